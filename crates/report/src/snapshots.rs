//! The paper's Fig. 6: the arms and the object at the snapshot instants, overlaid in one
//! oblique 3D view.

use std::path::Path;

use coop::report_data::{Series, arm_geometry, grasp_from_object, workspaces};
use coop::se3::Vector3;
use coop::task::Task;
use nalgebra::Point3;
use plotters::prelude::*;

use crate::ReportError;

/// The paper's Fig. 6: the arms (links as thick lines from joint origin to joint origin, the
/// base and the tool marked) and the object (the box of the task's `[object] size`, or the
/// polygon of the grasp points without one) at each snapshot instant, overlaid in one oblique
/// view, the early instants light and the late ones dark, each labelled with its time.
pub(crate) fn snapshots_figure(
    path: &Path,
    task: &Task,
    series: &Series,
) -> Result<(), ReportError> {
    let shots = snapshots(task, series)?;
    let (centre, half) = cube(&shots);
    let range = |k: usize| (centre[k] - half)..(centre[k] + half);
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        let root = SVGBackend::new(path, (1000, 760)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!(
                    "{}: the arms and the object at {} instants, t = 0 to {} s (Fig. 6)",
                    task.name,
                    shots.len(),
                    series.t.last().copied().unwrap_or(0.0)
                ),
                ("sans-serif", 20),
            )
            .margin(10)
            .build_cartesian_3d(range(0), range(2), range(1))?;
        chart.with_projection(|mut p| {
            p.yaw = 0.7;
            p.pitch = 0.45;
            p.scale = 0.85;
            p.into_matrix()
        });
        chart
            .configure_axes()
            .x_labels(5)
            .y_labels(5)
            .z_labels(5)
            .draw()?;
        let last = shots.len().saturating_sub(1).max(1) as f64;
        for (k, (t, arms, outline)) in shots.iter().enumerate() {
            // Light grey-blue at t = 0 to dark blue at t_f.
            let shade = 1.0 - k as f64 / last;
            let colour = RGBColor(
                (30.0 + 170.0 * shade) as u8,
                (60.0 + 150.0 * shade) as u8,
                (140.0 + 100.0 * shade) as u8,
            );
            // plotters' vertical axis is its second one; the world's is z.
            let to3 = |p: &Vector3<f64>| (p.x, p.z, p.y);
            for points in arms {
                chart.draw_series(LineSeries::new(
                    points.iter().map(to3),
                    colour.stroke_width(3),
                ))?;
                chart.draw_series(std::iter::once(Circle::new(
                    to3(&points[0]),
                    4,
                    colour.filled(),
                )))?;
                chart.draw_series(std::iter::once(Circle::new(
                    to3(&points[points.len() - 1]),
                    3,
                    RED.mix(0.5 + 0.5 * (1.0 - shade)).filled(),
                )))?;
            }
            chart.draw_series(LineSeries::new(
                outline.iter().map(to3),
                BLACK.mix(0.3 + 0.6 * (1.0 - shade)).stroke_width(1),
            ))?;
            // The time beside the object's far corner, which moves apart from instant to instant.
            let label = outline[2] + Vector3::new(0.0, 0.0, 0.03);
            chart.draw_series(std::iter::once(Text::new(
                format!("{t:.2} s"),
                to3(&label),
                ("sans-serif", 12)
                    .into_font()
                    .color(&BLACK.mix(0.4 + 0.6 * (1.0 - shade))),
            )))?;
        }
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| ReportError::Draw {
        path: path.to_owned(),
        message: e.to_string(),
    })
}

/// One instant of Fig. 6: its time, each arm's polyline (base, joint origins, tool), and the
/// object's outline.
type Shot = (f64, Vec<Vec<Vector3<f64>>>, Vec<Vector3<f64>>);

/// The snapshots of `series` as drawn: each arm's polyline and the object's outline (the box's
/// top and bottom faces, or without a box the polygon of the tool points).
fn snapshots(task: &Task, series: &Series) -> Result<Vec<Shot>, ReportError> {
    let mut workspaces = workspaces(task);
    let object = grasp_from_object(task, series);
    let mut shots = Vec::new();
    for (t, q, grasp) in &series.snapshots {
        let arms: Vec<_> = arm_geometry(task, &mut workspaces, q)?
            .into_iter()
            .map(|(points, _)| points)
            .collect();
        let outline: Vec<Vector3<f64>> = match &object {
            Some((grasp_from_object, size)) => {
                let pose = grasp * grasp_from_object;
                let (a, b, c) = (size[0] / 2.0, size[1] / 2.0, size[2] / 2.0);
                // The box's top face, then its bottom face, as closed loops.
                [c, -c]
                    .iter()
                    .flat_map(|&z| {
                        [(-a, -b), (a, -b), (a, b), (-a, b), (-a, -b)]
                            .map(|(x, y)| (pose * Point3::new(x, y, z)).coords)
                    })
                    .collect()
            }
            None => {
                let mut corners: Vec<_> = arms.iter().map(|p| p[p.len() - 1]).collect();
                corners.push(corners[0]);
                corners
            }
        };
        shots.push((*t, arms, outline));
    }
    Ok(shots)
}

/// The centre and half side of a cube around every point of `shots`: equal scales on the three
/// axes.
fn cube(shots: &[Shot]) -> (Vec<f64>, f64) {
    let all = shots
        .iter()
        .flat_map(|(_, arms, outline)| arms.iter().flatten().chain(outline.iter()));
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in all {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let half = (0..3).map(|k| hi[k] - lo[k]).fold(0.1f64, f64::max) / 2.0 * 1.05;
    let centre: Vec<f64> = (0..3).map(|k| (lo[k] + hi[k]) / 2.0).collect();
    (centre, half)
}

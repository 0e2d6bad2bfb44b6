//! The line figures of a report: Fig. 7 (eps_p), eps_o, sigma_min and each arm's joints
//! against their limits.

use std::path::Path;

use coop::report_data::{FLOOR, Series};
use coop::task::Task;
use plotters::prelude::*;

use crate::{FIGURES, ReportError};

const COLOURS: [RGBColor; 8] = [
    RGBColor(200, 30, 30),
    RGBColor(30, 60, 200),
    RGBColor(0, 140, 60),
    RGBColor(230, 130, 0),
    RGBColor(150, 40, 170),
    RGBColor(0, 150, 170),
    RGBColor(120, 80, 20),
    RGBColor(90, 90, 90),
];

type Curve<'a> = (&'a str, Vec<(f64, f64)>);

/// One figure: curves against time, a log or linear y axis, labelled axes, a legend, and
/// optional horizontal lines (`(label, y, colour index)`, dashed) such as joint limits.
fn figure(
    path: &Path,
    title: &str,
    y_label: &str,
    log_y: bool,
    curves: &[Curve<'_>],
    lines: &[(String, f64, usize)],
) -> Result<(), ReportError> {
    let t_max = curves
        .iter()
        .flat_map(|(_, p)| p.iter().map(|&(t, _)| t))
        .fold(0.0f64, f64::max)
        .max(1e-9);
    let ys = curves
        .iter()
        .flat_map(|(_, p)| p.iter().map(|&(_, y)| y))
        .chain(lines.iter().map(|l| l.1))
        .filter(|y| y.is_finite());
    let (y_min, y_max) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
        (lo.min(y), hi.max(y))
    });
    let (y_min, y_max) = if y_min <= y_max {
        (y_min, y_max)
    } else {
        (0.0, 1.0)
    };
    // Errors grow with time: their legend goes where the curves are not.
    let legend = if log_y {
        SeriesLabelPosition::LowerRight
    } else {
        SeriesLabelPosition::UpperRight
    };
    let decimals = if y_max - y_min > 10.0 { 0 } else { 3 };
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        let root = SVGBackend::new(path, (900, 560)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut builder = ChartBuilder::on(&root);
        builder
            .caption(title, ("sans-serif", 20))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(84);
        macro_rules! finish {
            ($chart:expr, $format:expr) => {{
                let mut chart = $chart;
                chart
                    .configure_mesh()
                    .x_desc("time (s)")
                    .y_desc(y_label)
                    .y_label_formatter(&$format)
                    .draw()?;
                for (k, (label, points)) in curves.iter().enumerate() {
                    let colour = COLOURS[k % COLOURS.len()];
                    chart
                        .draw_series(LineSeries::new(
                            points.iter().copied(),
                            colour.stroke_width(2),
                        ))?
                        .label(*label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
                }
                let mut labelled = Vec::new();
                for (label, y, k) in lines {
                    let colour = COLOURS[k % COLOURS.len()].mix(0.6);
                    let series = chart.draw_series(DashedLineSeries::new(
                        [(0.0, *y), (t_max, *y)],
                        6,
                        4,
                        colour.stroke_width(1),
                    ))?;
                    // One legend entry per label (a joint's lower and upper limit share one).
                    if !labelled.contains(label) {
                        labelled.push(label.clone());
                        series.label(label.as_str()).legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], colour)
                        });
                    }
                }
                chart
                    .configure_series_labels()
                    .position(legend)
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .draw()?;
            }};
        }
        if log_y {
            let low = 10f64.powf(y_min.max(FLOOR).log10().floor());
            let high = 10f64.powf(y_max.max(FLOOR).log10().ceil() + 0.01);
            finish!(
                builder.build_cartesian_2d(0.0..t_max, (low..high).log_scale())?,
                |y: &f64| format!("{y:.0e}")
            );
        } else {
            let pad = 0.05 * (y_max - y_min).max(1e-9);
            finish!(
                builder.build_cartesian_2d(0.0..t_max, (y_min - pad)..(y_max + pad))?,
                |y: &f64| format!("{y:.decimals$}")
            );
        }
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| ReportError::Draw {
        path: path.to_owned(),
        message: e.to_string(),
    })
}

/// Fig. 7 (eps_p) and the eps_o figure: one curve per run.
pub(crate) fn error_figures(task: &Task, runs: &[Series], dir: &Path) -> Result<(), ReportError> {
    let curves = |values: fn(&Series) -> &Vec<f64>| -> Vec<Curve<'_>> {
        runs.iter()
            .map(|s| {
                let points = s.t.iter().copied().zip(values(s).iter().copied()).collect();
                (s.label.as_str(), points)
            })
            .collect()
    };
    figure(
        &dir.join(FIGURES[0]),
        &format!("{}: relative positioning error eps_p (Fig. 7)", task.name),
        "eps_p (mm)",
        true,
        &curves(|s| &s.eps_p_mm),
        &[],
    )?;
    figure(
        &dir.join(FIGURES[1]),
        &format!("{}: relative orientation error eps_o", task.name),
        "eps_o (deg)",
        true,
        &curves(|s| &s.eps_o_deg),
        &[],
    )
}

/// Each arm's smallest singular value along `last`.
pub(crate) fn sigma_figure(task: &Task, last: &Series, dir: &Path) -> Result<(), ReportError> {
    let sigma_curves: Vec<Curve<'_>> = task
        .arms
        .iter()
        .zip(&last.sigma)
        .map(|(arm, sigma)| {
            (
                arm.name.as_str(),
                last.t.iter().copied().zip(sigma.iter().copied()).collect(),
            )
        })
        .collect();
    figure(
        &dir.join(FIGURES[2]),
        &format!(
            "{}: smallest singular value of each arm ({})",
            task.name, last.label
        ),
        "sigma_min (m)",
        false,
        &sigma_curves,
        &[],
    )
}

/// `joints-arm<i>.svg`: each arm's joints along `last`, with their finite limits dashed in the
/// joint's colour.
pub(crate) fn joint_figures(task: &Task, last: &Series, dir: &Path) -> Result<(), ReportError> {
    for (i, arm) in task.system.arms().iter().enumerate() {
        let joint_names: Vec<String> = (1..=arm.model.dof()).map(|j| format!("q{j}")).collect();
        let curves: Vec<Curve<'_>> = joint_names
            .iter()
            .enumerate()
            .map(|(j, name)| {
                let points = last
                    .t
                    .iter()
                    .zip(&last.q[i])
                    .map(|(&t, q)| (t, q[j].to_degrees()))
                    .collect();
                (name.as_str(), points)
            })
            .collect();
        let lines: Vec<(String, f64, usize)> = arm
            .model
            .joints()
            .iter()
            .enumerate()
            .flat_map(|(j, joint)| {
                [joint.limits.lower, joint.limits.upper]
                    .into_iter()
                    .filter(|x| x.is_finite())
                    .map(move |x| (format!("q{} limit", j + 1), x.to_degrees(), j))
            })
            .collect();
        figure(
            &dir.join(format!("joints-arm{}.svg", i + 1)),
            &format!(
                "{}: joints of arm {} ({}) with their limits",
                task.name, arm.name, last.label
            ),
            "joint angle (deg)",
            false,
            &curves,
            &lines,
        )?;
    }
    Ok(())
}

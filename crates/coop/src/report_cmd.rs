//! `coop report`: plots of a task's plans as SVG files (issue "Pictures", first part): the
//! paper's Fig. 6 (the arms and the object at 13 instants) and Fig. 7 (eps_p against time, one
//! curve per run), the relative-orientation error, each arm's joint angles with their limits,
//! and each arm's smallest singular value; and `report.html`, which holds them all with the
//! result tables and a 3D animation of the plan (crates/coop/src/report_html.rs).

use std::path::{Path, PathBuf};

use anyhow::{Context as _, bail};
use clap::Args;
use coop::kinematics::ArmWorkspace;
use coop::planner::{Joints, Mode, RunSummary, StepView};
use coop::se3::{Isometry3, Vector3};
use coop::task::{Task, load_task};
use nalgebra::Point3;
use plotters::prelude::*;

use crate::plan_cmd::plan_checked;

/// Arguments of `coop report`.
#[derive(Args, Debug)]
pub struct ReportArgs {
    /// Task file (TOML; format in docs/task-format.md).
    task: PathBuf,
    /// Write the figures and report.html here (created if missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Numbers of steps N, comma-separated (default: the task's `steps`).
    #[arg(long, value_delimiter = ',', value_name = "N,..")]
    steps: Option<Vec<usize>>,
    /// Modes, comma-separated (default: the task's `mode`).
    #[arg(long, value_delimiter = ',', value_name = "MODE,..")]
    mode: Option<Vec<Mode>>,
    /// Also write each figure as a PNG beside its SVG (same pixels on every machine: one
    /// embedded font).
    #[arg(long)]
    png: bool,
    /// Replace figures that are already in DIR.
    #[arg(long)]
    force: bool,
}

/// The figures `coop report` writes, besides one `joints-arm<i>.svg` per arm.
pub const FIGURES: [&str; 4] = [
    "fig7-eps-p.svg",
    "eps-o.svg",
    "sigma-min.svg",
    "fig6-snapshots.svg",
];

/// The self-contained page `coop report` writes beside the figures.
pub const REPORT_HTML: &str = "report.html";

/// The most instants in report.html's animation: longer runs are sampled evenly (each frame is
/// the plan's state at that instant, not an interpolation).
pub const ANIMATION_FRAMES: usize = 301;

/// Snapshots in `fig6-snapshots.svg`: t = 0, t_f / 12, ..., t_f, as the paper's Fig. 6.
pub const SNAPSHOTS: usize = 13;

/// The most points drawn per curve: longer runs are thinned to it, keeping each bin's largest
/// error so that no peak is lost.
const POINTS_PER_CURVE: usize = 2000;

/// Smallest error drawn on the log axes (exact zeros would have no place on them).
const FLOOR: f64 = 1e-16;

/// One instant of the animation.
pub(crate) struct Frame {
    pub t: f64,
    pub eps_p_mm: f64,
    pub eps_o_deg: f64,
    pub q: Vec<Joints>,
    pub desired_world_from_master_grasp: Isometry3<f64>,
    /// Reached by a step damped and slowed near a singularity.
    pub degraded: bool,
}

/// What one run left for the figures.
pub(crate) struct Series {
    pub label: String,
    pub mode: Mode,
    pub n: usize,
    t: Vec<f64>,
    eps_p_mm: Vec<f64>,
    eps_o_deg: Vec<f64>,
    q: Vec<Vec<Joints>>,
    sigma: Vec<Vec<f64>>,
    /// At each snapshot instant: its time, each arm's configuration, the desired master grasp.
    snapshots: Vec<(f64, Vec<Joints>, Isometry3<f64>)>,
    /// At most [`ANIMATION_FRAMES`] instants, evenly spread from t = 0 to t_f.
    pub frames: Vec<Frame>,
    /// The planner's summary (set once the run is over).
    pub summary: Option<RunSummary>,
    /// The first joint limit crossed, as `coop check` words it.
    pub violation: Option<String>,
}

fn record(task: &Task, n: usize, mode: Mode) -> anyhow::Result<Series> {
    let m = task.system.len();
    // A plan slowed near a singularity (`singularity = "damped"`) takes more than N steps:
    // learn how many first (a plan takes milliseconds), so that the curves, the snapshots and
    // the animation cover all of it. A failure shows in the run below.
    let total = match task.settings.damping {
        Some(_) => plan_checked(task, &task.settings(n, mode), ())
            .0
            .map_or(n, |s| s.steps_taken),
        None => n,
    };
    let stride = total.div_ceil(POINTS_PER_CURVE).max(1);
    let mut series = Series {
        label: format!("{mode}, N = {n}"),
        mode,
        n,
        t: Vec::new(),
        eps_p_mm: Vec::new(),
        eps_o_deg: Vec::new(),
        q: vec![Vec::new(); m],
        sigma: vec![Vec::new(); m],
        snapshots: Vec::new(),
        frames: Vec::new(),
        summary: None,
        violation: None,
    };
    let snapshot_steps: Vec<usize> = (0..SNAPSHOTS)
        .map(|i| (i * total + (SNAPSHOTS - 1) / 2) / (SNAPSHOTS - 1))
        .collect();
    let frames = ANIMATION_FRAMES.min(total + 1);
    let frame_steps: Vec<usize> = (0..frames)
        .map(|i| (i * total + (frames - 1) / 2) / (frames - 1).max(1))
        .collect();
    let mut next_frame = 0;
    // Each bin of `stride` instants keeps its largest errors and its last state.
    let (mut bin_p, mut bin_o) = (0.0f64, 0.0f64);
    let visitor = |step: &StepView<'_>| {
        if snapshot_steps.contains(&step.step)
            && series.snapshots.last().is_none_or(|s| s.0 < step.t)
        {
            series.snapshots.push((
                step.t,
                step.q.to_vec(),
                *step.desired_world_from_master_grasp,
            ));
        }
        if frame_steps.get(next_frame) == Some(&step.step) {
            next_frame += 1;
            series.frames.push(Frame {
                t: step.t,
                eps_p_mm: step.metrics.eps_p * 1e3,
                eps_o_deg: step.metrics.eps_o.to_degrees(),
                q: step.q.to_vec(),
                desired_world_from_master_grasp: *step.desired_world_from_master_grasp,
                degraded: step.degraded,
            });
        }
        bin_p = bin_p.max(step.metrics.eps_p * 1e3);
        bin_o = bin_o.max(step.metrics.eps_o.to_degrees());
        if step.step.is_multiple_of(stride) || step.step == total {
            series.t.push(step.t);
            series.eps_p_mm.push(bin_p.max(FLOOR));
            series.eps_o_deg.push(bin_o.max(FLOOR));
            for i in 0..m {
                series.q[i].push(step.q[i].clone());
                series.sigma[i].push(step.sigma_min[i]);
            }
            bin_p = 0.0;
            bin_o = 0.0;
        }
    };
    let (result, _, limits) = plan_checked(task, &task.settings(n, mode), visitor);
    series.summary =
        Some(result.map_err(|e| anyhow::anyhow!("task {}, {mode}, N = {n}: {e}", task.name))?);
    series.violation = limits
        .first_violation()
        .map(|v| crate::plan_cmd::describe_violation(task, v));
    Ok(series)
}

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
) -> anyhow::Result<()> {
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
    draw().map_err(|e| anyhow::anyhow!("{}: cannot draw the figure: {e}", path.display()))
}

/// One FK workspace per arm.
pub(crate) fn workspaces(task: &Task) -> Vec<ArmWorkspace> {
    task.system
        .arms()
        .iter()
        .map(|a| ArmWorkspace::new(&a.model))
        .collect()
}

/// The task's object box in the master grasp frame, with its size: the object rides on the
/// desired master grasp (eq. 9-12 move the grasp frame; the object is rigid with it), so its
/// pose at any instant is that grasp times this offset, fixed at t = 0.
pub(crate) fn grasp_from_object(
    task: &Task,
    series: &Series,
) -> Option<(Isometry3<f64>, [f64; 3])> {
    let start = series
        .frames
        .first()
        .map(|f| f.desired_world_from_master_grasp)
        .unwrap_or_else(Isometry3::identity);
    task.object
        .as_ref()
        .and_then(|o| o.world_from_object.zip(o.size))
        .map(|(world_from_object, size)| (start.inverse() * world_from_object, size))
}

/// One arm as drawn: its base, every joint origin and its tool point in the world, and its
/// world-frame tool pose.
pub(crate) type ArmGeometry = (Vec<Vector3<f64>>, Isometry3<f64>);

/// Each arm's [`ArmGeometry`] at `q`.
pub(crate) fn arm_geometry(
    task: &Task,
    workspaces: &mut [ArmWorkspace],
    q: &[Joints],
) -> anyhow::Result<Vec<ArmGeometry>> {
    let mut arms = Vec::with_capacity(q.len());
    for ((arm, ws), q) in task.system.arms().iter().zip(workspaces).zip(q) {
        let world_from_tool = arm.world_from_base * arm.model.forward_kinematics(ws, q)?;
        let mut points = vec![arm.world_from_base.translation.vector];
        points.extend(
            ws.joint_origins()
                .map(|p| (arm.world_from_base * Point3::from(p)).coords),
        );
        points.push(world_from_tool.translation.vector);
        arms.push((points, world_from_tool));
    }
    Ok(arms)
}

/// The paper's Fig. 6: the arms (links as thick lines from joint origin to joint origin, the
/// base and the tool marked) and the object (the box of the task's `[object] size`, or the
/// polygon of the grasp points without one) at each snapshot instant, overlaid in one oblique
/// view, the early instants light and the late ones dark, each labelled with its time.
fn snapshots_figure(path: &Path, task: &Task, series: &Series) -> anyhow::Result<()> {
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
    // Equal scales on the three axes: a cube around the scene.
    let half = (0..3).map(|k| hi[k] - lo[k]).fold(0.1f64, f64::max) / 2.0 * 1.05;
    let centre: Vec<f64> = (0..3).map(|k| (lo[k] + hi[k]) / 2.0).collect();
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
    draw().map_err(|e| anyhow::anyhow!("{}: cannot draw the figure: {e}", path.display()))
}

/// Runs `coop report`.
pub fn run(args: &ReportArgs) -> anyhow::Result<()> {
    let task = load_task(&args.task)?;
    let steps = args.steps.clone().unwrap_or_else(|| task.steps.clone());
    if let Some(&bad) = steps
        .iter()
        .find(|&&n| !(1..=coop::planner::MAX_STEPS).contains(&n))
    {
        bail!("--steps: {}", coop::task::steps_message(bad as i128));
    }
    let modes = args.mode.clone().unwrap_or_else(|| task.modes.clone());
    let text = write_report(&task, &steps, &modes, &args.out, args.png, args.force)?;
    crate::plan_cmd::print(&text)
}

/// Plans `task` for every mode and N and writes the figures into `dir`, each also as a PNG with
/// `png` (refusing to replace figures already there unless `force`); returns a line naming them. `coop plan --report`
/// calls it with the plan's own task (after `--master`, `--profile`).
pub fn write_report(
    task: &Task,
    steps: &[usize],
    modes: &[Mode],
    dir: &Path,
    png: bool,
    force: bool,
) -> anyhow::Result<String> {
    let m = task.system.len();
    let mut names: Vec<String> = FIGURES.iter().map(|s| (*s).to_owned()).collect();
    names.extend((1..=m).map(|i| format!("joints-arm{i}.svg")));
    if png {
        let pngs: Vec<String> = names.iter().map(|n| n.replace(".svg", ".png")).collect();
        names.extend(pngs);
    }
    names.push(REPORT_HTML.to_owned());
    let existing: Vec<&String> = names.iter().filter(|n| dir.join(n).exists()).collect();
    if !force && !existing.is_empty() {
        bail!(
            "{}: figures are already there ({}); pass --force to replace them",
            dir.display(),
            existing
                .iter()
                .map(|s| s.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot create the directory", dir.display()))?;
    let mut runs = Vec::new();
    for &mode in modes {
        for &n in steps {
            runs.push(record(task, n, mode)?);
        }
    }
    let curves = |values: fn(&Series) -> &Vec<f64>| -> Vec<Curve<'_>> {
        runs.iter()
            .map(|s| {
                let points = s.t.iter().copied().zip(values(s).iter().copied()).collect();
                (s.label.as_str(), points)
            })
            .collect()
    };
    let out = |name: &str| dir.join(name);
    figure(
        &out(FIGURES[0]),
        &format!("{}: relative positioning error eps_p (Fig. 7)", task.name),
        "eps_p (mm)",
        true,
        &curves(|s| &s.eps_p_mm),
        &[],
    )?;
    figure(
        &out(FIGURES[1]),
        &format!("{}: relative orientation error eps_o", task.name),
        "eps_o (deg)",
        true,
        &curves(|s| &s.eps_o_deg),
        &[],
    )?;
    // The joints and sigma_min of the last run (the last mode, the largest N given last).
    let Some(last) = runs.last() else {
        bail!("nothing to plot: no steps or no modes");
    };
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
        &out(FIGURES[2]),
        &format!(
            "{}: smallest singular value of each arm ({})",
            task.name, last.label
        ),
        "sigma_min (m)",
        false,
        &sigma_curves,
        &[],
    )?;
    snapshots_figure(&out(FIGURES[3]), task, last)?;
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
        // Each joint's finite limits, dashed in the joint's colour.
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
            &out(&format!("joints-arm{}.svg", i + 1)),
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
    let svgs: Vec<&String> = names.iter().filter(|n| n.ends_with(".svg")).collect();
    crate::report_html::write(task, &runs, dir, &svgs)?;
    if png {
        for svg in &svgs {
            let file = dir.join(svg);
            crate::report_png::rasterise(&file, &file.with_extension("png"))?;
        }
    }
    Ok(format!(
        "wrote {} files to {}: {}\n",
        names.len(),
        dir.display(),
        names.join(", ")
    ))
}

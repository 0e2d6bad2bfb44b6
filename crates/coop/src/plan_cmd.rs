//! `coop plan`: run a task file for several numbers of steps and modes, print a table (or JSON),
//! and optionally write trajectories, error series and the resolved task to a directory.
//!
//! With no arguments at all, `coop` runs the paper's example embedded in the binary
//! ([`run_paper_example`]).

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::{Context, bail};
use clap::Args;
use comfy_table::{Table, presets::UTF8_FULL_CONDENSED};
use coop::batch;
use coop::planner::{
    LimitCheck, LimitKind, Mode, PlanError, PlannerSettings, RunSummary, StepView, StepVisitor,
    TimeScaling, Violation, plan,
};
use coop::task::{Task, load_task};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;

use crate::output::matrix_rows;

/// Arguments of `coop plan`.
#[derive(Args, Debug)]
pub struct PlanArgs {
    /// Task file (TOML; format in docs/task-format.md).
    task: PathBuf,
    /// Numbers of steps N to run, comma-separated (default: the task's `steps`).
    #[arg(long, value_delimiter = ',', value_name = "N,..")]
    steps: Option<Vec<usize>>,
    /// Modes to run: open-loop, open-loop-rk2, open-loop-rk4, closed-loop, newton,
    /// comma-separated (default: the task's `mode`).
    #[arg(long, value_delimiter = ',', value_name = "MODE,..")]
    mode: Option<Vec<Mode>>,
    /// Time profile tau(t): linear (the paper's), cubic, quintic or trapezoidal (default: the
    /// task's `profile`, or linear).
    #[arg(long, value_name = "PROFILE")]
    profile: Option<TimeScaling>,
    /// Plan each run at the smallest t_f that keeps every joint of every arm within its speed
    /// and acceleration limits (from the robot files) under the profile; the table gives t_f.
    #[arg(long)]
    fastest: bool,
    /// Instead of --steps: for each mode, find the smallest N whose largest eps_p is at most
    /// this (m), report it, and run that N.
    #[arg(long, value_name = "METRES", conflicts_with = "steps")]
    target_eps_p: Option<f64>,
    /// Make another arm the master: its name, or its position in [[arms]] from 0; `auto` picks
    /// the one with the smallest open-loop drift and says by how much they differ.
    #[arg(long, value_name = "NAME|INDEX")]
    master: Option<String>,
    /// Write trajectory-<mode>-N<steps>.csv, errors-<mode>-N<steps>.csv and task.json here
    /// (created if missing).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print JSON: {"runs": [{"steps", "mode", "eps_p_max_m", ...}]}.
    #[arg(long)]
    json: bool,
    /// After the plans, write the figures and report.html of `coop report` into this directory.
    #[arg(long, value_name = "DIR")]
    report: Option<PathBuf>,
    /// With --report: each figure also as a PNG (as `coop report --png`).
    #[arg(long)]
    png: bool,
    /// No progress bar (there is one on a terminal for batches of a million instants or more).
    #[arg(long)]
    quiet: bool,
    /// With --out or --report: replace files that are already there (without it, coop refuses
    /// to overwrite them).
    #[arg(long)]
    force: bool,
    /// Run the (N, mode) runs on this many threads (default: rayon's, RAYON_NUM_THREADS or one
    /// per core). Results are the same, bit for bit, and printed in the same order.
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u16).range(1..))]
    threads: Option<u16>,
    /// Leave the worker threads to the operating system's scheduler. By default each is pinned
    /// to a CPU of its own when the process may use at least as many CPUs as there are threads
    /// (unpinned, two workers can share one CPU for milliseconds while another idles).
    #[arg(long)]
    no_pin: bool,
}

/// One degraded step of a run (`coop_planner::DegradedStep`).
#[derive(Serialize, Clone, Debug)]
struct DegradedJson {
    step: usize,
    t: f64,
    arm: String,
    sigma_min: f64,
    lambda: f64,
    scale: f64,
    eps_p_m: f64,
    newton_residual: f64,
}

/// One run's figures, the documented `--json` format.
#[derive(Serialize, Clone, Debug)]
struct RunJson {
    steps: usize,
    mode: String,
    eps_p_max_m: f64,
    eps_p_final_m: f64,
    eps_o_max_rad: f64,
    master_position_error_max_m: f64,
    master_orientation_error_max_rad: f64,
    sigma_min: Vec<f64>,
    /// t_f of the run (s): the task's, or the one --fastest found; later when `singularity =
    /// "damped"` slowed the motion.
    duration_s: f64,
    /// Steps taken: N, or more when the motion was slowed near a singularity.
    steps_taken: usize,
    /// Steps taken near a singularity (damped and slowed, `singularity = "damped"`).
    degraded_steps: Vec<DegradedJson>,
    /// The largest eps_p over the instants reached by regular steps, and by degraded ones (m).
    eps_p_max_regular_m: f64,
    eps_p_max_degraded_m: Option<f64>,
    /// The time profile.
    profile: String,
    /// Every joint stayed within its position, speed and acceleration limits.
    within_limits: bool,
    /// The first limit crossed, in words, or null.
    first_violation: Option<String>,
    /// The largest peak joint speed over its limit (joints with a known limit), or null.
    peak_speed_ratio: Option<f64>,
    elapsed_s: f64,
}

#[derive(Serialize)]
struct RunsJson {
    runs: Vec<RunJson>,
}

/// Runs `coop plan`.
pub fn run(args: &PlanArgs) -> anyhow::Result<()> {
    if args.force && args.out.is_none() && args.report.is_none() {
        bail!("--force: it applies to the files of --out or --report; give one of them");
    }
    if args.png && args.report.is_none() {
        bail!("--png: it applies to the figures of --report; give --report DIR");
    }
    let mut task = load_task(&args.task)?;
    if let Some(profile) = args.profile {
        task.settings.time_scaling = profile;
    }
    if args.master.as_deref() == Some("auto") {
        task = auto_master(task)?;
    } else if let Some(master) = &args.master {
        let Some(index) = task.arm_index(master) else {
            let names: Vec<&str> = task.arms.iter().map(|a| a.name.as_str()).collect();
            bail!(
                "--master {master}: no arm has this name or index (the arms are {}, indices 0 to {})",
                names.join(", "),
                names.len() - 1
            );
        };
        task = task.with_master(index)?;
    }
    let steps = match &args.steps {
        Some(steps) => {
            if let Some(&bad) = steps
                .iter()
                .find(|&&n| !(1..=coop::planner::MAX_STEPS).contains(&n))
            {
                bail!("--steps: {}", coop::task::steps_message(bad as i128));
            }
            steps.clone()
        }
        None => task.steps.clone(),
    };
    let modes = args.mode.clone().unwrap_or_else(|| task.modes.clone());
    // (N, mode) of every run: the task's or --steps' N for each mode, or the N found for the
    // --target-eps-p of each mode.
    let list: Vec<(usize, Mode)> = match args.target_eps_p {
        None => modes
            .iter()
            .flat_map(|&mode| steps.iter().map(move |&n| (n, mode)))
            .collect(),
        Some(target) => {
            if !(target.is_finite() && target > 0.0) {
                bail!("--target-eps-p: give a positive number of metres, got {target}");
            }
            let mut list = Vec::with_capacity(modes.len());
            for &mode in &modes {
                let (n, summary) = coop::planner::smallest_steps_for_eps_p(
                    &task.system,
                    &task.motion,
                    &task.initial,
                    &task.settings(1, mode),
                    target,
                )
                .with_context(|| format!("--target-eps-p {target:e}, {mode}"))?;
                eprintln!(
                    "{mode}: N = {n} is the smallest number of steps with max eps_p <= {target:e} m \
                     ({:.3e} m)",
                    summary.metrics.eps_p.max
                );
                list.push((n, mode));
            }
            list
        }
    };
    if let Some(dir) = &args.out {
        // Refuse before anything runs, so an earlier run's results are never half replaced.
        let mut names = vec!["task.json".to_owned()];
        for (n, mode) in &list {
            names.push(format!("trajectory-{mode}-N{n}.csv"));
            names.push(format!("errors-{mode}-N{n}.csv"));
        }
        let existing: Vec<&str> = names
            .iter()
            .filter(|name| dir.join(name).exists())
            .map(String::as_str)
            .collect();
        if !args.force && !existing.is_empty() {
            bail!(
                "--out {}: {} already there ({}); pass --force to replace the results",
                dir.display(),
                if existing.len() == 1 {
                    "a result file is"
                } else {
                    "result files are"
                },
                existing.join(", ")
            );
        }
        std::fs::create_dir_all(dir)
            .with_context(|| format!("--out {}: cannot create the directory", dir.display()))?;
        remove_stale_temporaries(dir);
        // The N of the runs: with --target-eps-p, the ones found.
        let mut used: Vec<usize> = match args.target_eps_p {
            Some(_) => list.iter().map(|&(n, _)| n).collect(),
            None => steps.clone(),
        };
        if args.target_eps_p.is_some() {
            used.sort_unstable();
            used.dedup();
        }
        write_task_json(dir, &task, &used, &modes)?;
    }
    let instants: u64 = list.iter().map(|&(n, _)| n as u64 + 1).sum();
    let bar = progress_bar(instants, args.quiet);
    let batch = || run_batch(&task, &list, args.out.as_deref(), args.fastest, &bar);
    let runs = batch::thread_pool(args.threads.map(usize::from), !args.no_pin)
        .context("cannot start the thread pool")?
        .install(batch)?;
    bar.finish_and_clear();
    if let Some(dir) = &args.report {
        // Every N of the runs, in every mode of the runs, drawn from the same task.
        let mut report_steps: Vec<usize> = list.iter().map(|&(n, _)| n).collect();
        report_steps.sort_unstable();
        report_steps.dedup();
        let line = crate::report_cmd::write_report(
            &task,
            &report_steps,
            &modes,
            dir,
            args.png,
            args.force,
        )?;
        eprint!("{line}");
    }
    if args.json {
        print(&format!(
            "{}\n",
            serde_json::to_string_pretty(&RunsJson { runs })?
        ))
    } else {
        print(&format!("{}\n{}", title(&task), runs_table(&task, &runs)))
    }
}

/// `--master auto`: the master with the smallest open-loop eps_p at the task's largest N, with a
/// report of every candidate on standard error. In coop each arm's open-loop differential is the
/// exact twist of its own desired segment (eq. 18 on `log(G_k^-1 G_k+1)`), so the master only
/// names the frame the motion is written in and the candidates differ at rounding level; the
/// report says so when it is the case.
fn auto_master(task: Task) -> anyhow::Result<Task> {
    let n = task.steps.iter().copied().max().unwrap_or(400);
    let mut drifts = Vec::with_capacity(task.arms.len());
    for index in 0..task.arms.len() {
        let candidate = task.with_master(index)?;
        let summary = plan(
            &candidate.system,
            &candidate.motion,
            &candidate.initial,
            &candidate.settings(n, Mode::OpenLoop),
            &mut (),
        )
        .map_err(|e| run_error(&candidate, Mode::OpenLoop, n, &e))?;
        drifts.push((summary.metrics.eps_p.max, index, candidate));
    }
    let best = drifts
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.0.total_cmp(&b.1.0).then(a.0.cmp(&b.0)))
        .map(|(k, _)| k)
        .unwrap_or(0);
    let (lowest, highest) = drifts.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), d| {
        (lo.min(d.0), hi.max(d.0))
    });
    let mut report = format!("--master auto: open-loop max eps_p at N = {n} with each master:");
    for (drift, index, _) in &drifts {
        report += &format!(" {} {:.6e} m;", task.arms[*index].name, drift);
    }
    let spread = (highest - lowest) / lowest.max(f64::MIN_POSITIVE);
    // Differences at rounding level choose nothing: the task's own master stays.
    let best = if spread < 1e-6 {
        task.system.master()
    } else {
        best
    };
    let name = &task.arms[drifts[best].1].name;
    report += &if spread < 1e-6 {
        format!(
            " the same to {spread:.1e} (relative): each arm's differential is the exact twist of \
             its own segment, so the master only names the frame; keeping {name}"
        )
    } else {
        format!(
            " {name} drifts least ({:.1} % below the largest)",
            spread * 100.0
        )
    };
    eprintln!("{report}");
    Ok(drifts.swap_remove(best).2)
}

/// `coop` with no arguments: the paper's Sec. 4 example (embedded, robots included) for its N
/// in open-loop and newton modes, one table per mode.
pub fn run_paper_example() -> anyhow::Result<()> {
    let task = Task::paper_example()?;
    let mut text = format!("{}\n", title(&task));
    let modes = [Mode::OpenLoop, Mode::Newton];
    let list: Vec<(usize, Mode)> = modes
        .iter()
        .flat_map(|&mode| task.steps.iter().map(move |&n| (n, mode)))
        .collect();
    let runs = run_batch(&task, &list, None, false, &ProgressBar::hidden())?;
    for runs in runs.chunks(task.steps.len().max(1)) {
        text += &format!("\n{}", runs_table(&task, runs));
    }
    print(&text)
}

fn title(task: &Task) -> String {
    let names: Vec<&str> = task.arms.iter().map(|a| a.name.as_str()).collect();
    let master = &task.arms[task.system.master()].name;
    let frame = match task.applied_to {
        coop::task::AppliedTo::MasterGrasp => "the master's grasp frame",
        coop::task::AppliedTo::Object => "the object frame",
    };
    let embedded = if task.arms.iter().any(|a| a.embedded) {
        ", embedded"
    } else {
        ""
    };
    format!(
        "task {} ({}{embedded}): arms {} (master {master}), motion on {frame}, t_f = {} s",
        task.name,
        task.source.display(),
        names.join(", "),
        task.duration
    )
}

/// Writes to stdout; a closed pipe (`coop ... | head`) ends the output quietly.
pub(crate) fn print(text: &str) -> anyhow::Result<()> {
    let mut out = io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != io::ErrorKind::BrokenPipe => Err(e).context("cannot write to stdout"),
        _ => Ok(()),
    }
}

/// Runs every (N, mode) of `list` in parallel on the current rayon pool, the costliest first
/// (`coop::batch`); the results come back in the order of `list`. Each run is independent and
/// deterministic, so the figures (all but the wall time) and the CSV files are bit-identical to a
/// serial batch. On failure, the error of the first failing run in `list` order, as a serial
/// batch would report it.
fn run_batch(
    task: &Task,
    list: &[(usize, Mode)],
    out: Option<&Path>,
    fastest: bool,
    bar: &ProgressBar,
) -> anyhow::Result<Vec<RunJson>> {
    batch::map_costliest_first(
        list,
        |&(n, mode)| batch::plan_cost(n, mode),
        |&(n, mode)| run_one(task, n, mode, out, fastest, bar),
    )
    .into_iter()
    .collect()
}

/// Plans `task` with `settings`, feeding `visitor` and a [`LimitCheck`]; returns both.
pub(crate) fn plan_checked<V: StepVisitor>(
    task: &Task,
    settings: &PlannerSettings,
    visitor: V,
) -> (Result<RunSummary, PlanError>, V, LimitCheck) {
    let mut both = (visitor, LimitCheck::new(&task.system));
    let result = plan(
        &task.system,
        &task.motion,
        &task.initial,
        settings,
        &mut both,
    );
    (result, both.0, both.1)
}

/// A plan error with the task, mode and N in front, and a hint where one helps.
fn run_error(task: &Task, mode: Mode, n: usize, error: &PlanError) -> anyhow::Error {
    let hint = hint(task, error);
    anyhow::anyhow!(
        "task {} ({}), {mode}, N = {n}: {error}{hint}",
        task.name,
        task.source.display()
    )
}

/// Counts instants into a progress bar, a batch at a time (the bar is shared by the threads).
struct Progress<'a> {
    bar: &'a ProgressBar,
    pending: u64,
}

impl StepVisitor for Progress<'_> {
    fn visit(&mut self, _: &StepView<'_>) {
        self.pending += 1;
        if self.pending == 4096 {
            self.bar.inc(self.pending);
            self.pending = 0;
        }
    }
}

impl Drop for Progress<'_> {
    fn drop(&mut self) {
        self.bar.inc(self.pending);
    }
}

/// A progress bar over `instants` on standard error, for long batches on a terminal; hidden
/// with `quiet`, when standard error is not a terminal, or for batches under a million instants.
fn progress_bar(instants: u64, quiet: bool) -> ProgressBar {
    use std::io::IsTerminal as _;
    if quiet || instants < 1_000_000 || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(instants), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {human_pos}/{human_len} instants, {eta} left")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

fn run_one(
    task: &Task,
    n: usize,
    mode: Mode,
    out: Option<&Path>,
    fastest: bool,
    bar: &ProgressBar,
) -> anyhow::Result<RunJson> {
    let progress = Progress { bar, pending: 0 };
    let mut settings = task.settings(n, mode);
    let start = Instant::now();
    if fastest {
        // The joint path does not depend on t_f: one plan at the task's t_f gives the speeds
        // and accelerations, which scale as 1/t_f and 1/t_f^2 (coop_planner::LimitCheck).
        let (result, (), check) = plan_checked(task, &settings, ());
        result.map_err(|e| run_error(task, mode, n, &e))?;
        settings.duration = check.fastest_duration(settings.duration).with_context(|| {
            format!(
                "--fastest: no joint of any arm of task {} has a speed or acceleration limit in \
                 its robot file",
                task.name
            )
        })?;
    }
    let (result, check) = match out {
        Some(dir) => {
            let writer = CsvWriter::create(dir, task, n, mode)?;
            let (result, (writer, _), check) = plan_checked(task, &settings, (writer, progress));
            if result.is_ok() {
                writer.commit()?;
            } else {
                writer.discard();
            }
            (result, check)
        }
        None => {
            let (result, _, check) = plan_checked(task, &settings, progress);
            (result, check)
        }
    };
    let elapsed = start.elapsed().as_secs_f64();
    let summary: RunSummary = result.map_err(|e| run_error(task, mode, n, &e))?;
    let m = &summary.metrics;
    Ok(RunJson {
        steps: n,
        mode: mode.to_string(),
        eps_p_max_m: m.eps_p.max,
        eps_p_final_m: m.eps_p.last,
        eps_o_max_rad: m.eps_o.max,
        master_position_error_max_m: m.master_position_error.max,
        master_orientation_error_max_rad: m.master_orientation_error.max,
        sigma_min: summary.sigma_min,
        duration_s: summary.duration,
        steps_taken: summary.steps_taken,
        eps_p_max_regular_m: summary.eps_p_max_regular,
        eps_p_max_degraded_m: summary.degraded.iter().map(|d| d.eps_p).reduce(f64::max),
        degraded_steps: summary
            .degraded
            .iter()
            .map(|d| DegradedJson {
                step: d.step,
                t: d.t,
                arm: task.arms[d.arm].name.clone(),
                sigma_min: d.sigma_min,
                lambda: d.lambda,
                scale: d.scale,
                eps_p_m: d.eps_p,
                newton_residual: d.residual,
            })
            .collect(),
        profile: settings.time_scaling.to_string(),
        within_limits: check.first_violation().is_none(),
        first_violation: check.first_violation().map(|v| describe_violation(task, v)),
        peak_speed_ratio: peak_speed_ratio(&check),
        elapsed_s: elapsed,
    })
}

/// The largest peak speed over its limit, over the joints with a known limit.
pub(crate) fn peak_speed_ratio(check: &LimitCheck) -> Option<f64> {
    check
        .joints()
        .iter()
        .flatten()
        .filter_map(|j| j.speed_ratio())
        .reduce(f64::max)
}

/// A violation in words: arm, joint, what, the value and the limit, and when.
pub(crate) fn describe_violation(task: &Task, v: &Violation) -> String {
    let arm = &task.arms[v.arm].name;
    let prismatic = task.system.arms()[v.arm]
        .model
        .joints()
        .get(v.joint - 1)
        .is_some_and(|j| j.kind == coop::kinematics::JointKind::Prismatic);
    let length = if prismatic { "m" } else { "rad" };
    let (value, limit) = (v.value, v.limit);
    let unit = match v.kind {
        LimitKind::Position => length.to_owned(),
        LimitKind::Velocity => format!("{length}/s"),
        LimitKind::Acceleration => format!("{length}/s^2"),
    };
    let relation = match v.kind {
        LimitKind::Position => "beyond its limit",
        _ => "above its limit",
    };
    format!(
        "arm `{arm}` joint {} {} {value:.4} {unit} {relation} {limit:.4} {unit} at t = {:.4} s",
        v.joint,
        v.kind.as_str(),
        v.t
    )
}

/// A figure for a person: 4 significant digits, scientific when small or large.
fn figure(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 {
        "0".into()
    } else if !x.is_finite() {
        format!("{x}")
    } else if (1e-3..1e5).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.2e}")
    }
}

fn runs_table(task: &Task, runs: &[RunJson]) -> String {
    let mut table = Table::new();
    table.load_style(UTF8_FULL_CONDENSED);
    let mut header: Vec<String> = [
        "N",
        "mode",
        "ε_p max (mm)",
        "ε_p final (mm)",
        "ε_o max (°)",
        "master max (mm)",
        "master max (°)",
    ]
    .iter()
    .map(|s| (*s).to_owned())
    .collect();
    header.extend(task.arms.iter().map(|a| format!("σ_min {}", a.name)));
    header.extend(["t_f (s)".into(), "limits".into(), "time (ms)".into()]);
    table.set_header(header);
    for run in runs {
        let mut row = vec![
            run.steps.to_string(),
            run.mode.clone(),
            figure(run.eps_p_max_m * 1e3),
            figure(run.eps_p_final_m * 1e3),
            figure(run.eps_o_max_rad.to_degrees()),
            figure(run.master_position_error_max_m * 1e3),
            figure(run.master_orientation_error_max_rad.to_degrees()),
        ];
        row.extend(run.sigma_min.iter().map(|s| format!("{s:.4}")));
        row.push(figure(run.duration_s));
        row.push(match (&run.first_violation, run.peak_speed_ratio) {
            (Some(_), _) => "crossed (see below)".into(),
            (None, Some(r)) => format!("ok, speed {:.0} %", r * 100.0),
            (None, None) => "ok".into(),
        });
        row.push(format!("{:.1}", run.elapsed_s * 1e3));
        table.add_row(row);
    }
    let mut text = format!("{table}\n");
    for run in runs {
        if let Some(violation) = &run.first_violation {
            text += &format!("N = {}, {}: {violation}\n", run.steps, run.mode);
        }
        if let (Some(first), Some(last)) = (run.degraded_steps.first(), run.degraded_steps.last()) {
            let lowest = run
                .degraded_steps
                .iter()
                .min_by(|a, b| a.sigma_min.total_cmp(&b.sigma_min))
                .unwrap_or(first);
            text += &format!(
                "N = {}, {}: {} degraded steps near a singularity (damped, slowed; t = {:.3} .. \
                 {:.3} s, {} steps in all, t_f {:.3} s): lowest sigma_min {:.2e} ({}), eps_p \
                 max {} mm on them, {} mm elsewhere\n",
                run.steps,
                run.mode,
                run.degraded_steps.len(),
                first.t,
                last.t,
                run.steps_taken,
                run.duration_s,
                lowest.sigma_min,
                lowest.arm,
                figure(run.eps_p_max_degraded_m.unwrap_or(0.0) * 1e3),
                figure(run.eps_p_max_regular_m * 1e3),
            );
        }
    }
    text
}

/// Extra words for errors whose cause is often a unit mistake.
fn hint(task: &Task, error: &PlanError) -> String {
    let PlanError::Unreachable { arm, .. } = error else {
        return String::new();
    };
    let Some(i) = task.arms.iter().position(|a| &a.name == arm) else {
        return String::new();
    };
    let target = task
        .system
        .desired_base_from_tool(i, &task.motion.world_from_master_grasp(0.0));
    let distance = target.translation.vector.norm();
    let unit = if distance > 50.0 {
        ": were they given in millimetres?"
    } else {
        ""
    };
    format!(
        " (its tool target is {distance:.3} m from its base origin; lengths in task files are metres{unit})"
    )
}

// ---------------------------------------------------------------------------------------------
// Files.

/// Removes the temporary files (`.<name>.<pid>.<serial>.tmp`) that runs killed mid-write left in
/// `dir`: those whose process is gone. A process is known to be alive only where `/proc` tells
/// (Linux); elsewhere nothing is removed, so a concurrent run's files are never touched.
fn remove_stale_temporaries(dir: &Path) {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        let Some(stem) = name.strip_prefix('.').and_then(|n| n.strip_suffix(".tmp")) else {
            continue;
        };
        // `<result name>.<pid>.<serial>`: the pid is the second field from the end.
        let mut fields = stem.rsplit('.');
        let (Some(serial), Some(pid)) = (fields.next(), fields.next()) else {
            continue;
        };
        if serial.parse::<usize>().is_err() {
            continue;
        }
        if let Ok(pid) = pid.parse::<u32>()
            && pid != std::process::id()
            && !proc.join(pid.to_string()).exists()
        {
            // Best effort: a file that cannot be removed only stays where it was.
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Writes `bytes` to `dir/name` under a temporary name first (see [`AtomicFile`]), so a killed
/// run never leaves a half file under the final name.
pub(crate) fn write_atomically(dir: &Path, name: &str, bytes: &[u8]) -> anyhow::Result<()> {
    let mut file = AtomicFile::create(dir, name)?;
    if let Err(e) = file.writer.write_all(bytes) {
        let temporary = file.temporary.display().to_string();
        file.discard();
        return Err(e).with_context(|| format!("cannot write {temporary}"));
    }
    file.commit()
}

/// A file written under a temporary name in its directory and renamed into place when complete.
struct AtomicFile {
    path: PathBuf,
    temporary: PathBuf,
    writer: BufWriter<File>,
}

impl AtomicFile {
    fn create(dir: &Path, name: &str) -> anyhow::Result<Self> {
        let path = dir.join(name);
        // Unique per file in this process: a batch may run the same (N, mode) twice, in
        // parallel; each writes its own temporary file and the renames replace one another.
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let serial = NEXT.fetch_add(1, Ordering::Relaxed);
        let temporary = dir.join(format!(".{name}.{}.{serial}.tmp", std::process::id()));
        let file = File::create(&temporary)
            .with_context(|| format!("cannot create {}", temporary.display()))?;
        Ok(Self {
            path,
            temporary,
            writer: BufWriter::new(file),
        })
    }

    fn commit(self) -> anyhow::Result<()> {
        let Self {
            path,
            temporary,
            writer,
        } = self;
        let file = writer
            .into_inner()
            .map_err(|e| e.into_error())
            .with_context(|| format!("cannot write {}", temporary.display()))?;
        drop(file);
        std::fs::rename(&temporary, &path).with_context(|| {
            format!(
                "cannot rename {} to {}",
                temporary.display(),
                path.display()
            )
        })
    }

    fn discard(self) {
        drop(self.writer);
        // Best effort: a leftover temporary file is harmless.
        let _ = std::fs::remove_file(&self.temporary);
    }
}

/// Streams every instant of a run to `trajectory-<mode>-N<steps>.csv` and
/// `errors-<mode>-N<steps>.csv`; keeps nothing of the plan in memory.
struct CsvWriter {
    trajectory: AtomicFile,
    errors: AtomicFile,
    names: Vec<String>,
    /// The q columns of the trajectory file.
    dof: usize,
    failure: Option<io::Error>,
}

impl CsvWriter {
    fn create(dir: &Path, task: &Task, n: usize, mode: Mode) -> anyhow::Result<Self> {
        let names: Vec<String> = task.arms.iter().map(|a| a.name.clone()).collect();
        let mut trajectory = AtomicFile::create(dir, &format!("trajectory-{mode}-N{n}.csv"))?;
        let mut errors = AtomicFile::create(dir, &format!("errors-{mode}-N{n}.csv"))?;
        // One row per arm and instant: as many q columns as the arm with the most joints has,
        // the cells past an arm's own joints left empty.
        let dof = task
            .system
            .arms()
            .iter()
            .map(|a| a.model.dof())
            .max()
            .unwrap_or(6);
        let joints: Vec<String> = (1..=dof).map(|j| format!("q{j}")).collect();
        let sigmas: Vec<String> = names.iter().map(|a| format!("sigma_min_{a}")).collect();
        (|| -> io::Result<()> {
            writeln!(trajectory.writer, "step,t,arm,{}", joints.join(","))?;
            writeln!(
                errors.writer,
                "step,t,eps_p_m,eps_o_rad,master_position_error_m,master_orientation_error_rad,{}",
                sigmas.join(",")
            )
        })()
        .context("cannot write the CSV headers")?;
        Ok(Self {
            trajectory,
            errors,
            names,
            dof,
            failure: None,
        })
    }

    fn write(&mut self, s: &StepView<'_>) -> io::Result<()> {
        // `{:?}` prints the shortest text that reads back to the same f64.
        for (name, q) in self.names.iter().zip(s.q) {
            let w = &mut self.trajectory.writer;
            write!(w, "{},{:?},{name}", s.step, s.t)?;
            for v in q {
                write!(w, ",{v:?}")?;
            }
            for _ in q.len()..self.dof {
                write!(w, ",")?;
            }
            writeln!(w)?;
        }
        let w = &mut self.errors.writer;
        let m = &s.metrics;
        write!(
            w,
            "{},{:?},{:?},{:?},{:?},{:?}",
            s.step, s.t, m.eps_p, m.eps_o, m.master_position_error, m.master_orientation_error
        )?;
        for sigma in s.sigma_min {
            write!(w, ",{sigma:?}")?;
        }
        writeln!(w)
    }

    fn commit(self) -> anyhow::Result<()> {
        if let Some(error) = self.failure {
            self.trajectory.discard();
            self.errors.discard();
            return Err(error).context("cannot write the CSV files");
        }
        self.trajectory.commit()?;
        self.errors.commit()
    }

    fn discard(self) {
        self.trajectory.discard();
        self.errors.discard();
    }
}

impl StepVisitor for CsvWriter {
    fn visit(&mut self, step: &StepView<'_>) {
        if self.failure.is_none()
            && let Err(error) = self.write(step)
        {
            self.failure = Some(error);
        }
    }
}

type Matrix = [[f64; 4]; 4];

#[derive(Serialize)]
struct TaskJson {
    name: String,
    description: String,
    source: String,
    units: &'static str,
    world_from_tool: &'static str,
    arms: Vec<ArmJson>,
    master: usize,
    master_name: String,
    grasp_form: &'static str,
    applied_to: &'static str,
    world_from_master_grasp_initial: Matrix,
    world_from_master_grasp_final: Matrix,
    world_from_frame_initial: Matrix,
    frame_from_master_grasp: Matrix,
    object: Option<ObjectJson>,
    t_f: f64,
    steps: Vec<usize>,
    modes: Vec<String>,
}

#[derive(Serialize)]
struct ArmJson {
    name: String,
    robot_file: String,
    robot_embedded: bool,
    base_link: Option<String>,
    tip_link: Option<String>,
    world_from_base: Matrix,
    flange_from_tool: Matrix,
    tool_from_grasp: Matrix,
    master_grasp_from_grasp: Matrix,
}

#[derive(Serialize)]
struct ObjectJson {
    world_from_object: Option<Matrix>,
    size: Option<[f64; 3]>,
}

fn write_task_json(dir: &Path, task: &Task, steps: &[usize], modes: &[Mode]) -> anyhow::Result<()> {
    let system = &task.system;
    let arms = task
        .arms
        .iter()
        .zip(system.arms())
        .enumerate()
        .map(|(i, (t, a))| ArmJson {
            name: t.name.clone(),
            robot_file: std::fs::canonicalize(&t.robot_file)
                .unwrap_or_else(|_| t.robot_file.clone())
                .display()
                .to_string(),
            robot_embedded: t.embedded,
            base_link: t.chain.base_link.clone(),
            tip_link: t.chain.tip_link.clone(),
            world_from_base: matrix_rows(&a.world_from_base),
            flange_from_tool: matrix_rows(&t.flange_from_tool),
            tool_from_grasp: matrix_rows(&a.tool_from_grasp),
            master_grasp_from_grasp: matrix_rows(system.master_grasp_from_grasp(i)),
        })
        .collect();
    let json = TaskJson {
        name: task.name.clone(),
        description: task.description.clone(),
        source: task.source.display().to_string(),
        units: "metres, radians, seconds; q in each robot file's joint convention",
        world_from_tool: "world_from_base * base_from_tool(q), base_from_tool = FK of robot_file with flange_from_tool as its tool; grasp frame = world_from_tool * tool_from_grasp",
        arms,
        master: system.master(),
        master_name: task.arms[system.master()].name.clone(),
        grasp_form: task.grasp_form.as_str(),
        applied_to: task.applied_to.as_str(),
        world_from_master_grasp_initial: matrix_rows(&task.motion.world_from_master_grasp(0.0)),
        world_from_master_grasp_final: matrix_rows(&task.motion.world_from_master_grasp(1.0)),
        world_from_frame_initial: matrix_rows(&task.motion.world_from_frame_initial),
        frame_from_master_grasp: matrix_rows(&task.motion.frame_from_master_grasp),
        object: task.object.as_ref().map(|o| ObjectJson {
            world_from_object: o.world_from_object.as_ref().map(matrix_rows),
            size: o.size,
        }),
        t_f: task.duration,
        steps: steps.to_vec(),
        modes: modes.iter().map(|m| m.to_string()).collect(),
    };
    let mut file = AtomicFile::create(dir, "task.json")?;
    serde_json::to_writer_pretty(&mut file.writer, &json)?;
    writeln!(file.writer)?;
    file.commit()
}

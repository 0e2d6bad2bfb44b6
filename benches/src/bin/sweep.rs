//! The step-count sweep behind `just bench`: plans the paper's Sec. 4 example (three RX-90L
//! arms) for N in {40, 400, 1000, 10^4, 10^5} in each mode, times each plan with
//! `std::time::Instant` (the median and the fastest of a few repetitions of at least 50 ms
//! each, taken in rounds over the rows), prints a table (N, mode, time per plan, time per
//! arm-step, max eps_p, Newton's iterations per instant), the same for the ring tasks of
//! `coop generate ring` (M = 2 to 64 arms), the spread of the time per arm-step over N and over
//! M, the open loop's fixed part against the conditioning tolerance, and a 2-thread batch
//! against a serial one; writes them into `docs/performance.md` between
//! the lines `<!-- sweep:begin -->` and `<!-- sweep:end -->` (appended with a heading if absent)
//! and draws `docs/sweep-eps-p.svg` and `docs/sweep-time.svg` (log-log).
//!
//! ```text
//! cargo run --release -p coop-bench --bin sweep
//! ```
//!
//! This is a sweep table of wall times; the criterion benches (`benches/plans.rs`) remain the
//! reference figures.

use std::error::Error;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use coop::task::Task;
use coop_bench::{paper, ring};
use coop_planner::{MetricPairs, Mode, RunSummary, StepView, StepVisitor, plan};
use plotters::prelude::*;

/// The command this binary is run with (written next to the table).
const COMMAND: &str = "cargo run --release -p coop-bench --bin sweep";
/// The lines the sweep's section of `docs/performance.md` sits between.
const BEGIN: &str = "<!-- sweep:begin -->";
const END: &str = "<!-- sweep:end -->";
/// Smallest eps_p drawn (the log axis would otherwise run down to exact zeros).
const EPS_FLOOR: f64 = 1e-16;

/// Step counts and repetitions per plan (the median and the fastest are reported).
const SWEEP: [(usize, usize); 5] = [
    (40, 7),
    (400, 7),
    (1000, 7),
    (10_000, 7),
    (paper::SWEEP_LARGEST, 5),
];

/// Arm counts, step count and modes of the ring sweep (`coop_bench::ring`), and its repetitions.
const RING_ARMS: [usize; 6] = ring::ARMS;
const RING_STEPS: usize = ring::STEPS;
const RING_MODES: [Mode; 2] = ring::MODES;
const RING_REPETITIONS: usize = 5;
/// The smallest N of the spread of time per arm-step over N.
const SPREAD_FROM: usize = 400;

/// The open loop's spread over N against `sigma_tolerance` (see [`tolerance_table`]): besides
/// the task's own (the default), a looser one, and one so loose that a plan needs almost no
/// certificate.
const LOOSER_TOLERANCES: [f64; 2] = [0.05, 0.9];
/// The step counts of that table: the ends of the spread over N.
const TOLERANCE_STEPS: [usize; 2] = [SPREAD_FROM, paper::SWEEP_LARGEST];
const TOLERANCE_REPETITIONS: usize = 5;

/// Plans in the parallel-batch measurement, the threads it uses, and its repetitions.
const BATCH_PLANS: usize = 16;
const BATCH_THREADS: usize = 2;
const BATCH_REPETITIONS: usize = 15;

/// The wall times of a row's repetitions.
#[derive(Clone, Copy, Debug, Default)]
struct Timing {
    /// The median.
    median: Duration,
    /// The fastest: what the plan costs when nothing else holds up this core; the least moved
    /// by the other tenants of the machine (see [`interleaved_timings`]).
    fastest: Duration,
}

impl Timing {
    /// The median and the fastest of `times` (zero for none).
    fn of(mut times: Vec<Duration>) -> Self {
        times.sort();
        Timing {
            median: times.get(times.len() / 2).copied().unwrap_or_default(),
            fastest: times.first().copied().unwrap_or_default(),
        }
    }
}

/// One row of the arm-count table.
struct RingRow {
    arms: usize,
    mode: Mode,
    pairs: MetricPairs,
    time: Timing,
}

impl RingRow {
    /// Time per arm-step (ns) of `time`: the plan's over N steps of M arms.
    fn arm_step_ns(&self, time: Duration) -> f64 {
        ns_per_arm_step(time, RING_STEPS, self.arms)
    }
}

/// Time per arm-step (ns) of a plan of `steps` steps of `arms` arms that took `time`.
fn ns_per_arm_step(time: Duration, steps: usize, arms: usize) -> f64 {
    time.as_secs_f64() * 1e9 / (steps * arms) as f64
}

/// How long one timed repetition of a cell lasts at least: a cell whose plan is shorter runs it
/// several times per repetition (see [`interleaved_timings`]).
const SAMPLE_WINDOW: Duration = Duration::from_millis(50);

/// The most plans in one repetition (a bound for plans far shorter than [`SAMPLE_WINDOW`]).
const MAX_PLANS_PER_SAMPLE: u32 = 10_000;

/// The median and the fastest wall time of each cell's plans, measured in rounds: after one
/// untimed plan of every cell, each round times one repetition of every cell that still needs
/// repetitions, so the repetitions of a cell are spread over the whole measurement. The
/// machine's cores are shared, and what else runs on them changes within seconds; timing a
/// cell's repetitions back to back put such a change on one row of the table only (on
/// 2026-12-15 one run of the old sweep read 413 ns per arm-step at N = 400 and 381 at 10^5,
/// another 279 and 229). While another tenant holds this core a plan runs up to about twice as
/// slow.
///
/// A repetition lasts at least `window`: a cell whose untimed plan took less runs
/// `ceil(window / that time)` plans per repetition (at most [`MAX_PLANS_PER_SAMPLE`]) and
/// counts their mean. A plan of 0.3 ms timed alone catches the host in one state, busy or
/// not, while one of 60 ms averages over both, so with one plan per repetition the short rows'
/// medians swung more than the long rows' (the open loop's spread over N read 1.10 to 1.24 in
/// the sweeps of 2026-12-15 before this). With a window, every row's repetition averages over
/// about as long a stretch of the host's load; a spell longer than the rounds still moves all
/// the rows it falls on. The fastest repetition is the cost with the core to itself over a
/// whole window.
fn interleaved_timings<C>(
    cells: &[C],
    repetitions: impl Fn(&C) -> usize,
    window: Duration,
    mut plan: impl FnMut(&C) -> Result<(), Box<dyn Error>>,
) -> Result<Vec<Timing>, Box<dyn Error>> {
    let mut plans_per_sample = Vec::with_capacity(cells.len());
    for cell in cells {
        let start = Instant::now();
        plan(cell)?;
        plans_per_sample.push(plans_per_window(start.elapsed(), window));
    }
    let rounds = cells.iter().map(&repetitions).max().unwrap_or(0);
    let mut times: Vec<Vec<Duration>> = vec![Vec::new(); cells.len()];
    for round in 0..rounds {
        for ((cell, cell_times), &plans) in cells.iter().zip(&mut times).zip(&plans_per_sample) {
            if round < repetitions(cell) {
                let start = Instant::now();
                for _ in 0..plans {
                    plan(cell)?;
                }
                cell_times.push(start.elapsed() / plans);
            }
        }
    }
    Ok(times.into_iter().map(Timing::of).collect())
}

/// Plans of `once` each that fill `window`: at least 1, at most [`MAX_PLANS_PER_SAMPLE`].
fn plans_per_window(once: Duration, window: Duration) -> u32 {
    if once >= window {
        return 1;
    }
    let plans = (window.as_secs_f64() / once.as_secs_f64()).ceil();
    if plans.is_finite() {
        (plans as u32).clamp(1, MAX_PLANS_PER_SAMPLE)
    } else {
        MAX_PLANS_PER_SAMPLE
    }
}

/// The batch: the paper example at N = 1000 in each mode in turn, `BATCH_PLANS` plans.
fn batch_plans() -> Vec<(usize, Mode)> {
    (0..BATCH_PLANS)
        .map(|k| (1000, Mode::ALL[k % Mode::ALL.len()]))
        .collect()
}

/// Multiply-adds in one work unit of the batch's control: as long as the batch's mean plan
/// (about 1.4 ms on this machine class), so that the control and the batch last alike.
const CONTROL_UNIT: u64 = 3 << 19;

/// One work unit of the control: four independent chains of multiplications and additions (not
/// `mul_add`, a libm call without the FMA target feature), no memory, no allocation; only the
/// core it runs on can hold it up.
fn control_unit(seed: u64) -> f64 {
    let mut x = [seed as f64, 1.0, 2.0, 3.0];
    for _ in 0..CONTROL_UNIT / 4 {
        for xi in &mut x {
            *xi = std::hint::black_box(*xi) * 0.999_999 + 1e-9;
        }
    }
    x.iter().sum()
}

/// The batch's serial and parallel times, and those of its control. A "cold" parallel run
/// follows a serial one, during which the pool's second worker slept; a "warm" one follows the
/// cold one at once.
struct BatchTimings {
    serial: Timing,
    parallel_cold: Timing,
    parallel_warm: Timing,
    /// On an unpinned pool (`--no-pin`), right after a serial run.
    parallel_unpinned: Timing,
    control_serial: Timing,
    control_parallel_cold: Timing,
    control_parallel_warm: Timing,
}

/// Serial and parallel time of the batch (on the pool, the costliest plans first:
/// `coop::batch`), after checking that both give the same summaries; and the same for a
/// control of `BATCH_PLANS` equal units of pure arithmetic ([`control_unit`]) through the same
/// pool and scheduler. The control's speed-up is what the machine gives any two-thread job at
/// the time (its two vCPUs are shared with other tenants): the batch can do no better.
fn batch(task: &Task) -> Result<BatchTimings, Box<dyn Error>> {
    let plans = batch_plans();
    let run_serial = || -> Result<Vec<RunSummary>, Box<dyn Error>> {
        Ok(plans
            .iter()
            .map(|&(n, mode)| paper::plan_once(task, n, mode))
            .collect::<Result<_, _>>()?)
    };
    // Pinned, as `coop plan --threads` pins its pool (see `coop::batch::thread_pool`).
    let pool = coop::batch::thread_pool(Some(BATCH_THREADS), true)?;
    let unpinned = coop::batch::thread_pool(Some(BATCH_THREADS), false)?;
    let run_parallel_on = |pool: &rayon::ThreadPool| -> Result<Vec<RunSummary>, Box<dyn Error>> {
        Ok(pool.install(|| {
            coop::batch::map_costliest_first(
                &plans,
                |&(n, mode)| coop::batch::plan_cost(n, mode),
                |&(n, mode)| paper::plan_once(task, n, mode),
            )
            .into_iter()
            .collect::<Result<_, _>>()
        })?)
    };
    let run_parallel = || run_parallel_on(&pool);
    let serial = run_serial()?;
    if serial != run_parallel()? || serial != run_parallel_on(&unpinned)? {
        return Err("a parallel batch differs from the serial one".into());
    }
    let units: Vec<u64> = (0..BATCH_PLANS as u64).collect();
    let control_serial = || units.iter().map(|&u| control_unit(u)).collect::<Vec<_>>();
    let control_parallel =
        || pool.install(|| coop::batch::map_costliest_first(&units, |_| 1.0, |&u| control_unit(u)));
    if control_serial() != control_parallel() {
        return Err("the parallel control differs from the serial one".into());
    }
    // The runs alternate, so that a change in what else the machine runs falls on all their
    // medians alike. Each parallel run is timed twice in a row: the first starts after a
    // serial run of about 20 ms, in which the second worker slept. With an unpinned pool the
    // first was often milliseconds slower, as Linux woke that worker on the busy CPU
    // (docs/performance.md, "Parallel batches"); the pair shows whether any such cost is left,
    // and an unpinned run after a serial one of its own shows what the pinning changes.
    let mut times: [Vec<Duration>; 7] = Default::default();
    let mut time = |k: usize, run: &mut dyn FnMut() -> Result<(), Box<dyn Error>>| {
        let start = Instant::now();
        let result = run();
        times[k].push(start.elapsed());
        result
    };
    for _ in 0..BATCH_REPETITIONS {
        for k in [0, 3, 0, 1, 2] {
            time(k, &mut || match k {
                0 => run_serial().map(|r| drop(std::hint::black_box(r))),
                3 => run_parallel_on(&unpinned).map(|r| drop(std::hint::black_box(r))),
                _ => run_parallel().map(|r| drop(std::hint::black_box(r))),
            })?;
        }
        time(4, &mut || {
            std::hint::black_box(control_serial());
            Ok(())
        })?;
        for k in [5, 6] {
            time(k, &mut || {
                std::hint::black_box(control_parallel());
                Ok(())
            })?;
        }
    }
    // The fields in the order of the indices above.
    let mut timings = times.into_iter().map(Timing::of);
    let mut next = || timings.next().unwrap_or_default();
    Ok(BatchTimings {
        serial: next(),
        parallel_cold: next(),
        parallel_warm: next(),
        parallel_unpinned: next(),
        control_serial: next(),
        control_parallel_cold: next(),
        control_parallel_warm: next(),
    })
}

/// The batch's line of the report: its speed-ups, cold and warm, and its control's.
fn batch_line(b: &BatchTimings) -> String {
    let ratio = |a: Duration, b: Duration| a.as_secs_f64() / b.as_secs_f64();
    let speed_ups = |serial: &Timing, parallel: &Timing| {
        format!(
            "{:.2}x (fastest {:.2}x)",
            ratio(serial.median, parallel.median),
            ratio(serial.fastest, parallel.fastest)
        )
    };
    format!(
        "Batch: {BATCH_PLANS} independent plans (the paper example, N = 1000, every mode in \
         turn), serially {} (fastest {}) and on {BATCH_THREADS} rayon threads {} (fastest {}) \
         right after the serial run and {} (fastest {}) right after that (medians of \
         {BATCH_REPETITIONS}, {} serial; same summaries checked): speed-up {} cold and {} warm. \
         Unpinned (`--no-pin`), right after a serial run: {} (fastest {}), speed-up {}. Control, \
         alternating with the batch: {BATCH_PLANS} equal units of pure arithmetic (no memory) on \
         the same pool, serially {} and on {BATCH_THREADS} threads {} cold and {} warm: {} cold \
         and {} warm. The control's figures are what this machine's shared vCPUs gave any \
         two-thread job during the measurement.",
        format_duration(b.serial.median),
        format_duration(b.serial.fastest),
        format_duration(b.parallel_cold.median),
        format_duration(b.parallel_cold.fastest),
        format_duration(b.parallel_warm.median),
        format_duration(b.parallel_warm.fastest),
        2 * BATCH_REPETITIONS,
        speed_ups(&b.serial, &b.parallel_cold),
        speed_ups(&b.serial, &b.parallel_warm),
        format_duration(b.parallel_unpinned.median),
        format_duration(b.parallel_unpinned.fastest),
        speed_ups(&b.serial, &b.parallel_unpinned),
        format_duration(b.control_serial.median),
        format_duration(b.control_parallel_cold.median),
        format_duration(b.control_parallel_warm.median),
        speed_ups(&b.control_serial, &b.control_parallel_cold),
        speed_ups(&b.control_serial, &b.control_parallel_warm),
    )
}

fn ring_table(rows: &[RingRow]) -> String {
    let mut out = format!(
        "| arms M | mode | metric pairs | time per plan (N = {RING_STEPS}) | \
         time per arm-step (ns) | fastest (ns) |\n\
         |---:|---|---|---:|---:|---:|\n"
    );
    for row in rows {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {:.0} | {:.0} |",
            row.arms,
            row.mode,
            row.pairs.as_str(),
            format_duration(row.time.median),
            row.arm_step_ns(row.time.median),
            row.arm_step_ns(row.time.fastest)
        );
    }
    out
}

/// One row of the table.
struct Row {
    steps: usize,
    mode: Mode,
    repetitions: usize,
    /// Wall time of one plan.
    time: Timing,
    /// Largest eps_p along the plan (m).
    max_eps_p: f64,
    /// Newton iterations per instant (the most of any arm), averaged over the plan.
    iterations: f64,
}

impl Row {
    /// Time per arm-step (ns) of `time`: the plan's over N steps of `arms` arms.
    fn arm_step_ns(&self, time: Duration, arms: usize) -> f64 {
        ns_per_arm_step(time, self.steps, arms)
    }
}

/// Counts the Newton iterations of a plan (`StepView::iterations` of each instant after the
/// first: the most any arm took there).
#[derive(Default)]
struct IterationCount {
    instants: usize,
    iterations: usize,
}

impl StepVisitor for IterationCount {
    fn visit(&mut self, view: &StepView<'_>) {
        if view.step > 0 {
            self.instants += 1;
            self.iterations += view.iterations;
        }
    }
}

impl IterationCount {
    /// Iterations per instant (NaN for a plan without instants).
    fn per_instant(&self) -> f64 {
        self.iterations as f64 / self.instants as f64
    }
}

fn main() -> Result<(), Box<dyn Error>> {
    let task = paper::task();
    let arms = task.system.len();
    let cells: Vec<(usize, usize, Mode)> = SWEEP
        .iter()
        .flat_map(|&(steps, repetitions)| Mode::ALL.map(|mode| (steps, repetitions, mode)))
        .collect();
    // An untimed plan of each cell for its eps_p and its Newton iterations (the timed plans
    // below have a visitor that does nothing).
    let mut untimed = Vec::with_capacity(cells.len());
    for &(steps, _, mode) in &cells {
        let mut count = IterationCount::default();
        let summary = plan(
            &task.system,
            &task.motion,
            &task.initial,
            &task.settings(steps, mode),
            &mut count,
        )?;
        untimed.push((summary.metrics.eps_p.max, count.per_instant()));
    }
    let times = interleaved_timings(
        &cells,
        |&(_, repetitions, _)| repetitions,
        SAMPLE_WINDOW,
        |&(steps, _, mode)| {
            std::hint::black_box(paper::plan_once(&task, steps, mode)?);
            Ok(())
        },
    )?;
    let rows: Vec<Row> = cells
        .iter()
        .zip(times)
        .zip(untimed)
        .map(
            |((&(steps, repetitions, mode), time), (max_eps_p, iterations))| Row {
                steps,
                mode,
                repetitions,
                time,
                max_eps_p,
                iterations,
            },
        )
        .collect();
    for row in &rows {
        eprintln!(
            "N = {:>6} {:<13} {} per plan, {:.0} ns per arm-step",
            row.steps,
            row.mode,
            format_duration(row.time.median),
            row.arm_step_ns(row.time.median, arms)
        );
    }

    let table = table(&rows, arms);
    println!("{table}");

    let mut ring_cells = Vec::new();
    for m in RING_ARMS {
        for pairs in [MetricPairs::All, MetricPairs::Master] {
            let task = ring::task(m, pairs)?;
            for mode in RING_MODES {
                ring_cells.push((m, pairs, mode, task.clone()));
            }
        }
    }
    let ring_times = interleaved_timings(
        &ring_cells,
        |_| RING_REPETITIONS,
        SAMPLE_WINDOW,
        |(_, _, mode, task)| {
            std::hint::black_box(paper::plan_once(task, RING_STEPS, *mode)?);
            Ok(())
        },
    )?;
    let ring_rows: Vec<RingRow> = ring_cells
        .iter()
        .zip(ring_times)
        .map(|(&(arms, pairs, mode, _), time)| RingRow {
            arms,
            mode,
            pairs,
            time,
        })
        .collect();
    for row in &ring_rows {
        eprintln!(
            "ring M = {:>2} {:<11} {:<6} {} per plan",
            row.arms,
            row.mode,
            row.pairs.as_str(),
            format_duration(row.time.median)
        );
    }
    let tolerance_table = tolerance_table(&task)?;
    println!("{tolerance_table}");
    let batch_line = batch_line(&batch(&task)?);
    println!("{batch_line}");
    let ring_table = ring_table(&ring_rows);
    println!("{ring_table}");

    let spread = spread_line(&rows, arms, &ring_rows);
    println!("{spread}");

    let docs = docs_dir();
    let section = section(
        &table,
        arms,
        &ring_table,
        &spread,
        &tolerance_table,
        &batch_line,
    );
    update_performance_md(&docs.join("performance.md"), &section)?;
    draw(
        &docs.join("sweep-eps-p.svg"),
        "Paper example: max eps_p against N",
        "max eps_p (m)",
        SeriesLabelPosition::UpperRight,
        &rows,
        |row| row.max_eps_p.max(EPS_FLOOR),
    )?;
    draw(
        &docs.join("sweep-time.svg"),
        "Paper example: time per plan against N",
        "time per plan (s)",
        SeriesLabelPosition::UpperLeft,
        &rows,
        |row| row.time.median.as_secs_f64(),
    )?;
    eprintln!(
        "wrote {}, {} and {}",
        docs.join("performance.md").display(),
        docs.join("sweep-eps-p.svg").display(),
        docs.join("sweep-time.svg").display()
    );
    Ok(())
}

/// The repository's `docs/` folder.
fn docs_dir() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().unwrap_or(manifest).join("docs")
}

/// A duration in the unit that suits it (us, ms or s), three significant figures.
fn format_duration(d: Duration) -> String {
    let s = d.as_secs_f64();
    if s < 1e-3 {
        format!("{:.1} us", s * 1e6)
    } else if s < 1.0 {
        format!("{:.3} ms", s * 1e3)
    } else {
        format!("{s:.3} s")
    }
}

/// The table, as Markdown.
fn table(rows: &[Row], arms: usize) -> String {
    let mut out = String::from(
        "| N | mode | time per plan | time per arm-step (ns) | fastest (ns) | max eps_p (m) | \
         iterations per instant | repetitions |\n\
         |---:|---|---:|---:|---:|---:|---:|---:|\n",
    );
    for row in rows {
        let iterations = if row.mode == Mode::Newton {
            format!("{:.3}", row.iterations)
        } else {
            "-".to_string()
        };
        let _ = writeln!(
            out,
            "| {} | {} | {} | {:.0} | {:.0} | {:.2e} | {iterations} | {} |",
            row.steps,
            row.mode,
            format_duration(row.time.median),
            row.arm_step_ns(row.time.median, arms),
            row.arm_step_ns(row.time.fastest, arms),
            row.max_eps_p,
            row.repetitions
        );
    }
    out
}

/// Largest over smallest of `values` (NaN for none).
fn spread(values: impl Iterator<Item = f64>) -> f64 {
    let (low, high) = values.fold((f64::INFINITY, 0.0_f64), |(low, high), x| {
        (low.min(x), high.max(x))
    });
    if low.is_finite() {
        high / low
    } else {
        f64::NAN
    }
}

/// How much the time per arm-step varies over the sweeps, per mode, for the medians and for
/// the fastest repetitions: from N = 400 up (below, a plan's fixed cost, Step 0, is a large
/// part of it) and over the ring tasks with master pairs (all pairs are quadratic in m by
/// definition).
fn spread_line(rows: &[Row], arms: usize, ring_rows: &[RingRow]) -> String {
    let over_n = |pick: fn(&Timing) -> Duration| -> String {
        Mode::ALL
            .iter()
            .map(|&mode| {
                let ratio = spread(
                    rows.iter()
                        .filter(|r| r.mode == mode && r.steps >= SPREAD_FROM)
                        .map(|r| r.arm_step_ns(pick(&r.time), arms)),
                );
                format!("{mode} {ratio:.2}")
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let over_m = |pick: fn(&Timing) -> Duration| -> String {
        RING_MODES
            .iter()
            .map(|&mode| {
                let ratio = spread(
                    ring_rows
                        .iter()
                        .filter(|r| r.mode == mode && r.pairs == MetricPairs::Master)
                        .map(|r| r.arm_step_ns(pick(&r.time))),
                );
                format!("{mode} {ratio:.2}")
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    // Newton's iterations per instant (with the predictor, one from the third instant on where
    // the segments are short enough): what its cost per instant follows.
    let newton_iterations: Vec<String> = rows
        .iter()
        .filter(|r| r.mode == Mode::Newton && r.steps >= SPREAD_FROM)
        .map(|r| format!("{:.3} at N = {}", r.iterations, r.steps))
        .collect();
    format!(
        "Spread of the time per arm-step (largest over smallest), medians (fastest):\n\
         \n\
         - over N = {SPREAD_FROM} to {}: {} ({});\n\
         - newton's iterations per instant: {};\n\
         - over the ring tasks with master pairs, M = {} to {}: {} ({}).",
        paper::SWEEP_LARGEST,
        over_n(|t| t.median),
        over_n(|t| t.fastest),
        newton_iterations.join(", "),
        RING_ARMS[0],
        RING_ARMS[RING_ARMS.len() - 1],
        over_m(|t| t.median),
        over_m(|t| t.fastest),
    )
}

/// The open loop at the ends of the spread over N (N = 400 and 10^5) with the task's
/// `sigma_tolerance` and each of [`LOOSER_TOLERANCES`], in rounds and windows as the main
/// table: the time per arm-step, the plan's certificates (`RunSummary::conditioning`, from an
/// untimed plan), and the spread. A certificate proves each arm's `sigma_min` again when
/// Weyl's bound from the last one has drifted more than the tolerance from the upper bound;
/// their number follows the path, not N, so they are a fixed part of a plan, the largest after
/// Step 0 (docs/performance.md, "Where a plan's time goes"). The table measures what the
/// default tolerance costs the spread.
fn tolerance_table(task: &Task) -> Result<String, Box<dyn Error>> {
    let arms = task.system.len();
    let own = task
        .settings(TOLERANCE_STEPS[0], Mode::OpenLoop)
        .sigma_tolerance;
    let cells: Vec<(f64, usize)> = std::iter::once(own)
        .chain(LOOSER_TOLERANCES)
        .flat_map(|tolerance| TOLERANCE_STEPS.map(|steps| (tolerance, steps)))
        .collect();
    let settings = |&(tolerance, steps): &(f64, usize)| {
        let mut settings = task.settings(steps, Mode::OpenLoop);
        settings.sigma_tolerance = tolerance;
        settings
    };
    let mut certificates = Vec::with_capacity(cells.len());
    for cell in &cells {
        let summary = plan(
            &task.system,
            &task.motion,
            &task.initial,
            &settings(cell),
            &mut (),
        )?;
        certificates.push(summary.conditioning.certificates);
    }
    let times = interleaved_timings(
        &cells,
        |_| TOLERANCE_REPETITIONS,
        SAMPLE_WINDOW,
        |cell| {
            std::hint::black_box(plan(
                &task.system,
                &task.motion,
                &task.initial,
                &settings(cell),
                &mut (),
            )?);
            Ok(())
        },
    )?;
    let per_arm_step = |time: Duration, steps: usize| ns_per_arm_step(time, steps, arms);
    let mut out = format!(
        "The open loop's fixed part against the conditioning tolerance (`[planner]\n\
         sigma_tolerance`, the task's {own} first), N = {} and {}, {TOLERANCE_REPETITIONS}\n\
         repetitions in rounds and windows as above:\n\
         \n\
         | sigma_tolerance | N | time per arm-step (ns) | fastest (ns) | certificates |\n\
         |---:|---:|---:|---:|---:|\n",
        TOLERANCE_STEPS[0], TOLERANCE_STEPS[1]
    );
    for ((&(tolerance, steps), time), count) in cells.iter().zip(&times).zip(&certificates) {
        let _ = writeln!(
            out,
            "| {tolerance} | {steps} | {:.0} | {:.0} | {count} |",
            per_arm_step(time.median, steps),
            per_arm_step(time.fastest, steps)
        );
    }
    let spreads: Vec<String> = cells
        .chunks(TOLERANCE_STEPS.len())
        .zip(times.chunks(TOLERANCE_STEPS.len()))
        .map(|(rows, times)| {
            let over = |pick: fn(&Timing) -> Duration| {
                spread(
                    rows.iter()
                        .zip(times)
                        .map(|(&(_, steps), t)| per_arm_step(pick(t), steps)),
                )
            };
            format!(
                "{} {:.2} ({:.2})",
                rows[0].0,
                over(|t| t.median),
                over(|t| t.fastest)
            )
        })
        .collect();
    let _ = write!(
        out,
        "\nSpread over N (N = {} against {}) per tolerance, medians (fastest): {}.\n",
        TOLERANCE_STEPS[0],
        TOLERANCE_STEPS[1],
        spreads.join(", ")
    );
    Ok(out)
}

/// What goes between the markers.
fn section(
    table: &str,
    arms: usize,
    ring_table: &str,
    spread_line: &str,
    tolerance_table: &str,
    batch_line: &str,
) -> String {
    format!(
        "Generated by the sweep binary (`benches/src/bin/sweep.rs`); do not edit by hand.\n\
         \n\
         ```text\n\
         {COMMAND}\n\
         ```\n\
         \n\
         - Date: {} (UTC, machine clock).\n\
         - CPU: `{}`.\n\
         - What: whole plans of the paper's Sec. 4 example ({arms} RX-90L arms,\n  \
         `Task::paper_example()`, Step 0 included, a visitor that does nothing); the median wall\n  \
         time (`std::time::Instant`) of the repetitions given, after one untimed plan, taken in\n  \
         rounds (each round times one repetition of every row) so that a busy spell of the\n  \
         shared machine falls on every row alike, and the fastest repetition (the plan's cost\n  \
         while nothing else holds up its core). A repetition lasts at least {} ms: a shorter\n  \
         plan runs as many times as fill it, and their mean counts. Time per arm-step is the\n  \
         time per plan over N x {arms}.\n  \
         Iterations per instant (Newton): the most any arm took at an instant, averaged over the\n  \
         plan.\n  \
         These are sweep figures; the criterion benches (`cargo bench -p coop-bench --bench\n  \
         plans`) remain the reference.\n\
         \n\
         {table}\n\
         ![max eps_p against N, one line per mode](sweep-eps-p.svg)\n\
         \n\
         ![time per plan against N, one line per mode](sweep-time.svg)\n\
         \n\
         (eps_p below {EPS_FLOOR:e} m is drawn at {EPS_FLOOR:e}.)\n\
         \n\
         Arm count: the ring tasks of `coop generate ring --arms M` (M RX-90L around a round table\n\
         carrying a disc, motion on the disc's centre), N = {RING_STEPS}, the median of\n\
         {RING_REPETITIONS} repetitions after one untimed plan, in rounds and windows as above;\n\
         time per arm-step is the time per plan\n\
         over N x M. Metric pairs `all` sums eps_p and eps_o over the m (m - 1) / 2 pairs (the\n\
         paper's definition, O(m^2) per instant); `master` over the master's m - 1 pairs\n\
         (`[planner] metric_pairs`).\n\
         \n\
         {ring_table}\n\
         {spread_line}\n\
         \n\
         {tolerance_table}\n\
         {batch_line}\n",
        utc_date(SystemTime::now()),
        cpu_model(),
        SAMPLE_WINDOW.as_millis()
    )
}

/// Replaces what is between the markers of `path` with `section`, or appends the markers with a
/// heading when the file has none. Errors when only one marker is there.
fn update_performance_md(path: &Path, section: &str) -> Result<(), Box<dyn Error>> {
    let text = std::fs::read_to_string(path)?;
    let updated = match (text.find(BEGIN), text.find(END)) {
        (Some(begin), Some(end)) if begin < end => {
            let after_begin = begin + BEGIN.len();
            format!("{}\n{section}{}", &text[..after_begin], &text[end..])
        }
        (None, None) => {
            let mut out = text.trim_end().to_owned();
            let _ = write!(out, "\n\n## Step-count sweep\n\n{BEGIN}\n{section}{END}\n");
            out
        }
        _ => {
            return Err(format!(
                "{}: the markers `{BEGIN}` and `{END}` must both be there, in that order",
                path.display()
            )
            .into());
        }
    };
    std::fs::write(path, updated)?;
    Ok(())
}

/// `YYYY-MM-DD` of `now` in UTC (days from the epoch to the proleptic Gregorian calendar,
/// H. Hinnant's `civil_from_days`).
fn utc_date(now: SystemTime) -> String {
    let days = now
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs() / 86_400)
        .unwrap_or(0) as i64;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}")
}

/// The first `model name` of `/proc/cpuinfo`, or `unknown`.
fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|info| {
            info.lines()
                .find(|line| line.starts_with("model name"))
                .and_then(|line| line.split_once(':'))
                .map(|(_, name)| name.trim().to_owned())
        })
        .unwrap_or_else(|| "unknown".to_owned())
}

/// A log-log plot of `value(row)` against N, one line per mode. Text goes into the SVG as
/// `<text>` elements (plotters without its `ttf` feature loads no font).
fn draw(
    path: &Path,
    title: &str,
    y_label: &str,
    legend: SeriesLabelPosition,
    rows: &[Row],
    value: impl Fn(&Row) -> f64,
) -> Result<(), Box<dyn Error>> {
    let x_min = rows.iter().map(|r| r.steps).min().unwrap_or(1) as f64;
    let x_max = rows.iter().map(|r| r.steps).max().unwrap_or(10) as f64;
    let ys: Vec<f64> = rows.iter().map(&value).collect();
    let y_min = ys.iter().copied().fold(f64::INFINITY, f64::min);
    let y_max = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    // Whole decades around the data.
    let y_range = 10f64.powf(y_min.log10().floor())..10f64.powf(y_max.log10().ceil() + 0.01);

    let root = SVGBackend::new(path, (800, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(80)
        .build_cartesian_2d((x_min * 0.8..x_max * 1.25).log_scale(), y_range.log_scale())?;
    chart
        .configure_mesh()
        .x_desc("N (steps)")
        .y_desc(y_label)
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .x_label_formatter(&|x| format!("{x:.0}"))
        .draw()?;
    let colours = [
        RGBColor(200, 30, 30),
        RGBColor(230, 130, 0),
        RGBColor(150, 40, 170),
        RGBColor(30, 60, 200),
        RGBColor(0, 140, 60),
    ];
    for (mode, colour) in Mode::ALL.into_iter().zip(colours) {
        let points: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.mode == mode)
            .map(|r| (r.steps as f64, value(r)))
            .collect();
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                colour.stroke_width(2),
            ))?
            .label(mode.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, colour.filled())))?;
    }
    chart
        .configure_series_labels()
        .position(legend)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounds_warm_every_cell_then_time_one_plan_of_each_cell_per_round() {
        let cells = [('a', 2), ('b', 3), ('c', 1)];
        let mut calls = Vec::new();
        let timings = interleaved_timings(
            &cells,
            |&(_, repetitions)| repetitions,
            Duration::ZERO,
            |&(name, _)| {
                calls.push(name);
                Ok(())
            },
        )
        .expect("no plan fails");
        // Warm-up a b c; round 0: a b c; round 1: a b; round 2: b.
        assert_eq!(calls, ['a', 'b', 'c', 'a', 'b', 'c', 'a', 'b', 'b']);
        assert_eq!(timings.len(), cells.len());
        assert!(timings.iter().all(|t| t.fastest <= t.median));
    }

    #[test]
    fn short_plans_run_several_times_per_repetition() {
        // An instant closure against an hour's window: every repetition runs the cap.
        let mut calls = 0u32;
        let timings = interleaved_timings(
            &[()],
            |_| 2,
            Duration::from_secs(3600),
            |_| {
                calls += 1;
                Ok(())
            },
        )
        .expect("no plan fails");
        assert_eq!(calls, 1 + 2 * MAX_PLANS_PER_SAMPLE);
        assert_eq!(timings.len(), 1);
        assert_eq!(
            plans_per_window(Duration::from_millis(60), SAMPLE_WINDOW),
            1
        );
        assert_eq!(
            plans_per_window(Duration::from_micros(300), SAMPLE_WINDOW),
            167
        );
        assert_eq!(
            plans_per_window(Duration::ZERO, SAMPLE_WINDOW),
            MAX_PLANS_PER_SAMPLE
        );
    }

    #[test]
    fn a_failing_plan_stops_the_rounds() {
        let mut calls = 0;
        let result = interleaved_timings(
            &[1, 2],
            |_| 3,
            Duration::ZERO,
            |&cell| {
                calls += 1;
                if cell == 2 && calls > 2 {
                    Err("no".into())
                } else {
                    Ok(())
                }
            },
        );
        assert!(result.is_err());
        assert_eq!(calls, 4);
    }

    /// Newton at N = 40 needs more than one iteration per instant and at most its cap; the
    /// open loop reports none.
    #[test]
    fn iteration_count_reads_the_plans_iterations() {
        let task = paper::task();
        let count = |mode: Mode| {
            let mut count = IterationCount::default();
            plan(
                &task.system,
                &task.motion,
                &task.initial,
                &task.settings(40, mode),
                &mut count,
            )
            .unwrap();
            (count.instants, count.per_instant())
        };
        let (instants, newton) = count(Mode::Newton);
        assert_eq!(instants, 40);
        let cap = task.settings(40, Mode::Newton).newton_max_iterations as f64;
        assert!(newton > 1.0 && newton <= cap, "{newton}");
        assert_eq!(count(Mode::OpenLoop).1, 0.0);
    }

    #[test]
    fn spread_is_largest_over_smallest() {
        assert_eq!(spread([2.0, 4.0, 3.0].into_iter()), 2.0);
        assert_eq!(spread([5.0].into_iter()), 1.0);
        assert!(spread(std::iter::empty()).is_nan());
    }
}

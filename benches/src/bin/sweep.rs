//! The step-count sweep behind `just bench`: plans the paper's Sec. 4 example (three RX-90L
//! arms) for N in {40, 400, 1000, 10^4, 10^5} in each mode, times each plan with
//! `std::time::Instant` (the median and the fastest of a few repetitions of at least 50 ms
//! each, taken in rounds over the rows), prints a table (N, mode, time per plan, time per
//! arm-step, max eps_p, Newton's iterations per instant), the same for the ring tasks of
//! `coop generate ring` (M = 2 to 64 arms), the spread of the time per arm-step over N and over
//! M, the command's own path against the bare plan (`coop plan`'s limit check and `--out` CSV
//! writer), the open loop's fixed part against the conditioning tolerance, and a 2-thread batch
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
//!
//! The modules, each of one concern: `config` (what is measured), `timing` (rounds, windows,
//! medians), `cli`, `batch` and `tolerance` (their measurements), `tables` (the Markdown of the
//! section), `markdown` (splicing it into the file), `plot` (the SVGs), `date`.

// The modules sit in `sweep/` beside this file: as `src/bin/*.rs` they would each be taken
// for a binary of their own.
#[path = "sweep/batch.rs"]
mod batch;
#[path = "sweep/cli.rs"]
mod cli;
#[path = "sweep/config.rs"]
mod config;
#[path = "sweep/date.rs"]
mod date;
#[path = "sweep/markdown.rs"]
mod markdown;
#[path = "sweep/plot.rs"]
mod plot;
#[path = "sweep/tables.rs"]
mod tables;
#[path = "sweep/timing.rs"]
mod timing;
#[path = "sweep/tolerance.rs"]
mod tolerance;

use std::error::Error;
use std::path::{Path, PathBuf};

use coop::task::Task;
use coop_bench::{paper, ring};
use coop_planner::{MetricPairs, Mode, Run, StepView, StepVisitor, plan};
use plotters::prelude::SeriesLabelPosition;

use config::{EPS_FLOOR, RING_ARMS, RING_MODES, RING_REPETITIONS, RING_STEPS, SWEEP};
use tables::{Parts, RingRow, Row, format_duration};
use timing::{SAMPLE_WINDOW, interleaved_timings};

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

/// The rows of the step-count table: an untimed plan of each cell for its eps_p and its Newton
/// iterations (the timed plans have a visitor that does nothing), then the timings.
fn paper_rows(task: &Task) -> Result<Vec<Row>, Box<dyn Error>> {
    let arms = task.system.len();
    let cells: Vec<(usize, usize, Mode)> = SWEEP
        .iter()
        .flat_map(|&(steps, repetitions)| Mode::ALL.map(|mode| (steps, repetitions, mode)))
        .collect();
    let mut untimed = Vec::with_capacity(cells.len());
    for &(steps, _, mode) in &cells {
        let mut count = IterationCount::default();
        let summary = plan(
            &task.problem(),
            Run { steps, mode },
            &task.config,
            &mut count,
        )?;
        untimed.push((summary.metrics.eps_p.max, count.per_instant()));
    }
    let times = interleaved_timings(
        &cells,
        |&(_, repetitions, _)| repetitions,
        SAMPLE_WINDOW,
        |&(steps, _, mode)| {
            std::hint::black_box(paper::plan_once(task, steps, mode)?);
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
    Ok(rows)
}

/// The rows of the arm-count table: each ring task with all and with master pairs, in each of
/// its modes.
fn ring_rows() -> Result<Vec<RingRow>, Box<dyn Error>> {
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
    let rows: Vec<RingRow> = ring_cells
        .iter()
        .zip(ring_times)
        .map(|(&(arms, pairs, mode, _), time)| RingRow {
            arms,
            mode,
            pairs,
            time,
        })
        .collect();
    for row in &rows {
        eprintln!(
            "ring M = {:>2} {:<11} {:<6} {} per plan",
            row.arms,
            row.mode,
            row.pairs.as_str(),
            format_duration(row.time.median)
        );
    }
    Ok(rows)
}

/// The repository's `docs/` folder.
fn docs_dir() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().unwrap_or(manifest).join("docs")
}

/// Writes the section into `docs/performance.md` and draws the two plots beside it.
fn write_docs(parts: &Parts<'_>, rows: &[Row]) -> Result<(), Box<dyn Error>> {
    let docs = docs_dir();
    markdown::update_file(&docs.join("performance.md"), &tables::section(parts))?;
    plot::draw(
        &docs.join("sweep-eps-p.svg"),
        "Paper example: max eps_p against N",
        "max eps_p (m)",
        SeriesLabelPosition::UpperRight,
        rows,
        |row| row.max_eps_p.max(EPS_FLOOR),
    )?;
    plot::draw(
        &docs.join("sweep-time.svg"),
        "Paper example: time per plan against N",
        "time per plan (s)",
        SeriesLabelPosition::UpperLeft,
        rows,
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

fn main() -> Result<(), Box<dyn Error>> {
    let task = paper::task();
    let arms = task.system.len();
    let rows = paper_rows(&task)?;
    let table = tables::table(&rows, arms);
    println!("{table}");
    let cli_table = cli::table(&task)?;
    println!("{cli_table}");

    let ring_rows = ring_rows()?;
    let tolerance_table = tolerance::table(&task)?;
    println!("{tolerance_table}");
    let batch_line = batch::line(&batch::measure(&task)?);
    println!("{batch_line}");
    let ring_table = tables::ring_table(&ring_rows);
    println!("{ring_table}");

    let spread = tables::spread_line(&rows, arms, &ring_rows);
    println!("{spread}");

    let parts = Parts {
        table: &table,
        cli_table: &cli_table,
        arms,
        ring_table: &ring_table,
        spread_line: &spread,
        tolerance_table: &tolerance_table,
        batch_line: &batch_line,
    };
    write_docs(&parts, &rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Newton at N = 40 needs more than one iteration per instant and at most its cap; the
    /// open loop reports none.
    #[test]
    fn iteration_count_reads_the_plans_iterations() {
        let task = paper::task();
        let count = |mode: Mode| {
            let mut count = IterationCount::default();
            plan(
                &task.problem(),
                Run { steps: 40, mode },
                &task.config,
                &mut count,
            )
            .unwrap();
            (count.instants, count.per_instant())
        };
        let (instants, newton) = count(Mode::Newton);
        assert_eq!(instants, 40);
        let cap = task.config.newton_max_iterations as f64;
        assert!(newton > 1.0 && newton <= cap, "{newton}");
        assert_eq!(count(Mode::OpenLoop).1, 0.0);
    }
}

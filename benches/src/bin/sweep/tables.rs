//! The sweep's rows and their Markdown: the step-count and arm-count tables, the spreads, and
//! the whole section that goes between the markers of `docs/performance.md`.

use std::fmt::Write as _;
use std::time::{Duration, SystemTime};

use coop_bench::paper;
use coop_planner::{MetricPairs, Mode};

use crate::config::{
    COMMAND, EPS_FLOOR, RING_ARMS, RING_MODES, RING_REPETITIONS, RING_STEPS, SPREAD_FROM,
};
use crate::date::utc_date;
use crate::timing::{SAMPLE_WINDOW, Timing, ns_per_arm_step, spread};

/// One row of the step-count table.
pub struct Row {
    /// N.
    pub steps: usize,
    /// The plan's mode.
    pub mode: Mode,
    /// Timed repetitions.
    pub repetitions: usize,
    /// Wall time of one plan.
    pub time: Timing,
    /// Largest eps_p along the plan (m).
    pub max_eps_p: f64,
    /// Newton iterations per instant (the most of any arm), averaged over the plan.
    pub iterations: f64,
}

impl Row {
    /// Time per arm-step (ns) of `time`: the plan's over N steps of `arms` arms.
    pub fn arm_step_ns(&self, time: Duration, arms: usize) -> f64 {
        ns_per_arm_step(time, self.steps, arms)
    }
}

/// One row of the arm-count table.
pub struct RingRow {
    /// M.
    pub arms: usize,
    /// The plan's mode.
    pub mode: Mode,
    /// The metrics' pairs.
    pub pairs: MetricPairs,
    /// Wall time of one plan.
    pub time: Timing,
}

impl RingRow {
    /// Time per arm-step (ns) of `time`: the plan's over N steps of M arms.
    pub fn arm_step_ns(&self, time: Duration) -> f64 {
        ns_per_arm_step(time, RING_STEPS, self.arms)
    }
}

/// A duration in the unit that suits it (us, ms or s), three significant figures.
pub fn format_duration(d: Duration) -> String {
    let s = d.as_secs_f64();
    if s < 1e-3 {
        format!("{:.1} us", s * 1e6)
    } else if s < 1.0 {
        format!("{:.3} ms", s * 1e3)
    } else {
        format!("{s:.3} s")
    }
}

/// The step-count table, as Markdown.
pub fn table(rows: &[Row], arms: usize) -> String {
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

/// The arm-count table, as Markdown.
pub fn ring_table(rows: &[RingRow]) -> String {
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

/// How much the time per arm-step varies over the sweeps, per mode, for the medians and for
/// the fastest repetitions: from N = 400 up (below, a plan's fixed cost, Step 0, is a large
/// part of it) and over the ring tasks with master pairs (all pairs are quadratic in m by
/// definition).
pub fn spread_line(rows: &[Row], arms: usize, ring_rows: &[RingRow]) -> String {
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
    // Newton's cost per instant follows its iterations per instant, so they are given beside it.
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

/// The parts of the generated section, each already Markdown.
pub struct Parts<'a> {
    /// The step-count table ([`table`]).
    pub table: &'a str,
    /// The command's path (`cli::table`).
    pub cli_table: &'a str,
    /// Arms of the paper example.
    pub arms: usize,
    /// The arm-count table ([`ring_table`]).
    pub ring_table: &'a str,
    /// The spreads ([`spread_line`]).
    pub spread_line: &'a str,
    /// The tolerance table (`tolerance::table`).
    pub tolerance_table: &'a str,
    /// The batch's paragraph (`batch::line`).
    pub batch_line: &'a str,
}

/// What goes between the markers.
pub fn section(parts: &Parts<'_>) -> String {
    let Parts {
        table,
        cli_table,
        arms,
        ring_table,
        spread_line,
        tolerance_table,
        batch_line,
    } = parts;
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
         {cli_table}\n\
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_take_the_unit_that_suits_them() {
        assert_eq!(format_duration(Duration::from_nanos(281_500)), "281.5 us");
        assert_eq!(format_duration(Duration::from_micros(1_460)), "1.460 ms");
        assert_eq!(format_duration(Duration::from_millis(2_500)), "2.500 s");
    }

    #[test]
    fn the_section_holds_every_part_and_no_marker() {
        let parts = Parts {
            table: "TABLE\n",
            cli_table: "CLI\n",
            arms: 3,
            ring_table: "RING\n",
            spread_line: "SPREAD",
            tolerance_table: "TOLERANCE\n",
            batch_line: "BATCH",
        };
        let text = section(&parts);
        for part in [
            "TABLE",
            "CLI",
            "RING",
            "SPREAD",
            "TOLERANCE",
            "BATCH",
            COMMAND,
        ] {
            assert!(text.contains(part), "{part}");
        }
        assert!(text.ends_with("BATCH\n"));
        assert!(!text.contains(crate::markdown::BEGIN) && !text.contains(crate::markdown::END));
    }
}

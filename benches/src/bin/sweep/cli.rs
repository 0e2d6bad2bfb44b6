//! The command's path: the library call `coop plan` makes for a run (`Task::plan_with`, the
//! plan with every joint checked against its limits), without and with the CSV writer of
//! `--out`, against the bare plan, in the same rounds.

use std::error::Error;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use coop::csv::CsvWriter;
use coop::task::Task;
use coop_bench::paper;
use coop_planner::{Mode, Run};

use crate::config::{CLI_MODES, CLI_REPETITIONS, CLI_STEPS};
use crate::tables::format_duration;
use crate::timing::{SAMPLE_WINDOW, Timing, interleaved_timings, ns_per_arm_step};

/// What one row times.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Call {
    /// `coop_planner::plan` with a visitor that does nothing (the main table's plans).
    Plan,
    /// `Task::plan_with`: the plan and the joint-limit check, as `coop plan` without `--out`.
    Task,
    /// `Task::plan_with` with `coop::csv::CsvWriter`, committed: `coop plan --out`.
    TaskCsv,
}

impl Call {
    const ALL: [Call; 3] = [Call::Plan, Call::Task, Call::TaskCsv];

    fn label(self) -> &'static str {
        match self {
            Call::Plan => "`coop_planner::plan`, visitor `()`",
            Call::Task => "`Task::plan_with` (limits)",
            Call::TaskCsv => "`Task::plan_with` (limits) + `CsvWriter`",
        }
    }
}

/// One run of `call`, the CSV files (if any) in `dir`.
fn run(
    task: &Task,
    steps: usize,
    mode: Mode,
    call: Call,
    dir: &Path,
) -> Result<(), Box<dyn Error>> {
    let run = Run { steps, mode };
    match call {
        Call::Plan => {
            std::hint::black_box(paper::plan_once(task, steps, mode)?);
        }
        Call::Task => {
            std::hint::black_box(task.plan_with(run, &task.config, &mut ())?);
        }
        Call::TaskCsv => {
            let mut csv = CsvWriter::create(dir, task, steps, mode)?;
            std::hint::black_box(task.plan_with(run, &task.config, &mut csv)?);
            csv.commit()?;
            // Removed at once: the next plan writes new files, as `coop plan --out` into an
            // empty directory does, rather than replacing these (a replacing rename makes ext4
            // start writing the old file back), and their writeback does not fall on the next
            // rows. The removal is timed with the plan.
            for kind in ["trajectory", "errors"] {
                std::fs::remove_file(dir.join(format!("{kind}-{mode}-N{steps}.csv")))?;
            }
        }
    }
    Ok(())
}

/// A directory of its own for the CSV files, removed when dropped.
struct Scratch(PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The table: for each N of [`CLI_STEPS`] and mode of [`CLI_MODES`], the three calls timed in
/// the same rounds and windows as the main table, the time per arm-step and each call's time
/// over the bare plan's, as Markdown.
pub fn table(task: &Task) -> Result<String, Box<dyn Error>> {
    let arms = task.system.len();
    let scratch = Scratch(std::env::temp_dir().join(format!("coop-sweep-{}", std::process::id())));
    std::fs::create_dir_all(&scratch.0)?;
    // The three calls plan the same thing: the summaries agree before anything is timed.
    for &steps in &CLI_STEPS {
        for &mode in &CLI_MODES {
            let bare = paper::plan_once(task, steps, mode)?;
            let checked = task.plan_with(Run { steps, mode }, &task.config, &mut ())?;
            if checked.summary != bare {
                return Err(
                    format!("N = {steps} {mode}: Task::plan_with differs from plan").into(),
                );
            }
        }
    }
    let cells: Vec<(usize, Mode, Call)> = CLI_STEPS
        .iter()
        .flat_map(|&steps| {
            CLI_MODES
                .iter()
                .flat_map(move |&mode| Call::ALL.map(|call| (steps, mode, call)))
        })
        .collect();
    let times = interleaved_timings(
        &cells,
        |_| CLI_REPETITIONS,
        SAMPLE_WINDOW,
        |&(steps, mode, call)| run(task, steps, mode, call, &scratch.0),
    )?;
    let mut out = format!(
        "The command's path: the library call `coop plan` makes for each run, `Task::plan_with`\n\
         (the plan, and every joint checked against its position, speed and acceleration limits),\n\
         without and with `--out`'s CSV writer (`coop::csv::CsvWriter`, whose rows are written on a\n\
         thread of their own; both files go to the system's temporary directory, are renamed into\n\
         place and removed), against the bare plan (the call of the table above), all timed in the\n\
         same rounds, {CLI_REPETITIONS} repetitions in windows as above. The ratios are each call's\n\
         time over the bare plan's, medians (fastest). The command's progress counter, one\n\
         increment per instant, is not in it.\n\
         \n\
         | N | mode | call | time per plan | time per arm-step (ns) | fastest (ns) | over the bare plan |\n\
         |---:|---|---|---:|---:|---:|---:|\n"
    );
    for (rows, times) in cells
        .chunks(Call::ALL.len())
        .zip(times.chunks(Call::ALL.len()))
    {
        let bare: &Timing = &times[0];
        for (&(steps, mode, call), time) in rows.iter().zip(times) {
            let ratio = |pick: fn(&Timing) -> f64| pick(time) / pick(bare);
            let _ = writeln!(
                out,
                "| {steps} | {mode} | {} | {} | {:.0} | {:.0} | {:.2} ({:.2}) |",
                call.label(),
                format_duration(time.median),
                ns_per_arm_step(time.median, steps, arms),
                ns_per_arm_step(time.fastest, steps, arms),
                ratio(|t| t.median.as_secs_f64()),
                ratio(|t| t.fastest.as_secs_f64()),
            );
        }
    }
    Ok(out)
}

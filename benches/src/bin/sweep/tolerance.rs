//! The open loop's fixed part against the conditioning tolerance: the same plans at the ends
//! of the spread over N with fewer certificates.

use std::error::Error;
use std::fmt::Write as _;
use std::time::Duration;

use coop::task::Task;
use coop_planner::{Mode, PlannerConfig, Run, plan};

use crate::config::{LOOSER_TOLERANCES, TOLERANCE_REPETITIONS, TOLERANCE_STEPS};
use crate::timing::{SAMPLE_WINDOW, Timing, interleaved_timings, ns_per_arm_step, spread};

/// The open loop at the ends of the spread over N (N = 400 and 10^5) with the task's
/// `sigma_tolerance` and each of [`LOOSER_TOLERANCES`], in rounds and windows as the main
/// table: the time per arm-step, the plan's certificates (`RunSummary::conditioning`, from an
/// untimed plan), and the spread, as Markdown. A certificate proves each arm's `sigma_min`
/// again when Weyl's bound from the last one has drifted more than the tolerance from the
/// upper bound; their number follows the path, not N, so they are a fixed part of a plan, the
/// largest after Step 0 (docs/performance.md, "Where a plan's time goes"). The table measures
/// what the default tolerance costs the spread.
pub fn table(task: &Task) -> Result<String, Box<dyn Error>> {
    let arms = task.system.len();
    let own = task.config.sigma_tolerance;
    let cells: Vec<(f64, usize)> = std::iter::once(own)
        .chain(LOOSER_TOLERANCES)
        .flat_map(|tolerance| TOLERANCE_STEPS.map(|steps| (tolerance, steps)))
        .collect();
    let run = |&(_, steps): &(f64, usize)| Run {
        steps,
        mode: Mode::OpenLoop,
    };
    let config = |&(tolerance, _): &(f64, usize)| PlannerConfig {
        sigma_tolerance: tolerance,
        ..task.config
    };
    let mut certificates = Vec::with_capacity(cells.len());
    for cell in &cells {
        let summary = plan(&task.problem(), run(cell), &config(cell), &mut ())?;
        certificates.push(summary.conditioning.certificates);
    }
    let times = interleaved_timings(
        &cells,
        |_| TOLERANCE_REPETITIONS,
        SAMPLE_WINDOW,
        |cell| {
            std::hint::black_box(plan(&task.problem(), run(cell), &config(cell), &mut ())?);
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

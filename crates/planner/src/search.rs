//! The smallest number of steps N that meets an eps_p target.

use crate::config::{MAX_STEPS, PlannerConfig, Run};
use crate::error::PlanError;
use crate::mode::Mode;
use crate::plan::plan;
use crate::problem::Problem;
use crate::summary::RunSummary;

/// The smallest number of steps N whose plan keeps the largest `eps_p` at or below `target`
/// (m), in `mode`; returns N and that plan's summary.
///
/// Doubling from N = 1 until the target is met, then bisection between the last N that missed
/// and the first that met it: `2 log2 N` plans, about `4 N` steps in all. It assumes that
/// `eps_p` falls with N (every mode does, as 1/N, 1/N^2 or faster); the N returned meets the
/// target and N - 1 does not. A plan that fails at some N (a joint limit crossed by a coarse
/// step, Newton not converging) counts as missing the target there; if the target is not met
/// by N = [`MAX_STEPS`], the last failure (or [`PlanError::EpsPTargetNotMet`]) is returned.
pub fn smallest_steps_for_eps_p(
    problem: &Problem<'_>,
    mode: Mode,
    config: &PlannerConfig,
    target: f64,
) -> Result<(usize, RunSummary), PlanError> {
    if !(target.is_finite() && target > 0.0) {
        return Err(PlanError::InvalidEpsPTarget { target });
    }
    let run = |steps: usize| plan(problem, Run { steps, mode }, config, &mut ());
    let meets = |result: &Result<RunSummary, PlanError>| matches!(result, Ok(summary) if summary.metrics.eps_p.max <= target);
    // Doubling: `missed` is the largest N known to miss, `hit` the first N found to meet.
    let mut missed = 0;
    let mut hit = 1;
    let mut result = run(hit);
    while !meets(&result) {
        if hit >= MAX_STEPS {
            return Err(match result {
                Err(e) => e,
                Ok(summary) => PlanError::EpsPTargetNotMet {
                    target,
                    steps: MAX_STEPS,
                    eps_p_max: summary.metrics.eps_p.max,
                },
            });
        }
        missed = hit;
        hit = (2 * hit).min(MAX_STEPS);
        result = run(hit);
    }
    let mut best = result;
    while hit - missed > 1 {
        let middle = missed + (hit - missed) / 2;
        let attempt = run(middle);
        if meets(&attempt) {
            hit = middle;
            best = attempt;
        } else {
            missed = middle;
        }
    }
    best.map(|summary| (hit, summary))
}

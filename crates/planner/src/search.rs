//! The smallest number of steps N that meets an eps_p target with the joint path well sampled.

use crate::config::{MAX_STEPS, PlannerConfig, Run};
use crate::error::{PlanError, Requirement};
use crate::joints::Joints;
use crate::mode::Mode;
use crate::plan::plan;
use crate::problem::Problem;
use crate::summary::RunSummary;
use crate::visit::{StepView, StepVisitor};

/// What [`smallest_steps_for_eps_p`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct SmallestSteps {
    /// N.
    pub steps: usize,
    /// The summary of the plan with N steps.
    pub summary: RunSummary,
    /// The largest increment of any joint of any arm in one step of that plan (rad; m for a
    /// prismatic joint): at most `PlannerConfig::max_joint_step`.
    pub largest_joint_step: f64,
}

/// The smallest number of steps N whose plan keeps the largest `eps_p` at or below `target`
/// (m) and moves no joint by more than `config.max_joint_step` in one step, in `mode`.
///
/// The second condition is the floor that keeps the joint path sampled: the modes that track
/// the desired pose (closed-loop, Newton) meet a loose eps_p target with a handful of steps, or
/// one, whose instants are far apart on the joint path.
///
/// Doubling from N = 1 until both are met, then bisection between the last N that missed and
/// the first that met them: `2 log2 N` plans, about `4 N` steps in all. It assumes that `eps_p`
/// and the joint steps fall with N (every mode's `eps_p` does, as 1/N, 1/N^2 or faster; the
/// joint steps as 1/N); the N returned meets both and N - 1 does not. A plan that fails at some
/// N (a joint limit crossed by a coarse step, Newton not converging) counts as missing there;
/// if the conditions are not met by N = [`MAX_STEPS`], the last failure (or
/// [`PlanError::EpsPTargetNotMet`]) is returned.
pub fn smallest_steps_for_eps_p(
    problem: &Problem<'_>,
    mode: Mode,
    config: &PlannerConfig,
    target: f64,
) -> Result<SmallestSteps, PlanError> {
    if !(target.is_finite() && target > 0.0) {
        return Err(PlanError::InvalidEpsPTarget { target });
    }
    let max_joint_step = config.max_joint_step;
    if !(max_joint_step.is_finite() && max_joint_step > 0.0) {
        return Err(PlanError::InvalidConfig {
            field: "max_joint_step",
            value: max_joint_step,
            requirement: Requirement::Positive,
        });
    }
    let run = |steps: usize| {
        let mut largest = LargestJointStep::default();
        plan(problem, Run { steps, mode }, config, &mut largest).map(|summary| SmallestSteps {
            steps,
            summary,
            largest_joint_step: largest.largest,
        })
    };
    let meets = |result: &Result<SmallestSteps, PlanError>| {
        matches!(result, Ok(found) if found.summary.metrics.eps_p.max <= target
            && found.largest_joint_step <= max_joint_step)
    };
    // Doubling: `missed` is the largest N known to miss, `hit` the first N found to meet.
    let mut missed = 0;
    let mut hit = 1;
    let mut result = run(hit);
    while !meets(&result) {
        if hit >= MAX_STEPS {
            return Err(match result {
                Err(e) => e,
                Ok(found) => PlanError::EpsPTargetNotMet {
                    target,
                    max_joint_step,
                    steps: MAX_STEPS,
                    eps_p_max: found.summary.metrics.eps_p.max,
                    largest_joint_step: found.largest_joint_step,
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
    best
}

/// The largest `|q_j(k+1) - q_j(k)|` over the joints of every arm and every step of a plan.
#[derive(Default)]
struct LargestJointStep {
    previous: Vec<Joints>,
    largest: f64,
}

impl StepVisitor for LargestJointStep {
    fn visit(&mut self, step: &StepView<'_>) {
        for (before, now) in self.previous.iter().zip(step.q) {
            for (a, b) in before.iter().zip(now) {
                // NaN never reaches a visitor; `max` would drop one anyway.
                self.largest = self.largest.max((b - a).abs());
            }
        }
        self.previous.clear();
        self.previous.extend_from_slice(step.q);
    }
}

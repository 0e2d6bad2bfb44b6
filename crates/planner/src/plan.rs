//! [`plan`]: Steps 0 to 5 of Sec. 3.3, instant by instant.

use coop_grasp::CooperativeSystem;

use crate::config::{self, PlannerConfig, Run};
use crate::error::PlanError;
use crate::initial::initial_configurations;
use crate::joints::MAX_JOINTS;
use crate::null_space::NullSpaceTerm;
use crate::path::Instants;
use crate::problem::Problem;
use crate::stepper::SystemStepper;
use crate::summary::RunSummary;
use crate::visit::StepVisitor;

/// Plans the motion: Steps 0-5 of Sec. 3.3, calling `visitor` at every instant 0..=N (more
/// when [`crate::Damping`] slows the motion near a singularity: `RunSummary::steps_taken`).
///
/// Every arm needs 6 to [`MAX_JOINTS`] joints. Errors are typed and name the arm, the step and
/// the figure; no NaN reaches the visitor. A visitor whose [`StepVisitor::should_stop`] turns
/// `true` stops the plan after the instant it has just seen ([`PlanError::Interrupted`]).
pub fn plan<V: StepVisitor>(
    problem: &Problem<'_>,
    run: Run,
    config: &PlannerConfig,
    visitor: &mut V,
) -> Result<RunSummary, PlanError> {
    steps(problem, run, config, None, visitor)
}

/// [`plan`], with `term`'s preferred joint velocity added to every redundant arm's null-space
/// motion ([`NullSpaceTerm`]): the tool twists, and so the grasp path, are those of [`plan`];
/// arms of six joints move exactly as in [`plan`].
pub fn plan_with_null_space<V: StepVisitor>(
    problem: &Problem<'_>,
    run: Run,
    config: &PlannerConfig,
    term: &mut dyn NullSpaceTerm,
    visitor: &mut V,
) -> Result<RunSummary, PlanError> {
    steps(problem, run, config, Some(term), visitor)
}

/// Steps 0-5, with or without a null-space term.
fn steps<'t, V: StepVisitor>(
    problem: &Problem<'_>,
    run: Run,
    config: &PlannerConfig,
    mut term: Option<&mut (dyn NullSpaceTerm + 't)>,
    visitor: &mut V,
) -> Result<RunSummary, PlanError> {
    config::check(&run, config)?;
    check_joint_counts(problem.system)?;
    // Step 1: the motion decomposed by eq. (12), each instant's desired pose in closed form.
    let (mut instants, desired) = Instants::new(problem.motion, run, config);
    // Step 0: every arm's initial configuration by IK at its grasp.
    let q = initial_configurations(problem.system, &desired, problem.initial, config)?;
    let mut arms = SystemStepper::start(problem.system, run, config, q, desired)?;
    hand_over(&arms, visitor)?;
    while instants.unfinished() {
        // Each arm's conditioning where the step starts: it stops the plan, or slows the step.
        let weakest = arms.conditioning()?;
        // Step 2: the next elementary segment of the path.
        let segment = instants.next(weakest);
        // Steps 3-5 for every arm: differentials (eq. 18), joint increments (eq. 20), update.
        arms.step(&segment, term.as_deref_mut())?;
        hand_over(&arms, visitor)?;
    }
    arms.finish()
}

/// Hands the instant reached to `visitor`, then stops the plan if the visitor asks to.
#[inline]
fn hand_over<V: StepVisitor>(arms: &SystemStepper<'_>, visitor: &mut V) -> Result<(), PlanError> {
    let view = arms.view();
    visitor.visit(&view);
    if visitor.should_stop() {
        return Err(PlanError::Interrupted { step: view.step });
    }
    Ok(())
}

/// Every arm has 6 to [`MAX_JOINTS`] joints.
fn check_joint_counts(system: &CooperativeSystem) -> Result<(), PlanError> {
    for arm in system.arms() {
        if !(6..=MAX_JOINTS).contains(&arm.model.dof()) {
            return Err(PlanError::JointCount {
                arm: arm.name.clone(),
                dof: arm.model.dof(),
            });
        }
    }
    Ok(())
}

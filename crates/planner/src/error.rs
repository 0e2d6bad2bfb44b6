//! Why a plan failed: one variant per cause, each naming the arm, the step and the figure, and
//! keeping the kinematics error behind it as its `source`.

use std::fmt;

use coop_kinematics::ik::{Branch, IkError};
use coop_kinematics::{JointVectorError, StepError};

use crate::joints::MAX_JOINTS;

/// Why a plan failed: what, which arm, which step, and the figure.
///
/// The messages of the variants that wrap a cause end with the cause's own message, so that
/// printing the error alone says everything; [`std::error::Error::source`] gives the cause
/// itself.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// The number of steps `Run::steps` is 0 or above [`crate::MAX_STEPS`].
    #[error("steps = {steps} is not a usable number of steps: it must be in 1..={max}")]
    StepCount {
        /// The number asked for.
        steps: usize,
        /// [`crate::MAX_STEPS`].
        max: usize,
    },
    /// A field of the [`crate::PlannerConfig`] has a value the planner cannot use.
    #[error("`{field}` = {value} is invalid: it must be {requirement}")]
    InvalidConfig {
        /// The field, as named in [`crate::PlannerConfig`] (`damping.onset` for a field of
        /// its [`crate::Damping`]).
        field: &'static str,
        /// Its value (counts as numbers).
        value: f64,
        /// What the field must be.
        requirement: Requirement,
    },
    /// N slowed down to `damping.min_scale` per step could exceed [`crate::MAX_STEPS`].
    #[error(
        "steps = {steps} slowed down to damping.min_scale = {min_scale} could take {slowed} \
         steps, above the limit of {max}"
    )]
    SlowedStepCount {
        /// `Run::steps`.
        steps: usize,
        /// `Damping::min_scale`.
        min_scale: f64,
        /// The most steps the slowed plan could take.
        slowed: f64,
        /// [`crate::MAX_STEPS`].
        max: usize,
    },
    /// The `target` of [`crate::smallest_steps_for_eps_p`] is not a positive number.
    #[error("the eps_p target must be a positive number of metres, got {target}")]
    InvalidEpsPTarget {
        /// The target given (m).
        target: f64,
    },
    /// No N up to [`crate::MAX_STEPS`] keeps eps_p at or below the target with every joint step
    /// at most `max_joint_step` ([`crate::smallest_steps_for_eps_p`]).
    #[error(
        "eps_p target {target:e} m with joint steps of at most {max_joint_step:e} not met by N = \
         {steps} (the limit): eps_p max there is {eps_p_max:.3e} m, the largest joint step \
         {largest_joint_step:.3e}"
    )]
    EpsPTargetNotMet {
        /// The target (m).
        target: f64,
        /// The largest joint step allowed, `PlannerConfig::max_joint_step` (rad, or m).
        max_joint_step: f64,
        /// The largest N tried, [`crate::MAX_STEPS`].
        steps: usize,
        /// The largest eps_p of that plan (m).
        eps_p_max: f64,
        /// The largest joint step of that plan (rad, or m).
        largest_joint_step: f64,
    },
    /// An arm has fewer than 6 joints (it cannot follow the 6 constrained directions of a
    /// rigid grasp) or more than [`MAX_JOINTS`].
    #[error(
        "arm `{arm}` has {dof} joints; the planner needs 6 to {MAX_JOINTS}: {}",
        joint_count_reason(*.dof)
    )]
    JointCount {
        /// Arm name.
        arm: String,
        /// Its joints.
        dof: usize,
    },
    /// One initial configuration per arm is needed.
    #[error("{given} initial configurations given for {arms} arms")]
    InitialCount {
        /// Given.
        given: usize,
        /// Arms.
        arms: usize,
    },
    /// An arm cannot reach its grasp at t = 0 (Step 0).
    #[error("arm `{arm}` cannot reach its grasp at t = 0")]
    Unreachable {
        /// Arm name.
        arm: String,
        /// Why Step 0 found no configuration.
        #[source]
        source: InitialError,
    },
    /// An arm's initial configuration is outside its joint limits.
    #[error("arm `{arm}`: initial joint {joint} = {value:.6} is outside [{lower:.6}, {upper:.6}]")]
    InitialOutsideLimits {
        /// Arm name.
        arm: String,
        /// Joint (1-based).
        joint: usize,
        /// Value (rad or m).
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// The smallest singular value of an arm's body Jacobian fell below `min_sigma`.
    #[error(
        "arm `{arm}` is singular at step {step}: sigma_min = {sigma_min:.3e} (threshold {threshold:.1e})"
    )]
    Singular {
        /// Arm name.
        arm: String,
        /// Step at whose start the Jacobian was evaluated.
        step: usize,
        /// Smallest singular value of the body Jacobian.
        sigma_min: f64,
        /// The threshold it fell below, `min_sigma`.
        threshold: f64,
    },
    /// An arm's smallest singular value is not a number: its Jacobian has a non-finite entry.
    #[error(
        "arm `{arm}`: the body Jacobian at the start of step {step} has a non-finite entry \
         (sigma_min is NaN)"
    )]
    NonFiniteJacobian {
        /// Arm name.
        arm: String,
        /// Step at whose start the Jacobian was evaluated.
        step: usize,
    },
    /// An arm's differential step failed: its linear solve met a singular matrix to working
    /// precision, or the kinematics refused its joint vector.
    #[error("arm `{arm}`: the step to instant {step} failed")]
    StepFailed {
        /// Arm name.
        arm: String,
        /// The instant the step was to reach (0: the stepper could not start at the initial
        /// configuration, or after a re-initialisation at the instant it reached).
        step: usize,
        /// The kinematics' error.
        #[source]
        source: StepError,
    },
    /// A joint left its position limits.
    #[error(
        "arm `{arm}`: joint {joint} = {value:.6} leaves [{lower:.6}, {upper:.6}] at step {step}"
    )]
    JointLimit {
        /// Arm name.
        arm: String,
        /// Joint (1-based).
        joint: usize,
        /// Step after which the value is reached.
        step: usize,
        /// Value (rad or m).
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// Newton iterations did not reach the tolerance.
    #[error(
        "arm `{arm}`: Newton iterations stopped at residual {residual:.3e} at step {step}, sigma_min {sigma_min:.3e} at the step's start (the grasp is out of reach there, or the arm is near a singularity)"
    )]
    NotConverged {
        /// Arm name.
        arm: String,
        /// Step.
        step: usize,
        /// Residual reached.
        residual: f64,
        /// The arm's smallest singular value where the step started.
        sigma_min: f64,
    },
    /// The IK of a periodic re-initialisation (`PlannerConfig::reinit_every`) failed.
    #[error("arm `{arm}`: re-initialisation by IK at step {step} failed")]
    ReinitFailed {
        /// Arm name.
        arm: String,
        /// The instant (1..=N).
        step: usize,
        /// The IK's error.
        #[source]
        source: IkError,
    },
    /// The exact smallest singular value of the summary could not be computed at the
    /// configuration where an arm's per-step figure was lowest.
    #[error("arm `{arm}`: the exact sigma_min of the summary failed")]
    SummaryConditioning {
        /// Arm name.
        arm: String,
        /// The kinematics' error.
        #[source]
        source: StepError,
    },
    /// The visitor asked the plan to stop ([`crate::StepVisitor::should_stop`]) after it had
    /// seen instant `step`: the plan was cancelled, not wrong.
    #[error("the plan was stopped after instant {step}: its visitor asked to stop (should_stop)")]
    Interrupted {
        /// The last instant the visitor saw.
        step: usize,
    },
}

/// Why Step 0 found no initial configuration for an arm (the cause of
/// [`PlanError::Unreachable`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum InitialError {
    /// A `Given` or `Near` joint vector does not fit the arm.
    #[error(transparent)]
    JointVector(#[from] JointVectorError),
    /// The IK found no configuration (out of reach, no solution in the limits, the numeric
    /// IK stopped before its tolerance).
    #[error(transparent)]
    Ik(#[from] IkError),
    /// A branch was asked for an arm without a closed-form IK.
    #[error(
        "branch {branch} asked, but the closed-form IK does not apply (InitialConfiguration::Near \
         uses the numeric IK)"
    )]
    NoClosedForm {
        /// The branch asked for.
        branch: Branch,
        /// Why the closed form does not apply.
        #[source]
        source: IkError,
    },
    /// A `Given` configuration does not reach the grasp.
    #[error(
        "the given configuration misses the grasp by a residual of {residual:.3e} \
         (initial_tolerance = {tolerance:.1e})"
    )]
    GivenMissesGrasp {
        /// `|log(T(q)^-1 T_grasp)|` (m and rad).
        residual: f64,
        /// `PlannerConfig::initial_tolerance`.
        tolerance: f64,
    },
    /// The IK's solution misses the grasp by more than `initial_tolerance`.
    #[error("IK residual {residual:.3e} (initial_tolerance = {tolerance:.1e})")]
    IkResidual {
        /// The solution's residual (m and rad).
        residual: f64,
        /// `PlannerConfig::initial_tolerance`.
        tolerance: f64,
    },
}

/// What a field of the configuration must be ([`PlanError::InvalidConfig`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Requirement {
    /// A finite number `>= 0`.
    NonNegative,
    /// A finite number `> 0`.
    Positive,
    /// A number below this.
    Below(f64),
    /// At most this.
    AtMost(f64),
    /// At least 1.
    AtLeastOne,
    /// In `(0, 1]`.
    UnitInterval,
    /// A finite number above another field's value.
    Above {
        /// The other field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
}

impl fmt::Display for Requirement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonNegative => f.write_str("a finite number >= 0"),
            Self::Positive => f.write_str("a positive finite number"),
            Self::Below(limit) => write!(f, "below {limit}"),
            Self::AtMost(limit) => write!(f, "at most {limit}"),
            Self::AtLeastOne => f.write_str("at least 1"),
            Self::UnitInterval => f.write_str("in (0, 1]"),
            Self::Above { field, value } => {
                write!(f, "a finite number above `{field}` = {value}")
            }
        }
    }
}

/// Why an arm of `dof` joints is outside the planner's 6 to [`MAX_JOINTS`]: too few to follow a
/// rigid grasp, or more than the per-step solver's fixed-size buffers hold.
fn joint_count_reason(dof: usize) -> String {
    if dof < 6 {
        "a rigid grasp constrains all 6 directions of the tool, so fewer joints cannot follow \
         the motion"
            .into()
    } else {
        format!(
            "the per-step solver holds at most {MAX_JOINTS} joint columns (fixed-size buffers, \
             so a step allocates nothing), though the kinematics takes longer chains; end the \
             chain earlier (`tip_link`) or make the joints the task does not need fixed"
        )
    }
}

#[cfg(test)]
mod tests {
    use super::PlanError;

    #[test]
    fn a_nine_joint_arm_is_refused_for_the_solver_limit_not_for_too_few_joints() {
        let long = PlanError::JointCount {
            arm: "snake".into(),
            dof: 9,
        }
        .to_string();
        assert!(!long.contains("fewer joints"), "{long}");
        assert!(long.contains("at most 8 joint columns"), "{long}");
        let short = PlanError::JointCount {
            arm: "scara".into(),
            dof: 4,
        }
        .to_string();
        assert!(short.contains("fewer joints cannot follow"), "{short}");
    }
}

//! What a plan is run with: the per-run values ([`Run`]: N and the mode) apart from the
//! configuration that stays the same across runs ([`PlannerConfig`]: duration, tolerances,
//! damping), and the checks both must pass before a plan starts.

use coop_metrics::MetricPairs;

use crate::error::{PlanError, Requirement};
use crate::mode::Mode;
use crate::timing::TimeScaling;

/// The most steps N one plan takes: 10^7. At about 0.5 us per arm-step that is seconds per arm
/// (docs/performance.md), and even the paper's open loop is then within 3e-8 m on its example
/// (its error falls as 1/N); a larger N is a typing mistake, and refusing it keeps a run from
/// hanging for days.
pub const MAX_STEPS: usize = 10_000_000;

/// The most Newton iterations allowed per step: 1000. Newton converges quadratically; when 20
/// iterations do not reach the tolerance, thousands more will not either.
pub const MAX_NEWTON_ITERATIONS: usize = 1000;

/// The values that change from one run of a problem to the next.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Run {
    /// Number N of elementary segments, 1 to [`MAX_STEPS`].
    pub steps: usize,
    /// How each step's differentials are formed.
    pub mode: Mode,
}

impl Default for Run {
    /// N = 400 in the paper's open loop.
    fn default() -> Self {
        Self {
            steps: 400,
            mode: Mode::OpenLoop,
        }
    }
}

/// The planner's configuration: everything but the per-run [`Run`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannerConfig {
    /// `t_f`, the duration of the motion (s); `tau = t / t_f`.
    pub duration: f64,
    /// Newton mode: stop iterating at an instant when every arm's residual
    /// `|log(T_i^-1 T_i^des)|` is at most this (m and rad).
    pub newton_tolerance: f64,
    /// Newton mode: iterations allowed per instant from each start (a six-joint arm's first
    /// start is a prediction from the last instants; if the iterations from there fail,
    /// they restart from the instant before: see [`Mode::Newton`]).
    pub newton_max_iterations: usize,
    /// A body Jacobian whose smallest singular value falls below this is reported as singular.
    pub min_sigma: f64,
    /// Report a joint leaving its position limits.
    pub check_joint_limits: bool,
    /// Largest residual accepted for the initial configurations.
    pub initial_tolerance: f64,
    /// Accuracy of the per-step `sigma_min`, in `[0, 1)`: a proved lower bound at most
    /// `sigma_tolerance` (relative) below the exact value; the exact value wherever `sigma_min`
    /// comes within twice `min_sigma` (twice the damping onset when [`Damping`] is on). 0
    /// computes the exact SVD at every step (several times slower); see
    /// [`crate::StepView::sigma_min`].
    pub sigma_tolerance: f64,
    /// The pairs of arms `eps_p` and `eps_o` sum over: all (the paper's, O(m^2) per instant) or
    /// the master's with each slave (O(m)).
    pub metric_pairs: MetricPairs,
    /// Open-loop modes: every K instants, re-solve each arm's configuration by IK at its desired
    /// pose (the closed form on the branch nearest its current configuration, numeric IK from
    /// there for arms without one), as the paper's conclusion proposes; the drift restarts from
    /// zero. `None` (the default) never does; `Some(0)` is refused. A re-initialisation
    /// allocates (the IK's solution list); the steps between stay allocation-free.
    pub reinit_every: Option<usize>,
    /// The time profile `tau = s(t / t_f)`: the instants are evenly spaced in time, at
    /// `tau_k = s(k / N)` ([`TimeScaling`]; the paper's is linear).
    pub time_scaling: TimeScaling,
    /// Redundant arms (more than six joints): the gain `k` (rad^2) of the null-space motion
    /// `-k (I - J^+ J) grad H(q)` per unit of `tau` that keeps joints near the middle of their
    /// ranges without moving the tool ([`crate::ArmStepper`]); 0 gives the bare least-norm rates, which
    /// let the joints wander in the null space. The default, 10, pulls a joint with a half-range
    /// of 3 rad back towards its centre by about a factor e over the motion (`exp(-k / r^2)`,
    /// where the null space allows); far larger gains make the first steps jump. No effect on
    /// six-joint arms. In Newton mode the term rides on each instant's first iteration; the later
    /// ones only correct the pose.
    pub null_space_gain: f64,
    /// Singularity robustness ([`Damping`]); `None` (the default, the paper's behaviour): an arm
    /// whose `sigma_min` falls below `min_sigma` stops the plan with [`PlanError::Singular`].
    pub damping: Option<Damping>,
    /// The N search ([`crate::smallest_steps_for_eps_p`]) only: the largest increment
    /// `|q_j(k+1) - q_j(k)|` of any joint of any arm in one step that the N it picks may have
    /// (rad; m for a prismatic joint), so that the plan samples the joint path, not only the
    /// pose errors: Newton meets any eps_p target at N = 1, a plan of two instants. The default,
    /// 2 degrees, is the sampling of the paper's own coarsest plan (its example at N = 40 moves
    /// a joint by at most 1.98 degrees per step). The plan itself does not read it.
    pub max_joint_step: f64,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        Self {
            duration: 3.0,
            newton_tolerance: 1e-12,
            newton_max_iterations: 20,
            min_sigma: 1e-4,
            check_joint_limits: true,
            initial_tolerance: 1e-9,
            sigma_tolerance: 0.02,
            metric_pairs: MetricPairs::All,
            reinit_every: None,
            time_scaling: TimeScaling::Linear,
            null_space_gain: 10.0,
            damping: None,
            max_joint_step: 2f64.to_radians(),
        }
    }
}

/// Singularity robustness (beyond the paper): near a singular configuration, damped least
/// squares for the arm, and the object's motion slowed for every arm together.
///
/// At each step, an arm whose `sigma_min` is below `onset` moves by the damped least-squares
/// rates with `lambda^2 = max^2 (1 - (sigma_min / onset)^2)` (0 at the onset, `max^2` at a
/// singular configuration: the damping grows only near a singularity; Chiaverini, Egeland and
/// Kanestrom 1991, "Achieving user-defined accuracy with damped least-squares inverse
/// kinematics", ICAR), and the step covers only the fraction
/// `clamp(lowest sigma_min / onset, min_scale, 1)` of its segment of the path, for all arms:
/// every arm's target stays on the same rigid motion of the object, so the grasp is kept while
/// the path is slowed (time runs on at `t_f / N` per step, so a slowed plan ends after `t_f`
/// and has more than N steps). Each such step is a [`crate::DegradedStep`] of the [`crate::RunSummary`]; in
/// Newton mode an iteration count reaching `newton_max_iterations` there is reported, not an
/// error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damping {
    /// `sigma_0` (m): damping and slowing start below it.
    pub onset: f64,
    /// `lambda_max` (m): the damping at a singular configuration.
    pub max: f64,
    /// The smallest fraction of a segment one step covers, in `(0, 1]`.
    pub min_scale: f64,
}

impl Default for Damping {
    /// `onset = 0.02`, `max = 0.02`, `min_scale = 0.1`: on an RX-90L's wrist (`sigma_min` about
    /// `0.42 |q5|`) damping starts within 2.7 deg of `q5 = 0`, and joint rates in the lost
    /// direction stay below `|xi| / (2 max) = 25 |xi|` per step.
    fn default() -> Self {
        Self {
            onset: 0.02,
            max: 0.02,
            min_scale: 0.1,
        }
    }
}

/// `Err(InvalidConfig)` for `field` unless `valid`.
fn require(
    valid: bool,
    field: &'static str,
    value: f64,
    requirement: Requirement,
) -> Result<(), PlanError> {
    if valid {
        Ok(())
    } else {
        Err(PlanError::InvalidConfig {
            field,
            value,
            requirement,
        })
    }
}

/// Refuses a run or a configuration the planner cannot use, naming the field at fault.
pub(crate) fn check(run: &Run, config: &PlannerConfig) -> Result<(), PlanError> {
    if run.steps == 0 || run.steps > MAX_STEPS {
        return Err(PlanError::StepCount {
            steps: run.steps,
            max: MAX_STEPS,
        });
    }
    let iterations = config.newton_max_iterations;
    require(
        iterations <= MAX_NEWTON_ITERATIONS,
        "newton_max_iterations",
        iterations as f64,
        Requirement::AtMost(MAX_NEWTON_ITERATIONS as f64),
    )?;
    require(
        config.duration.is_finite() && config.duration > 0.0,
        "duration",
        config.duration,
        Requirement::Positive,
    )?;
    for (field, value) in [
        ("newton_tolerance", config.newton_tolerance),
        ("min_sigma", config.min_sigma),
        ("initial_tolerance", config.initial_tolerance),
        ("sigma_tolerance", config.sigma_tolerance),
        ("null_space_gain", config.null_space_gain),
    ] {
        require(
            value.is_finite() && value >= 0.0,
            field,
            value,
            Requirement::NonNegative,
        )?;
    }
    if let Some(d) = &config.damping {
        check_damping(run, config, d)?;
    }
    if let Some(every) = config.reinit_every {
        require(
            every >= 1,
            "reinit_every",
            every as f64,
            Requirement::AtLeastOne,
        )?;
    }
    require(
        config.sigma_tolerance < 1.0,
        "sigma_tolerance",
        config.sigma_tolerance,
        Requirement::Below(1.0),
    )?;
    if run.mode == Mode::Newton {
        require(
            iterations >= 1,
            "newton_max_iterations",
            iterations as f64,
            Requirement::AtLeastOne,
        )?;
    }
    Ok(())
}

/// The [`Damping`] fields, and the longest plan they could slow `run` to.
fn check_damping(run: &Run, config: &PlannerConfig, d: &Damping) -> Result<(), PlanError> {
    require(
        d.onset.is_finite() && d.onset > config.min_sigma,
        "damping.onset",
        d.onset,
        Requirement::Above {
            field: "min_sigma",
            value: config.min_sigma,
        },
    )?;
    require(
        d.max.is_finite() && d.max > 0.0,
        "damping.max",
        d.max,
        Requirement::Positive,
    )?;
    require(
        d.min_scale > 0.0 && d.min_scale <= 1.0,
        "damping.min_scale",
        d.min_scale,
        Requirement::UnitInterval,
    )?;
    if run.steps as f64 / d.min_scale > MAX_STEPS as f64 {
        return Err(PlanError::SlowedStepCount {
            steps: run.steps,
            min_scale: d.min_scale,
            slowed: (run.steps as f64 / d.min_scale).ceil(),
            max: MAX_STEPS,
        });
    }
    Ok(())
}

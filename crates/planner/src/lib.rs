//! The differential master/slave planner of Sec. 3.3 of the paper, for any number m >= 2 of
//! arms of 6 to 8 joints, with the drift the paper complains about removed.
//!
//! Step 0 solves each arm's initial configuration by IK (the branch chosen per arm); Step 1
//! decomposes the motion by eq. (12) ([`Motion`]); the motion is cut into N elementary segments;
//! at each one every arm's tool-frame differential comes from eq. (18) and its joint increments
//! from eq. (20) with its body Jacobian; Step 5 updates `q <- q + dq`. The [`Mode`]s:
//!
//! - [`Mode::OpenLoop`], the paper: each arm's differential is that of the *desired* path,
//!   `xi_i,k = Ad(tool_from_master_grasp_i) log(G(tau_k)^-1 G(tau_k+1))`, so the linearisation
//!   error of eq. (20) accumulates (eps_p ~ 1/N);
//! - [`Mode::ClosedLoop`]: the differential goes from the arm's *actual* tool pose (FK) to its
//!   desired pose at the next instant (eq. 14), `xi_i,k = log(T_i(q_k)^-1 T_i^des(tau_k+1))`,
//!   so errors do not accumulate (eps_p ~ 1/N^2);
//! - [`Mode::Newton`]: closed-loop, iterated at each instant until every arm's pose residual is
//!   below a tolerance: the "reference to the inverse geometric model" the paper's conclusion asks
//!   for (errors at rounding level), each instant's iterations starting from a prediction;
//! - [`Mode::OpenLoopRk2`], [`Mode::OpenLoopRk4`]: open loop on the joint-space equation
//!   `dq/dtau = J_body(q)^-1 V_tool(tau)` with the midpoint and classical Runge-Kutta rules
//!   (errors ~ 1/N^2 and 1/N^4).
//!
//! Beyond the paper: [`TimeScaling`] profiles for `tau(t)`, a joint-limit check of the
//! time-parameterised plan and the fastest `t_f` under the limits ([`LimitCheck`]), periodic
//! re-initialisation by IK (`PlannerSettings::reinit_every`), the smallest N for an eps_p target
//! ([`smallest_steps_for_eps_p`]), redundant arms (least-norm rates with a null-space term away
//! from the joint limits, `PlannerSettings::null_space_gain`), singularity robustness (damped
//! least squares with the motion slowed for all arms together, [`Damping`]), and the per-arm
//! step on its own ([`ArmStepper`]).
//!
//! The planner streams: [`plan`] calls a [`StepVisitor`] once per instant with a view of the
//! state, so N = 10^6 needs no memory for the path; [`PlanCollector`] is the visitor that keeps it.
//!
//! ```
//! use coop_grasp::{CooperativeArm, CooperativeSystem, paper_tool_from_grasp};
//! use coop_kinematics::{ik::Branch, robots};
//! use coop_planner::{InitialConfiguration, Mode, Motion, PlanCollector, PlannerSettings, plan};
//! use coop_se3::{Isometry3, Vector3};
//! use std::f64::consts::PI;
//!
//! // Two RX-90L facing each other, 2 m apart, lift a 0.8 m bar by 0.2 m.
//! let arms = vec![
//!     CooperativeArm::new("a", robots::rx90l(), Isometry3::identity(), paper_tool_from_grasp()),
//!     CooperativeArm::new("b", robots::rx90l(), Isometry3::new(Vector3::new(2.0, 0.0, 0.0), Vector3::z() * PI), paper_tool_from_grasp()),
//! ];
//! // master grasp frame: x_A = -y, y_A = +x (the tool points at the other arm), z_A = +z.
//! let grasp0 = Isometry3::new(Vector3::new(0.6, 0.0, 0.6), Vector3::z() * (-PI / 2.0));
//! let k = Isometry3::new(Vector3::new(0.0, 0.8, 0.0), Vector3::z() * PI);
//! let system = CooperativeSystem::new(arms, 0, vec![Isometry3::identity(), k]).unwrap();
//! let motion = Motion::on_master_grasp(&grasp0, &(Isometry3::translation(0.0, 0.0, 0.2) * grasp0));
//! let branch: Branch = "right-up-noflip".parse().unwrap();
//! let initial = vec![InitialConfiguration::Branch(branch); 2];
//! let settings = PlannerSettings { steps: 50, mode: Mode::Newton, ..PlannerSettings::default() };
//! let mut collector = PlanCollector::default();
//! let summary = plan(&system, &motion, &initial, &settings, &mut collector).unwrap();
//! assert!(summary.metrics.eps_p.max < 1e-9);
//! assert_eq!(collector.plan().steps.len(), 51);
//! ```

#![deny(missing_docs)]

mod arm;
mod conditioning;
mod predictor;
mod segment;
mod timing;

use std::fmt;
use std::str::FromStr;

use coop_grasp::CooperativeSystem;
use coop_kinematics::ik::{Branch, IkError, IkSettings, SphericalWristIk};
use coop_kinematics::{ArmWorkspace, StepError};
pub use coop_metrics::MetricPairs;
use coop_metrics::{MetricsSummary, MetricsTable, StepMetrics};
use coop_se3::{Isometry3, MotionDecomposition, Twist, transform_twist};

pub use arm::{ArmStepper, Joints, MAX_JOINTS};
pub use conditioning::ConditioningCounts;
use predictor::JointPredictor;
use segment::{DesiredPoses, SegmentTwists};
pub use timing::{JointUse, LimitCheck, LimitKind, TRAPEZOIDAL_BLEND, TimeScaling, Violation};

/// How each step's differentials are formed (see the crate docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mode {
    /// The paper's algorithm: differentials of the desired path.
    OpenLoop,
    /// Open loop with the explicit midpoint rule (RK2) in joint space on
    /// `dq/dtau = J_body(q)^-1 V_tool(tau)`: two Jacobian solves per step, error ~ 1/N^2.
    OpenLoopRk2,
    /// Open loop with the classical fourth-order Runge-Kutta rule on the same equation: four
    /// Jacobian solves per step, error ~ 1/N^4.
    OpenLoopRk4,
    /// Differentials from each arm's actual pose to its desired pose at the next instant.
    ClosedLoop,
    /// Closed-loop iterated to convergence at every instant. A six-joint arm starts each
    /// instant from the quadratic through its last three instants, extrapolated (a
    /// predictor-corrector scheme: one iteration then reaches the default tolerance at almost
    /// every instant from N = 400 on); if that prediction is not clearly nearer the target, or
    /// the iterations from it fail, it starts from the instant before. Damped steps and
    /// redundant arms always start from the instant before.
    Newton,
}

impl Mode {
    /// Every mode.
    pub const ALL: [Mode; 5] = [
        Mode::OpenLoop,
        Mode::OpenLoopRk2,
        Mode::OpenLoopRk4,
        Mode::ClosedLoop,
        Mode::Newton,
    ];

    /// `"open-loop"`, `"open-loop-rk2"`, `"open-loop-rk4"`, `"closed-loop"` or `"newton"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Mode::OpenLoop => "open-loop",
            Mode::OpenLoopRk2 => "open-loop-rk2",
            Mode::OpenLoopRk4 => "open-loop-rk4",
            Mode::ClosedLoop => "closed-loop",
            Mode::Newton => "newton",
        }
    }

    /// The open-loop modes: no feedback from the actual poses, so errors accumulate.
    pub fn is_open_loop(self) -> bool {
        matches!(self, Mode::OpenLoop | Mode::OpenLoopRk2 | Mode::OpenLoopRk4)
    }

    /// The modes that integrate the joint rates over each segment (Runge-Kutta).
    pub(crate) fn is_runge_kutta(self) -> bool {
        matches!(self, Mode::OpenLoopRk2 | Mode::OpenLoopRk4)
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Mode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Mode::ALL
            .into_iter()
            .find(|m| m.as_str() == s)
            .ok_or_else(|| {
                format!(
                    "unknown mode `{s}` (expected open-loop, open-loop-rk2, open-loop-rk4, \
                     closed-loop or newton)"
                )
            })
    }
}

/// The prescribed motion: a frame F rigidly attached to the object (the master's grasp frame in
/// the paper, or e.g. the object's centre) follows eq. (9)-(10),
/// `world_from_F(tau) = world_from_F(0) M(tau)`, and the master grasp frame rides on it:
/// `G^A(tau) = world_from_F(tau) F_from_master_grasp`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// `world_from_F(0)`.
    pub world_from_frame_initial: Isometry3<f64>,
    /// `M(tau)`: the decomposition of eq. (12), in F's initial frame.
    pub decomposition: MotionDecomposition,
    /// The master grasp frame in F (the identity when F is the master grasp frame).
    pub frame_from_master_grasp: Isometry3<f64>,
}

impl Motion {
    /// The paper's motion: the master grasp frame goes from `initial` to `final_` (both
    /// `world_from_master_grasp`).
    pub fn on_master_grasp(initial: &Isometry3<f64>, final_: &Isometry3<f64>) -> Self {
        Self::on_frame(initial, final_, Isometry3::identity())
    }

    /// A motion of the frame F from `initial` to `final_` (both `world_from_F`), with the master
    /// grasp frame at `frame_from_master_grasp` in F.
    pub fn on_frame(
        initial: &Isometry3<f64>,
        final_: &Isometry3<f64>,
        frame_from_master_grasp: Isometry3<f64>,
    ) -> Self {
        Self {
            world_from_frame_initial: *initial,
            decomposition: MotionDecomposition::between(initial, final_),
            frame_from_master_grasp,
        }
    }

    /// `G^A(tau)`, the master grasp frame in the world at normalised time `tau` (eq. 10).
    pub fn world_from_master_grasp(&self, tau: f64) -> Isometry3<f64> {
        self.world_from_frame_initial * self.decomposition.at(tau) * self.frame_from_master_grasp
    }

    /// The master grasp frame's body velocity `(G^-1 dG/dtau)^vee` at `tau`: M's body velocity
    /// ([`MotionDecomposition::body_velocity`]) carried to the grasp frame,
    /// `Ad(F_from_master_grasp^-1) V_M(tau)`. Per unit of `tau`.
    pub fn master_grasp_body_velocity(&self, tau: f64) -> Twist {
        transform_twist(
            &self.frame_from_master_grasp.inverse(),
            &self.decomposition.body_velocity(tau),
        )
    }

    /// The same motion for `system` with arm `new_master` as master: F is unchanged, the master
    /// grasp frame in F becomes `F_from_master_grasp K_new_master*`.
    #[track_caller]
    pub fn for_master(&self, system: &CooperativeSystem, new_master: usize) -> Self {
        Self {
            frame_from_master_grasp: self.frame_from_master_grasp
                * system.master_grasp_from_grasp(new_master),
            ..*self
        }
    }
}

/// How an arm's initial configuration is found (Step 0).
#[derive(Clone, Debug, PartialEq)]
pub enum InitialConfiguration {
    /// The closed-form IK solution of this branch.
    Branch(Branch),
    /// The IK solution nearest to this configuration (closed form if the arm has one, numeric
    /// from this seed otherwise).
    Near(Vec<f64>),
    /// This configuration, checked to reach the grasp.
    Given(Vec<f64>),
}

/// Settings of a planner run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannerSettings {
    /// Number N of elementary segments.
    pub steps: usize,
    /// `t_f`, the duration of the motion (s); `tau = t / t_f`.
    pub duration: f64,
    /// How each step's differentials are formed.
    pub mode: Mode,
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
    /// [`StepView::sigma_min`].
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
    /// ranges without moving the tool ([`ArmStepper`]); 0 gives the bare least-norm rates, which
    /// let the joints wander in the null space. The default, 10, pulls a joint with a half-range
    /// of 3 rad back towards its centre by about a factor e over the motion (`exp(-k / r^2)`,
    /// where the null space allows); far larger gains make the first steps jump. No effect on
    /// six-joint arms. In Newton mode the term rides on each instant's first iteration; the later
    /// ones only correct the pose.
    pub null_space_gain: f64,
    /// Singularity robustness ([`Damping`]); `None` (the default, the paper's behaviour): an arm
    /// whose `sigma_min` falls below `min_sigma` stops the plan with [`PlanError::Singular`].
    pub damping: Option<Damping>,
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
/// and has more than N steps). Each such step is a [`DegradedStep`] of the [`RunSummary`]; in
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

/// One step taken near a singularity ([`Damping`]): where, how damped and slowed, and the
/// errors it left.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DegradedStep {
    /// The instant the step reached (1..).
    pub step: usize,
    /// Its time (s).
    pub t: f64,
    /// The arm with the smallest `sigma_min` at the step's start (position in the system).
    pub arm: usize,
    /// That `sigma_min` (m).
    pub sigma_min: f64,
    /// That arm's damping `lambda` (m).
    pub lambda: f64,
    /// The fraction of the segment the step covered.
    pub scale: f64,
    /// `eps_p` at the instant reached (m).
    pub eps_p: f64,
    /// Newton mode: the largest pose residual left over the arms (0 in the other modes).
    pub residual: f64,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        Self {
            steps: 400,
            duration: 3.0,
            mode: Mode::OpenLoop,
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
        }
    }
}

/// Why a plan failed: what, which arm, which step, and the figure.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// The settings are not usable.
    #[error("invalid settings: {0}")]
    Settings(String),
    /// An arm has fewer than 6 joints (it cannot follow the 6 constrained directions of a
    /// rigid grasp) or more than [`MAX_JOINTS`].
    #[error(
        "arm `{arm}` has {dof} joints; the planner needs 6 to {MAX_JOINTS}: a rigid grasp \
         constrains all 6 directions of the tool, so fewer joints cannot follow the motion"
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
    /// An arm cannot reach its grasp at t = 0.
    #[error("arm `{arm}` cannot reach its grasp at t = 0: {reason}")]
    Unreachable {
        /// Arm name.
        arm: String,
        /// Why, with the IK residual where there is one.
        reason: String,
    },
    /// The IK of a periodic re-initialisation (`PlannerSettings::reinit_every`) failed.
    #[error("arm `{arm}`: re-initialisation by IK at step {step} failed: {reason}")]
    ReinitFailed {
        /// Arm name.
        arm: String,
        /// The instant (1..=N).
        step: usize,
        /// The IK's error.
        reason: String,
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
    /// An arm's body Jacobian is (near) singular.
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
        /// The threshold it fell below.
        threshold: f64,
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
}

/// The state at one instant, handed to a [`StepVisitor`].
#[derive(Clone, Copy, Debug)]
pub struct StepView<'a> {
    /// Instant index k, 0..=N (beyond N when [`Damping`] slowed the motion).
    pub step: usize,
    /// Time `t = k t_f / N` (s): instants are evenly spaced in time.
    pub t: f64,
    /// Normalised path parameter `tau` (`k / N` under the linear profile without damping).
    pub tau: f64,
    /// Every arm's configuration.
    pub q: &'a [Joints],
    /// Every arm's actual tool pose in the world.
    pub world_from_tool: &'a [Isometry3<f64>],
    /// The desired master grasp frame at this instant.
    pub desired_world_from_master_grasp: &'a Isometry3<f64>,
    /// Errors at this instant.
    pub metrics: StepMetrics,
    /// Each arm's smallest singular value of the body Jacobian where the step that led here
    /// started (at step 0: at the initial configuration): exact at step 0, wherever it comes
    /// within twice `min_sigma` (twice the damping onset when damping is on), and with
    /// `sigma_tolerance = 0`; elsewhere a proved lower bound at most `sigma_tolerance` (relative)
    /// below the exact value (an `L D L^T` certificate carried by Weyl's inequality,
    /// `conditioning.rs`).
    pub sigma_min: &'a [f64],
    /// Newton iterations used to reach this instant (the largest over the arms, those from a
    /// dropped prediction included; 1 for the closed-loop mode, 0 for open-loop and at step 0).
    pub iterations: usize,
    /// The step that reached this instant was damped and slowed ([`Damping`]).
    pub degraded: bool,
}

/// Receives every instant of a plan.
pub trait StepVisitor {
    /// Called once per instant, in order, from step 0 to step N.
    fn visit(&mut self, step: &StepView<'_>);
}

/// `()` discards every instant: for runs where only the [`RunSummary`] matters.
impl StepVisitor for () {
    fn visit(&mut self, _: &StepView<'_>) {}
}

/// Two visitors at once, `a` first: e.g. an output writer and a [`LimitCheck`].
impl<A: StepVisitor, B: StepVisitor> StepVisitor for (A, B) {
    fn visit(&mut self, step: &StepView<'_>) {
        self.0.visit(step);
        self.1.visit(step);
    }
}

impl<F: FnMut(&StepView<'_>)> StepVisitor for F {
    fn visit(&mut self, step: &StepView<'_>) {
        self(step)
    }
}

/// What a run reports at its end.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    /// Max, RMS and final value of every metric.
    pub metrics: MetricsSummary,
    /// Each arm's smallest `sigma_min` along the plan: the exact SVD where the per-step figure
    /// was lowest (within `sigma_tolerance` of the exact minimum; exact with
    /// `sigma_tolerance = 0`).
    pub sigma_min: Vec<f64>,
    /// Largest number of Newton iterations at one instant.
    pub max_iterations: usize,
    /// The master grasp frame reached at the end, from the master's actual tool pose.
    pub final_world_from_master_grasp: Isometry3<f64>,
    /// Every arm's initial configuration (Step 0).
    pub initial_q: Vec<Joints>,
    /// How the per-step `sigma_min` values were obtained, over all arms (the summary's exact
    /// SVDs above not counted).
    pub conditioning: ConditioningCounts,
    /// The steps taken near a singularity, in order (empty without [`Damping`]).
    pub degraded: Vec<DegradedStep>,
    /// The largest `eps_p` over the instants not reached by a degraded step (m): the figure
    /// the mode is held to; `metrics.eps_p.max` includes the degraded steps.
    pub eps_p_max_regular: f64,
    /// The number of steps taken (N, or more when [`Damping`] slowed the motion).
    pub steps_taken: usize,
    /// The time of the last instant (s): `t_f`, or later when the motion was slowed.
    pub duration: f64,
}

/// One stored instant of a [`Plan`].
#[derive(Clone, Debug, PartialEq)]
pub struct PlanStep {
    /// Time (s).
    pub t: f64,
    /// Every arm's configuration.
    pub q: Vec<Joints>,
    /// Errors.
    pub metrics: StepMetrics,
    /// Every arm's `sigma_min`.
    pub sigma_min: Vec<f64>,
}

/// A whole plan, kept in memory.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Plan {
    /// Instants 0..=N.
    pub steps: Vec<PlanStep>,
}

impl Plan {
    /// Joint-rate estimates `(q_{k+1} - q_k) / dt` of arm `arm` for each segment (N of them).
    #[track_caller]
    pub fn joint_rates(&self, arm: usize) -> Vec<Joints> {
        self.steps
            .windows(2)
            .map(|w| {
                let dt = w[1].t - w[0].t;
                w[1].q[arm]
                    .iter()
                    .zip(&w[0].q[arm])
                    .map(|(b, a)| (b - a) / dt)
                    .collect()
            })
            .collect()
    }
}

/// A [`StepVisitor`] that stores every instant into a [`Plan`].
#[derive(Clone, Debug, Default)]
pub struct PlanCollector {
    plan: Plan,
}

impl PlanCollector {
    /// The plan collected so far.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The plan, by value.
    pub fn into_plan(self) -> Plan {
        self.plan
    }
}

impl StepVisitor for PlanCollector {
    fn visit(&mut self, step: &StepView<'_>) {
        self.plan.steps.push(PlanStep {
            t: step.t,
            q: step.q.to_vec(),
            metrics: step.metrics,
            sigma_min: step.sigma_min.to_vec(),
        });
    }
}

/// The most steps N one plan takes: 10^7. At about 0.5 us per arm-step that is seconds per arm
/// (docs/performance.md), and even the paper's open loop is then within 3e-8 m on its example
/// (its error falls as 1/N); a larger N is a typing mistake, and refusing it keeps a run from
/// hanging for days.
pub const MAX_STEPS: usize = 10_000_000;

/// Newton iterations from the stepper's configuration towards `target`, given the residual
/// `xi` there: at least one, until the residual is at most `tolerance` or after `most`. The
/// first iteration carries a redundant arm's null-space term, with `weight`. Returns the
/// iterations taken and the last residual, or the step's error (the stepper then stays at
/// the last iterate).
fn newton(
    stepper: &mut ArmStepper<'_>,
    target: &Isometry3<f64>,
    mut xi: Twist,
    weight: f64,
    tolerance: f64,
    most: usize,
) -> (usize, Result<Twist, StepError>) {
    let mut used = 0;
    loop {
        let weight = if used == 0 { weight } else { 0.0 };
        if let Err(e) = stepper.step_with_null_space(&xi, weight) {
            return (used, Err(e));
        }
        used += 1;
        xi = stepper.residual(target);
        if xi.norm() <= tolerance || used >= most {
            return (used, Ok(xi));
        }
    }
}

/// The most Newton iterations allowed per step: 1000. Newton converges quadratically; when 20
/// iterations do not reach the tolerance, thousands more will not either.
pub const MAX_NEWTON_ITERATIONS: usize = 1000;

fn check_settings(settings: &PlannerSettings) -> Result<(), PlanError> {
    let bad = |what: &str| Err(PlanError::Settings(what.to_owned()));
    if settings.steps == 0 {
        return bad("the number of steps must be at least 1");
    }
    if settings.steps > MAX_STEPS {
        return Err(PlanError::Settings(format!(
            "the number of steps N = {} is above the limit of {MAX_STEPS} (10^7)",
            settings.steps
        )));
    }
    if settings.newton_max_iterations > MAX_NEWTON_ITERATIONS {
        return Err(PlanError::Settings(format!(
            "newton_max_iterations = {} is above the limit of {MAX_NEWTON_ITERATIONS}",
            settings.newton_max_iterations
        )));
    }
    if !(settings.duration.is_finite() && settings.duration > 0.0) {
        return bad("the duration t_f must be a positive number of seconds");
    }
    for (name, value) in [
        ("newton_tolerance", settings.newton_tolerance),
        ("min_sigma", settings.min_sigma),
        ("initial_tolerance", settings.initial_tolerance),
        ("sigma_tolerance", settings.sigma_tolerance),
        ("null_space_gain", settings.null_space_gain),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(PlanError::Settings(format!(
                "{name} must be a finite number >= 0, got {value}"
            )));
        }
    }
    if let Some(d) = &settings.damping {
        if !(d.onset.is_finite() && d.onset > settings.min_sigma) {
            return Err(PlanError::Settings(format!(
                "damping onset must be a finite number above min_sigma ({}), got {}",
                settings.min_sigma, d.onset
            )));
        }
        if !(d.max.is_finite() && d.max > 0.0) {
            return Err(PlanError::Settings(format!(
                "damping max must be a positive finite number, got {}",
                d.max
            )));
        }
        if !(d.min_scale > 0.0 && d.min_scale <= 1.0) {
            return Err(PlanError::Settings(format!(
                "damping min_scale must be in (0, 1], got {}",
                d.min_scale
            )));
        }
        if settings.steps as f64 / d.min_scale > MAX_STEPS as f64 {
            return Err(PlanError::Settings(format!(
                "N = {} slowed down to min_scale = {} could take {} steps, above the limit of \
                 {MAX_STEPS}",
                settings.steps,
                d.min_scale,
                (settings.steps as f64 / d.min_scale).ceil()
            )));
        }
    }
    if settings.reinit_every == Some(0) {
        return bad("reinit_every must be at least 1 (or none)");
    }
    if settings.sigma_tolerance >= 1.0 {
        return Err(PlanError::Settings(format!(
            "sigma_tolerance must be below 1, got {}",
            settings.sigma_tolerance
        )));
    }
    if settings.mode == Mode::Newton && settings.newton_max_iterations == 0 {
        return bad("newton_max_iterations must be at least 1");
    }
    Ok(())
}

/// Step 0: every arm's initial configuration.
fn initial_configurations(
    system: &CooperativeSystem,
    world_from_master_grasp: &Isometry3<f64>,
    initial: &[InitialConfiguration],
    settings: &PlannerSettings,
) -> Result<Vec<Joints>, PlanError> {
    if initial.len() != system.len() {
        return Err(PlanError::InitialCount {
            given: initial.len(),
            arms: system.len(),
        });
    }
    let mut configurations = Vec::with_capacity(system.len());
    for (i, (arm, how)) in system.arms().iter().zip(initial).enumerate() {
        let model = &arm.model;
        let unreachable = |reason: String| PlanError::Unreachable {
            arm: arm.name.clone(),
            reason,
        };
        let target = system.desired_base_from_tool(i, world_from_master_grasp);
        let mut ws = ArmWorkspace::new(model);
        let closed_form = SphericalWristIk::new(model);
        // A Given or Near vector must fit the arm (the Joints below would not hold more).
        if let InitialConfiguration::Near(q) | InitialConfiguration::Given(q) = how {
            model
                .check_joint_vector(q)
                .map_err(|e| unreachable(e.to_string()))?;
        }
        // The residual of the closed form's branch solution is the one measured below (the same
        // function of the same q and target); the other cases measure it there.
        let mut known_residual = None;
        let q: Joints = match (how, closed_form) {
            (InitialConfiguration::Branch(branch), Ok(ik)) => {
                let solution = ik
                    .solve_branch(&target, *branch)
                    .map_err(|e| unreachable(e.to_string()))?;
                known_residual = Some(solution.residual);
                solution.q.into_iter().collect()
            }
            (InitialConfiguration::Branch(branch), Err(e)) => {
                return Err(unreachable(format!("branch {branch} asked, but {e}")));
            }
            (InitialConfiguration::Near(reference), Ok(ik)) => ik
                .solve_nearest(&target, reference)
                .map_err(|e| unreachable(e.to_string()))?
                .q
                .into_iter()
                .collect(),
            (InitialConfiguration::Near(seed), Err(_)) => {
                let mut q = seed.clone();
                match model.solve_ik(&mut ws, &target, &mut q, &IkSettings::default()) {
                    Ok(_) => q.iter().copied().collect(),
                    Err(IkError::NotConverged { residual, .. }) => {
                        return Err(unreachable(format!(
                            "numeric IK stopped at residual {residual:.3e}"
                        )));
                    }
                    Err(e) => return Err(unreachable(e.to_string())),
                }
            }
            (InitialConfiguration::Given(q), _) => {
                let residual = model
                    .pose_residual(&mut ws, q, &target)
                    .map_err(|e| unreachable(e.to_string()))?;
                if residual > settings.initial_tolerance {
                    return Err(unreachable(format!(
                        "the given configuration misses the grasp by a residual of {residual:.3e}"
                    )));
                }
                q.iter().copied().collect()
            }
        };
        let residual = match known_residual {
            Some(residual) => residual,
            None => model
                .pose_residual(&mut ws, &q, &target)
                .map_err(|e| unreachable(e.to_string()))?,
        };
        if residual > settings.initial_tolerance {
            return Err(unreachable(format!("IK residual {residual:.3e}")));
        }
        for (j, (joint, &value)) in model.joints().iter().zip(&q).enumerate() {
            if settings.check_joint_limits && !joint.limits.contains(value) {
                return Err(PlanError::InitialOutsideLimits {
                    arm: arm.name.clone(),
                    joint: j + 1,
                    value,
                    lower: joint.limits.lower,
                    upper: joint.limits.upper,
                });
            }
        }
        configurations.push(q);
    }
    Ok(configurations)
}

/// The smallest number of steps N whose plan keeps the largest `eps_p` at or below `target`
/// (m), in `settings.mode` (`settings.steps` is ignored); returns N and that plan's summary.
///
/// Doubling from N = 1 until the target is met, then bisection between the last N that missed
/// and the first that met it: `2 log2 N` plans, about `4 N` steps in all. It assumes that
/// `eps_p` falls with N (every mode does, as 1/N, 1/N^2 or faster); the N returned meets the
/// target and N - 1 does not. A plan that fails at some N (a joint limit crossed by a coarse
/// step, Newton not converging) counts as missing the target there; if the target is not met
/// by N = [`MAX_STEPS`], the last failure (or a settings error naming the best figure) is
/// returned.
pub fn smallest_steps_for_eps_p(
    system: &CooperativeSystem,
    motion: &Motion,
    initial: &[InitialConfiguration],
    settings: &PlannerSettings,
    target: f64,
) -> Result<(usize, RunSummary), PlanError> {
    if !(target.is_finite() && target > 0.0) {
        return Err(PlanError::Settings(format!(
            "the eps_p target must be a positive number of metres, got {target}"
        )));
    }
    let run = |steps: usize| {
        let settings = PlannerSettings { steps, ..*settings };
        plan(system, motion, initial, &settings, &mut ())
    };
    let meets = |result: &Result<RunSummary, PlanError>| matches!(result, Ok(summary) if summary.metrics.eps_p.max <= target);
    // Doubling: `missed` is the largest N known to miss, `hit` the first N found to meet.
    let mut missed = 0;
    let mut hit = 1;
    let mut result = run(hit);
    while !meets(&result) {
        if hit >= MAX_STEPS {
            return Err(match result {
                Err(e) => e,
                Ok(summary) => PlanError::Settings(format!(
                    "eps_p target {target:e} m not met by N = {MAX_STEPS} (the limit): eps_p \
                     max there is {:.3e} m",
                    summary.metrics.eps_p.max
                )),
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

/// The IK solution at `target` nearest `q`: the closed form when the arm has one, else numeric
/// IK started from `q`.
fn reinitialised(
    model: &coop_kinematics::ArmModel,
    closed_form: Option<&SphericalWristIk>,
    target: &Isometry3<f64>,
    q: &[f64],
) -> Result<Joints, String> {
    match closed_form {
        Some(ik) => ik
            .solve_nearest(target, q)
            .map(|s| s.q.into_iter().collect())
            .map_err(|e| e.to_string()),
        None => {
            let mut ws = ArmWorkspace::new(model);
            let mut q = q.to_vec();
            model
                .solve_ik(&mut ws, target, &mut q, &IkSettings::default())
                .map_err(|e| e.to_string())?;
            Ok(q.iter().copied().collect())
        }
    }
}

/// Plans the motion: Steps 0-5 of Sec. 3.3, calling `visitor` at every instant 0..=N (more
/// when [`Damping`] slows the motion near a singularity: `RunSummary::steps_taken`).
///
/// Every arm needs 6 to [`MAX_JOINTS`] joints. Errors are typed and name the arm, the step and
/// the figure; no NaN reaches the visitor.
pub fn plan(
    system: &CooperativeSystem,
    motion: &Motion,
    initial: &[InitialConfiguration],
    settings: &PlannerSettings,
    visitor: &mut impl StepVisitor,
) -> Result<RunSummary, PlanError> {
    check_settings(settings)?;
    for arm in system.arms() {
        if !(6..=MAX_JOINTS).contains(&arm.model.dof()) {
            return Err(PlanError::JointCount {
                arm: arm.name.clone(),
                dof: arm.model.dof(),
            });
        }
    }
    let m = system.len();
    let n = settings.steps;
    // The desired pose of each instant in closed form, and M(tau_k)'s half turn kept from one
    // instant to the next for the segment's twist (`segment.rs`).
    let poses = DesiredPoses::new(motion);
    let (mut desired, mut half_turn_now) = poses.at(0.0);
    let segments = SegmentTwists::new(motion);
    // The RK modes' master grasp velocity at the start of the step to come.
    let mut velocity_now = if settings.mode.is_runge_kutta() {
        motion.master_grasp_body_velocity(0.0)
    } else {
        Twist::zero()
    };
    let mut q = initial_configurations(system, &desired, initial, settings)?;
    let initial_q = q.clone();
    let mut world_from_tool = vec![Isometry3::identity(); m];
    let mut sigma_min = vec![f64::INFINITY; m];
    let mut arms: Vec<ArmStepper<'_>> = Vec::with_capacity(m);
    // Each arm's lowest reported value and where it was reported: the exact value there is
    // computed once, at the end.
    let mut lowest: Vec<(f64, Joints)> = Vec::with_capacity(m);
    let mut summary = MetricsSummary::default();
    let table = MetricsTable::with_pairs(system, settings.metric_pairs);
    let mut max_iterations = 0;
    // Counts of steppers replaced by a re-initialisation.
    let mut conditioning = ConditioningCounts::default();
    // Periodic re-initialisation: the open-loop modes only (the others track the desired pose).
    let reinit_every = settings
        .reinit_every
        .filter(|_| settings.mode.is_open_loop());
    let closed_forms: Vec<Option<SphericalWristIk>> = system
        .arms()
        .iter()
        .map(|a| reinit_every.and_then(|_| SphericalWristIk::new(&a.model).ok()))
        .collect();

    // Instant 0.
    for (i, arm) in system.arms().iter().enumerate() {
        let (stepper, sigma) =
            ArmStepper::new(&arm.model, &q[i]).map_err(|e| PlanError::Unreachable {
                arm: arm.name.clone(),
                reason: e.to_string(),
            })?;
        world_from_tool[i] = arm.world_from_base * stepper.base_from_tool();
        sigma_min[i] = sigma;
        lowest.push((sigma, q[i].clone()));
        arms.push(stepper);
    }
    let metrics = table.step_metrics(&world_from_tool, &desired);
    summary.push(&metrics);
    visitor.visit(&StepView {
        step: 0,
        t: 0.0,
        tau: 0.0,
        q: &q,
        world_from_tool: &world_from_tool,
        desired_world_from_master_grasp: &desired,
        metrics,
        sigma_min: &sigma_min,
        iterations: 0,
        degraded: false,
    });

    // Progress along the path, in segments: k after k full steps; a slowed step adds less
    // (`Damping`). Whole numbers stay exact in f64, so an undamped plan computes the same
    // instants as `tau_k = s(k / N)`.
    let mut progress = 0.0f64;
    let mut tau = 0.0f64;
    let mut k = 0usize;
    // Newton mode: the first iterate extrapolated from the last instants (`predictor`).
    let mut predictor = JointPredictor::new(if settings.mode == Mode::Newton { m } else { 0 });
    predictor.record(progress, &q);
    // Room for N degraded steps up front, so that a damped plan's loop allocates only past N
    // of them (a slowed plan has at most N / min_scale).
    let mut degraded_steps = Vec::with_capacity(if settings.damping.is_some() { n } else { 0 });
    let mut eps_p_max_regular = metrics.eps_p;
    // Where sigma_min steers the motion (the damping and the slowing scale below the onset),
    // it is the exact value: the certified bound jumps by up to `sigma_tolerance` at each new
    // certificate, and the scale would pass those jumps on to the joint accelerations.
    let exact_below = settings
        .damping
        .map_or(settings.min_sigma, |d| d.onset.max(settings.min_sigma));
    while progress < n as f64 {
        // Every arm's conditioning at the step's start (the steppers hold FK and the Jacobian
        // at q[i], from instant 0 or the step before): a singular arm stops the plan, unless
        // damping is on, which then slows the step for all.
        let mut weakest = (f64::INFINITY, 0);
        for (i, (arm, stepper)) in system.arms().iter().zip(&mut arms).enumerate() {
            sigma_min[i] = stepper.sigma_min(settings.sigma_tolerance, exact_below);
            if sigma_min[i] < lowest[i].0 {
                lowest[i] = (sigma_min[i], q[i].clone());
            }
            // NaN must fail the test too.
            if sigma_min[i].is_nan()
                || (settings.damping.is_none() && sigma_min[i] < settings.min_sigma)
            {
                return Err(PlanError::Singular {
                    arm: arm.name.clone(),
                    step: k,
                    sigma_min: sigma_min[i],
                    threshold: settings.min_sigma,
                });
            }
            if sigma_min[i] < weakest.0 {
                weakest = (sigma_min[i], i);
            }
        }
        let damping = settings.damping.filter(|d| weakest.0 < d.onset);
        let degraded = damping.is_some();
        let scale = damping.map_or(1.0, |d| (weakest.0 / d.onset).clamp(d.min_scale, 1.0));
        progress = if degraded {
            (progress + scale).min(n as f64)
        } else {
            // A full segment; after slowed steps the rest of the path is shared evenly among
            // the whole steps left, so that the plan does not end on a fraction of a segment
            // (a jump in speed). Without damping `remaining` is a whole number and this is
            // exactly `progress + 1`.
            let remaining = n as f64 - progress;
            let steps_left = remaining.ceil();
            if steps_left <= 1.0 {
                n as f64
            } else {
                progress + remaining / steps_left
            }
        };
        let tau_next = if progress >= n as f64 {
            1.0
        } else {
            settings.time_scaling.tau(progress / n as f64)
        };
        let (next, half_turn_next) = poses.at(tau_next);
        // The exact body twist of the desired segment, eq. (15a): G(tau_k+1) = G(tau_k) exp(xi),
        // in closed form from M(tau_k) (`segment.rs`).
        let xi_path = if settings.mode == Mode::OpenLoop {
            segments.twist(half_turn_now, tau_next - tau)
        } else {
            Twist::zero()
        };
        // The RK modes integrate dq/dtau = J^-1 V_tool(tau) over [tau_k, tau_k+1]: the master
        // grasp frame's velocity at the start, middle and end of the segment. The end is the
        // next segment's start (tau_k+1 becomes tau), so it is carried over: two evaluations
        // per instant, not three.
        let h = tau_next - tau;
        let velocities = if settings.mode.is_runge_kutta() {
            let start = velocity_now;
            velocity_now = motion.master_grasp_body_velocity(tau_next);
            [
                start,
                motion.master_grasp_body_velocity(tau + 0.5 * h),
                velocity_now,
            ]
        } else {
            [Twist::zero(); 3]
        };
        let mut step_iterations = 0;
        let mut residual_left = 0.0f64;
        // Damped steps start Newton from q_k, as without the predictor: their rates follow
        // the damping, not the path.
        let prediction = if settings.mode == Mode::Newton && !degraded {
            predictor.weights(progress)
        } else {
            None
        };
        for (i, (arm, stepper)) in system.arms().iter().zip(&mut arms).enumerate() {
            let step_error = |e: StepError| PlanError::Settings(format!("arm `{}`: {e}", arm.name));
            // Damped least squares for the arms below the onset, lambda^2 = max^2 (1 - s^2).
            if let Some(d) = &settings.damping {
                let ratio = (sigma_min[i] / d.onset).min(1.0);
                stepper.set_damping(d.max * (1.0 - ratio * ratio).sqrt());
            }
            // The null-space motion of a redundant arm over this segment (per unit of tau).
            let gain = settings.null_space_gain;
            let used = match settings.mode {
                Mode::OpenLoop => {
                    stepper
                        .step_with_null_space(&system.tool_twist(i, &xi_path), gain * h)
                        .map_err(step_error)?;
                    0
                }
                Mode::OpenLoopRk2 => {
                    let [start, middle, _] = &velocities;
                    let (start, middle) =
                        (system.tool_twist(i, start), system.tool_twist(i, middle));
                    stepper
                        .midpoint(&start, &middle, h, gain)
                        .map_err(step_error)?;
                    0
                }
                Mode::OpenLoopRk4 => {
                    let [start, middle, end] = velocities.map(|v| system.tool_twist(i, &v));
                    stepper
                        .rk4(&start, &middle, &end, h, gain)
                        .map_err(step_error)?;
                    0
                }
                Mode::ClosedLoop => {
                    let target = system.desired_base_from_tool(i, &next);
                    stepper
                        .step_with_null_space(&stepper.residual(&target), gain * h)
                        .map_err(step_error)?;
                    1
                }
                Mode::Newton => {
                    let target = system.desired_base_from_tool(i, &next);
                    let plain = stepper.residual(&target);
                    let tolerance = settings.newton_tolerance;
                    let most = settings.newton_max_iterations;
                    let mut used = 0;
                    let mut converged = false;
                    // Six-joint arms start from the predicted q (predictor.rs) when it is
                    // clearly nearer the target than q_k. A redundant arm does not: where its
                    // iterates end on the self-motion manifold depends on where they start,
                    // and its null-space term rides on the first iteration. If the iterations
                    // from the prediction fail (the prediction can land on a singularity to
                    // working precision, where the path's next instant is one), Newton
                    // restarts from q_k: a prediction that goes wrong costs iterations, not the
                    // plan.
                    if let Some(weights) = &prediction
                        && arm.model.dof() == 6
                        && stepper.move_to(&predictor.predict(i, weights)).is_ok()
                    {
                        let predicted = stepper.residual(&target);
                        if predicted.norm() <= 0.5 * plain.norm() {
                            let (n, end) =
                                newton(stepper, &target, predicted, 0.0, tolerance, most);
                            used = n;
                            converged = end.is_ok_and(|xi| xi.norm() <= tolerance);
                        }
                        if !converged {
                            // q[i] is still q_k.
                            stepper.move_to(&q[i]).map_err(step_error)?;
                        }
                    }
                    if !converged {
                        let (n, end) = newton(stepper, &target, plain, gain * h, tolerance, most);
                        used += n;
                        let xi = end.map_err(step_error)?;
                        if xi.norm() > tolerance {
                            if !degraded {
                                return Err(PlanError::NotConverged {
                                    arm: arm.name.clone(),
                                    step: k + 1,
                                    residual: xi.norm(),
                                    sigma_min: sigma_min[i],
                                });
                            }
                            // Reported with the degraded step, not an error.
                            residual_left = residual_left.max(xi.norm());
                        }
                    }
                    used
                }
            };
            step_iterations = step_iterations.max(used);
            if let Some(every) = reinit_every
                && (k + 1).is_multiple_of(every)
            {
                let target = system.desired_base_from_tool(i, &next);
                let fail = |reason: String| PlanError::ReinitFailed {
                    arm: arm.name.clone(),
                    step: k + 1,
                    reason,
                };
                let q_new =
                    reinitialised(&arm.model, closed_forms[i].as_ref(), &target, stepper.q())
                        .map_err(fail)?;
                conditioning += stepper.conditioning_counts();
                *stepper = ArmStepper::new(&arm.model, &q_new)
                    .map_err(|e| fail(e.to_string()))?
                    .0;
            }
            q[i].copy_from_slice(stepper.q());
            if settings.check_joint_limits {
                for (j, (joint, &value)) in arm.model.joints().iter().zip(&q[i]).enumerate() {
                    if !joint.limits.contains(value) {
                        return Err(PlanError::JointLimit {
                            arm: arm.name.clone(),
                            joint: j + 1,
                            step: k + 1,
                            value,
                            lower: joint.limits.lower,
                            upper: joint.limits.upper,
                        });
                    }
                }
            }
            world_from_tool[i] = arm.world_from_base * stepper.base_from_tool();
        }
        max_iterations = max_iterations.max(step_iterations);
        if settings.mode == Mode::Newton {
            predictor.record(progress, &q);
        }
        desired = next;
        half_turn_now = half_turn_next;
        tau = tau_next;
        k += 1;
        // Time runs on at t_f / N per step: a slowed plan ends after t_f.
        let t = k as f64 / n as f64 * settings.duration;
        let metrics = table.step_metrics(&world_from_tool, &desired);
        summary.push(&metrics);
        if let Some(d) = damping {
            let ratio = (weakest.0 / d.onset).min(1.0);
            degraded_steps.push(DegradedStep {
                step: k,
                t,
                arm: weakest.1,
                sigma_min: weakest.0,
                lambda: d.max * (1.0 - ratio * ratio).sqrt(),
                scale,
                eps_p: metrics.eps_p,
                residual: residual_left,
            });
        } else if !eps_p_max_regular.is_nan()
            && (metrics.eps_p.is_nan() || metrics.eps_p > eps_p_max_regular)
        {
            // A NaN stays (f64::max would drop it).
            eps_p_max_regular = metrics.eps_p;
        }
        visitor.visit(&StepView {
            step: k,
            t,
            tau: tau_next,
            q: &q,
            world_from_tool: &world_from_tool,
            desired_world_from_master_grasp: &desired,
            metrics,
            sigma_min: &sigma_min,
            iterations: step_iterations,
            degraded,
        });
    }
    let mut summary_sigma = Vec::with_capacity(m);
    for (arm, (_, at)) in system.arms().iter().zip(&lowest) {
        summary_sigma.push(
            ArmStepper::exact_sigma_min(&arm.model, at)
                .map_err(|e| PlanError::Settings(format!("arm `{}`: {e}", arm.name)))?,
        );
    }
    let master = system.master();
    for stepper in &arms {
        conditioning += stepper.conditioning_counts();
    }
    Ok(RunSummary {
        conditioning,
        metrics: summary,
        sigma_min: summary_sigma,
        max_iterations,
        final_world_from_master_grasp: system
            .implied_world_from_master_grasp(master, &world_from_tool[master]),
        initial_q,
        degraded: degraded_steps,
        eps_p_max_regular,
        steps_taken: k,
        duration: k as f64 / n as f64 * settings.duration,
    })
}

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
//! re-initialisation by IK (`PlannerConfig::reinit_every`), the smallest N for an eps_p target
//! with the joint path sampled ([`smallest_steps_for_eps_p`]), redundant arms (least-norm rates
//! with a null-space term away from the joint limits, `PlannerConfig::null_space_gain`, and a
//! hook for any other null-space preference, [`NullSpaceTerm`] with [`plan_with_null_space`]),
//! singularity robustness (damped least squares with the motion slowed for all arms together,
//! [`Damping`]), and the per-arm step on its own ([`ArmStepper`]).
//!
//! The planner streams: [`plan`] calls a [`StepVisitor`] once per instant with a view of the
//! state, so N = 10^6 needs no memory for the path; [`PlanCollector`] is the visitor that keeps it.
//!
//! ```
//! use coop_grasp::{CooperativeArm, CooperativeSystem, paper_tool_from_grasp};
//! use coop_kinematics::{ik::Branch, robots};
//! use coop_planner::{InitialConfiguration, Mode, Motion, PlanCollector, PlannerConfig, Problem, Run, plan};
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
//! let problem = Problem { system: &system, motion: &motion, initial: &initial };
//! let run = Run { steps: 50, mode: Mode::Newton };
//! let mut collector = PlanCollector::default();
//! let summary = plan(&problem, run, &PlannerConfig::default(), &mut collector).unwrap();
//! assert!(summary.metrics.eps_p.max < 1e-9);
//! assert_eq!(collector.plan().steps.len(), 51);
//! ```

#![deny(missing_docs)]

// Steps 0 to 5 (`plan.rs`) over the paper's objects, then the per-arm step and its kernels.
mod arm;
mod conditioning;
mod config;
mod error;
mod initial;
mod joints;
mod limits;
mod mode;
mod null_space;
mod path;
mod plan;
mod predictor;
mod problem;
mod search;
mod segment;
mod solver;
mod stepper;
mod summary;
mod timing;
mod visit;

pub use arm::ArmStepper;
pub use conditioning::ConditioningCounts;
pub use config::{Damping, MAX_NEWTON_ITERATIONS, MAX_STEPS, PlannerConfig, Run};
pub use coop_metrics::MetricPairs;
pub use error::{InitialError, PlanError, Requirement};
pub use initial::InitialConfiguration;
pub use joints::{Joints, MAX_JOINTS};
pub use limits::{JointUse, LimitCheck, LimitKind, Violation};
pub use mode::Mode;
pub use null_space::NullSpaceTerm;
pub use plan::{plan, plan_with_null_space};
pub use problem::{Motion, Problem};
pub use search::{SmallestSteps, smallest_steps_for_eps_p};
pub use summary::{DegradedStep, RunSummary};
pub use timing::{TRAPEZOIDAL_BLEND, TimeScaling};
pub use visit::{Plan, PlanCollector, PlanStep, StepView, StepVisitor, StopFlag};

//! The joint path of every arm, stacked: `q(s)`, `q'(s)`, `q''(s)` of all arms at once, for the
//! object's path parameter `s` in `[0, 1]` (the planner's `tau`).
//!
//! The path is the planner's: a newton-mode plan (Steps 0-5 of Sec. 3.3, exact to rounding)
//! on the grid fixes each arm's branch, Newton's method at each `s` puts every arm on its
//! desired pose exactly ([`crate::arm_path::newton`]), and the derivatives come from eq. (20)
//! per unit of `s` ([`crate::arm_path`]), never from differences of samples.

use coop_grasp::CooperativeSystem;
use coop_kinematics::ArmWorkspace;
use coop_planner::{Mode, Motion, PlannerConfig, Problem, Run, StepView, TimeScaling, plan};
use coop_se3::{Twist, UnitQuaternion, transform_twist};

use crate::arm_path::{derivatives, newton, on_path};
use crate::error::TimingError;

/// Every arm's joints at one `s`, stacked in the system's arm order (6 per arm).
#[derive(Clone, Debug, PartialEq)]
pub struct PathPoint {
    /// The path parameter.
    pub s: f64,
    /// `q(s)`.
    pub q: Vec<f64>,
    /// `dq/ds`.
    pub dq: Vec<f64>,
    /// `d^2 q / ds^2`.
    pub ddq: Vec<f64>,
}

impl PathPoint {
    /// Arm `arm`'s six joints of `v` (one of `q`, `dq`, `ddq`).
    pub fn arm(v: &[f64], arm: usize) -> &[f64] {
        &v[6 * arm..6 * arm + 6]
    }
}

/// The master grasp frame's body twist per unit `s` and its derivative: `Ad(F^-1) V_M(s)` of
/// [`Motion::master_grasp_body_velocity`] and `Ad(F^-1) dV_M/ds`, where
/// `V_M = [R(s)^T p; phi r]` (eq. 9) has `dV_M/ds = [-(phi r) x R(s)^T p; 0]`.
pub fn master_grasp_twist_and_rate(motion: &Motion, s: f64) -> (Twist, Twist) {
    let d = &motion.decomposition;
    let rotation = UnitQuaternion::from_axis_angle(&d.axis, d.angle * s);
    let w = d.axis.into_inner() * d.angle;
    let v = rotation.inverse_transform_vector(&d.translation);
    let to_grasp = motion.frame_from_master_grasp.inverse();
    (
        transform_twist(&to_grasp, &Twist::new(v, w)),
        transform_twist(&to_grasp, &Twist::new(-w.cross(&v), w * 0.0)),
    )
}

/// The stacked joint path of a cooperative motion, evaluated exactly at any `s`.
#[derive(Clone, Debug)]
pub struct JointPath<'a> {
    system: &'a CooperativeSystem,
    motion: &'a Motion,
    /// The path at the grid `s_k = k / N`.
    grid: Vec<PathPoint>,
}

impl<'a> JointPath<'a> {
    /// The path of `problem` on a grid of `segments` equal steps of `s`: a newton plan of that
    /// many steps under `config` (its profile and damping set aside), each instant then put on
    /// the path by Newton's method with its derivatives.
    ///
    /// # Errors
    ///
    /// [`TimingError::JointCount`] for an arm of other than 6 joints, the plan's errors, and
    /// [`TimingError::Newton`] or [`TimingError::Singular`] at a grid point.
    pub fn new(
        problem: &Problem<'a>,
        config: &PlannerConfig,
        segments: usize,
    ) -> Result<Self, TimingError> {
        for arm in problem.system.arms() {
            if arm.model.dof() != 6 {
                return Err(TimingError::JointCount {
                    arm: arm.name.clone(),
                    dof: arm.model.dof(),
                });
            }
        }
        let config = PlannerConfig {
            time_scaling: TimeScaling::Linear,
            damping: None,
            ..*config
        };
        let mut seeds: Vec<Vec<f64>> = Vec::with_capacity(segments + 1);
        let mut collect = |view: &StepView<'_>| {
            seeds.push(view.q.iter().flat_map(|q| q.iter().copied()).collect());
        };
        let run = Run {
            steps: segments,
            mode: Mode::Newton,
        };
        plan(problem, run, &config, &mut collect).map_err(TimingError::Plan)?;
        let mut path = Self {
            system: problem.system,
            motion: problem.motion,
            grid: Vec::with_capacity(seeds.len()),
        };
        for (k, seed) in seeds.into_iter().enumerate() {
            let point = path.solve(k as f64 / segments as f64, seed)?;
            path.grid.push(point);
        }
        Ok(path)
    }

    /// The cooperative system the path belongs to.
    pub fn system(&self) -> &CooperativeSystem {
        self.system
    }

    /// The motion of the object.
    pub fn motion(&self) -> &Motion {
        self.motion
    }

    /// The path at the grid points, `s_k = k / N`.
    pub fn grid(&self) -> &[PathPoint] {
        &self.grid
    }

    /// The path at any `s` in `[0, 1]`: Newton's method from the nearest grid point's Taylor
    /// prediction `q + q' ds + q'' ds^2 / 2`.
    ///
    /// # Errors
    ///
    /// As [`JointPath::new`] at a grid point.
    pub fn at(&self, s: f64) -> Result<PathPoint, TimingError> {
        let s = s.clamp(0.0, 1.0);
        let n = self.grid.len() - 1;
        let k = ((s * n as f64).round() as usize).min(n);
        let near = &self.grid[k];
        let ds = s - near.s;
        let seed = near
            .q
            .iter()
            .zip(&near.dq)
            .zip(&near.ddq)
            .map(|((q, d), dd)| q + d * ds + 0.5 * dd * ds * ds)
            .collect();
        self.solve(s, seed)
    }

    /// Every arm on its desired pose at `s` from `seed`, with its derivatives.
    fn solve(&self, s: f64, mut q: Vec<f64>) -> Result<PathPoint, TimingError> {
        let world_from_master_grasp = self.motion.world_from_master_grasp(s);
        let (xi, xi_rate) = master_grasp_twist_and_rate(self.motion, s);
        let mut dq = vec![0.0; q.len()];
        let mut ddq = vec![0.0; q.len()];
        for (i, arm) in self.system.arms().iter().enumerate() {
            let mut ws = ArmWorkspace::new(&arm.model);
            let target = self
                .system
                .desired_base_from_tool(i, &world_from_master_grasp);
            let qi = &mut q[6 * i..6 * i + 6];
            let residual = newton(&arm.model, &mut ws, qi, &target);
            if !on_path(residual) {
                return Err(TimingError::Newton {
                    arm: arm.name.clone(),
                    s,
                    residual,
                });
            }
            let tool_xi = self.system.tool_twist(i, &xi);
            let tool_rate = self.system.tool_twist(i, &xi_rate);
            let Some((d, dd)) = derivatives(&arm.model, &mut ws, qi, &tool_xi, &tool_rate) else {
                return Err(TimingError::Singular {
                    arm: arm.name.clone(),
                    s,
                });
            };
            dq[6 * i..6 * i + 6].copy_from_slice(&d);
            ddq[6 * i..6 * i + 6].copy_from_slice(&dd);
        }
        Ok(PathPoint { s, q, dq, ddq })
    }
}

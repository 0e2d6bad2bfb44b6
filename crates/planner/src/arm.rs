//! [`ArmStepper`]: one arm's share of a plan step (Steps 3-5 of Sec. 3.3), the per-arm work of
//! [`crate::plan`], public so that it can be measured on its own and driven from a controller.

use arrayvec::ArrayVec;
use coop_kinematics::{
    ArmModel, ArmWorkspace, Singular, StepError, solve6, solve6_spherical_wrist,
};
use coop_se3::{Isometry3, Matrix6, Twist, Vector3, Vector6, log_se3};
use nalgebra::SVector;

use crate::conditioning::{ConditioningCounts, SigmaMonitor, exact};
use crate::householder::HouseholderQr;

/// The most joints per arm the planner takes. Six give eq. (20) as the paper writes it; seven
/// or eight (redundant arms, an arm on a rail) the least-norm solution with a null-space term.
pub const MAX_JOINTS: usize = 8;

/// One arm's joint values, stored inline (no heap: the planner loop allocates nothing), read
/// as a slice.
pub type Joints = ArrayVec<f64, MAX_JOINTS>;

/// A redundant arm's joint-space vectors, zero-padded to [`MAX_JOINTS`] entries: padding
/// columns of the Jacobian change neither `J J^T` nor the least-norm solution.
type PaddedJoints = SVector<f64, MAX_JOINTS>;

/// How joint rates come from a tool twist at the current configuration.
// One per arm, so the size does not matter; boxing the larger variant would allocate at every
// redundant step, which the planner loop must not.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
enum Solver {
    /// Six joints: eq. (20), `J dq = xi`, with the 6 x 6 elimination, or for an arm with a
    /// spherical wrist two 3 x 3 blocks (`wrist_to_tool` the tool origin minus the wrist
    /// centre; `coop_kinematics::solve6_spherical_wrist`).
    Square {
        jacobian: Matrix6<f64>,
        wrist_to_tool: Option<Vector3<f64>>,
    },
    /// More joints: `J^T = Q R` (Householder, fixed size, `Q` kept as its reflectors:
    /// `householder.rs`). Then `J = R^T Q^T`, the least-norm solution of `J dq = xi` is
    /// `dq = Q R^-T xi`, the projector onto the null space is `I - Q Q^T`, and `R` (6 x 6) has
    /// the singular values of `J`, which the conditioning check reads. No normal equations:
    /// `J J^T` would square the condition number.
    Redundant(HouseholderQr),
}

impl Solver {
    fn at(model: &ArmModel, ws: &ArmWorkspace) -> Result<Self, StepError> {
        if model.dof() == 6 {
            return Ok(Self::Square {
                jacobian: model.base_aligned_jacobian6(ws)?,
                wrist_to_tool: model.wrist_to_tool(ws),
            });
        }
        let mut columns = [[0.0; 6]; MAX_JOINTS];
        model.base_aligned_jacobian_columns_into(
            ws,
            &mut columns.as_flattened_mut()[..6 * model.dof()],
        )?;
        Ok(Self::Redundant(HouseholderQr::new(&columns)))
    }

    /// The 6 x 6 matrix whose singular values are the Jacobian's.
    fn conditioning_matrix(&self) -> &Matrix6<f64> {
        match self {
            Self::Square { jacobian, .. } => jacobian,
            Self::Redundant(qr) => qr.r(),
        }
    }

    /// Joint rates for the base-axes twist `rhs`; for a redundant arm plus `z()` projected
    /// onto the null space of `J` (a motion of the joints that leaves the tool where it is, to
    /// first order). `z` is only called for a redundant arm.
    ///
    /// With `lambda2 = lambda^2 > 0`, the damped least-squares rates instead (Nakamura and
    /// Hanafusa 1986, "Inverse kinematic solutions with singularity robustness for robot
    /// manipulator control", J. Dyn. Sys. Meas. Control 108(3); Wampler 1986):
    /// `dq = J^T (J J^T + lambda^2 I)^-1 rhs`, which minimises
    /// `|J dq - rhs|^2 + lambda^2 |dq|^2`, exists at a singular `J` and keeps `|dq|` below
    /// `|rhs| / (2 lambda)` in the directions the arm is losing.
    fn rates(
        &self,
        rhs: &Vector6<f64>,
        z: impl FnOnce() -> PaddedJoints,
        n: usize,
        lambda2: f64,
    ) -> Result<Joints, Singular> {
        let not_positive = |m: &Matrix6<f64>| Singular {
            column: 0,
            pivot: 0.0,
            scale: m.amax(),
        };
        match self {
            Self::Square { jacobian, .. } if lambda2 > 0.0 => {
                // (J^T J + lambda^2 I) dq = J^T rhs: symmetric positive definite for lambda > 0.
                let normal = jacobian.tr_mul(jacobian) + Matrix6::identity() * lambda2;
                let dq = normal
                    .cholesky()
                    .ok_or_else(|| not_positive(&normal))?
                    .solve(&jacobian.tr_mul(rhs));
                Ok(joints(dq.as_slice()))
            }
            Self::Square {
                jacobian,
                wrist_to_tool: Some(r),
            } => Ok(joints(solve6_spherical_wrist(jacobian, r, rhs)?.as_slice())),
            Self::Square { jacobian, .. } => Ok(joints(solve6(jacobian, rhs)?.as_slice())),
            Self::Redundant(qr) if lambda2 > 0.0 => {
                // J = R^T Q^T: J J^T = R^T R, J^T = Q R.
                let r = qr.r();
                let normal = r.tr_mul(r) + Matrix6::identity() * lambda2;
                let y = normal
                    .cholesky()
                    .ok_or_else(|| not_positive(&normal))?
                    .solve(rhs);
                let dq = qr.range_plus_null(&(r * y), &z().into());
                Ok(joints(&dq[..n]))
            }
            Self::Redundant(qr) => {
                let r = qr.r();
                let singular = || {
                    let diagonal = r.diagonal().map(f64::abs);
                    Singular {
                        column: diagonal.imin(),
                        pivot: diagonal.min(),
                        scale: r.amax(),
                    }
                };
                let u = r
                    .tr_solve_upper_triangular(rhs)
                    .filter(|u| u.iter().all(|x| x.is_finite()))
                    .ok_or_else(singular)?;
                let dq = qr.range_plus_null(&u, &z().into());
                Ok(joints(&dq[..n]))
            }
        }
    }
}

/// One arm along a plan (6 to [`MAX_JOINTS`] joints): its configuration, the forward
/// kinematics and Jacobian there, and the running estimate of its smallest singular value.
///
/// Each [`ArmStepper::step`] costs one forward kinematics: the pose and Jacobian it leaves serve
/// the metrics of the instant, the conditioning check and the solve of the next step. The
/// Jacobian is kept in base axes about the tool origin (`diag(R, R) J_body`): it has the body
/// Jacobian's singular values and is read straight from the joint frames. A redundant arm
/// (more than six joints) moves by the least-norm joint rates plus, in the
/// `*_with_null_space` calls, a null-space motion down the gradient of
/// `H(q) = 1/2 sum_j ((q_j - c_j) / r_j)^2` (`c_j` the centre, `r_j` the half-width of joint
/// j's range; joints without finite limits take no part), which keeps joints away from their
/// limits without moving the tool (Liegeois 1977, "Automatic supervisory control of the
/// configuration and behavior of multibody mechanisms", IEEE Trans. SMC 7(12)).
///
/// ```
/// use coop_kinematics::robots;
/// use coop_planner::ArmStepper;
/// use coop_se3::{Isometry3, Translation3};
/// let model = robots::rx90l();
/// let (mut arm, sigma) = ArmStepper::new(&model, &[0.1, 0.5, 1.2, 0.2, 0.6, -0.3]).unwrap();
/// assert!(sigma > 0.05);
/// // Newton iterations towards a pose 1 mm above the current one.
/// let target = Translation3::new(0.0, 0.0, 1e-3) * arm.base_from_tool();
/// for _ in 0..3 {
///     let xi = arm.residual(&target);
///     arm.step(&xi).unwrap();
/// }
/// assert!(arm.residual(&target).norm() < 1e-12);
/// ```
#[derive(Clone, Debug)]
pub struct ArmStepper<'m> {
    model: &'m ArmModel,
    ws: ArmWorkspace,
    q: Joints,
    base_from_tool: Isometry3<f64>,
    solver: Solver,
    monitor: SigmaMonitor,
    /// Per joint: the centre of its range and `1 / r_j^2` (0 without finite limits).
    centre: PaddedJoints,
    weight: PaddedJoints,
    /// `lambda^2` of the damped least-squares rates; 0: the exact solve of eq. (20).
    lambda2: f64,
}

impl<'m> ArmStepper<'m> {
    /// Starts at `q`: forward kinematics, Jacobian and the exact `sigma_min` there (returned).
    /// The arm needs 6 to [`MAX_JOINTS`] joints (else [`StepError::NotSixJoints`]).
    pub fn new(model: &'m ArmModel, q: &[f64]) -> Result<(Self, f64), StepError> {
        let n = model.dof();
        if !(6..=MAX_JOINTS).contains(&n) {
            return Err(StepError::NotSixJoints { dof: n });
        }
        let mut ws = ArmWorkspace::new(model);
        let base_from_tool = model.forward_kinematics(&mut ws, q)?;
        let solver = Solver::at(model, &ws)?;
        let (monitor, sigma) = SigmaMonitor::new(solver.conditioning_matrix());
        let (mut centre, mut weight) = (PaddedJoints::zeros(), PaddedJoints::zeros());
        for (j, joint) in model.joints().iter().enumerate() {
            let (lower, upper) = (joint.limits.lower, joint.limits.upper);
            if lower.is_finite() && upper.is_finite() && upper > lower {
                centre[j] = 0.5 * (lower + upper);
                weight[j] = 1.0 / (0.5 * (upper - lower)).powi(2);
            }
        }
        Ok((
            Self {
                model,
                ws,
                q: joints(q),
                base_from_tool,
                solver,
                monitor,
                centre,
                weight,
                lambda2: 0.0,
            },
            sigma,
        ))
    }

    /// The exact smallest singular value of the body Jacobian at `q` (an SVD).
    pub fn exact_sigma_min(model: &ArmModel, q: &[f64]) -> Result<f64, StepError> {
        let mut ws = ArmWorkspace::new(model);
        model.forward_kinematics(&mut ws, q)?;
        if model.dof() == 6 {
            return Ok(exact(&model.base_aligned_jacobian6(&ws)?));
        }
        Ok(exact(Solver::at(model, &ws)?.conditioning_matrix()))
    }

    /// The joint values.
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// The tool pose at [`ArmStepper::q`], in the arm's base frame.
    pub fn base_from_tool(&self) -> &Isometry3<f64> {
        &self.base_from_tool
    }

    /// `sigma_min` of the Jacobian at [`ArmStepper::q`]: a certified lower bound at most
    /// `tolerance` (relative, in `[0, 1)`) below the exact value, exact when it comes below
    /// `2 threshold` or with `tolerance = 0` (see `PlannerConfig::sigma_tolerance`).
    // Every step calls it: left to itself, LLVM stopped inlining it into the plan loop when that
    // grew, which cost about 40 instructions per arm-step (callgrind).
    #[inline]
    pub fn sigma_min(&mut self, tolerance: f64, threshold: f64) -> f64 {
        self.monitor
            .update(self.solver.conditioning_matrix(), tolerance, threshold)
    }

    /// The damping `lambda` (m, >= 0) of the rates from now on: 0 (the default) solves eq. (20)
    /// exactly; above 0, damped least squares (see the crate's `PlannerConfig::damping`).
    pub fn set_damping(&mut self, lambda: f64) {
        self.lambda2 = lambda * lambda;
    }

    /// How the `sigma_min` values so far were obtained (see [`ConditioningCounts`]).
    pub fn conditioning_counts(&self) -> ConditioningCounts {
        self.monitor.counts()
    }

    /// The body twist from the current tool pose to `base_from_target`,
    /// `log(T(q)^-1 T_target)`: the closed-loop differential of eq. (14)-(15).
    pub fn residual(&self, base_from_target: &Isometry3<f64>) -> Twist {
        log_se3(&(self.base_from_tool.inverse() * base_from_target))
    }

    /// `-gain grad H(q)`: the null-space motion per unit of `gain` (see the type's docs).
    fn null_space_motion(&self, q: &[f64], gain: f64) -> PaddedJoints {
        let mut z = PaddedJoints::zeros();
        if gain != 0.0 {
            for (j, &qj) in q.iter().enumerate() {
                z[j] = -gain * (qj - self.centre[j]) * self.weight[j];
            }
        }
        z
    }

    /// One explicit midpoint (RK2) step of `dq/dtau = J^+(q) V(tau) - gain (I - J^+ J) grad H`
    /// over a segment of length `h` in `tau`, given the tool's body velocity at its start and
    /// middle (per unit of `tau`); then FK and Jacobian at the new `q`. Each stage solves with
    /// the Jacobian at its own configuration. `gain` acts on redundant arms only (for six joints
    /// `J^+ = J^-1` and the null space is empty). On error nothing changes.
    pub fn midpoint(
        &mut self,
        start: &Twist,
        middle: &Twist,
        h: f64,
        gain: f64,
    ) -> Result<(), StepError> {
        let k1 = self.rate_here(start, gain)?;
        let k2 = self.rate_at(&add(&self.q, 0.5 * h, &k1), middle, gain)?;
        self.advance(&add(&self.q, h, &k2))
    }

    /// One classical fourth-order Runge-Kutta step of the same equation, given the tool's body
    /// velocity at the segment's start, middle and end; then FK and Jacobian at the new `q`.
    /// On error nothing changes.
    pub fn rk4(
        &mut self,
        start: &Twist,
        middle: &Twist,
        end: &Twist,
        h: f64,
        gain: f64,
    ) -> Result<(), StepError> {
        let k1 = self.rate_here(start, gain)?;
        let k2 = self.rate_at(&add(&self.q, 0.5 * h, &k1), middle, gain)?;
        let k3 = self.rate_at(&add(&self.q, 0.5 * h, &k2), middle, gain)?;
        let k4 = self.rate_at(&add(&self.q, h, &k3), end, gain)?;
        let mut q = joints(&self.q);
        for (j, qj) in q.iter_mut().enumerate() {
            *qj += h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
        }
        self.advance(&q)
    }

    /// `dq/dtau` at the current configuration (its FK and Jacobian are at hand).
    fn rate_here(&self, v_body: &Twist, gain: f64) -> Result<Joints, StepError> {
        let rhs = self.model.body_twist_in_base_axes(&self.ws, v_body);
        let z = || self.null_space_motion(&self.q, gain);
        Ok(self.solver.rates(&rhs, z, self.q.len(), self.lambda2)?)
    }

    /// `dq/dtau` at `q`: FK and Jacobian there (in the workspace, which [`Self::advance`]
    /// restores), then the solve.
    fn rate_at(&mut self, q: &[f64], v_body: &Twist, gain: f64) -> Result<Joints, StepError> {
        let restore = |this: &mut Self| {
            this.model
                .forward_kinematics(&mut this.ws, &this.q)
                .map(|_| ())
        };
        let result = (|| {
            self.model.forward_kinematics(&mut self.ws, q)?;
            let solver = Solver::at(self.model, &self.ws)?;
            let rhs = self.model.body_twist_in_base_axes(&self.ws, v_body);
            let z = || self.null_space_motion(q, gain);
            Ok::<_, StepError>(solver.rates(&rhs, z, q.len(), self.lambda2)?)
        })();
        if result.is_err() {
            // Leave the workspace at the stepper's own q, as if nothing had happened.
            restore(self)?;
        }
        result
    }

    /// Moves to `q`: FK and Jacobian there. On a non-finite `q` nothing changes but the
    /// workspace, which is restored.
    fn advance(&mut self, q: &[f64]) -> Result<(), StepError> {
        match self.model.forward_kinematics(&mut self.ws, q) {
            Ok(base_from_tool) => {
                match &mut self.solver {
                    Solver::Square {
                        jacobian,
                        wrist_to_tool,
                    } => {
                        self.model.base_aligned_jacobian6_into(&self.ws, jacobian)?;
                        *wrist_to_tool = self.model.wrist_to_tool(&self.ws);
                    }
                    solver => *solver = Solver::at(self.model, &self.ws)?,
                }
                self.q.copy_from_slice(q);
                self.base_from_tool = base_from_tool;
                Ok(())
            }
            Err(e) => {
                self.model.forward_kinematics(&mut self.ws, &self.q)?;
                Err(e.into())
            }
        }
    }

    /// Moves to `q` without a step: forward kinematics and Jacobian there (for a predicted
    /// starting point, as Newton mode's). On error (a joint vector that does not fit the arm,
    /// a singular Jacobian) nothing changes.
    pub fn move_to(&mut self, q: &[f64]) -> Result<(), StepError> {
        self.advance(q)
    }

    /// Eq. (20) and Step 5: solves `J_body dq = xi_body` (least-norm for a redundant arm), sets
    /// `q <- q + dq`, then runs the forward kinematics and Jacobian at the new `q`. On error (a
    /// singular Jacobian, a non-finite result) nothing changes.
    pub fn step(&mut self, xi_body: &Twist) -> Result<(), StepError> {
        self.step_with_null_space(xi_body, 0.0)
    }

    /// [`ArmStepper::step`] plus, for a redundant arm, the null-space motion
    /// `-weight (I - J^+ J) grad H(q)` (see the type's docs); for six joints the same as
    /// [`ArmStepper::step`].
    pub fn step_with_null_space(&mut self, xi_body: &Twist, weight: f64) -> Result<(), StepError> {
        let rhs = self.model.body_twist_in_base_axes(&self.ws, xi_body);
        // Six joints, undamped: eq. (20) in fixed-size arrays, kept in registers (through the
        // general path's `Joints` the increment went to memory and back in pieces of other
        // sizes, and the loads stalled).
        if self.lambda2 == 0.0
            && let Solver::Square {
                jacobian,
                wrist_to_tool,
            } = &self.solver
            && let Ok(q0) = <&[f64; 6]>::try_from(self.q.as_slice())
        {
            let dq = match wrist_to_tool {
                Some(r) => solve6_spherical_wrist(jacobian, r, &rhs)?,
                None => solve6(jacobian, &rhs)?,
            };
            let q: [f64; 6] = std::array::from_fn(|j| q0[j] + dq[j]);
            return self.advance(&q);
        }
        let z = || self.null_space_motion(&self.q, weight);
        let mut q = self.solver.rates(&rhs, z, self.q.len(), self.lambda2)?;
        for (q, q0) in q.iter_mut().zip(&self.q) {
            *q += q0;
        }
        self.advance(&q)
    }
}

/// `q + h k`.
fn add(q: &[f64], h: f64, k: &[f64]) -> Joints {
    let mut out = joints(k);
    for (o, q) in out.iter_mut().zip(q) {
        *o = q + h * *o;
    }
    out
}

/// `values` as [`Joints`] (a copy of at most [`MAX_JOINTS`] values; callers pass one arm's).
fn joints(values: &[f64]) -> Joints {
    let mut out = Joints::new();
    // Never fails: every caller passes at most MAX_JOINTS values (the arm's joints).
    let _ = out.try_extend_from_slice(&values[..values.len().min(MAX_JOINTS)]);
    out
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;
    use coop_kinematics::robots;
    use coop_se3::Vector3;

    #[test]
    fn a_step_is_the_kinematics_differential_step_and_sigma_stays_bracketed() {
        for model in [robots::rx90l(), robots::puma560()] {
            let q0 = [0.1, 0.5, 1.2, 0.2, 0.6, -0.3];
            let (mut arm, sigma) = ArmStepper::new(&model, &q0).unwrap();
            assert_eq!(sigma, ArmStepper::exact_sigma_min(&model, &q0).unwrap());
            let mut ws = ArmWorkspace::new(&model);
            let mut q = q0;
            let xi = Twist::new(
                Vector3::new(2e-4, -1e-4, 3e-4),
                Vector3::new(5e-4, 0.0, -4e-4),
            );
            for _ in 0..300 {
                let reported = arm.sigma_min(0.02, 1e-4);
                let exact = ArmStepper::exact_sigma_min(&model, arm.q()).unwrap();
                assert!(reported <= exact * (1.0 + 1e-12), "{reported} > {exact}");
                assert!(
                    reported >= exact * 0.98 * (1.0 - 1e-12),
                    "{reported} << {exact}"
                );
                arm.step(&xi).unwrap();
                model.differential_step(&mut ws, &mut q, &xi).unwrap();
                for (a, b) in arm.q().iter().zip(&q) {
                    assert!((a - b).abs() < 1e-12, "{a} vs {b}");
                }
                let fk = model.forward_kinematics(&mut ws, &q).unwrap();
                assert!(
                    (arm.base_from_tool().translation.vector - fk.translation.vector).norm()
                        < 1e-12
                );
            }
        }
    }

    /// A 7-joint arm with the Franka Panda's joint frames (its URDF origins, as in
    /// robots/panda.urdf) and its joint limits.
    fn seven_joints() -> ArmModel {
        use coop_kinematics::JointLimits;
        use std::f64::consts::FRAC_PI_2 as H;
        let frame = |x: f64, y: f64, z: f64, roll: f64| {
            Isometry3::new(Vector3::new(x, y, z), Vector3::x() * roll)
        };
        let limits = [
            (-2.8973, 2.8973),
            (-1.7628, 1.7628),
            (-2.8973, 2.8973),
            (-3.0718, -0.0698),
            (-2.8973, 2.8973),
            (-0.0175, 3.7525),
            (-2.8973, 2.8973),
        ];
        let origins = [
            frame(0.0, 0.0, 0.333, 0.0),
            frame(0.0, 0.0, 0.0, -H),
            frame(0.0, -0.316, 0.0, H),
            frame(0.0825, 0.0, 0.0, H),
            frame(-0.0825, 0.384, 0.0, -H),
            frame(0.0, 0.0, 0.0, H),
            frame(0.088, 0.0, 0.0, H),
        ];
        let mut builder = ArmModel::builder("panda-like");
        for (k, (origin, (lower, upper))) in origins.iter().zip(limits).enumerate() {
            builder = builder.revolute(
                &format!("joint{}", k + 1),
                *origin,
                JointLimits::position(lower, upper),
            );
        }
        builder
            .flange(Isometry3::translation(0.0, 0.0, 0.107))
            .build()
            .unwrap()
    }

    const PANDA_READY: [f64; 7] = [0.1, -0.6, 0.2, -2.2, 0.1, 1.7, 0.8];

    /// The body Jacobian (6 x 7) in base axes at `q`, from coop-kinematics' general routine.
    fn aligned(model: &ArmModel, q: &[f64]) -> nalgebra::Matrix6xX<f64> {
        let mut ws = ArmWorkspace::new(model);
        model.forward_kinematics(&mut ws, q).unwrap();
        let mut columns = vec![0.0; 6 * model.dof()];
        model
            .base_aligned_jacobian_columns_into(&ws, &mut columns)
            .unwrap();
        nalgebra::Matrix6xX::from_column_slice(&columns)
    }

    #[test]
    fn a_redundant_step_is_the_least_norm_solution_and_sigma_is_the_jacobians() {
        let model = seven_joints();
        let (mut arm, sigma) = ArmStepper::new(&model, &PANDA_READY).unwrap();
        let j = aligned(&model, &PANDA_READY);
        let exact = j.singular_values().min();
        assert!((sigma - exact).abs() <= 1e-12 * exact, "{sigma} vs {exact}");
        assert_eq!(
            sigma,
            ArmStepper::exact_sigma_min(&model, &PANDA_READY).unwrap()
        );
        // J^+ from nalgebra's SVD (Moore-Penrose), applied to the same base-axes twist.
        let xi = Twist::new(
            Vector3::new(2e-4, -1e-4, 3e-4),
            Vector3::new(5e-4, 0.0, -4e-4),
        );
        let rhs = model.body_twist_in_base_axes(&arm.ws, &xi);
        let expected = j.clone().pseudo_inverse(1e-12).unwrap() * rhs;
        arm.step(&xi).unwrap();
        for (k, (q, q0)) in arm.q().iter().zip(&PANDA_READY).enumerate() {
            assert!(
                (q - q0 - expected[k]).abs() < 1e-13,
                "joint {k}: {} vs {}",
                q - q0,
                expected[k]
            );
        }
    }

    #[test]
    fn newton_on_a_redundant_arm_converges_and_the_null_space_keeps_the_tool() {
        let model = seven_joints();
        let (mut arm, _) = ArmStepper::new(&model, &PANDA_READY).unwrap();
        let start = *arm.base_from_tool();
        let target = Isometry3::new(Vector3::new(0.02, -0.01, 0.015), Vector3::y() * 0.05) * start;
        for _ in 0..8 {
            arm.step(&arm.residual(&target)).unwrap();
        }
        assert!(arm.residual(&target).norm() < 1e-13);
        // The null-space motion alone moves the tool by O(weight^2) and lowers
        // H = 1/2 sum ((q - c) / r)^2.
        let h = |q: &[f64]| {
            model
                .joints()
                .iter()
                .zip(q)
                .map(|(joint, &q)| {
                    let (lo, hi) = (joint.limits.lower, joint.limits.upper);
                    (2.0 * (q - 0.5 * (lo + hi)) / (hi - lo)).powi(2) / 2.0
                })
                .sum::<f64>()
        };
        let before = h(arm.q());
        let weight = 1e-3;
        arm.step_with_null_space(&Twist::zero(), weight).unwrap();
        let moved = arm.residual(&target).norm();
        assert!(moved < 10.0 * weight * weight, "the tool moved {moved}");
        assert!(moved > 0.0);
        assert!(h(arm.q()) < before, "{} >= {before}", h(arm.q()));
        // A six-joint arm has no null space: the weight changes nothing.
        let six = robots::rx90l();
        let q6 = [0.1, 0.5, 1.2, 0.2, 0.6, -0.3];
        let (mut a, _) = ArmStepper::new(&six, &q6).unwrap();
        let (mut b, _) = ArmStepper::new(&six, &q6).unwrap();
        a.step(&Twist::zero()).unwrap();
        b.step_with_null_space(&Twist::zero(), 0.5).unwrap();
        assert_eq!(a.q(), b.q());
    }

    #[test]
    fn damped_rates_exist_at_a_singularity_and_stay_bounded() {
        // RX-90L straight up: elbow stretched and wrist axes aligned, J singular.
        for model in [robots::rx90l(), seven_joints()] {
            let q0: Vec<f64> = if model.dof() == 6 {
                vec![0.0; 6]
            } else {
                // Nearly stretched (joint 4 at its limit nearest 0): at the elbow singularity.
                vec![0.0, 0.0, 0.0, -0.0698, 0.0, 0.0, 0.0]
            };
            let (mut arm, _) = ArmStepper::new(&model, &q0).unwrap();
            let xi = Twist::new(
                Vector3::new(1e-3, 2e-3, -1e-3),
                Vector3::new(0.0, 1e-3, 0.0),
            );
            let lambda = 0.02;
            arm.set_damping(lambda);
            arm.step(&xi).unwrap();
            let dq: f64 = arm
                .q()
                .iter()
                .zip(&q0)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            // |J^T (J J^T + l^2)^-1| <= 1 / (2 l), and the twist in base axes has the same norm.
            assert!(dq <= xi.norm() / (2.0 * lambda) * (1.0 + 1e-12), "{dq}");
            assert!(dq > 0.0);
        }
        // Far from a singularity a small damping changes the step by O(lambda^2 / sigma^2).
        let model = robots::rx90l();
        let q0 = [0.1, 0.5, 1.2, 0.2, 0.6, -0.3];
        let xi = Twist::new(
            Vector3::new(2e-4, -1e-4, 3e-4),
            Vector3::new(5e-4, 0.0, -4e-4),
        );
        let (mut exact, sigma) = ArmStepper::new(&model, &q0).unwrap();
        let (mut damped, _) = ArmStepper::new(&model, &q0).unwrap();
        damped.set_damping(1e-3);
        exact.step(&xi).unwrap();
        damped.step(&xi).unwrap();
        let gap: f64 = exact
            .q()
            .iter()
            .zip(damped.q())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let size: f64 = exact
            .q()
            .iter()
            .zip(&q0)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            gap <= 2.0 * size * (1e-3 / sigma).powi(2),
            "{gap} vs {size}"
        );
        assert!(gap > 0.0);
        // Damping 0 is the exact solve again.
        damped.set_damping(0.0);
        let (mut again, _) = ArmStepper::new(&model, damped.q()).unwrap();
        damped.step(&xi).unwrap();
        again.step(&xi).unwrap();
        assert_eq!(damped.q(), again.q());
    }

    #[test]
    fn five_joints_are_refused() {
        let six = robots::rx90l();
        let joints = six.joints();
        let mut builder = ArmModel::builder("five");
        for joint in &joints[..5] {
            builder = builder.revolute(&joint.name, joint.previous_from_joint, joint.limits);
        }
        let five = builder.build().unwrap();
        assert!(matches!(
            ArmStepper::new(&five, &[0.1; 5]),
            Err(StepError::NotSixJoints { dof: 5 })
        ));
    }

    #[test]
    fn a_singular_jacobian_leaves_the_state_unchanged() {
        let model = robots::rx90l();
        // Straight up: elbow stretched and wrist axes aligned.
        let (mut arm, sigma) = ArmStepper::new(&model, &[0.0; 6]).unwrap();
        assert!(sigma < 1e-12);
        let before = arm.q().to_vec();
        let xi = Twist::new(Vector3::new(1e-3, 0.0, 0.0), Vector3::zeros());
        assert!(matches!(arm.step(&xi), Err(StepError::Singular(_))));
        assert_eq!(arm.q(), &before[..]);
    }
}

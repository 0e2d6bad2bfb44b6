//! [`ArmStepper`]: one arm's share of a plan step (Steps 3-5 of Sec. 3.3), the per-arm work of
//! [`crate::plan`], public so that it can be measured on its own and driven from a controller.

use coop_kinematics::{ArmModel, ArmWorkspace, StepError, solve6};
use coop_se3::{Isometry3, Matrix6, Twist, log_se3};

use crate::conditioning::{ConditioningCounts, SigmaMonitor, exact};

/// One 6-joint arm along a plan: its configuration, the forward kinematics and Jacobian there,
/// and the running estimate of its smallest singular value.
///
/// Each [`ArmStepper::step`] costs one forward kinematics: the pose and Jacobian it leaves serve
/// the metrics of the instant, the conditioning check and the solve of the next step. The
/// Jacobian is kept in base axes about the tool origin (`diag(R, R) J_body`): it has the body
/// Jacobian's singular values and is read straight from the joint frames.
///
/// ```
/// use coop_kinematics::robots;
/// use coop_planner::ArmStepper;
/// use coop_se3::{Isometry3, Translation3};
/// let model = robots::rx90l();
/// let (mut arm, sigma) = ArmStepper::new(&model, [0.1, 0.5, 1.2, 0.2, 0.6, -0.3]).unwrap();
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
    q: [f64; 6],
    base_from_tool: Isometry3<f64>,
    jacobian: Matrix6<f64>,
    monitor: SigmaMonitor,
}

impl<'m> ArmStepper<'m> {
    /// Starts at `q`: forward kinematics, Jacobian and the exact `sigma_min` there (returned).
    pub fn new(model: &'m ArmModel, q: [f64; 6]) -> Result<(Self, f64), StepError> {
        let mut ws = ArmWorkspace::new(model);
        let base_from_tool = model.forward_kinematics(&mut ws, &q)?;
        let jacobian = model.base_aligned_jacobian6(&ws)?;
        let (monitor, sigma) = SigmaMonitor::new(&jacobian);
        Ok((
            Self {
                model,
                ws,
                q,
                base_from_tool,
                jacobian,
                monitor,
            },
            sigma,
        ))
    }

    /// The exact smallest singular value of the body Jacobian at `q` (an SVD).
    pub fn exact_sigma_min(model: &ArmModel, q: &[f64; 6]) -> Result<f64, StepError> {
        let mut ws = ArmWorkspace::new(model);
        model.forward_kinematics(&mut ws, q)?;
        Ok(exact(&model.base_aligned_jacobian6(&ws)?))
    }

    /// The joint values.
    pub fn q(&self) -> &[f64; 6] {
        &self.q
    }

    /// The tool pose at [`ArmStepper::q`], in the arm's base frame.
    pub fn base_from_tool(&self) -> &Isometry3<f64> {
        &self.base_from_tool
    }

    /// `sigma_min` of the Jacobian at [`ArmStepper::q`]: a certified lower bound at most
    /// `tolerance` (relative, in `[0, 1)`) below the exact value, exact when it comes below
    /// `2 threshold` or with `tolerance = 0` (see `PlannerSettings::sigma_tolerance`).
    pub fn sigma_min(&mut self, tolerance: f64, threshold: f64) -> f64 {
        self.monitor.update(&self.jacobian, tolerance, threshold)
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

    /// One explicit midpoint (RK2) step of `dq/dtau = J_body(q)^-1 V(tau)` over a segment of
    /// length `h` in `tau`, given the tool's body velocity at its start and middle (per unit of
    /// `tau`); then FK and Jacobian at the new `q`. Each stage solves with the Jacobian at its
    /// own configuration. On error nothing changes.
    pub fn midpoint(&mut self, start: &Twist, middle: &Twist, h: f64) -> Result<(), StepError> {
        let k1 = self.rate_here(start)?;
        let k2 = self.rate_at(&add(&self.q, 0.5 * h, &k1), middle)?;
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
    ) -> Result<(), StepError> {
        let k1 = self.rate_here(start)?;
        let k2 = self.rate_at(&add(&self.q, 0.5 * h, &k1), middle)?;
        let k3 = self.rate_at(&add(&self.q, 0.5 * h, &k2), middle)?;
        let k4 = self.rate_at(&add(&self.q, h, &k3), end)?;
        let mut q = self.q;
        for j in 0..6 {
            q[j] += h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
        }
        self.advance(&q)
    }

    /// `dq/dtau` at the current configuration (its FK and Jacobian are at hand).
    fn rate_here(&self, v_body: &Twist) -> Result<[f64; 6], StepError> {
        let rhs = self.model.body_twist_in_base_axes(&self.ws, v_body);
        Ok(solve6(&self.jacobian, &rhs)?.into())
    }

    /// `dq/dtau` at `q`: FK and Jacobian there (in the workspace, which [`Self::advance`]
    /// restores), then the solve.
    fn rate_at(&mut self, q: &[f64; 6], v_body: &Twist) -> Result<[f64; 6], StepError> {
        let restore = |this: &mut Self| {
            this.model
                .forward_kinematics(&mut this.ws, &this.q)
                .map(|_| ())
        };
        let result = (|| {
            self.model.forward_kinematics(&mut self.ws, q)?;
            let mut jacobian = Matrix6::zeros();
            self.model
                .base_aligned_jacobian6_into(&self.ws, &mut jacobian)?;
            let rhs = self.model.body_twist_in_base_axes(&self.ws, v_body);
            Ok::<_, StepError>(solve6(&jacobian, &rhs)?.into())
        })();
        if result.is_err() {
            // Leave the workspace at the stepper's own q, as if nothing had happened.
            restore(self)?;
        }
        result
    }

    /// Moves to `q`: FK and Jacobian there. On a non-finite `q` nothing changes but the
    /// workspace, which is restored.
    fn advance(&mut self, q: &[f64; 6]) -> Result<(), StepError> {
        match self.model.forward_kinematics(&mut self.ws, q) {
            Ok(base_from_tool) => {
                self.q = *q;
                self.base_from_tool = base_from_tool;
                self.model
                    .base_aligned_jacobian6_into(&self.ws, &mut self.jacobian)?;
                Ok(())
            }
            Err(e) => {
                self.model.forward_kinematics(&mut self.ws, &self.q)?;
                Err(e.into())
            }
        }
    }

    /// Eq. (20) and Step 5: solves `J_body dq = xi_body`, sets `q <- q + dq`, then runs the
    /// forward kinematics and Jacobian at the new `q`. On error (a singular Jacobian, a
    /// non-finite result) nothing changes.
    pub fn step(&mut self, xi_body: &Twist) -> Result<(), StepError> {
        let rhs = self.model.body_twist_in_base_axes(&self.ws, xi_body);
        let dq = solve6(&self.jacobian, &rhs)?;
        self.advance(&std::array::from_fn(|j| self.q[j] + dq[j]))
    }
}

/// `q + h k`.
fn add(q: &[f64; 6], h: f64, k: &[f64; 6]) -> [f64; 6] {
    std::array::from_fn(|j| q[j] + h * k[j])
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
            let (mut arm, sigma) = ArmStepper::new(&model, q0).unwrap();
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

    #[test]
    fn a_singular_jacobian_leaves_the_state_unchanged() {
        let model = robots::rx90l();
        // Straight up: elbow stretched and wrist axes aligned.
        let (mut arm, sigma) = ArmStepper::new(&model, [0.0; 6]).unwrap();
        assert!(sigma < 1e-12);
        let before = *arm.q();
        let xi = Twist::new(Vector3::new(1e-3, 0.0, 0.0), Vector3::zeros());
        assert!(matches!(arm.step(&xi), Err(StepError::Singular(_))));
        assert_eq!(*arm.q(), before);
    }
}

//! Numeric IK for any chain: Levenberg-Marquardt on the body twist of the pose error.

use coop_se3::{Isometry3, Matrix6, Vector6, log_se3};

use super::IkError;
use crate::jacobian::Frame;
use crate::model::ArmModel;
use crate::workspace::ArmWorkspace;

/// Settings of the numeric IK ([`ArmModel::solve_ik`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkSettings {
    /// Stop when the residual `|log(T(q)^-1 target)|` is at most this.
    pub tolerance: f64,
    /// Stop after this many iterations (accepted or rejected steps).
    pub max_iterations: usize,
    /// Initial Levenberg-Marquardt damping `lambda` (added to `J J^T`).
    pub initial_damping: f64,
    /// Largest change of one joint in one step (rad or m); longer steps are scaled down.
    pub max_step: f64,
    /// Clamp every iterate into the joint position limits.
    pub respect_limits: bool,
}

impl Default for IkSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-12,
            max_iterations: 200,
            initial_damping: 1e-3,
            max_step: 0.5,
            respect_limits: true,
        }
    }
}

/// What a converged numeric IK reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkReport {
    /// Iterations used.
    pub iterations: usize,
    /// Final residual.
    pub residual: f64,
}

const MIN_DAMPING: f64 = 1e-12;
const MAX_DAMPING: f64 = 1e8;

impl ArmModel {
    /// The residual `|log(base_from_tool(q)^-1 target)|` of `q` (FK into `ws`).
    pub fn pose_residual(
        &self,
        ws: &mut ArmWorkspace,
        q: &[f64],
        base_from_target: &Isometry3<f64>,
    ) -> Result<f64, IkError> {
        let reached = self.forward_kinematics(ws, q)?;
        Ok(log_se3(&(reached.inverse() * base_from_target)).norm())
    }

    /// Numeric IK: moves `q` (the seed on entry) to a configuration whose tool pose is
    /// `base_from_target`, by damped least squares with Levenberg-Marquardt damping:
    ///
    /// ```text
    /// e = log(T(q)^-1 target),   dq = J^T (J J^T + lambda I)^-1 e,   J the body Jacobian,
    /// ```
    ///
    /// accepting a step only when it lowers the residual (then `lambda /= 10`, else `lambda *= 10`).
    /// Works for any number of joints (the 6 x 6 system `J J^T + lambda I` is solved whatever n is).
    /// With `respect_limits`, every iterate is clamped into the position limits.
    ///
    /// On success `q` holds the solution. Otherwise `q` holds the best estimate, which the error
    /// [`IkError::NotConverged`] also carries with its residual. Allocates nothing on success.
    ///
    /// ```
    /// use approx::assert_relative_eq;
    /// use coop_kinematics::{ArmWorkspace, ik::IkSettings};
    /// let model = coop_kinematics::robots::rx90l();
    /// let mut ws = ArmWorkspace::new(&model);
    /// let goal = [0.3, 0.4, 1.1, -0.2, 0.7, 0.5];
    /// let target = model.forward_kinematics(&mut ws, &goal).unwrap();
    /// let mut q = [0.35, 0.45, 1.0, -0.1, 0.6, 0.4];
    /// let report = model.solve_ik(&mut ws, &target, &mut q, &IkSettings::default()).unwrap();
    /// assert!(report.residual <= 1e-12);
    /// assert_relative_eq!(q.as_slice(), goal.as_slice(), epsilon = 1e-9);
    /// ```
    pub fn solve_ik(
        &self,
        ws: &mut ArmWorkspace,
        base_from_target: &Isometry3<f64>,
        q: &mut [f64],
        settings: &IkSettings,
    ) -> Result<IkReport, IkError> {
        self.check_joint_vector(q)?;
        self.check_workspace(ws)?;
        let target_finite = base_from_target
            .translation
            .vector
            .iter()
            .all(|x| x.is_finite())
            && base_from_target
                .rotation
                .coords
                .iter()
                .all(|x| x.is_finite());
        if !target_finite {
            return Err(IkError::NonFiniteTarget);
        }
        if settings.respect_limits {
            for (qk, joint) in q.iter_mut().zip(&self.joints) {
                *qk = joint.limits.clamp(*qk);
            }
        }
        let error_of = |model: &ArmModel, ws: &mut ArmWorkspace, q: &[f64]| -> Vector6<f64> {
            model.forward_kinematics_unchecked(ws, q);
            log_se3(&(ws.base_from_tool.to_isometry().inverse() * base_from_target)).to_vector6()
        };
        let mut error = error_of(self, ws, q);
        let mut residual = error.norm();
        let mut damping = settings.initial_damping.max(MIN_DAMPING);
        let mut iterations = 0;
        while residual > settings.tolerance && iterations < settings.max_iterations {
            iterations += 1;
            // FK at the current q is in ws: either from the error evaluation above or from the
            // accepted trial; a rejected trial is re-evaluated below.
            self.jacobian_from_frames(ws, Frame::Body);
            let j = &ws.jacobian;
            let a: Matrix6<f64> = j * j.transpose() + Matrix6::identity() * damping;
            let Some(cholesky) = a.cholesky() else {
                damping *= 10.0;
                continue;
            };
            let dq = j.transpose() * cholesky.solve(&error);
            let largest = dq.amax();
            let scale = if largest > settings.max_step {
                settings.max_step / largest
            } else {
                1.0
            };
            ws.scratch_q.copy_from_slice(q);
            for ((trial, joint), d) in ws.scratch_q.iter_mut().zip(&self.joints).zip(dq.iter()) {
                *trial += d * scale;
                if settings.respect_limits {
                    *trial = joint.limits.clamp(*trial);
                }
            }
            let trial_q = std::mem::take(&mut ws.scratch_q);
            let trial_error = error_of(self, ws, &trial_q);
            let trial_residual = trial_error.norm();
            if trial_residual < residual {
                q.copy_from_slice(&trial_q);
                error = trial_error;
                residual = trial_residual;
                damping = (damping * 0.1).max(MIN_DAMPING);
            } else {
                damping *= 10.0;
                // restore the FK frames of the current q for the next Jacobian.
                self.forward_kinematics_unchecked(ws, q);
            }
            ws.scratch_q = trial_q;
            if damping > MAX_DAMPING {
                break;
            }
        }
        if residual <= settings.tolerance {
            Ok(IkReport {
                iterations,
                residual,
            })
        } else {
            Err(IkError::NotConverged {
                best: q.to_vec(),
                residual,
                iterations,
            })
        }
    }
}

//! How one arm's joint rates come from a tool twist: eq. (20) for six joints, the least-norm
//! solution for more, damped least squares near a singularity.

use coop_kinematics::{
    ArmModel, ArmWorkspace, Singular, StepError, solve6, solve6_spherical_wrist,
};
use coop_se3::{Matrix6, Vector3, Vector6};

use crate::joints::{Joints, MAX_JOINTS, PaddedJoints, joints};
use coop_kinematics::linalg::HouseholderQr;

/// How joint rates come from a tool twist at the current configuration.
// One per arm, so the size does not matter; boxing the larger variant would allocate at every
// redundant step, which the planner loop must not.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
pub(crate) enum Solver {
    /// Six joints: eq. (20), `J dq = xi`, with the 6 x 6 elimination, or for an arm with a
    /// spherical wrist two 3 x 3 blocks (`wrist_to_tool` the tool origin minus the wrist
    /// centre; `coop_kinematics::solve6_spherical_wrist`).
    Square {
        jacobian: Matrix6<f64>,
        wrist_to_tool: Option<Vector3<f64>>,
    },
    /// More joints: `J^T = Q R` (Householder, fixed size, `Q` kept as its reflectors:
    /// `coop_kinematics::linalg::HouseholderQr`). Then `J = R^T Q^T`, the least-norm solution of `J dq = xi` is
    /// `dq = Q R^-T xi`, the projector onto the null space is `I - Q Q^T`, and `R` (6 x 6) has
    /// the singular values of `J`, which the conditioning check reads. No normal equations:
    /// `J J^T` would square the condition number.
    Redundant(HouseholderQr),
}

impl Solver {
    #[inline]
    pub(crate) fn at(model: &ArmModel, ws: &ArmWorkspace) -> Result<Self, StepError> {
        if model.dof() == 6 {
            return Ok(Self::Square {
                jacobian: model.base_aligned_jacobian6(ws)?,
                wrist_to_tool: model.wrist_to_tool(ws)?,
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
    #[inline]
    pub(crate) fn conditioning_matrix(&self) -> &Matrix6<f64> {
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
    #[inline]
    pub(crate) fn rates(
        &self,
        rhs: &Vector6<f64>,
        z: impl FnOnce() -> PaddedJoints,
        n: usize,
        lambda2: f64,
    ) -> Result<Joints, Singular> {
        let not_positive = |m: &Matrix6<f64>| Singular::NotPositiveDefinite { scale: m.amax() };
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
                    Singular::RankDeficient {
                        index: diagonal.imin(),
                        diagonal: diagonal.min(),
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

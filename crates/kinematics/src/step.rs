//! The differential step of eq. (20): joint increments from a tool-frame differential, and the
//! base-aligned Jacobian and twist it solves with.

use coop_se3::{Matrix6, Twist, Vector3, Vector6};

use crate::fk::JointVectorError;
use crate::joint::JointKind;
use crate::linalg::{Singular, solve_columns, solve_wrist_columns};
use crate::link::Affine;
use crate::model::ArmModel;
use crate::workspace::ArmWorkspace;

/// Why a differential step failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StepError {
    /// The joint vector does not fit the model.
    #[error(transparent)]
    JointVector(#[from] JointVectorError),
    /// The arm's number of joints is outside the range the step takes: exactly 6 for eq. (20)
    /// ([`ArmModel::differential_step`], whose solution is then unique), 6 to 8 for the
    /// least-norm step of `coop-planner`'s `ArmStepper`.
    #[error("the differential step needs {} joints, this arm has {dof}", joint_range(*.min, *.max))]
    JointCount {
        /// The arm's number of joints.
        dof: usize,
        /// The fewest joints the step takes.
        min: usize,
        /// The most joints the step takes.
        max: usize,
    },
    /// A buffer given for the Jacobian's columns does not hold `6 n` values.
    #[error("the Jacobian buffer holds {got} values; the arm's 6 x n Jacobian needs {expected}")]
    ColumnBufferLength {
        /// `6 n`.
        expected: usize,
        /// The buffer's length.
        got: usize,
    },
    /// The body Jacobian is singular at the current configuration.
    #[error(transparent)]
    Singular(#[from] Singular),
}

/// `"6"` or `"6 to 8"`.
fn joint_range(min: usize, max: usize) -> String {
    if min == max {
        min.to_string()
    } else {
        format!("{min} to {max}")
    }
}

/// The joint count of eq. (20) for a 6 x 6 Jacobian.
fn six_joints(dof: usize) -> StepError {
    StepError::JointCount {
        dof,
        min: 6,
        max: 6,
    }
}

impl ArmModel {
    /// One step of eq. (20): solves `J_body(q) dq = xi_body` and updates `q <- q + dq` (the
    /// corrected Step 5 of Sec. 3.3). Returns `dq`.
    ///
    /// `xi_body` is the tool-frame differential (the paper's `Delta^k`, eq. 16b). The pose after
    /// the step is `T(q) (I + hat(xi)) + O(|xi|^2)`: the linearisation error is the open-loop
    /// drift of the paper (Sec. 4). On error `q` is left unchanged.
    ///
    /// The hot path of the planner: no allocation; timings in `docs/performance.md`. It leaves
    /// in `ws` the joint frames and tool pose at the `q` it was given (before the update), not
    /// the Jacobian: [`crate::ArmWorkspace::jacobian`] stays that of the last
    /// [`ArmModel::jacobian`] call.
    ///
    /// ```
    /// use approx::assert_relative_eq;
    /// use coop_kinematics::ArmWorkspace;
    /// use coop_se3::{Twist, exp_se3};
    /// use nalgebra::Vector3;
    /// let model = coop_kinematics::robots::rx90l();
    /// let mut ws = ArmWorkspace::new(&model);
    /// let mut q = [0.1, 0.5, 1.2, 0.2, 0.6, -0.3];
    /// let before = model.forward_kinematics(&mut ws, &q).unwrap();
    /// let xi = Twist::new(Vector3::new(1e-4, 0.0, -2e-4), Vector3::new(0.0, 1e-4, 0.0));
    /// model.differential_step(&mut ws, &mut q, &xi).unwrap();
    /// let after = model.forward_kinematics(&mut ws, &q).unwrap();
    /// // first order: the error is O(|xi|^2).
    /// assert_relative_eq!(after, before * exp_se3(&xi), epsilon = 1e-6);
    /// ```
    pub fn differential_step(
        &self,
        ws: &mut ArmWorkspace,
        q: &mut [f64],
        xi_body: &Twist,
    ) -> Result<Vector6<f64>, StepError> {
        if self.dof() != 6 {
            return Err(six_joints(self.dof()));
        }
        self.check_joint_vector(q)?;
        self.check_workspace(ws)?;
        self.forward_kinematics_unchecked(ws, q);
        // `J_body dq = xi` premultiplied by `diag(R, R)`, `R` the tool's rotation: the same
        // solution (to rounding), but the columns are `[z_k x (p_tool - p_k); z_k]` straight from
        // the joint frames (the Jacobian in base axes, `Frame::BaseAligned`), and one twist is
        // rotated by `R` instead of twelve vectors by `R^T`. Built on the stack as the columns of
        // `[J | xi]`, which the solver takes as they are.
        let [j0, j1, j2, j3, j4, j5] = self.aligned_columns(ws)?;
        let [v, w] = rotate_to_base(ws, xi_body);
        let rhs = [v[0], v[1], v[2], w[0], w[1], w[2]];
        let dq = Vector6::from(match self.wrist_to_tool_array(ws)? {
            // Two 3 x 3 blocks (Sec. 3.3.1 of Siciliano et al., see solve6_spherical_wrist).
            Some(r) => solve_wrist_columns(&[j0, j1, j2, j3, j4, j5], &r, &rhs)?,
            None => solve_columns(&mut [j0, j1, j2, j3, j4, j5, rhs])?,
        });
        for (qk, d) in q.iter_mut().zip(dq.iter()) {
            *qk += d;
        }
        Ok(dq)
    }

    /// The 6 x 6 Jacobian in base axes about the tool origin ([`crate::Frame::BaseAligned`]),
    /// from the joint frames of the last forward kinematics in `ws`: `diag(R, R) J_body`, with
    /// the same singular values as the body Jacobian (`R` is a rotation). With
    /// [`ArmModel::body_twist_in_base_axes`] it gives the step of eq. (20) without building the
    /// body Jacobian: `J_aligned dq = diag(R, R) xi_body`.
    pub fn base_aligned_jacobian6(&self, ws: &ArmWorkspace) -> Result<Matrix6<f64>, StepError> {
        let mut jacobian = Matrix6::zeros();
        self.base_aligned_jacobian6_into(ws, &mut jacobian)?;
        Ok(jacobian)
    }

    /// [`ArmModel::base_aligned_jacobian6`] written into `jacobian` (the hot path: no 288-byte
    /// value to move).
    #[inline]
    pub fn base_aligned_jacobian6_into(
        &self,
        ws: &ArmWorkspace,
        jacobian: &mut Matrix6<f64>,
    ) -> Result<(), StepError> {
        // nalgebra stores a matrix column by column, as the columns are kept here.
        jacobian
            .as_mut_slice()
            .copy_from_slice(self.aligned_columns(ws)?.as_flattened());
        Ok(())
    }

    /// The base-aligned Jacobian of an arm with any number of joints, written column by
    /// column into `columns` (`6 n` values, column-major as nalgebra stores a matrix; the
    /// redundant-arm step of `coop-planner` reads it into a zero-padded fixed-size matrix).
    /// Same columns as [`ArmModel::base_aligned_jacobian6`], from the frames of the last forward
    /// kinematics in `ws`.
    pub fn base_aligned_jacobian_columns_into(
        &self,
        ws: &ArmWorkspace,
        columns: &mut [f64],
    ) -> Result<(), StepError> {
        let n = self.dof();
        self.check_workspace(ws)?;
        if columns.len() != 6 * n {
            return Err(StepError::ColumnBufferLength {
                expected: 6 * n,
                got: columns.len(),
            });
        }
        let p = ws.base_from_tool.columns[3];
        for ((out, joint), (_, kind)) in columns
            .chunks_exact_mut(6)
            .zip(&ws.base_from_joint)
            .zip(&self.links)
        {
            out.copy_from_slice(&jacobian_column(&p, joint, *kind));
        }
        Ok(())
    }

    /// The tool origin minus the wrist centre, in base axes, at the last forward kinematics in
    /// `ws`, for an arm with a spherical wrist ([`ArmModel::has_spherical_wrist`]); `None`
    /// otherwise. With [`ArmModel::base_aligned_jacobian6`] it gives
    /// [`solve6_spherical_wrist`](crate::solve6_spherical_wrist). A workspace made for another
    /// model is [`JointVectorError::WorkspaceSize`].
    #[inline]
    pub fn wrist_to_tool(&self, ws: &ArmWorkspace) -> Result<Option<Vector3<f64>>, StepError> {
        Ok(self.wrist_to_tool_array(ws)?.map(Vector3::from))
    }

    #[inline(always)]
    fn wrist_to_tool_array(&self, ws: &ArmWorkspace) -> Result<Option<[f64; 3]>, StepError> {
        self.check_workspace(ws)?;
        let Some(along) = self.wrist_along_axis4 else {
            return Ok(None);
        };
        // A spherical wrist implies six joints, so frame 3 exists.
        let [_, _, z, o] = ws.base_from_joint[3].columns;
        let p = ws.base_from_tool.columns[3];
        Ok(Some(std::array::from_fn(|i| p[i] - (o[i] + along * z[i]))))
    }

    /// `diag(R, R) xi_body`, `R` the tool rotation of the last forward kinematics in `ws`.
    pub fn body_twist_in_base_axes(&self, ws: &ArmWorkspace, xi_body: &Twist) -> Vector6<f64> {
        let [v, w] = rotate_to_base(ws, xi_body);
        Vector6::new(v[0], v[1], v[2], w[0], w[1], w[2])
    }

    /// The columns `[z_k x (p_tool - p_k); z_k]` (revolute) or `[z_k; 0]` (prismatic) of the
    /// base-aligned Jacobian, from the frames in `ws`.
    #[inline(always)]
    fn aligned_columns(&self, ws: &ArmWorkspace) -> Result<[[f64; 6]; 6], StepError> {
        let p = ws.base_from_tool.columns[3];
        // Fixed-size views: the columns are then an array literal the compiler writes in place,
        // with no zeroing or copying first.
        let Ok(links) = <&[_; 6]>::try_from(&self.links[..]) else {
            return Err(six_joints(self.dof()));
        };
        let Ok(frames) = <&[_; 6]>::try_from(&ws.base_from_joint[..]) else {
            return Err(JointVectorError::WorkspaceSize {
                expected: 6,
                got: ws.dof(),
            }
            .into());
        };
        Ok([
            jacobian_column(&p, &frames[0], links[0].1),
            jacobian_column(&p, &frames[1], links[1].1),
            jacobian_column(&p, &frames[2], links[2].1),
            jacobian_column(&p, &frames[3], links[3].1),
            jacobian_column(&p, &frames[4], links[4].1),
            jacobian_column(&p, &frames[5], links[5].1),
        ])
    }
}

/// One column of the base-aligned Jacobian: `[z_k x (p_tool - p_k); z_k]` for a revolute
/// joint, `[z_k; 0]` for a prismatic one; `p` is the tool origin.
#[inline(always)]
fn jacobian_column(p: &[f64; 3], joint: &Affine, kind: JointKind) -> [f64; 6] {
    let [_, _, a, o] = joint.columns;
    match kind {
        JointKind::Revolute => {
            let d = [p[0] - o[0], p[1] - o[1], p[2] - o[2]];
            [
                a[1] * d[2] - a[2] * d[1],
                a[2] * d[0] - a[0] * d[2],
                a[0] * d[1] - a[1] * d[0],
                a[0],
                a[1],
                a[2],
            ]
        }
        JointKind::Prismatic => [a[0], a[1], a[2], 0.0, 0.0, 0.0],
    }
}

/// `[R v, R w]` for the body twist `[v; w]`, `R` the tool rotation in `ws`.
#[inline(always)]
fn rotate_to_base(ws: &ArmWorkspace, xi_body: &Twist) -> [[f64; 3]; 2] {
    let [x, y, z, _] = ws.base_from_tool.columns;
    let rotate = |v: &Vector3<f64>| {
        let mut out = [0.0; 3];
        for (i, o) in out.iter_mut().enumerate() {
            *o = x[i] * v.x + y[i] * v.y + z[i] * v.z;
        }
        out
    };
    [rotate(&xi_body.v), rotate(&xi_body.w)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_general_columns_are_the_base_aligned_jacobian_for_any_number_of_joints() {
        use crate::{Frame, robots};
        let cases: [(ArmModel, Vec<f64>); 3] = [
            (robots::rx90l(), vec![0.1, 0.5, 1.2, 0.2, 0.6, -0.3]),
            (robots::puma560(), vec![0.3, -0.4, 0.2, 1.0, 0.7, -1.1]),
            (robots::panda(), vec![0.1, -0.6, 0.2, -2.2, 0.1, 1.7, 0.8]),
        ];
        for (model, q) in cases {
            let mut ws = ArmWorkspace::new(&model);
            model.jacobian(&mut ws, &q, Frame::BaseAligned).unwrap();
            let reference = ws.jacobian().clone();
            model.forward_kinematics(&mut ws, &q).unwrap();
            let mut columns = vec![0.0; 6 * model.dof()];
            model
                .base_aligned_jacobian_columns_into(&ws, &mut columns)
                .unwrap();
            for (a, b) in columns.iter().zip(reference.as_slice()) {
                assert!((a - b).abs() < 1e-14, "{}: {a} vs {b}", model.name());
            }
            if model.dof() == 6 {
                let six = model.base_aligned_jacobian6(&ws).unwrap();
                assert_eq!(six.as_slice(), &columns[..]);
            }
            assert!(matches!(
                model.base_aligned_jacobian_columns_into(&ws, &mut columns[1..]),
                Err(StepError::ColumnBufferLength { .. })
            ));
        }
    }

    /// Uniform in [-1, 1), from the workspace's seeded generator.
    fn rng(seed: u64) -> impl FnMut() -> f64 {
        let mut rng = coop_testkit::SplitMix64::new(seed);
        move || rng.uniform(-1.0, 1.0)
    }

    #[test]
    fn the_step_solves_the_body_jacobian_system() {
        // differential_step solves the rotated system diag(R, R) J_body dq = diag(R, R) xi;
        // the solution must be that of J_body dq = xi.
        let model = crate::robots::rx90l();
        let mut ws = ArmWorkspace::new(&model);
        let mut next = rng(9);
        for _ in 0..200 {
            let q: Vec<f64> = (0..6).map(|_| 1.2 * next()).collect();
            let xi = Twist::new(
                Vector3::new(next(), next(), next()) * 1e-3,
                Vector3::new(next(), next(), next()) * 1e-3,
            );
            model.jacobian(&mut ws, &q, crate::Frame::Body).unwrap();
            let j: Matrix6<f64> = ws.jacobian().fixed_columns::<6>(0).into_owned();
            let Some(reference) = j.lu().solve(&xi.to_vector6()) else {
                continue;
            };
            let mut stepped = q.clone();
            let dq = model.differential_step(&mut ws, &mut stepped, &xi).unwrap();
            let condition = j.norm() * j.try_inverse().unwrap().norm();
            assert!((dq - reference).amax() <= 1e-15 * condition * reference.amax().max(1e-3));
            for ((after, before), d) in stepped.iter().zip(&q).zip(dq.iter()) {
                assert_eq!(*after, before + d);
            }
        }
    }
}

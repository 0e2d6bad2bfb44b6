//! Forward kinematics into an [`ArmWorkspace`], and the checks of its inputs.

use coop_se3::Isometry3;

use crate::linalg::sincos;
use crate::link::Affine;
use crate::model::ArmModel;
use crate::workspace::ArmWorkspace;

/// A joint vector that does not fit the model, or a workspace made for another model.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum JointVectorError {
    /// `q` has the wrong number of entries.
    #[error("expected {expected} joint values, got {got}")]
    WrongLength {
        /// The model's number of joints.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// `q[joint]` is NaN or infinite.
    #[error("joint value q[{joint}] = {value} is not finite")]
    NonFinite {
        /// Index of the joint (0-based).
        joint: usize,
        /// The value given.
        value: f64,
    },
    /// The workspace was made for a model with another number of joints
    /// ([`ArmWorkspace::new`] of this model makes one that fits).
    #[error(
        "the workspace was made for an arm of {got} joints, this model has {expected}: make it \
         with ArmWorkspace::new(&model)"
    )]
    WorkspaceSize {
        /// The model's number of joints.
        expected: usize,
        /// The number of joints the workspace is sized for.
        got: usize,
    },
}

impl ArmModel {
    /// Checks that `ws` was made for a model of this many joints (by [`ArmWorkspace::new`]).
    #[inline(always)]
    pub fn check_workspace(&self, ws: &ArmWorkspace) -> Result<(), JointVectorError> {
        if ws.dof() == self.dof() {
            Ok(())
        } else {
            Err(JointVectorError::WorkspaceSize {
                expected: self.dof(),
                got: ws.dof(),
            })
        }
    }

    /// Checks that `q` has `n` finite entries.
    pub fn check_joint_vector(&self, q: &[f64]) -> Result<(), JointVectorError> {
        if q.len() != self.dof() {
            return Err(JointVectorError::WrongLength {
                expected: self.dof(),
                got: q.len(),
            });
        }
        match q.iter().position(|x| !x.is_finite()) {
            Some(joint) => Err(JointVectorError::NonFinite {
                joint,
                value: q[joint],
            }),
            None => Ok(()),
        }
    }

    /// Forward kinematics: the tool pose `base_from_tool(q)`; every joint frame is left in `ws`.
    ///
    /// ```
    /// use approx::assert_relative_eq;
    /// use coop_kinematics::{ArmModel, ArmWorkspace};
    /// let model = coop_kinematics::robots::rx90l();
    /// let mut ws = ArmWorkspace::new(&model);
    /// let flange = model.forward_kinematics(&mut ws, &[0.0; 6]).unwrap();
    /// // arm straight up: 0.420 + 0.450 + 0.650 + 0.085 m above the base plate.
    /// assert_relative_eq!(flange.translation.z, 1.605, epsilon = 1e-12);
    /// ```
    pub fn forward_kinematics(
        &self,
        ws: &mut ArmWorkspace,
        q: &[f64],
    ) -> Result<Isometry3<f64>, JointVectorError> {
        self.check_joint_vector(q)?;
        self.check_workspace(ws)?;
        self.forward_kinematics_unchecked(ws, q);
        Ok(ws.base_from_tool.to_isometry())
    }

    /// FK into `ws` without the checks: the hot path. `q.len()` and `ws.dof()` must equal
    /// `dof()` (every public caller checks them first).
    ///
    /// Per revolute joint: `frame <- frame * previous_from_joint * Rz(q)`, with the fixed part in
    /// the form [`crate::link::Link`] keeps it (signed axes picked and negated, or one general
    /// 3x3 product with `Rz(q)` folded into the fixed rotation first).
    #[inline]
    pub(crate) fn forward_kinematics_unchecked(&self, ws: &mut ArmWorkspace, q: &[f64]) {
        debug_assert_eq!(q.len(), self.dof());
        debug_assert_eq!(ws.dof(), self.dof());
        /// Joints whose sines and cosines are taken together ([`sincos`]), before their frames
        /// are multiplied.
        const CHUNK: usize = 6;
        let mut frame = Affine::IDENTITY;
        for ((links, q), out) in self
            .links
            .chunks(CHUNK)
            .zip(q.chunks(CHUNK))
            .zip(ws.base_from_joint.chunks_mut(CHUNK))
        {
            // Every angle of the chunk (in SIMD; entries past the chain's end are 0, those of
            // prismatic joints are computed and not used).
            let angles: [f64; CHUNK] = match q.try_into() {
                Ok(full) => full,
                Err(_) => std::array::from_fn(|k| q.get(k).copied().unwrap_or(0.0)),
            };
            let mut sin_cos = [(0.0, 1.0); CHUNK];
            sincos::sin_cos_all(&angles, &mut sin_cos);
            for (((&(link, kind), &qk), &sc), out) in
                links.iter().zip(q).zip(&sin_cos).zip(out.iter_mut())
            {
                frame = link.joint_frame(&frame, kind, qk, sc);
                *out = frame;
            }
        }
        ws.base_from_tool = self.last_from_tool.after(&frame);
    }
}

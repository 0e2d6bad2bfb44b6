//! Jacobians in the frame a [`Frame`] names, from the joint frames of forward kinematics.

use coop_se3::{Isometry3, Vector3};

use crate::fk::JointVectorError;
use crate::joint::JointKind;
use crate::link::Affine;
use crate::model::ArmModel;
use crate::workspace::ArmWorkspace;

/// The frame a Jacobian (or a twist) is expressed in. Read this before using a Jacobian: mixing
/// them up is the most common kinematics bug.
///
/// With `T = base_from_tool(q)`, `z_k` and `p_k` the axis and origin of joint `k` in the base
/// frame and twists in `[v; w]` order:
///
/// | variant | twist it maps joint rates to | revolute column `k` |
/// |---|---|---|
/// | `Body` | `T^-1 dT = hat([v; w])`: tool velocity and angular velocity, **in the tool frame** (eq. 16a, what eq. 20 needs) | `[R^T (z_k x (p_tool - p_k)); R^T z_k]` |
/// | `Spatial` | `dT T^-1 = hat([v; w])`: the base-frame twist; `v` is the velocity of the point at the base origin | `[p_k x z_k; z_k]` |
/// | `BaseAligned` | tool-origin velocity and angular velocity, **in the base frame's axes** | `[z_k x (p_tool - p_k); z_k]` |
///
/// A prismatic column is `[R^T z_k; 0]`, `[z_k; 0]`, `[z_k; 0]` respectively.
/// `J_spatial = Ad(T) J_body`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Frame {
    /// Tool (end-effector) frame: the paper's differential `Delta^k` of eq. (16a).
    Body,
    /// Base frame, left perturbation.
    Spatial,
    /// Tool origin, base axes (Pinocchio's `LOCAL_WORLD_ALIGNED`).
    BaseAligned,
}

impl ArmModel {
    /// Fills `ws.jacobian` in `frame` from the joint frames already in `ws`.
    #[inline]
    pub(crate) fn jacobian_from_frames(&self, ws: &mut ArmWorkspace, frame: Frame) {
        let tool = ws.base_from_tool;
        for (k, (joint, &(_, kind))) in ws.base_from_joint.iter().zip(&self.links).enumerate() {
            let (v, w) = match frame {
                Frame::Body => body_column(&tool, joint, kind),
                Frame::Spatial | Frame::BaseAligned => {
                    let z = joint.axis(2);
                    match kind {
                        JointKind::Revolute => match frame {
                            Frame::Spatial => (joint.origin().cross(&z), z),
                            _ => (z.cross(&(tool.origin() - joint.origin())), z),
                        },
                        JointKind::Prismatic => (z, Vector3::zeros()),
                    }
                }
            };
            let mut column = ws.jacobian.column_mut(k);
            column.fixed_rows_mut::<3>(0).copy_from(&v);
            column.fixed_rows_mut::<3>(3).copy_from(&w);
        }
    }

    /// Forward kinematics and the 6 x n Jacobian in `frame` at `q`; returns the tool pose and
    /// leaves the Jacobian in `ws` ([`ArmWorkspace::jacobian`]).
    ///
    /// ```
    /// use approx::assert_relative_eq;
    /// use coop_kinematics::{ArmWorkspace, Frame};
    /// use coop_se3::adjoint;
    /// let model = coop_kinematics::robots::puma560();
    /// let mut ws = ArmWorkspace::new(&model);
    /// let q = [0.1, 0.2, -0.3, 0.4, 0.5, -0.6];
    /// let tool = model.jacobian(&mut ws, &q, Frame::Body).unwrap();
    /// let body = ws.jacobian().clone();
    /// model.jacobian(&mut ws, &q, Frame::Spatial).unwrap();
    /// assert_relative_eq!(adjoint(&tool) * body, ws.jacobian().clone(), epsilon = 1e-12);
    /// ```
    pub fn jacobian(
        &self,
        ws: &mut ArmWorkspace,
        q: &[f64],
        frame: Frame,
    ) -> Result<Isometry3<f64>, JointVectorError> {
        self.check_joint_vector(q)?;
        self.check_workspace(ws)?;
        self.forward_kinematics_unchecked(ws, q);
        self.jacobian_from_frames(ws, frame);
        Ok(ws.base_from_tool.to_isometry())
    }
}

/// Column of the body Jacobian for joint frame `joint` (in the base) and tool frame `tool`:
/// `[R^T (z x (p_tool - p)); R^T z]` for a revolute joint, `[R^T z; 0]` for a prismatic one.
#[inline(always)]
pub(crate) fn body_column(
    tool: &Affine,
    joint: &Affine,
    kind: JointKind,
) -> (Vector3<f64>, Vector3<f64>) {
    // `R^T v`: the dot products of `v` with the tool's axes.
    let (x, y, w) = (tool.axis(0), tool.axis(1), tool.axis(2));
    let to_tool = |v: Vector3<f64>| Vector3::new(x.dot(&v), y.dot(&v), w.dot(&v));
    let z = joint.axis(2);
    match kind {
        JointKind::Revolute => (
            to_tool(z.cross(&(tool.origin() - joint.origin()))),
            to_tool(z),
        ),
        JointKind::Prismatic => (to_tool(z), Vector3::zeros()),
    }
}

//! Serial-arm kinematics for coop: models from DH tables (standard and modified) and URDF chains,
//! forward kinematics, body and spatial Jacobians, conditioning, and inverse kinematics (closed
//! form for 6R arms with a spherical wrist, numeric for any chain).
//!
//! Conventions are those of [`coop_se3`]: metres and radians, poses named `a_from_b`, twists
//! `[v; w]`. Frames of an arm: `base` (robot base), joint frames (z along each joint axis),
//! `flange`, and `tool` (the TCP, the paper's end-effector frame `H`, eq. 3a).
//!
//! The split follows Pinocchio: an immutable [`ArmModel`] and an [`ArmWorkspace`] made from it
//! that holds every buffer, so FK, Jacobians and the differential step allocate nothing.
//!
//! ```
//! use approx::assert_relative_eq;
//! use coop_kinematics::{ArmWorkspace, Frame};
//!
//! let model = coop_kinematics::robots::puma560();
//! let mut ws = ArmWorkspace::new(&model);
//! // Corke's qz: R = I, t = (0.4521, -0.15005, 0.4318).
//! let tool = model.forward_kinematics(&mut ws, &[0.0; 6]).unwrap();
//! assert_relative_eq!(tool.translation.vector, nalgebra::Vector3::new(0.4521, -0.15005, 0.4318), epsilon = 1e-12);
//! model.jacobian(&mut ws, &[0.0; 6], Frame::Body).unwrap();
//! assert_eq!(ws.jacobian().ncols(), 6);
//! ```

#![deny(missing_docs)]

mod dh;
mod exact_array;
pub mod fields;
mod fk;
pub mod ik;
mod load;
mod model;
pub mod robots;
mod step;
mod urdf;

pub use dh::{DhConvention, DhJoint, DhTable};
pub use exact_array::ExactArray;
pub use fk::{ArmWorkspace, Conditioning, Frame, JointVectorError};
pub use load::{
    ChainSelection, MAX_CHAIN_JOINTS, MAX_ROBOT_FILE_BYTES, MAX_URDF_ELEMENTS, RobotFileError,
    RobotFileErrorKind, clip_long_lines, dh_table_from_toml, load_robot,
};
pub use model::{
    ArmModel, ArmModelBuilder, Joint, JointKind, JointLimits, ModelError, ModelSource,
};
pub use step::{Singular, StepError, solve6, solve6_spherical_wrist};

/// Builds the arm model of a chain of a URDF text (`<string>` in error messages).
pub fn arm_from_urdf_str(text: &str, chain: &ChainSelection) -> Result<ArmModel, RobotFileError> {
    urdf::arm_from_urdf(text, chain).map_err(|kind| RobotFileError {
        path: "<string>".into(),
        kind,
    })
}

/// Builds the arm model of a DH TOML text (`<string>` in error messages).
pub fn arm_from_dh_toml_str(text: &str) -> Result<ArmModel, RobotFileError> {
    dh_table_from_toml(text)
        .and_then(|t| t.to_model().map_err(Into::into))
        .map_err(|kind| RobotFileError {
            path: "<string>".into(),
            kind,
        })
}

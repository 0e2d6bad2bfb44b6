//! Inverse kinematics: closed form for 6R arms with a spherical wrist ([`SphericalWristIk`]) and
//! damped least squares for any chain ([`ArmModel::solve_ik`](crate::ArmModel::solve_ik)).
//!
//! Both measure the residual the same way: `|log(base_from_tool(q)^-1 target)|`, the norm of the
//! body twist from the reached tool pose to the target (metres and radians mixed with a 1 m
//! length scale).

mod branch;
mod closed_form;
mod geometry;
mod numeric;
mod subproblems;

pub use branch::{Branch, BranchSolution, Elbow, Shoulder, Singularity, Wrist};
pub use geometry::SphericalWristIk;
pub use numeric::{IkReport, IkSettings};

use crate::fk::JointVectorError;

/// Why an inverse kinematics request failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IkError {
    /// The seed or reference configuration does not fit the model.
    #[error(transparent)]
    JointVector(#[from] JointVectorError),
    /// The target pose has a non-finite entry.
    #[error("the target pose has a non-finite entry")]
    NonFiniteTarget,
    /// The closed form does not apply to this arm.
    #[error("closed-form IK does not apply to this arm: {reason}")]
    NotApplicable {
        /// Which geometric condition fails.
        reason: String,
    },
    /// No configuration reaches the target.
    #[error("the target is out of reach: {reason}")]
    Unreachable {
        /// Why (e.g. the wrist centre is beyond the arm's reach).
        reason: String,
    },
    /// Every solution of the closed form lies outside the joint limits, or no branch matches.
    #[error("no solution {reason}")]
    NoSolution {
        /// Which constraint removed the solutions.
        reason: String,
    },
    /// The numeric solver stopped before reaching the tolerance; `best` is the configuration with
    /// the smallest residual it found.
    #[error("numeric IK did not converge: residual {residual:.3e} after {iterations} iterations")]
    NotConverged {
        /// Best configuration found.
        best: Vec<f64>,
        /// Its residual.
        residual: f64,
        /// Iterations used.
        iterations: usize,
    },
}

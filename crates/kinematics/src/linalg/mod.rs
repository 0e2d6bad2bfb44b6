//! The small dense kernels of the kinematics and the planner, each with its tests: fixed-size,
//! allocation-free, and written so that their floating-point operations (and so every plan's
//! numbers) are fixed.
//!
//! | kernel | what for |
//! |---|---|
//! | [`solve6`] | the 6 x 6 system of the differential step, eq. (20) (Gaussian elimination) |
//! | [`solve6_spherical_wrist`] | the same system for an arm with a spherical wrist, as two 3 x 3 blocks |
//! | sines and cosines | the joint rotations of forward kinematics, a chunk of angles at a time (fdlibm's kernels) |
//! | [`HouseholderQr`] | `J^T = Q R` of a redundant arm (7 or 8 joints): least-norm rates and the null space |
//! | [`smallest_singular`] | the exact `sigma_min` of a 6 x 6 Jacobian and its right singular vector (one-sided Jacobi) |
//! | [`Ldl6`] | `L D L^T` of a symmetric 6 x 6 matrix: decides positive definiteness (the planner's `sigma_min` certificate) |
//!
//! Failed solves are [`Singular`], one variant per cause.

mod householder;
mod jacobi_svd;
mod ldl;
pub(crate) mod sincos;
mod singular;
mod solve6;
mod wrist_solve;

pub use householder::{HouseholderQr, QR_ROWS};
pub use jacobi_svd::smallest_singular;
pub use ldl::Ldl6;
pub use singular::{JointBlock, Singular};
pub(crate) use solve6::solve_columns;
pub use solve6::solve6;
pub(crate) use wrist_solve::solve_wrist_columns;
pub use wrist_solve::solve6_spherical_wrist;

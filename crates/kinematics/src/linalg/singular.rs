//! [`Singular`]: why a small dense solve found no solution, one variant per cause.

use std::fmt;

/// A linear system of the differential step that has no solution to working precision.
///
/// Each variant says which kernel failed and what it measured; none of the numbers is a
/// singular value (the conditioning of a Jacobian is measured by its smallest singular value,
/// [`crate::Conditioning`] or [`crate::linalg::smallest_singular`]).
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Singular {
    /// Gaussian elimination ([`crate::solve6`]) found no pivot above `64 eps` times the
    /// largest entry of the matrix.
    #[error(
        "the 6x6 Jacobian is singular to working precision: at elimination column {column} the \
         largest pivot left is {pivot:.3e}, below 64 eps times its largest entry {scale:.3e}"
    )]
    Pivot {
        /// Column of elimination (0-based) where the pivot vanished.
        column: usize,
        /// The largest pivot candidate there (absolute value).
        pivot: f64,
        /// Largest absolute entry of the matrix.
        scale: f64,
    },
    /// One 3 x 3 block of the spherical-wrist solve ([`crate::solve6_spherical_wrist`]) has a
    /// determinant below `64 eps` times the product of its column lengths.
    #[error(
        "the {block} block of the Jacobian is singular to working precision: its first column \
         is {distance:.3e} from the plane of the other two (largest entry of the Jacobian \
         {scale:.3e})"
    )]
    WristBlock {
        /// Which block: the arm joints' or the wrist joints'.
        block: JointBlock,
        /// Distance of the block's first column from the plane of its other two.
        distance: f64,
        /// Largest absolute entry of the 6 x 6 matrix.
        scale: f64,
    },
    /// The matrix, or the solution computed from it, has a NaN or infinite entry.
    #[error("the Jacobian or the joint increments have a non-finite entry (NaN or infinite)")]
    NonFinite,
    /// The damped normal matrix (`J^T J + lambda^2 I`, or `R^T R + lambda^2 I` for a redundant
    /// arm) is not positive definite to working precision: its Cholesky factorisation failed.
    #[error(
        "the damped normal matrix is not positive definite to working precision (largest entry \
         {scale:.3e})"
    )]
    NotPositiveDefinite {
        /// Largest absolute entry of the normal matrix.
        scale: f64,
    },
    /// The triangular factor `R` of a redundant arm's `J^T = Q R`
    /// ([`crate::linalg::HouseholderQr`]) cannot be solved with: `J` has rank below 6.
    #[error(
        "the Jacobian has rank below 6: the triangular factor R of J^T = Q R has diagonal \
         entry {diagonal:.3e} at index {index} (largest entry {scale:.3e})"
    )]
    RankDeficient {
        /// Index (0-based) of `R`'s diagonal entry of smallest magnitude.
        index: usize,
        /// That entry's magnitude.
        diagonal: f64,
        /// Largest absolute entry of `R`.
        scale: f64,
    },
}

/// The two 3 x 3 blocks of a spherical-wrist arm's Jacobian about the wrist centre.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum JointBlock {
    /// Joints 1 to 3 (a shoulder or elbow singularity).
    Arm,
    /// Joints 4 to 6 (a wrist singularity: axes 4 and 6 aligned).
    Wrist,
}

impl fmt::Display for JointBlock {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            JointBlock::Arm => "arm (joints 1 to 3)",
            JointBlock::Wrist => "wrist (joints 4 to 6)",
        })
    }
}

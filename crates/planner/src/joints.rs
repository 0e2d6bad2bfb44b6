//! One arm's joint vectors, stored inline so that the planner loop allocates nothing.

use arrayvec::ArrayVec;
use nalgebra::SVector;

/// The most joints per arm the planner takes. Six give eq. (20) as the paper writes it; seven
/// or eight (redundant arms, an arm on a rail) the least-norm solution with a null-space term.
pub const MAX_JOINTS: usize = 8;

/// One arm's joint values, stored inline (no heap: the planner loop allocates nothing), read
/// as a slice.
pub type Joints = ArrayVec<f64, MAX_JOINTS>;

/// A redundant arm's joint-space vectors, zero-padded to [`MAX_JOINTS`] entries: padding
/// columns of the Jacobian change neither `J J^T` nor the least-norm solution.
pub(crate) type PaddedJoints = SVector<f64, MAX_JOINTS>;

/// `q + h k`.
#[inline]
pub(crate) fn add(q: &[f64], h: f64, k: &[f64]) -> Joints {
    let mut out = joints(k);
    for (o, q) in out.iter_mut().zip(q) {
        *o = q + h * *o;
    }
    out
}

/// `values` as [`Joints`] (a copy of at most [`MAX_JOINTS`] values; callers pass one arm's).
#[inline]
pub(crate) fn joints(values: &[f64]) -> Joints {
    let mut out = Joints::new();
    // Never fails: every caller passes at most MAX_JOINTS values (the arm's joints).
    let _ = out.try_extend_from_slice(&values[..values.len().min(MAX_JOINTS)]);
    out
}

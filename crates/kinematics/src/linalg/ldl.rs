//! `L D L^T` of a symmetric positive definite 6 x 6 matrix: Cholesky without its square roots,
//! which decides positive definiteness and solves with the same factors.
//!
//! Used by `coop-planner`'s conditioning certificate: `sigma_min(J) >= s` exactly when
//! `J^T J - s^2 I` is positive definite, which the factorisation decides (Sylvester's law of
//! inertia: `D` has as many positive entries as the matrix has positive eigenvalues).

use coop_se3::Vector6;

/// `a = L D L^T` with `L` unit lower triangular: Cholesky without its square roots (Cholesky's
/// factor is `L D^(1/2)`), so the six pivots cost a division each and no `sqrt` sits on the
/// factorisation's dependency chain.
///
/// ```
/// use coop_kinematics::linalg::Ldl6;
/// use nalgebra::{Matrix6, Vector6};
/// let a = Matrix6::from_fn(|i, j| if i == j { 4.0 } else { 1.0 });
/// let lower: [[f64; 6]; 6] = std::array::from_fn(|p| std::array::from_fn(|q| a[(p, q)]));
/// let factors = Ldl6::factor(&lower).unwrap();
/// let b = Vector6::new(1.0, -2.0, 0.5, 3.0, 0.0, 1.5);
/// assert!((a * factors.solve(&b) - b).amax() < 1e-14);
/// // Shifted by more than its smallest eigenvalue (3), it is not positive definite.
/// let shifted: [[f64; 6]; 6] =
///     std::array::from_fn(|p| std::array::from_fn(|q| a[(p, q)] - if p == q { 3.5 } else { 0.0 }));
/// assert!(Ldl6::factor(&shifted).is_none());
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Ldl6 {
    /// The strict lower triangle of `L D` (`[i][k] = L_ik D_kk` for `k < i`). Kept unscaled,
    /// so that a pivot's reciprocal enters the next column's sums by one product
    /// (`c_jk^2 / D_kk`), not three (`L_jk`, then `L_jk D_kk`, then `L_jk (L_jk D_kk)`): the
    /// chain from one pivot to the next is a division, a product and a difference.
    c: [[f64; 6]; 6],
    /// `1 / D_jj`.
    inverse_pivot: [f64; 6],
}

impl Ldl6 {
    /// The factors of the symmetric 6 x 6 `a`, read from its lower triangle (`a[p][q]` for
    /// `q <= p`); `None` when a pivot is not positive (or NaN): `a` is then not positive definite.
    #[inline(always)]
    pub fn factor(a: &[[f64; 6]; 6]) -> Option<Ldl6> {
        let mut c = [[0.0; 6]; 6];
        let mut inverse_pivot = [0.0; 6];
        let positive = column::<0>(a, &mut c, &mut inverse_pivot)
            && column::<1>(a, &mut c, &mut inverse_pivot)
            && column::<2>(a, &mut c, &mut inverse_pivot)
            && column::<3>(a, &mut c, &mut inverse_pivot)
            && column::<4>(a, &mut c, &mut inverse_pivot)
            && column::<5>(a, &mut c, &mut inverse_pivot);
        positive.then_some(Ldl6 { c, inverse_pivot })
    }

    /// `L_ik`, `k < i`.
    #[inline(always)]
    pub fn l(&self, i: usize, k: usize) -> f64 {
        self.c[i][k] * self.inverse_pivot[k]
    }

    /// The pivot `D_ii`.
    pub fn pivot(&self, i: usize) -> f64 {
        1.0 / self.inverse_pivot[i]
    }

    /// Solves `L D L^T x = b`.
    #[inline]
    pub fn solve(&self, b: &Vector6<f64>) -> Vector6<f64> {
        let mut y = [0.0; 6];
        for i in 0..6 {
            let mut s = b[i];
            for (k, yk) in y.iter().enumerate().take(i) {
                s -= self.l(i, k) * yk;
            }
            y[i] = s;
        }
        let mut x = Vector6::zeros();
        for i in (0..6).rev() {
            let mut s = y[i] * self.inverse_pivot[i];
            for k in i + 1..6 {
                s -= self.l(k, i) * x[k];
            }
            x[i] = s;
        }
        x
    }
}

/// Column `J` of [`Ldl6::factor`]: the pivot `D_JJ` (false when it is not positive) and the
/// column `c_iJ` below it. `J` is a constant so that every loop has a fixed trip count and the
/// whole factorisation unrolls into straight-line code with its entries in registers.
#[allow(clippy::needless_range_loop)] // indices as in the formulas
#[inline(always)]
fn column<const J: usize>(
    a: &[[f64; 6]; 6],
    c: &mut [[f64; 6]; 6],
    inverse_pivot: &mut [f64; 6],
) -> bool {
    // D_JJ = a_JJ - sum_k L_Jk^2 D_kk = a_JJ - sum_k c_Jk^2 / D_kk (the latest pivot last, so
    // the rest of the sum is ready when its reciprocal arrives).
    let mut d = a[J][J];
    for k in 0..J {
        d -= c[J][k] * c[J][k] * inverse_pivot[k];
    }
    if d.is_nan() || d <= 0.0 {
        return false;
    }
    inverse_pivot[J] = 1.0 / d;
    for i in J + 1..6 {
        // c_iJ = L_iJ D_JJ = a_iJ - sum_k L_ik L_Jk D_kk.
        let mut s = a[i][J];
        for k in 0..J {
            s -= c[i][k] * c[J][k] * inverse_pivot[k];
        }
        c[i][J] = s;
    }
    true
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use coop_se3::Matrix6;

    use super::*;

    fn lower(a: &Matrix6<f64>) -> [[f64; 6]; 6] {
        std::array::from_fn(|p| std::array::from_fn(|q| if q <= p { a[(p, q)] } else { 0.0 }))
    }

    /// `J^T J` of a fixed, well-conditioned `J`.
    fn gram() -> Matrix6<f64> {
        let j = Matrix6::from_fn(|i, k| {
            ((i * 7 + k * 3) % 11) as f64 / 11.0 + if i == k { 1.0 } else { 0.0 }
        });
        j.tr_mul(&j)
    }

    #[test]
    fn the_factors_reproduce_the_matrix_and_agree_with_cholesky() {
        let a = gram();
        let f = Ldl6::factor(&lower(&a)).unwrap();
        let l = Matrix6::from_fn(|i, k| match i.cmp(&k) {
            std::cmp::Ordering::Equal => 1.0,
            std::cmp::Ordering::Greater => f.l(i, k),
            std::cmp::Ordering::Less => 0.0,
        });
        let d = Matrix6::from_diagonal(&Vector6::from_fn(|i, _| f.pivot(i)));
        assert!((l * d * l.transpose() - a).norm() < 1e-12 * a.norm());
        // Cholesky's factor is L D^(1/2): nalgebra's agrees.
        let g = a.cholesky().unwrap().unpack();
        let d_half = d.map(f64::sqrt);
        assert!((l * d_half - g).norm() < 1e-12 * g.norm());
        let b = Vector6::new(1.0, -2.0, 0.5, 3.0, 0.0, 1.5);
        let x = f.solve(&b);
        assert!((a * x - b).norm() < 1e-10 * b.norm());
    }

    #[test]
    fn a_shift_past_the_smallest_eigenvalue_is_refused_and_one_below_it_is_not() {
        let a = gram();
        let smallest = a.symmetric_eigenvalues().min();
        let shifted = |s: f64| lower(&(a - Matrix6::identity() * s));
        assert!(Ldl6::factor(&shifted(smallest * 1.001)).is_none());
        assert!(Ldl6::factor(&shifted(smallest * 0.999)).is_some());
        let mut nan = lower(&a);
        nan[3][3] = f64::NAN;
        assert!(Ldl6::factor(&nan).is_none());
    }
}

//! The smallest singular value of a 6 x 6 matrix and its right singular vector, by one-sided
//! Jacobi on the transposed triangular factor of a pivoted QR: the exact SVDs of the planner's
//! conditioning check (each arm's start, the summary's minimum, and every step near a
//! singularity). Fixed size and three rotations at a time in flight make it cheaper than
//! nalgebra's general Golub-Kahan SVD of a `Matrix6`.
//!
//! Method (Drmač and Veselić, "New fast and accurate Jacobi SVD algorithm I", SIAM J. Matrix
//! Anal. Appl. 29 (2008), Sec. 2 and 3, without their refinements):
//!
//! 1. `J P = Q R`, Householder QR with column pivoting (Businger and Golub 1965): `R` keeps
//!    `J`'s singular values, and with pivoting the rows of `R` are graded, so that Jacobi on
//!    `X = R^T` needs fewer sweeps than on `J` itself.
//! 2. One-sided Jacobi (Hestenes 1958) on the columns of `X`: each rotation makes two columns
//!    orthogonal, and when all are, `X W = U Sigma` with `W` the product of the rotations, the
//!    column norms the singular values. The 15 pairs are taken in the round-robin order (five
//!    rounds of three disjoint pairs), so the three rotations of a round are independent and
//!    the processor works on them at once; that order converges like the cyclic one (Luk and
//!    Park, "On parallel Jacobi orderings", SIAM J. Sci. Stat. Comput. 10 (1989)).
//!    The rotation is Rutishauser's (as in LAPACK's `dgesvj`), and a pair is rotated while its
//!    columns' cosine exceeds `6 eps`; the iteration stops after a sweep that rotates nothing.
//! 3. `R^T = U Sigma W^T`, so `J = (Q W) Sigma (P U)^T`: the right singular vector of `J` for
//!    the column `k` of smallest norm is `P x_k / sigma_k`. Neither `Q` nor `W` is formed.
//!
//! Each Householder reflection and rotation is orthogonal to within rounding, so the computed
//! values are those of a matrix within a small multiple of `eps |J|` of `J` (backward stable,
//! as Golub-Kahan; one-sided Jacobi moreover keeps small singular values of a graded matrix to
//! high relative accuracy, Demmel and Veselić 1992).

use coop_se3::{Matrix6, Vector6};

/// The round-robin (circle method) order of the 15 pairs of six columns: five rounds of three
/// disjoint pairs.
const ROUNDS: [[(usize, usize); 3]; 5] = [
    [(0, 5), (1, 4), (2, 3)],
    [(0, 4), (3, 5), (1, 2)],
    [(0, 3), (2, 4), (1, 5)],
    [(0, 2), (1, 3), (4, 5)],
    [(0, 1), (2, 5), (3, 4)],
];

/// Columns whose cosine is at most this count as orthogonal (see the sweep).
const ORTHOGONAL: f64 = 6.0 * f64::EPSILON;

/// Far more sweeps than a finite 6 x 6 needs (Jacobi converges quadratically; each of the
/// tests' 200,000 seeded matrices converges within it); reaching it falls back to nalgebra's
/// SVD.
const MAX_SWEEPS: usize = 40;

/// `sigma_min(j)` and a unit right singular vector of it; `None` for a matrix with a
/// non-finite entry.
///
/// ```
/// use coop_kinematics::linalg::smallest_singular;
/// use nalgebra::{Matrix6, Vector6};
/// let j = Matrix6::from_diagonal(&Vector6::new(3.0, 2.0, 0.5, 4.0, 1.0, 6.0));
/// let (sigma, v) = smallest_singular(&j).unwrap();
/// assert!((sigma - 0.5).abs() < 1e-15);
/// assert!((v[2].abs() - 1.0).abs() < 1e-15);
/// ```
pub fn smallest_singular(j: &Matrix6<f64>) -> Option<(f64, Vector6<f64>)> {
    if !j.iter().all(|x| x.is_finite()) {
        return None;
    }
    let Some(Converged {
        sigma,
        x,
        permutation,
    }) = jacobi(j)
    else {
        return nalgebra_smallest(j);
    };
    let k = (1..6).fold(0, |k, i| if sigma[i] < sigma[k] { i } else { k });
    if sigma[k] == 0.0 {
        // Rank deficient to the last bit, so x_k is zero and gives no direction: nalgebra's
        // SVD (with its vectors) gives one of the null space.
        return nalgebra_smallest(j);
    }
    // P x_k, normalised (x_k / sigma_k is a unit vector to rounding; X is scaled, see jacobi).
    let mut v = Vector6::zeros();
    for (c, &original) in permutation.iter().enumerate() {
        v[original] = x[k][c];
    }
    Some((sigma[k], v / v.norm()))
}

/// nalgebra's Golub-Kahan SVD, for the two cases above (a zero singular value, and the sweep
/// cap, which the tests never reach).
fn nalgebra_smallest(j: &Matrix6<f64>) -> Option<(f64, Vector6<f64>)> {
    let svd = j.try_svd_unordered(false, true, f64::EPSILON, 1000)?;
    let k = svd.singular_values.imin();
    Some((svd.singular_values[k], svd.v_t?.row(k).transpose()))
}

/// All six singular values (unordered), for the tests.
#[cfg(test)]
pub(crate) fn singular_values(j: &Matrix6<f64>) -> Option<[f64; 6]> {
    if !j.iter().all(|x| x.is_finite()) {
        return None;
    }
    jacobi(j).map(|converged| converged.sigma)
}

/// What [`jacobi`] ends with.
struct Converged {
    /// The singular values: the column norms of the converged `X W`, unscaled.
    sigma: [f64; 6],
    /// The columns of `X W` for `2^e J` (`2^e` the scaling in [`jacobi`]).
    x: [[f64; 6]; 6],
    /// The pivot order: `J P` has column `c` = column `permutation[c]` of `J`.
    permutation: [usize; 6],
}

/// Steps 1 and 2 of the module docs; `None` at the sweep cap. `j` is finite.
#[allow(clippy::needless_range_loop)] // fixed bounds: the loops unroll
fn jacobi(j: &Matrix6<f64>) -> Option<Converged> {
    // Scaled by a power of two (exact) so that no square below over- or underflows.
    let largest = j.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if largest == 0.0 {
        return Some(Converged {
            sigma: [0.0; 6],
            x: [[0.0; 6]; 6],
            permutation: [0, 1, 2, 3, 4, 5],
        });
    }
    let exponent = (-largest.log2().ceil()).clamp(-1000.0, 1000.0) as i32;
    let scale = 2.0_f64.powi(exponent);
    let mut a: [[f64; 6]; 6] = std::array::from_fn(|k| std::array::from_fn(|i| j[(i, k)] * scale));
    let mut permutation = [0, 1, 2, 3, 4, 5];

    // Step 1: Householder QR with column pivoting, on the columns a[k] in place.
    for k in 0..6 {
        let tail = |column: &[f64; 6]| -> f64 { (k..6).map(|i| column[i] * column[i]).sum() };
        let mut pivot = k;
        let mut pivot_norm2 = tail(&a[k]);
        for c in k + 1..6 {
            let n2 = tail(&a[c]);
            if n2 > pivot_norm2 {
                pivot = c;
                pivot_norm2 = n2;
            }
        }
        a.swap(k, pivot);
        permutation.swap(k, pivot);
        if k == 5 || pivot_norm2 == 0.0 {
            continue;
        }
        // The reflection H = I - tau h h^T with H a[k] = alpha e_k, alpha of the sign opposite
        // to a[k][k] (no cancellation in h_k).
        let norm = pivot_norm2.sqrt();
        let alpha = if a[k][k] > 0.0 { -norm } else { norm };
        let mut h = [0.0; 6];
        h[k..].copy_from_slice(&a[k][k..]);
        h[k] -= alpha;
        let tau = 1.0 / (norm * (norm + a[k][k].abs()));
        a[k][k] = alpha;
        for i in k + 1..6 {
            a[k][i] = 0.0;
        }
        for c in k + 1..6 {
            let f = tau * (k..6).map(|i| h[i] * a[c][i]).sum::<f64>();
            for i in k..6 {
                a[c][i] -= f * h[i];
            }
        }
    }

    // Step 2: X = R^T (column i of X is row i of R, R[i][c] = a[c][i]).
    let mut x: [[f64; 6]; 6] = std::array::from_fn(|i| std::array::from_fn(|c| a[c][i]));
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        for round in &ROUNDS {
            for &(p, q) in round {
                let alpha = dot6(&x[p], &x[p]);
                let beta = dot6(&x[q], &x[q]);
                let gamma = dot6(&x[p], &x[q]);
                // Orthogonal to working accuracy (this also skips zero columns): the cosine
                // below 6 eps, the rounding of a 6-term dot product. A threshold of eps itself
                // cannot always be met, and the sweeps then never end (LAPACK's dgesvj uses
                // sqrt(m) eps for the same reason).
                if gamma.abs() <= ORTHOGONAL * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                // Rutishauser: the angle that zeroes the (p, q) entry of X^T X, the smaller root.
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                for i in 0..6 {
                    let (u, w) = (x[p][i], x[q][i]);
                    x[p][i] = c * u - s * w;
                    x[q][i] = s * u + c * w;
                }
            }
        }
        if !rotated {
            let sigma = std::array::from_fn(|k| dot6(&x[k], &x[k]).sqrt() / scale);
            return Some(Converged {
                sigma,
                x,
                permutation,
            });
        }
    }
    None
}

/// A dot product of 6-vectors in two interleaved halves.
#[inline(always)]
fn dot6(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    (a[0] * b[0] + a[2] * b[2] + a[4] * b[4]) + (a[1] * b[1] + a[3] * b[3] + a[5] * b[5])
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use proptest::prelude::*;

    use super::*;

    /// nalgebra's singular values, ascending.
    fn reference(j: &Matrix6<f64>) -> [f64; 6] {
        let mut s: [f64; 6] = j.singular_values().as_slice().try_into().unwrap();
        s.sort_by(f64::total_cmp);
        s
    }

    fn sorted(mut s: [f64; 6]) -> [f64; 6] {
        s.sort_by(f64::total_cmp);
        s
    }

    /// A matrix from 36 entries, its columns scaled by `10^-grade[k]` (graded, as a Jacobian
    /// whose wrist columns are short beside its arm columns, or a near-singular one).
    fn matrix(entries: &[f64; 36], grade: &[f64; 6]) -> Matrix6<f64> {
        Matrix6::from_fn(|i, k| entries[6 * k + i] * 10f64.powf(-grade[k]))
    }

    /// The values agree with nalgebra's to a few `eps |J|` (both are backward stable), and the
    /// vector is a unit vector that `J` shrinks to `sigma_min`.
    fn check(j: &Matrix6<f64>) {
        let (sigma, v) = smallest_singular(j).unwrap();
        let ours = sorted(singular_values(j).unwrap());
        let theirs = reference(j);
        let tolerance = 1e-14 * theirs[5];
        for (a, b) in ours.iter().zip(&theirs) {
            assert!((a - b).abs() <= tolerance, "{ours:?} against {theirs:?}");
        }
        assert_eq!(sigma, ours[0]);
        assert!((v.norm() - 1.0).abs() <= 1e-15, "{v}");
        assert!(
            ((j * v).norm() - sigma).abs() <= tolerance,
            "{}",
            (j * v).norm()
        );
    }

    fn config() -> ProptestConfig {
        ProptestConfig {
            cases: 512,
            failure_persistence: None,
            ..ProptestConfig::default()
        }
    }

    proptest! {
        #![proptest_config(config())]

        #[test]
        fn agrees_with_golub_kahan_on_random_and_graded_matrices(
            entries in prop::array::uniform32(-1.0f64..1.0)
                .prop_flat_map(|a| (Just(a), prop::array::uniform4(-1.0f64..1.0))),
            grade in prop::array::uniform6(0.0f64..6.0),
        ) {
            let (first, last) = entries;
            let mut all = [0.0; 36];
            all[..32].copy_from_slice(&first);
            all[32..].copy_from_slice(&last);
            check(&matrix(&all, &[0.0; 6]));
            check(&matrix(&all, &grade));
        }

        /// The singular values do not change when columns are permuted or negated, and scale
        /// exactly with a power of two (the scaling inside is one).
        #[test]
        fn invariant_under_column_permutations_signs_and_binary_scaling(
            entries in prop::array::uniform32(-1.0f64..1.0),
            shift in 0usize..6,
            negate in 0usize..6,
            exponent in -300i32..300,
        ) {
            let mut all = [0.5; 36];
            all[..32].copy_from_slice(&entries);
            let j = matrix(&all, &[0.0; 6]);
            let base = sorted(singular_values(&j).unwrap());
            let mut moved = Matrix6::from_fn(|i, k| j[(i, (k + shift) % 6)]);
            moved.column_mut(negate).neg_mut();
            let permuted = sorted(singular_values(&moved).unwrap());
            for (a, b) in base.iter().zip(&permuted) {
                prop_assert!((a - b).abs() <= 1e-14 * base[5]);
            }
            let factor = 2f64.powi(exponent);
            let scaled = sorted(singular_values(&(j * factor)).unwrap());
            for (a, b) in base.iter().zip(&scaled) {
                prop_assert_eq!(a * factor, *b);
            }
        }
    }

    /// Every one of 200,000 seeded random and graded matrices converges within the sweep cap
    /// (with a threshold of `eps` on the cosine, some of them would rotate for ever).
    #[test]
    fn converges_on_many_seeded_matrices() {
        let mut rng = coop_testkit::SplitMix64::new(0x5eed_5eed);
        let mut uniform = move || rng.next_f64();
        for n in 0..200_000 {
            let entries: [f64; 36] = std::array::from_fn(|_| 2.0 * uniform() - 1.0);
            let grade: [f64; 6] =
                std::array::from_fn(|_| if n % 2 == 0 { 0.0 } else { 6.0 * uniform() });
            let j = matrix(&entries, &grade);
            assert!(singular_values(&j).is_some(), "no convergence on {j}");
        }
    }

    /// `U diag(sigma) V^T` with `U`, `V` products of Householder reflections: the singular
    /// values are known, spread over eight decades, and the right singular vector of the smallest
    /// is `V e_5`.
    #[test]
    fn recovers_known_singular_values_and_vector() {
        let reflection = |h: [f64; 6]| -> Matrix6<f64> {
            let h = Vector6::from(h).normalize();
            Matrix6::identity() - 2.0 * h * h.transpose()
        };
        let u = reflection([1.0, -2.0, 0.5, 3.0, -1.0, 2.0])
            * reflection([0.3, 1.0, 1.0, -0.2, 0.7, -1.5]);
        let v = reflection([-1.0, 0.4, 2.0, 1.0, 0.1, -0.6])
            * reflection([2.0, 1.0, -1.0, 0.5, 0.5, 1.0]);
        let known = [3.0, 1.0, 0.5, 0.1, 1e-4, 1e-8];
        let j = u * Matrix6::from_diagonal(&Vector6::from(known)) * v.transpose();
        let values = sorted(singular_values(&j).unwrap());
        for (got, want) in values.iter().zip(known.iter().rev()) {
            // Absolute error a few eps |J|, so relative 1e-8 on the smallest.
            assert!((got - want).abs() <= 1e-15 * 3.0 * 8.0, "{values:?}");
        }
        let (sigma, direction) = smallest_singular(&j).unwrap();
        assert_eq!(sigma, values[0]);
        let expected = v.column(5);
        assert!(
            1.0 - direction.dot(&expected).abs() <= 1e-12,
            "{direction} against {expected}"
        );
    }

    #[test]
    fn rank_deficient_matrices_give_zero_and_a_null_vector() {
        let mut j = matrix(
            &std::array::from_fn(|k| ((k * 7 % 11) as f64 - 5.0) / 5.0),
            &[0.0; 6],
        );
        let column = j.column(1).into_owned();
        j.set_column(4, &(-column));
        let (sigma, v) = smallest_singular(&j).unwrap();
        assert!(sigma <= 1e-15 * reference(&j)[5], "{sigma}");
        assert!((j * v).norm() <= 1e-14, "{}", (j * v).norm());
        assert!((v.norm() - 1.0).abs() <= 1e-15);

        let (sigma, v) = smallest_singular(&Matrix6::zeros()).unwrap();
        assert_eq!(sigma, 0.0);
        assert!((v.norm() - 1.0).abs() <= 1e-15);
    }

    #[test]
    fn non_finite_entries_give_none() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut j = Matrix6::identity();
            j[(3, 2)] = bad;
            assert!(smallest_singular(&j).is_none());
        }
    }

    /// Two equal singular values (a cluster): still converges, and both are found.
    #[test]
    fn repeated_singular_values() {
        let j = Matrix6::from_diagonal(&Vector6::new(2.0, 1.0, 1.0, 0.5, 0.5, 0.5));
        let rotation = Matrix6::from_fn(|i, k| ((i + 2 * k) as f64).sin());
        let (q, _) = rotation.qr().unpack();
        check(&(q * j));
        check(&(q * j * q.transpose()));
    }
}

//! Each arm's smallest singular value along a plan, certified at every step for the price of a
//! few hundred flops instead of an SVD.
//!
//! A 6 x 6 SVD costs about ten times the differential step itself. Along a plan the Jacobian
//! changes a little per step, so the right singular vector `v` of `sigma_min` from the step
//! before is nearly right again, and two cheap facts bracket the new value:
//!
//! - upper bound: `sigma_min(J) <= |J v|` for any unit `v` (min-max characterisation);
//! - lower bound: `sigma_min(J) >= s` exactly when `J^T J - s^2 I` is positive definite, which an
//!   `L D L^T` factorisation (Cholesky without its square roots) decides (Sylvester's law of
//!   inertia: it meets a non-positive pivot iff an eigenvalue is `<= s^2`).
//!
//! A certificate takes `s = (1 - tolerance / 16) |J v|`; when the factorisation succeeds, `s` is
//! a proved lower bound, at most `tolerance / 16` (relative) below the exact value. The same
//! factor then gives one step of shifted inverse iteration, `v <- (J^T J - s^2 I)^-1 v`, whose
//! shift sits just below `sigma_min^2`, so `v` stays converged (the other directions shrink by
//! about `(tolerance / 8) sigma_min^2 / (sigma_2^2 - sigma_min^2)` per certificate). Between
//! certificates, Weyl's inequality carries the last one forward: `sigma_min(J) >=
//! s_ref - |J - J_ref|_F` (36 multiply-adds), reported while it stays within `tolerance` of the
//! upper bound `|J v|`. When the factorisation fails (`v` went stale) or the bound comes within
//! twice the singularity threshold, the exact SVD is taken instead and renews `v` and the
//! reference: every singularity decision uses an exact value. So every reported value is a
//! proved lower bound at most `tolerance` below the exact one.
//!
//! Rounding: an `L D L^T` factorisation that succeeds in floating point is exact for a matrix
//! within a small multiple of `eps |J|^2` of `J^T J - s^2 I`, as Cholesky's is: it is Gaussian
//! elimination with `U = D L^T`, whose backward error is of the order of `n eps |L| |D| |L^T|`
//! (Higham, "Accuracy and Stability of Numerical Algorithms", 2nd ed., Theorem 9.3; the products
//! here are taken in another order, which changes the constant, not the form), and with positive
//! pivots Cauchy-Schwarz bounds each entry of `|L| |D| |L^T|` by the diagonal of `L D L^T`, at
//! most about `|J|^2`; that is far below the margin
//! `(1 - (1 - tolerance)^2) sigma_min^2` wherever the bound is used (`sigma_min >= 2 min_sigma`).
//!
//! A step costs a 6 x 6 difference norm and a matrix-vector product (about 110 flops); a
//! certificate adds `J^T J`, a 6 x 6 `L D L^T` and two triangular solves (about 300 flops).
//! On the paper example (3 arms,
//! default tolerance 0.02) certificates fall on 23 % of the arm-steps at N = 400, 10 % at
//! N = 1000 and 0.11 % at N = 10^5 (278, 305, 325 in all: roughly one per arm per 1 % of the
//! path), and the SVD runs only at the start (`RunSummary::conditioning`; the test
//! `the_conditioning_check_certifies_rarely...` in `tests/paper_example.rs` prints them), so the
//! time per step does not depend on N, as an SVD every few steps would make it.

use coop_se3::{Matrix6, Vector6};

use coop_kinematics::linalg::{Ldl6, smallest_singular};

/// Tracks one arm's smallest singular value of its body Jacobian.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SigmaMonitor {
    /// Unit estimate of the right singular vector of `sigma_min`.
    v: Vector6<f64>,
    /// The Jacobian of the last certificate (or exact SVD) and the lower bound proved there.
    j_ref: Matrix6<f64>,
    lower_ref: f64,
    /// What the reported values cost so far.
    counts: ConditioningCounts,
}

/// How a run's per-step `sigma_min` values were obtained, summed over the arms: the
/// certificates proved and the exact SVDs taken (the starting one included). The other steps
/// carried a bound forward by Weyl's inequality.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ConditioningCounts {
    /// `L D L^T` certificates.
    pub certificates: usize,
    /// Exact SVDs.
    pub svds: usize,
}

impl std::ops::AddAssign for ConditioningCounts {
    fn add_assign(&mut self, other: Self) {
        self.certificates += other.certificates;
        self.svds += other.svds;
    }
}

impl SigmaMonitor {
    /// Starts from the exact SVD of `j`; returns the monitor and the exact `sigma_min`.
    pub(crate) fn new(j: &Matrix6<f64>) -> (Self, f64) {
        let (sigma, v) = exact_with_vector(j);
        (
            Self {
                v,
                j_ref: *j,
                lower_ref: sigma,
                counts: ConditioningCounts {
                    certificates: 0,
                    svds: 1,
                },
            },
            sigma,
        )
    }

    /// A certified lower bound of `sigma_min(j)`, at most `tolerance` (relative) below it; the
    /// exact value when the bound comes below `2 threshold` or `tolerance` is 0 (see the module
    /// docs). `tolerance` is in `[0, 1)`.
    pub(crate) fn update(&mut self, j: &Matrix6<f64>, tolerance: f64, threshold: f64) -> f64 {
        if tolerance > 0.0 {
            let upper = norm_of_product(j, &self.v);
            // Weyl: sigma_min moves by at most |J - J_ref|_2 <= |J - J_ref|_F, so the bound
            // proved at J_ref still holds, loosened by that distance; it is kept while it is
            // within the tolerance of the upper bound (a NaN fails the comparisons).
            let weyl = self.lower_ref - frobenius_distance(j, &self.j_ref);
            if weyl >= (1.0 - tolerance) * upper && weyl >= 2.0 * threshold {
                return weyl;
            }
            // A new certificate, a sixteenth of the tolerance below the upper bound, so that
            // Weyl's bound from it lasts for the next steps; failing that (v has drifted from
            // the smallest direction, as when two singular values come close), the whole
            // tolerance below it, which is still a valid report and far cheaper than an SVD.
            for fraction in [0.0625, 1.0] {
                let lower = upper * (1.0 - fraction * tolerance);
                if lower >= 2.0 * threshold
                    && let Some(factors) = Ldl6::factor(&gram_lower(j, lower * lower))
                {
                    let w = factors.solve(&self.v);
                    let norm = w.norm();
                    if norm.is_finite() && norm > 0.0 {
                        self.v = w / norm;
                    }
                    self.j_ref = *j;
                    self.lower_ref = lower;
                    self.counts.certificates += 1;
                    return lower;
                }
            }
        }
        let (sigma, v) = exact_with_vector(j);
        self.v = v;
        self.j_ref = *j;
        self.lower_ref = sigma;
        self.counts.svds += 1;
        sigma
    }

    /// The certificates and SVDs so far.
    pub(crate) fn counts(&self) -> ConditioningCounts {
        self.counts
    }
}

/// The exact smallest singular value (no allocation); NaN for a matrix with a non-finite entry.
#[inline(never)]
pub(crate) fn exact(j: &Matrix6<f64>) -> f64 {
    smallest_singular(j).map_or(f64::NAN, |(sigma, _)| sigma)
}

/// The exact smallest singular value and its unit right singular vector
/// ([`smallest_singular`]: a pivoted QR and one-sided Jacobi). Out of line, so that the code
/// of [`SigmaMonitor::update`], which runs every step, keeps only the cheap paths inline: this
/// one runs at the start and near singularities.
#[inline(never)]
fn exact_with_vector(j: &Matrix6<f64>) -> (f64, Vector6<f64>) {
    smallest_singular(j).unwrap_or((f64::NAN, Vector6::x()))
}

/// The 36 entries of `m`, column by column (nalgebra's storage order).
#[inline(always)]
fn entries(m: &Matrix6<f64>) -> &[f64; 36] {
    m.as_slice()
        .try_into()
        .expect("a 6 x 6 matrix has 36 entries")
}

/// `|J v|`, column by column in two halves (columns 0-2 and 3-5 summed apart, so each lane's
/// chain of dependent additions is three long, not six).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // fixed indices: the loops unroll
fn norm_of_product(j: &Matrix6<f64>, v: &Vector6<f64>) -> f64 {
    let e = entries(j);
    let half = |first: usize| -> [f64; 6] {
        let mut p = [0.0; 6];
        for i in 0..6 {
            p[i] = e[6 * first + i] * v[first]
                + e[6 * (first + 1) + i] * v[first + 1]
                + e[6 * (first + 2) + i] * v[first + 2];
        }
        p
    };
    let (a, b) = (half(0), half(3));
    let product: [f64; 6] = std::array::from_fn(|i| a[i] + b[i]);
    dot6(&product, &product).sqrt()
}

/// `|a - b|_F` in four interleaved partial sums: one running sum of 36 squares is a chain of
/// 36 dependent additions, four take a quarter of its latency (and fill two SIMD registers;
/// more sums ran out of registers).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // fixed indices: the loops unroll
fn frobenius_distance(a: &Matrix6<f64>, b: &Matrix6<f64>) -> f64 {
    let (a, b) = (entries(a), entries(b));
    let mut sums = [0.0; 4];
    for k in 0..9 {
        for l in 0..4 {
            let d = a[4 * k + l] - b[4 * k + l];
            sums[l] += d * d;
        }
    }
    ((sums[0] + sums[1]) + (sums[2] + sums[3])).sqrt()
}

/// The lower triangle of `J^T J - shift I`, row by row (`[p][q]` for `q <= p`): the dot products
/// of `J`'s columns, which nalgebra keeps contiguous. Inlined with [`Ldl6::factor`], so that the matrix
/// is not built in memory.
#[inline(always)]
fn gram_lower(j: &Matrix6<f64>, shift: f64) -> [[f64; 6]; 6] {
    let column = |k: usize| -> [f64; 6] { std::array::from_fn(|i| j[(i, k)]) };
    let columns: [[f64; 6]; 6] = std::array::from_fn(column);
    let mut a = [[0.0; 6]; 6];
    for (p, row) in a.iter_mut().enumerate() {
        for (q, entry) in row.iter_mut().enumerate().take(p + 1) {
            *entry = dot6(&columns[p], &columns[q]);
        }
        row[p] -= shift;
    }
    a
}

/// A dot product of 6-vectors summed in two interleaved halves (even and odd entries), the
/// shape two-lane SIMD computes.
#[inline(always)]
fn dot6(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    let even = a[0] * b[0] + a[2] * b[2] + a[4] * b[4];
    let odd = a[1] * b[1] + a[3] * b[3] + a[5] * b[5];
    even + odd
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    /// A smooth path of matrices whose smallest singular values cross and then go to 0.
    fn path(step: usize) -> Matrix6<f64> {
        let t = step as f64 * 0.01;
        let mut j = Matrix6::from_fn(|i, k| {
            ((i * 7 + k * 3) % 11) as f64 / 11.0 + if i == k { 1.0 } else { 0.0 }
        });
        let shrink = (1.0 - t / 2.0).max(1e-6);
        for k in 0..6 {
            j[(5, k)] *= shrink;
        }
        j[(0, 1)] += t.sin() * 0.1;
        j
    }

    #[test]
    fn reports_a_certified_lower_bound_within_the_tolerance_and_exact_near_the_threshold() {
        for tolerance in [0.02, 0.2] {
            let threshold = 1e-3;
            let (mut monitor, _) = SigmaMonitor::new(&path(0));
            let (mut exact_steps, mut bounded_steps) = (0, 0);
            for step in 1..250 {
                let j = path(step);
                let reported = monitor.update(&j, tolerance, threshold);
                let truth = exact(&j);
                assert!(
                    reported <= truth * (1.0 + 1e-12),
                    "step {step}: {reported} > {truth}"
                );
                assert!(
                    reported >= truth * (1.0 - tolerance) * (1.0 - 1e-12),
                    "step {step}: {reported} too far below {truth}"
                );
                if truth < 2.0 * threshold {
                    exact_steps += 1;
                    assert!(
                        (reported - truth).abs() <= 1e-12 * truth.max(1e-300),
                        "step {step}: {reported} vs {truth}"
                    );
                } else if reported < truth * (1.0 - 1e-9) {
                    bounded_steps += 1;
                }
            }
            assert!(exact_steps > 10, "{exact_steps}");
            assert!(bounded_steps > 100, "the bound is used: {bounded_steps}");
        }
    }

    #[test]
    fn zero_tolerance_is_the_exact_svd_every_step() {
        let (mut monitor, first) = SigmaMonitor::new(&path(0));
        assert_eq!(first, exact(&path(0)));
        for step in 1..50 {
            let j = path(step);
            assert_eq!(monitor.update(&j, 0.0, 0.0), exact(&j));
        }
    }

    #[test]
    fn a_stale_vector_falls_back_to_the_exact_value() {
        // Start on one matrix, then jump to one whose smallest direction is elsewhere: the
        // upper bound |J v| is then far above sigma_min, the shifted factorisation fails and the
        // exact SVD is used.
        let a = Matrix6::from_diagonal(&Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 0.1));
        let b = Matrix6::from_diagonal(&Vector6::new(0.2, 2.0, 3.0, 4.0, 5.0, 6.0));
        let (mut monitor, sigma) = SigmaMonitor::new(&a);
        assert_eq!(sigma, exact(&a));
        assert!((sigma - 0.1).abs() <= 1e-16, "{sigma}");
        let exact_b = exact(&b);
        assert!((exact_b - 0.2).abs() <= 1e-16, "{exact_b}");
        assert_eq!(monitor.update(&b, 0.02, 1e-4), exact_b);
        // From there the cheap bounds work on b's neighbours: v was renewed. On b itself
        // Weyl's bound (distance 0) is the exact value again; 5 % away it is too loose, and a
        // certificate a sixteenth of the tolerance below |J v| = 0.21 is proved instead.
        assert_eq!(monitor.update(&b, 0.02, 1e-4), exact_b);
        let mut b2 = b;
        b2[(0, 0)] = 0.21;
        let reported = monitor.update(&b2, 0.02, 1e-4);
        assert!(
            (reported - 0.21 * (1.0 - 0.02 / 16.0)).abs() < 1e-12,
            "{reported}"
        );
        // and Weyl's bound from that certificate serves a step 1e-4 further.
        b2[(0, 0)] = 0.2101;
        let reported = monitor.update(&b2, 0.02, 1e-4);
        assert!(
            (reported - (0.21 * (1.0 - 0.02 / 16.0) - 1e-4)).abs() < 1e-12,
            "{reported}"
        );
    }

    #[test]
    fn nan_takes_the_exact_branch_and_reports_nan() {
        let (mut monitor, _) = SigmaMonitor::new(&path(0));
        let mut j = path(1);
        j[(2, 3)] = f64::NAN;
        assert!(monitor.update(&j, 0.02, 1e-4).is_nan());
    }

    #[test]
    fn the_shifted_gram_matrix_is_positive_definite_exactly_below_sigma_min_squared() {
        let j = path(3);
        let a = j.tr_mul(&j);
        let lower = gram_lower(&j, 0.0);
        for p in 0..6 {
            for q in 0..=p {
                assert!((lower[p][q] - a[(p, q)]).abs() < 1e-14, "({p}, {q})");
            }
        }
        let sigma = exact(&j);
        assert!(Ldl6::factor(&gram_lower(&j, (sigma * 1.001).powi(2))).is_none());
        assert!(Ldl6::factor(&gram_lower(&j, (sigma * 0.999).powi(2))).is_some());
    }
}

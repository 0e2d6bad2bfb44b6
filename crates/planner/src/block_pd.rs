//! A division-free positive-definiteness test of a symmetric 6 x 6 matrix in 3 x 3 blocks, with
//! its own rounding bound, and the shifted inverse-iteration vector from the same quantities:
//! the conditioning certificate of [`crate::conditioning`] without the six dependent divisions
//! of an `L D L^T`.
//!
//! With `A = [B C^T; C D]` (3 x 3 blocks), `A` is positive definite iff `B` is and so is the
//! Schur complement `S = D - C B^-1 C^T` (Horn and Johnson, "Matrix Analysis", 2nd ed.,
//! Theorem 7.7.7). Written with the adjugate, `B^-1 = adj(B) / det(B)`, the test needs no
//! division: `S' = det(B) D - C adj(B) C^T = det(B) S`, and by Sylvester's criterion (ibid.,
//! Theorem 7.2.5) `A` is positive definite iff the leading principal minors of `B` and of `S'`
//! are positive (`det(B) > 0` makes `S'` and `S` alike). The longest chain of dependent
//! operations is 14 products and sums, against six divisions with a product and a difference
//! between each in the `L D L^T` (Sec. "Performance" of docs/performance.md has the timings).
//!
//! Rounding. Each minor is a polynomial in the entries of `A`, evaluated by a circuit of
//! products, sums and differences. In the standard model `fl(x op y) = (x op y)(1 + d)`,
//! `|d| <= u = 2^-53`, the computed value is the sum of the circuit's monomials (with
//! multiplicity), each multiplied by at most `K` factors `(1 + d)`, where `K` counts the
//! operations a monomial passes through (a sum adds one to the larger count of its operands, a
//! product one to the sum of theirs). So `|computed - exact| <= gamma_K M`, `gamma_K = K u / (1
//! - K u)`, where `M` is the same circuit evaluated on `|entries|` with every difference made a
//! sum (Higham, "Accuracy and Stability of Numerical Algorithms", 2nd ed., Sec. 3.1 and Lemma
//! 3.1; his bound for an inner product is this argument's simplest case). `M` is computed
//! alongside (an independent chain of the same length, so it costs instructions, not latency),
//! and its computed value is at least `(1 - u)^K M`. The deepest minor, `det(S')`, has `K = 32`
//! (`S'`: 9; its 2 x 2 minors: 20; the determinant: 32), so `gamma_K M <= 2^-47 M_computed`,
//! and a minor counts as positive when it exceeds `2^-46 M_computed` (exact product by a power of
//! two) plus a floor for underflow: a product below the smallest normal number errs by at most
//! `2^-1075` absolutely. With every entry at most `2^24` in magnitude (checked: the shift and
//! the diagonal at most `2^22`; the off-diagonal entries are inner products of columns, at most
//! the geometric mean of two diagonal entries of `J^T J` by Cauchy-Schwarz) each such error
//! reaches a minor multiplied by at most `2^17 (2^24)^11` (at most 82,944 monomials of degree at
//! most 12), over fewer than `2^8` products: `2^-786` in all, under the floor `2^-700`. The
//! same bound shows that nothing overflows. A minor shown positive is then positive in exact
//! arithmetic, so the test never claims a matrix positive definite that is not; a matrix it
//! cannot decide (a minor within its rounding bound of 0, an entry out of range) is left to the
//! `L D L^T`.

use coop_se3::Vector6;

/// `2^e` for an exponent of a normal `f64`.
const fn pow2(e: i64) -> f64 {
    f64::from_bits(((1023 + e) as u64) << 52)
}

/// `2^-46`: a computed minor is positive in exact arithmetic when it exceeds this multiple of
/// its magnitude circuit (`gamma_32 / (1 - u)^32 < 2^-47`; see the module docs).
const THETA: f64 = pow2(-46);

/// `2^-700`: the absolute error that underflow can add to a minor is at most `2^-786` (module
/// docs).
const FLOOR: f64 = pow2(-700);

/// `2^22`: the largest shift and diagonal entry the rounding bound covers.
const RANGE: f64 = pow2(22);

/// What the test found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Verdict {
    /// Positive definite in exact arithmetic; with a positive multiple of `A^-1 b`.
    Proved(Vector6<f64>),
    /// A leading principal minor is negative in exact arithmetic: not positive definite.
    Refuted,
    /// Within the rounding bound, or out of range: undecided.
    Unknown,
}

/// A value of the circuit and of its magnitude twin (the same operations on absolute values,
/// differences made sums): the pair that bounds the value's rounding error.
#[derive(Clone, Copy, Debug)]
struct Tracked {
    value: f64,
    magnitude: f64,
}

impl Tracked {
    #[inline(always)]
    fn input(x: f64) -> Self {
        Self {
            value: x,
            magnitude: x.abs(),
        }
    }

    /// Positive in exact arithmetic.
    #[inline(always)]
    fn positive(self) -> bool {
        self.value > THETA * self.magnitude + FLOOR
    }

    /// Negative in exact arithmetic.
    #[inline(always)]
    fn negative(self) -> bool {
        self.value < -(THETA * self.magnitude + FLOOR)
    }
}

impl std::ops::Add for Tracked {
    type Output = Self;
    #[inline(always)]
    fn add(self, other: Self) -> Self {
        Self {
            value: self.value + other.value,
            magnitude: self.magnitude + other.magnitude,
        }
    }
}

impl std::ops::Sub for Tracked {
    type Output = Self;
    #[inline(always)]
    fn sub(self, other: Self) -> Self {
        Self {
            value: self.value - other.value,
            magnitude: self.magnitude + other.magnitude,
        }
    }
}

impl std::ops::Mul for Tracked {
    type Output = Self;
    #[inline(always)]
    fn mul(self, other: Self) -> Self {
        Self {
            value: self.value * other.value,
            magnitude: self.magnitude * other.magnitude,
        }
    }
}

/// The adjugate of the symmetric 3 x 3 `s` (full storage) and its determinant. Each entry is a
/// difference of two products (`K` = 2 operations past its inputs' counts), the determinant
/// three products of an entry and a cofactor summed left to right.
#[inline(always)]
fn adjugate3(s: &[[Tracked; 3]; 3]) -> ([[Tracked; 3]; 3], Tracked) {
    let e00 = s[1][1] * s[2][2] - s[2][1] * s[2][1];
    let e11 = s[0][0] * s[2][2] - s[2][0] * s[2][0];
    let e22 = s[0][0] * s[1][1] - s[1][0] * s[1][0];
    let e10 = s[2][0] * s[2][1] - s[1][0] * s[2][2];
    let e20 = s[1][0] * s[2][1] - s[1][1] * s[2][0];
    let e21 = s[1][0] * s[2][0] - s[0][0] * s[2][1];
    let det = s[0][0] * e00 + s[1][0] * e10 + s[2][0] * e20;
    ([[e00, e10, e20], [e10, e11, e21], [e20, e21, e22]], det)
}

/// `m x` for a 3 x 3 `m` of plain values.
#[inline(always)]
fn apply3(m: &[[Tracked; 3]; 3], x: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| m[i][0].value * x[0] + m[i][1].value * x[1] + m[i][2].value * x[2])
}

/// Decides whether the symmetric `a` (read from its lower triangle, `[p][q]` for `q <= p`) is
/// positive definite, and when it is, returns `w`, a positive multiple of `a^-1 b` (the
/// inverse-iteration step of the caller; not normalised). `shift` is what was subtracted from
/// the diagonal of `J^T J` to give `a`; it enters only the range check of the rounding bound.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // indices as in the formulas
pub(crate) fn block_pd_solve(a: &[[f64; 6]; 6], shift: f64, b: &Vector6<f64>) -> Verdict {
    let in_range = shift <= RANGE && (0..6).all(|i| a[i][i] <= RANGE);
    if !in_range {
        return Verdict::Unknown;
    }
    let lower = |p: usize, q: usize| Tracked::input(if q <= p { a[p][q] } else { a[q][p] });
    let block: [[Tracked; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|k| lower(i, k)));
    let c: [[Tracked; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|k| lower(3 + i, k)));
    let d: [[Tracked; 3]; 3] =
        std::array::from_fn(|i| std::array::from_fn(|k| lower(3 + i, 3 + k)));
    let (adj_b, det_b) = adjugate3(&block);
    // P = C adj(B); S' = det(B) D - P C^T (symmetric: the lower triangle is computed and
    // mirrored, so that both triangles hold the same rounded values).
    let p: [[Tracked; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|k| {
            c[i][0] * adj_b[0][k] + c[i][1] * adj_b[1][k] + c[i][2] * adj_b[2][k]
        })
    });
    let mut s = [[Tracked::input(0.0); 3]; 3];
    for i in 0..3 {
        for j in 0..=i {
            s[i][j] = det_b * d[i][j] - (p[i][0] * c[j][0] + p[i][1] * c[j][1] + p[i][2] * c[j][2]);
            s[j][i] = s[i][j];
        }
    }
    let (adj_s, det_s) = adjugate3(&s);
    // Sylvester: the leading principal minors of B, then those of S' (the 2 x 2 one is the
    // cofactor adj_22).
    let minors = [block[0][0], adj_b[2][2], det_b, s[0][0], adj_s[2][2], det_s];
    if minors.iter().all(|m| m.positive()) {
        // A x = b in blocks: x2 = S^-1 (b2 - C B^-1 b1), x1 = B^-1 (b1 - C^T x2). Times
        // det(S') det(B) > 0: y = det(B) b2 - P b1, x2' = adj(S') y, x1' = adj(B) (det(S') b1 -
        // C^T x2'), and w = (x1', det(B) x2') = det(S') det(B) x.
        let (b1, b2) = ([b[0], b[1], b[2]], [b[3], b[4], b[5]]);
        let pb1 = apply3(&p, b1);
        let y: [f64; 3] = std::array::from_fn(|i| det_b.value * b2[i] - pb1[i]);
        let x2 = apply3(&adj_s, y);
        let ct_x2: [f64; 3] = std::array::from_fn(|k| {
            c[0][k].value * x2[0] + c[1][k].value * x2[1] + c[2][k].value * x2[2]
        });
        let r: [f64; 3] = std::array::from_fn(|k| det_s.value * b1[k] - ct_x2[k]);
        let x1 = apply3(&adj_b, r);
        return Verdict::Proved(Vector6::new(
            x1[0],
            x1[1],
            x1[2],
            det_b.value * x2[0],
            det_b.value * x2[1],
            det_b.value * x2[2],
        ));
    }
    // A leading minor of A is that of B, or det(B) times that of S = S' / det(B) (with
    // det(B) > 0 shown): negative in exact arithmetic refutes.
    let refuted = minors[..3].iter().any(|m| m.negative())
        || (det_b.positive() && minors[3..].iter().any(|m| m.negative()));
    if refuted {
        Verdict::Refuted
    } else {
        Verdict::Unknown
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use coop_se3::{Matrix6, Vector6};
    use proptest::prelude::*;

    use super::*;

    fn lower_of(g: &Matrix6<f64>, shift: f64) -> [[f64; 6]; 6] {
        std::array::from_fn(|p| {
            std::array::from_fn(|q| {
                if q <= p {
                    g[(p, q)] - if p == q { shift } else { 0.0 }
                } else {
                    0.0
                }
            })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// Shifted Gram matrices around sigma_min^2: a proof only below it, a refusal above,
        /// and the solve's direction that of `a^-1 b` (nalgebra's Cholesky).
        #[test]
        fn decides_like_the_eigenvalues_and_solves_in_the_same_direction(
            entries in proptest::collection::vec(-1.0f64..1.0, 36),
            offset in -0.5f64..0.5,
        ) {
            let j = Matrix6::from_iterator(entries) + Matrix6::identity();
            let g = j.tr_mul(&j);
            let sigma = j.singular_values().min();
            let shift = sigma * sigma * (1.0 + offset * 0.1);
            let a = lower_of(&g, shift);
            let b = Vector6::new(0.3, -0.2, 0.5, 0.1, 0.7, -0.4);
            let margin = sigma * sigma * offset * 0.1;
            match block_pd_solve(&a, shift, &b) {
                Verdict::Proved(w) => {
                    prop_assert!(margin < 1e-12 * g.norm(), "proved with margin {margin}");
                    let shifted = g - Matrix6::identity() * shift;
                    let x = shifted.cholesky().unwrap().solve(&b);
                    let cos = w.dot(&x) / (w.norm() * x.norm());
                    prop_assert!(cos > 1.0 - 1e-9, "cos {cos}");
                }
                Verdict::Refuted => prop_assert!(margin > -1e-12 * g.norm(), "refuted with margin {margin}"),
                Verdict::Unknown => prop_assert!(margin.abs() < 1e-6 * g.norm(), "undecided with margin {margin}"),
            }
        }
    }

    #[test]
    fn an_exactly_singular_matrix_is_not_proved() {
        // Integer entries: every operation is exact, and the minors of a rank-5 Gram matrix are
        // exactly 0, which the test must not count as positive.
        let mut j = Matrix6::from_fn(|i, k| {
            ((i * 5 + k * 3) % 7) as f64 - 3.0 + if i == k { 4.0 } else { 0.0 }
        });
        for k in 0..6 {
            j[(5, k)] = j[(0, k)] + j[(1, k)];
        }
        let g = j.tr_mul(&j);
        let verdict = block_pd_solve(&lower_of(&g, 0.0), 0.0, &Vector6::x());
        assert!(!matches!(verdict, Verdict::Proved(_)), "{verdict:?}");
    }

    #[test]
    fn out_of_range_and_nan_are_undecided() {
        let g = Matrix6::identity() * 1e7;
        assert_eq!(
            block_pd_solve(&lower_of(&g, 0.0), 0.0, &Vector6::x()),
            Verdict::Unknown
        );
        let mut a = lower_of(&Matrix6::identity(), 0.0);
        a[4][2] = f64::NAN;
        assert!(!matches!(
            block_pd_solve(&a, 0.0, &Vector6::x()),
            Verdict::Proved(_)
        ));
    }
}

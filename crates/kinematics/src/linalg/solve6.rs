//! The 6 x 6 solve of the differential step (eq. 20): Gaussian elimination with partial
//! pivoting, on the stack.

use coop_se3::{Matrix6, Vector6};

use super::Singular;

/// Solves `a x = b` for a 6 x 6 `a` by Gaussian elimination with partial pivoting, on the stack.
///
/// Specialised for the planner's step (eq. 20): fixed size, no allocation, fully unrolled by the
/// compiler. A pivot below `64 eps max|a|` is reported as [`Singular::Pivot`] instead of
/// producing infinities, and a matrix with a NaN or infinite entry as [`Singular::NonFinite`]. It detects exact singularity only;
/// near-singular arms are judged by their smallest singular value ([`crate::Conditioning`]).
///
/// ```
/// use approx::assert_relative_eq;
/// use coop_kinematics::solve6;
/// use nalgebra::{Matrix6, Vector6};
/// let a = Matrix6::from_fn(|i, j| if i == j { 2.0 } else { 1.0 / (1.0 + (i + j) as f64) });
/// let x = Vector6::new(1.0, -2.0, 3.0, -4.0, 5.0, -6.0);
/// assert_relative_eq!(solve6(&a, &(a * x)).unwrap(), x, epsilon = 1e-13);
/// ```
#[inline]
pub fn solve6(a: &Matrix6<f64>, b: &Vector6<f64>) -> Result<Vector6<f64>, Singular> {
    let mut columns = [[0.0f64; 6]; 7];
    for (column, a) in columns.iter_mut().zip(a.column_iter()) {
        column.copy_from_slice(a.as_slice());
    }
    columns[6].copy_from_slice(b.as_slice());
    solve_columns(&mut columns).map(Vector6::from)
}

/// [`solve6`] on the columns of `[a | b]` (overwritten).
///
/// Gaussian elimination with partial pivoting, column by column, with implicit row exchanges:
/// rows stay where they are, a row used as a pivot row drops out of the elimination (its
/// multiplier is zero), and each pivot row, divided by its pivot, is kept in pivot order for the
/// back substitution.
///
/// Columns as 6-vectors make every elimination a whole-column two-lane SIMD operation (no
/// masks, no row swap), and the constant loop bounds let the compiler unroll it all into
/// straight code: on a 6x6 system the time goes to the chain from one column's pivot to the next
/// (compare, divide, multiply, subtract), which the three-round pivot tournament and a back
/// substitution without division keep short.
#[inline(always)]
pub(crate) fn solve_columns(columns: &mut [[f64; 6]; 7]) -> Result<[f64; 6], Singular> {
    // Largest |a_ij| for the singularity threshold (a NaN entry may or may not be skipped here:
    // it ends in `Singular` either way, see `eliminate`). Row-wise maxima first (SIMD).
    let mut row_max = columns[0];
    for max in &mut row_max {
        *max = max.abs();
    }
    for column in &columns[1..6] {
        for (max, &x) in row_max.iter_mut().zip(column) {
            let x = x.abs();
            *max = if x > *max { x } else { *max };
        }
    }
    let scale = larger_of(
        larger_of(row_max[0], row_max[1]),
        larger_of(
            larger_of(row_max[2], row_max[3]),
            larger_of(row_max[4], row_max[5]),
        ),
    );
    let tiny = 64.0 * f64::EPSILON * scale;
    let mut active = [1.0f64; 6];
    let u0 = eliminate::<0>(columns, &mut active, tiny, scale)?;
    let u1 = eliminate::<1>(columns, &mut active, tiny, scale)?;
    let u2 = eliminate::<2>(columns, &mut active, tiny, scale)?;
    let u3 = eliminate::<3>(columns, &mut active, tiny, scale)?;
    let u4 = eliminate::<4>(columns, &mut active, tiny, scale)?;
    let u5 = eliminate::<5>(columns, &mut active, tiny, scale)?;
    // Back substitution with the unit upper triangle: `x_k = c_k - sum_{j > k} u_kj x_j`, the
    // term of `x_{k+1}` (the one just found) subtracted last, so one multiply and subtract per
    // unknown are on the dependency chain.
    let unit_rows = [u0, u1, u2, u3, u4, u5];
    let mut x = [0.0f64; 6];
    for k in (0..6).rev() {
        let row = &unit_rows[k];
        let mut sum = row[6];
        for j in (k + 1..6).rev() {
            sum -= row[j] * x[j];
        }
        x[k] = sum;
    }
    Ok(x)
}

/// `max(a, b)`; `a` when either is NaN.
#[inline(always)]
fn larger_of(a: f64, b: f64) -> f64 {
    if b > a { b } else { a }
}

/// The larger of two pivot candidates `(|value|, value, row)`; the first one when neither is.
#[inline(always)]
fn larger(first: (f64, f64, usize), second: (f64, f64, usize)) -> (f64, f64, usize) {
    if second.0 > first.0 { second } else { first }
}

/// One column of [`solve_columns`]: chooses the pivot of column `K` among the rows still active
/// (`active[r] = 1`), eliminates column `K` from them and returns the pivot row divided by the
/// pivot (entries right of `K`; the others are 0).
#[inline(always)]
fn eliminate<const K: usize>(
    columns: &mut [[f64; 6]; 7],
    active: &mut [f64; 6],
    tiny: f64,
    scale: f64,
) -> Result<[f64; 7], Singular> {
    let column = columns[K];
    // Pivot: the largest |entry| among active rows, the first of equal ones. An inactive row
    // competes with -1 (`|x| 0 + (0 - 1)`) and never wins. A NaN may win (it compares false
    // both ways) and then fails the test below; if it loses, its row turns all NaN and so does,
    // through it, every column it meets: each NaN reaches a pivot test at the latest when its
    // row or column is the last one left.
    let candidate = |r: usize| {
        (
            column[r].abs() * active[r] + (active[r] - 1.0),
            column[r],
            r,
        )
    };
    let (best, pivot, pivot_row) = larger(
        larger(
            larger(candidate(0), candidate(1)),
            larger(candidate(2), candidate(3)),
        ),
        larger(candidate(4), candidate(5)),
    );
    // Not `best <= tiny`: a NaN must fail too (and no row left, best = -1, does).
    let usable = best > tiny;
    if !usable {
        return Err(pivot_error(K, best, scale));
    }
    // The pivot row leaves the active set; the multipliers' numerators are zero for it and for
    // the rows used already.
    let mut factor = [0.0f64; 6];
    for (r, (f, a)) in factor.iter_mut().zip(active.iter_mut()).enumerate() {
        if r == pivot_row {
            *a = 0.0;
        }
        *f = column[r] * *a;
    }
    let inv = 1.0 / pivot;
    let mut unit = [0.0f64; 7];
    for j in K + 1..7 {
        let u = columns[j][pivot_row] * inv;
        unit[j] = u;
        for (c, f) in columns[j].iter_mut().zip(factor) {
            *c -= f * u;
        }
    }
    Ok(unit)
}

/// The error of a failed pivot test: a NaN candidate, no active row left (`best < 0`, which
/// only a NaN entry causes) or a non-finite scale is [`Singular::NonFinite`].
#[cold]
#[inline(never)]
fn pivot_error(column: usize, best: f64, scale: f64) -> Singular {
    if best.is_nan() || best < 0.0 || !scale.is_finite() {
        Singular::NonFinite
    } else {
        Singular::Pivot {
            column,
            pivot: best,
            scale,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve6_reports_a_singular_matrix() {
        let mut a = Matrix6::identity();
        a[(3, 3)] = 0.0;
        let err = solve6(&a, &Vector6::repeat(1.0)).unwrap_err();
        assert!(
            matches!(err, Singular::Pivot { column: 3, pivot, .. } if pivot == 0.0),
            "{err:?}"
        );
    }

    #[test]
    fn solve6_reports_nan_as_singular() {
        let mut a = Matrix6::identity();
        a[(0, 0)] = f64::NAN;
        assert_eq!(solve6(&a, &Vector6::repeat(1.0)), Err(Singular::NonFinite));
    }

    /// Uniform in [-1, 1), from the workspace's seeded generator.
    fn rng(seed: u64) -> impl FnMut() -> f64 {
        let mut rng = coop_testkit::SplitMix64::new(seed);
        move || rng.uniform(-1.0, 1.0)
    }

    #[test]
    fn solve6_agrees_with_a_reference_lu_on_random_systems() {
        let mut next = rng(3);
        for trial in 0..2000 {
            // Random entries, some rows scaled far apart and some entries zero, so the pivot
            // order varies.
            let mut a = Matrix6::from_fn(|_, _| next());
            for i in 0..6 {
                if next() > 0.6 {
                    a.row_mut(i).scale_mut(1e3);
                }
                if next() > 0.7 {
                    a[(i, trial % 6)] = 0.0;
                }
            }
            let b = Vector6::from_fn(|_, _| next());
            let reference = a.lu().solve(&b).unwrap();
            let x = solve6(&a, &b).unwrap();
            let size = reference.amax().max(1.0);
            let condition = a.norm() * a.try_inverse().unwrap().norm();
            assert!(
                (x - reference).amax() <= 1e-15 * condition * size,
                "trial {trial}: {x} vs {reference}"
            );
            assert!((a * x - b).amax() <= 1e-13 * a.amax() * x.amax().max(1.0));
        }
    }
    #[test]
    fn a_nan_anywhere_is_singular() {
        let mut next = rng(17);
        let a = Matrix6::from_fn(|_, _| next());
        for i in 0..6 {
            for j in 0..6 {
                let mut bad = a;
                bad[(i, j)] = f64::NAN;
                assert!(
                    solve6(&bad, &Vector6::repeat(1.0)).is_err(),
                    "NaN at ({i}, {j})"
                );
            }
        }
    }

    #[test]
    fn solve6_pivots() {
        // zero on the diagonal, solvable only with row exchanges.
        let a = Matrix6::from_fn(|i, j| {
            if (i + 1) % 6 == j {
                1.0 + i as f64
            } else {
                0.0
            }
        });
        let x = Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
        let solved = solve6(&a, &(a * x)).unwrap();
        approx::assert_relative_eq!(solved, x, epsilon = 1e-14);
    }
}

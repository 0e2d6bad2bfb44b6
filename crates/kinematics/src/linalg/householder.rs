//! The QR factorisation of a redundant arm's `J^T` (zero-padded to 8 x 6), kept as six
//! Householder reflectors, and the two products a least-norm step needs of it.
//!
//! For `n > 6` joints `coop-planner` solves `J dq = xi` in the least-norm sense and adds a motion
//! in the null space of `J`. With `J^T = Q R` (`Q` 8 x 6 with orthonormal columns, `R`
//! 6 x 6 upper triangular) and `Q_full = H_0 H_1 ... H_5` the 8 x 8 orthogonal matrix whose first
//! six columns are `Q`,
//!
//! ```text
//! dq = Q u + (I - Q Q^T) z = Q_full [u; (Q_full^T z)_6..8],    u = R^-T xi,
//! ```
//!
//! so one sweep of the reflectors over `z` and one back give the whole rate, and `Q` is never
//! formed. This is LAPACK's `dgeqr2` (Golub and Van Loan, "Matrix Computations", 4th ed.,
//! Algorithm 5.2.1) in fixed size: `H_k = I - tau_k v_k v_k^T` with `v_k` zero above entry `k`
//! and 1 at it. `Q` is never formed: applying the reflectors is cheaper than a general QR that
//! builds it.
//!
//! Padding rows (joints past the arm's `n`) are zero in `J^T`; the reflectors then leave those
//! entries alone (their `v_k` entries are 0), so the padding's rates are `z`'s, which the
//! caller drops.

use coop_se3::{Matrix6, Vector6};

/// Rows of the padded `J^T`: the most joints of an arm this factorisation takes.
pub const QR_ROWS: usize = 8;

/// Rows of the padded `J^T`, shorter in the formulas.
const ROWS: usize = QR_ROWS;

/// `J^T = Q R` of a 6 x [`QR_ROWS`] (zero-padded) Jacobian.
///
/// ```
/// use coop_kinematics::linalg::{HouseholderQr, QR_ROWS};
/// use nalgebra::Vector6;
/// // A 7-joint Jacobian whose first six columns are the identity and whose last is e_0.
/// let mut columns = [[0.0; 6]; QR_ROWS];
/// for k in 0..6 {
///     columns[k][k] = 1.0;
/// }
/// columns[6][0] = 1.0;
/// let qr = HouseholderQr::new(&columns);
/// // The least-norm solution of J dq = e_0 shares the motion between joints 0 and 6.
/// let xi = Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
/// let u = qr.r().tr_solve_upper_triangular(&xi).unwrap();
/// let dq = qr.range_plus_null(&u, &[0.0; QR_ROWS]);
/// assert!((dq[0] - 0.5).abs() < 1e-15 && (dq[6] - 0.5).abs() < 1e-15);
/// ```
#[derive(Clone, Debug)]
pub struct HouseholderQr {
    /// Column `k`: `R`'s column `k` in entries `0..=k` and `v_k` below (its 1 at `k` not
    /// stored), as LAPACK keeps them.
    a: [[f64; ROWS]; 6],
    /// `tau_k`: 0 when column `k` was already triangular (no reflection).
    tau: [f64; 6],
    /// `R`: its singular values are `J`'s.
    r: Matrix6<f64>,
}

impl HouseholderQr {
    /// Factors `J^T`; `columns[j]` is the Jacobian's column `j` (a joint's 6-vector), zero for
    /// padding joints.
    pub fn new(columns: &[[f64; 6]; QR_ROWS]) -> Self {
        // a[k] is column k of J^T (row k of J), factored in place.
        let mut a: [[f64; ROWS]; 6] =
            std::array::from_fn(|k| std::array::from_fn(|i| columns[i][k]));
        let mut tau = [0.0; 6];
        // One const-generic call per column: with constant trip counts the loops unroll and
        // the factor stays in registers.
        factor_column::<0>(&mut a, &mut tau);
        factor_column::<1>(&mut a, &mut tau);
        factor_column::<2>(&mut a, &mut tau);
        factor_column::<3>(&mut a, &mut tau);
        factor_column::<4>(&mut a, &mut tau);
        factor_column::<5>(&mut a, &mut tau);
        let r = Matrix6::from_fn(|i, j| if i <= j { a[j][i] } else { 0.0 });
        Self { a, tau, r }
    }

    /// `R` (6 x 6, upper triangular): its singular values are `J`'s.
    pub fn r(&self) -> &Matrix6<f64> {
        &self.r
    }

    /// `Q u + (I - Q Q^T) z`: `u` along the rows of `J`, `z` projected onto `J`'s null space.
    pub fn range_plus_null(&self, u: &Vector6<f64>, z: &[f64; QR_ROWS]) -> [f64; QR_ROWS] {
        let mut w = *z;
        self.apply_q_full_transpose(&mut w);
        w[..6].copy_from_slice(u.as_slice());
        self.apply_q_full(&mut w);
        w
    }

    /// `x <- Q_full^T x = H_5 ... H_0 x`.
    #[inline(always)]
    fn apply_q_full_transpose(&self, x: &mut [f64; ROWS]) {
        let (a, tau) = (&self.a, &self.tau);
        reflect::<0>(&a[0], tau[0], x);
        reflect::<1>(&a[1], tau[1], x);
        reflect::<2>(&a[2], tau[2], x);
        reflect::<3>(&a[3], tau[3], x);
        reflect::<4>(&a[4], tau[4], x);
        reflect::<5>(&a[5], tau[5], x);
    }

    /// `x <- Q_full x = H_0 ... H_5 x`.
    #[inline(always)]
    fn apply_q_full(&self, x: &mut [f64; ROWS]) {
        let (a, tau) = (&self.a, &self.tau);
        reflect::<5>(&a[5], tau[5], x);
        reflect::<4>(&a[4], tau[4], x);
        reflect::<3>(&a[3], tau[3], x);
        reflect::<2>(&a[2], tau[2], x);
        reflect::<1>(&a[1], tau[1], x);
        reflect::<0>(&a[0], tau[0], x);
    }
}

/// Step `K` of the factorisation: the reflector that zeroes column `K` below its diagonal,
/// applied to the columns after it.
#[allow(clippy::needless_range_loop)] // indices as in the formulas, with constant bounds
#[inline(always)]
fn factor_column<const K: usize>(a: &mut [[f64; ROWS]; 6], tau: &mut [f64; 6]) {
    let alpha = a[K][K];
    let mut sigma = 0.0;
    for i in K + 1..ROWS {
        sigma += a[K][i] * a[K][i];
    }
    if sigma == 0.0 {
        // Already triangular: H_K = I (R's diagonal keeps alpha's sign).
        return;
    }
    // beta has the opposite sign of alpha, so alpha - beta does not cancel.
    let norm = (alpha * alpha + sigma).sqrt();
    let beta = if alpha >= 0.0 { -norm } else { norm };
    let scale = 1.0 / (alpha - beta);
    for i in K + 1..ROWS {
        a[K][i] *= scale;
    }
    tau[K] = (beta - alpha) / beta;
    a[K][K] = beta;
    let (done, rest) = a.split_at_mut(K + 1);
    for column in rest {
        reflect::<K>(&done[K], tau[K], column);
    }
}

/// `x <- (I - tau v v^T) x` for the reflector `K`: `v` 1 at `K`, 0 above it, and `column[i]`
/// below it.
#[allow(clippy::needless_range_loop)] // indices as in the formulas, with constant bounds
#[inline(always)]
fn reflect<const K: usize>(column: &[f64; ROWS], tau: f64, x: &mut [f64; ROWS]) {
    if tau == 0.0 {
        return;
    }
    let mut dot = x[K];
    for i in K + 1..ROWS {
        dot += column[i] * x[i];
    }
    let t = tau * dot;
    x[K] -= t;
    for i in K + 1..ROWS {
        x[i] -= t * column[i];
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;
    use nalgebra::{SMatrix, SVector};
    use proptest::prelude::*;

    type Jacobian = SMatrix<f64, 6, ROWS>;

    fn jacobian(joints: usize) -> impl Strategy<Value = Jacobian> {
        prop::collection::vec(-2.0..2.0f64, 6 * ROWS).prop_map(move |entries| {
            Jacobian::from_fn(|i, c| if c < joints { entries[6 * c + i] } else { 0.0 })
        })
    }

    fn columns(j: &Jacobian) -> [[f64; 6]; ROWS] {
        std::array::from_fn(|c| std::array::from_fn(|i| j[(i, c)]))
    }

    /// `Q_full` as a matrix, from its action on the unit vectors.
    fn q_full(qr: &HouseholderQr) -> SMatrix<f64, ROWS, ROWS> {
        SMatrix::<f64, ROWS, ROWS>::from_fn(|i, c| {
            let mut x = [0.0; ROWS];
            x[c] = 1.0;
            qr.apply_q_full(&mut x);
            x[i]
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 256,
            failure_persistence: None,
            ..ProptestConfig::default()
        })]

        /// `Q_full` is orthogonal, `J^T = Q R` with `R` upper triangular, and the rate is the
        /// least-norm solution plus the projection of `z` onto the null space: `J dq = xi`, and
        /// `dq` minus the least-norm solution is `z`'s null-space part. Against nalgebra's QR
        /// of `J^T`, for 7 and 8 joints (the padding's rate is `z`'s).
        #[test]
        fn the_factors_and_the_rate_are_those_of_the_least_norm_solution(
            (joints, j) in (7..=ROWS).prop_flat_map(|n| (Just(n), jacobian(n))),
            xi in prop::array::uniform6(-1.0..1.0f64),
            z in prop::array::uniform8(-1.0..1.0f64),
        ) {
            let sigma_min = j.singular_values().min();
            prop_assume!(sigma_min > 1e-3);
            let qr = HouseholderQr::new(&columns(&j));
            let q = q_full(&qr);
            let identity = SMatrix::<f64, ROWS, ROWS>::identity();
            prop_assert!((q.transpose() * q - identity).norm() < 1e-14);
            let r = qr.r();
            prop_assert!((0..6).all(|i| (0..i).all(|c| r[(i, c)] == 0.0)));
            let q6 = q.fixed_columns::<6>(0).into_owned();
            prop_assert!((q6 * r - j.transpose()).norm() < 1e-14 * (1.0 + j.norm()));
            let reference = j.transpose().qr();
            prop_assert!(
                (r.tr_mul(r) - reference.r().tr_mul(&reference.r())).norm()
                    < 1e-13 * (1.0 + j.norm_squared())
            );

            let xi = Vector6::from(xi);
            let u = r.tr_solve_upper_triangular(&xi).unwrap();
            let dq = SVector::<f64, ROWS>::from(qr.range_plus_null(&u, &z));
            let scale = 1.0 + xi.norm() / sigma_min;
            prop_assert!((j * dq - xi).norm() < 1e-12 * scale);
            // The least-norm solution and the null-space projector from nalgebra's QR of J^T
            // (J^T = Q_r R_r, so J Q_r u = R_r^T u), not from its SVD (`pseudo_inverse`), whose
            // backward error reaches 1e-11 |J| on rare random 6 x 8 matrices (nalgebra issue
            // #1172 is of this kind).
            let q_r = reference.q();
            let least_norm = q_r * reference.r().tr_solve_upper_triangular(&xi).unwrap();
            let z = SVector::<f64, ROWS>::from(z);
            let null = z - q_r * q_r.tr_mul(&z);
            prop_assert!((dq - least_norm - null).norm() < 1e-12 * (scale + z.norm()));
            for padding in joints..ROWS {
                prop_assert!(dq[padding] == z[padding], "{dq:?}");
            }
        }
    }

    #[test]
    fn an_already_triangular_column_takes_no_reflection() {
        // J^T with column 0 = e_0: no reflection for k = 0, R's diagonal keeps the sign.
        let mut j = Jacobian::zeros();
        for k in 0..6 {
            j[(k, k)] = -1.0 - k as f64;
        }
        j[(3, 6)] = 0.5;
        let qr = HouseholderQr::new(&columns(&j));
        assert_eq!(qr.tau[0], 0.0);
        assert_eq!(qr.r()[(0, 0)], -1.0);
        assert!((qr.r().tr_mul(qr.r()) - j * j.transpose()).norm() < 1e-14);
    }

    /// A well-conditioned case (`sigma_min` 0.37) on which nalgebra's pseudo-inverse is
    /// 1.3e-11 off (its SVD's backward error is 2.9e-11): the rate meets `J dq = xi` to rounding
    /// and agrees with the QR reference.
    #[test]
    fn a_case_where_the_svd_pseudo_inverse_is_inaccurate_is_the_least_norm_solution() {
        let columns: [[f64; 6]; ROWS] = [
            [
                0.8209283434174771,
                0.4229425130529584,
                1.9599098239220905,
                -0.3925642898191514,
                1.1300706620473158,
                1.6199363567540919,
            ],
            [
                0.5851814335344784,
                -0.8418181648806343,
                -0.09084027758167745,
                -0.47289454099196776,
                1.9049997845242108,
                0.8850420389111305,
            ],
            [
                -0.09974537830172647,
                1.0680042878952427,
                -1.7489416693690472,
                1.8461675145419019,
                0.3035407692697687,
                0.7784724699803823,
            ],
            [
                0.8475266058148899,
                -1.9620049825448895,
                1.106288314914536,
                0.09771481319923551,
                -1.8412121179643441,
                0.30788467258936786,
            ],
            [
                0.45978502859995485,
                -0.35682468507397064,
                -0.9788741596814399,
                -1.1831653122925048,
                0.0,
                -0.263096173398299,
            ],
            [
                -1.0092214170320046,
                -0.4875462622363265,
                1.0501579459305057,
                -1.1425428383126786,
                0.7932486867205826,
                -1.6193210621580538,
            ],
            [
                0.016294191777483466,
                -0.03398081887299719,
                -1.0772200546634132,
                -1.5107311299882737,
                -1.719835602911966,
                -0.23295601243722702,
            ],
            [0.0; 6],
        ];
        let j = Jacobian::from_fn(|i, c| columns[c][i]);
        let xi = Vector6::new(0.7828864023105793, 0.0, 0.0, 0.0, 0.0, 0.0);
        let qr = HouseholderQr::new(&columns);
        let u = qr.r().tr_solve_upper_triangular(&xi).unwrap();
        let dq = SVector::<f64, ROWS>::from(qr.range_plus_null(&u, &[0.0; ROWS]));
        assert!((j * dq - xi).norm() < 1e-14, "{}", (j * dq - xi).norm());
        let reference = j.transpose().qr();
        let least_norm = reference.q() * reference.r().tr_solve_upper_triangular(&xi).unwrap();
        assert!(
            (dq - least_norm).norm() < 1e-14,
            "{}",
            (dq - least_norm).norm()
        );
    }
}

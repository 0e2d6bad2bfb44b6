//! The differential step of eq. (20): joint increments from a tool-frame differential.

use coop_se3::{Matrix6, Twist, Vector3, Vector6};

use crate::fk::{ArmWorkspace, JointVectorError};
use crate::model::{Affine, ArmModel, JointKind};

/// A 6 x 6 system whose matrix is singular to working precision.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error(
    "the 6x6 Jacobian is singular to working precision (pivot {pivot:.3e} at column {column}, largest entry {scale:.3e})"
)]
pub struct Singular {
    /// Column of elimination where the pivot vanished.
    pub column: usize,
    /// The pivot found (absolute value).
    pub pivot: f64,
    /// Largest absolute entry of the matrix.
    pub scale: f64,
}

/// Solves `a x = b` for a 6 x 6 `a` by Gaussian elimination with partial pivoting, on the stack.
///
/// Specialised for the planner's step (eq. 20): fixed size, no allocation, fully unrolled by the
/// compiler. A pivot below `64 eps max|a|` is reported as [`Singular`] instead of producing
/// infinities, and so is a matrix with a NaN entry. It detects exact singularity only;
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

/// Solves `a x = b` for the 6 x 6 base-aligned Jacobian `a` of an arm with a spherical wrist
/// ([`ArmModel::has_spherical_wrist`]), `wrist_to_tool` the tool origin minus the wrist centre
/// (base axes, [`ArmModel::wrist_to_tool`]): two 3 x 3 solves instead of one 6 x 6.
///
/// About the wrist centre `c` the Jacobian is block lower triangular, because the wrist joints
/// do not move `c` (Siciliano, Sciavicco, Villani and Oriolo, "Robotics: Modelling, Planning
/// and Control", Springer 2009, Sec. 3.3.1, the decoupling of arm and wrist
/// singularities): with `r = p - c`, the velocity of `c` is `v + r x w`, the first three
/// columns about `c` are `a_k + r x z_k`, so the arm joints solve
/// `[a_k + r x z_k]_{k<3} x_arm = v + r x w` and the wrist joints then
/// `[z_3 z_4 z_5] x_wrist = w - [z_0 z_1 z_2] x_arm`. `det a` is the product of the two
/// blocks' determinants, so each block's singularity is the arm's (shoulder/elbow, wrist).
///
/// Each 3 x 3 block is solved by its adjugate (`x = (c_0 . b, c_1 . b, c_2 . b) / det`, `c_i`
/// the cross products of the other two columns), whose error is of the order of the block's
/// condition number times the rounding unit, like elimination's. A block whose determinant is
/// below `64 eps` times the product of its column lengths (or NaN) is [`Singular`] (column 0
/// for the arm block, 3 for the wrist; `pivot` the distance of the block's first column from
/// the plane of the other two). The result is that of [`solve6`] to rounding; the linear parts
/// of columns 4 to 6 of `a` (which vanish about `c`) are not read.
///
/// ```
/// use approx::assert_relative_eq;
/// use coop_kinematics::{ArmWorkspace, robots, solve6, solve6_spherical_wrist};
/// use nalgebra::Vector6;
/// let model = robots::puma560();
/// assert!(model.has_spherical_wrist());
/// let mut ws = ArmWorkspace::new(&model);
/// model.forward_kinematics(&mut ws, &[0.3, -0.4, 0.2, 1.0, 0.7, -1.1]).unwrap();
/// let j = model.base_aligned_jacobian6(&ws).unwrap();
/// let r = model.wrist_to_tool(&ws).unwrap();
/// let b = Vector6::new(1e-3, -2e-3, 5e-4, 1e-3, 0.0, -2e-3);
/// let x = solve6_spherical_wrist(&j, &r, &b).unwrap();
/// assert_relative_eq!(x, solve6(&j, &b).unwrap(), epsilon = 1e-14);
/// ```
#[inline(always)]
pub fn solve6_spherical_wrist(
    a: &Matrix6<f64>,
    wrist_to_tool: &Vector3<f64>,
    b: &Vector6<f64>,
) -> Result<Vector6<f64>, Singular> {
    // The columns read in place: a copy on the stack, stored and loaded back in pieces of
    // other sizes, stalled the loads (store forwarding fails).
    let (columns, _) = a.as_slice().as_chunks::<6>();
    let columns: &[[f64; 6]; 6] = columns.try_into().expect("a 6 x 6 matrix has 6 columns");
    let r = [wrist_to_tool.x, wrist_to_tool.y, wrist_to_tool.z];
    let rhs = [b[0], b[1], b[2], b[3], b[4], b[5]];
    solve_wrist_columns(columns, &r, &rhs).map(Vector6::from)
}

/// [`solve6_spherical_wrist`] on the columns of `a` (base-aligned, about the tool origin) and
/// `b = [v; w]`, `r` the tool origin minus the wrist centre.
#[inline(always)]
pub(crate) fn solve_wrist_columns(
    columns: &[[f64; 6]; 6],
    r: &[f64; 3],
    b: &[f64; 6],
) -> Result<[f64; 6], Singular> {
    let z = |k: usize| [columns[k][3], columns[k][4], columns[k][5]];
    // The arm block about the wrist centre: a_k + r x z_k.
    let shifted = |k: usize| {
        add3(
            &[columns[k][0], columns[k][1], columns[k][2]],
            &cross(r, &z(k)),
        )
    };
    let (v, w) = ([b[0], b[1], b[2]], [b[3], b[4], b[5]]);
    let [x0, x1, x2] = solve3(
        &[shifted(0), shifted(1), shifted(2)],
        &add3(&v, &cross(r, &w)),
        0,
        columns,
    )?;
    let (z0, z1, z2) = (z(0), z(1), z(2));
    let wrist_rhs: [f64; 3] =
        std::array::from_fn(|i| w[i] - (z0[i] * x0 + z1[i] * x1 + z2[i] * x2));
    let [x3, x4, x5] = solve3(&[z(3), z(4), z(5)], &wrist_rhs, 3, columns)?;
    let x = [x0, x1, x2, x3, x4, x5];
    if x.iter().all(|x| x.is_finite()) {
        Ok(x)
    } else {
        Err(Singular {
            column: 0,
            pivot: f64::NAN,
            scale: largest_entry(columns),
        })
    }
}

/// `a x = b` for a 3 x 3 `a` given by its columns, by the adjugate; `Singular` (at `column`
/// of the whole system `whole`) below the threshold of [`solve6_spherical_wrist`].
#[inline(always)]
fn solve3(
    a: &[[f64; 3]; 3],
    b: &[f64; 3],
    column: usize,
    whole: &[[f64; 6]; 6],
) -> Result<[f64; 3], Singular> {
    let c0 = cross(&a[1], &a[2]);
    let c1 = cross(&a[2], &a[0]);
    let c2 = cross(&a[0], &a[1]);
    let det = dot3(&a[0], &c0);
    // det^2 against (64 eps)^2 |a_0|^2 |a_1|^2 |a_2|^2 (Hadamard's bound |det| <= the product
    // of the lengths), squared to need no square root; a NaN fails the test.
    let bound = 64.0 * f64::EPSILON;
    let volume = dot3(&a[0], &a[0]) * dot3(&a[1], &a[1]) * dot3(&a[2], &a[2]);
    let usable = det * det > bound * bound * volume;
    if usable {
        let inv = 1.0 / det;
        return Ok([dot3(&c0, b) * inv, dot3(&c1, b) * inv, dot3(&c2, b) * inv]);
    }
    Err(Singular {
        column,
        pivot: det.abs() / dot3(&c0, &c0).sqrt(),
        scale: largest_entry(whole),
    })
}

/// The largest |entry| of a 6 x 6 matrix given by its columns (for [`Singular::scale`]): only
/// a failed solve reads it.
#[cold]
#[inline(never)]
fn largest_entry(columns: &[[f64; 6]; 6]) -> f64 {
    columns
        .as_flattened()
        .iter()
        .fold(0.0, |m: f64, x| if x.abs() > m { x.abs() } else { m })
}

#[inline(always)]
fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
fn add3(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// Where the wrist centre of `model` lies on joint 4's axis (the distance from joint 4's frame
/// origin), when joints 4 to 6 of a 6-joint arm are revolute with axes meeting in one point to
/// `1e-13` of the arm's size; `None` otherwise. The axes are read at `q = 0`: each wrist axis is
/// fixed in the link before it, so where they meet does not depend on `q`.
pub(crate) fn spherical_wrist(model: &ArmModel) -> Option<f64> {
    if model.dof() != 6
        || model.links[3..]
            .iter()
            .any(|(_, kind)| *kind != JointKind::Revolute)
    {
        return None;
    }
    let mut ws = ArmWorkspace::new(model);
    model.forward_kinematics_unchecked(&mut ws, &[0.0; 6]);
    let frames = &ws.base_from_joint;
    let axis = |k: usize| (frames[k].origin(), frames[k].axis(2));
    let size = frames
        .iter()
        .map(|f| f.origin().norm())
        .chain([ws.base_from_tool.origin().norm()])
        .fold(0.0, f64::max);
    let tolerance = 1e-13 * size.max(1.0);
    let ((o4, z4), (o5, z5), (o6, z6)) = (axis(3), axis(4), axis(5));
    // The point of axis 4 nearest to axis 5 (Eberly's closest points of two lines): with
    // d = o5 - o4, t = (d . z4 - (z4 . z5)(d . z5)) / (1 - (z4 . z5)^2) for unit z4, z5.
    let cosine = z4.dot(&z5);
    let sine2 = 1.0 - cosine * cosine;
    if sine2 < 1e-12 {
        return None; // parallel: no single point
    }
    let d = o5 - o4;
    let t = (d.dot(&z4) - cosine * d.dot(&z5)) / sine2;
    let centre = o4 + z4 * t;
    let off_axis = |o: &Vector3<f64>, z: &Vector3<f64>| (centre - o).cross(z).norm();
    (off_axis(&o5, &z5) <= tolerance && off_axis(&o6, &z6) <= tolerance && t.is_finite())
        .then_some(t)
}

/// [`solve6`] on the columns of `[a | b]` (overwritten).
///
/// Gaussian elimination with partial pivoting, column by column, with implicit row exchanges:
/// rows stay where they are, a row used as a pivot row drops out of the elimination (its
/// multiplier is zero), and each pivot row, divided by its pivot, is kept in pivot order for the
/// back substitution.
///
/// Why this shape: on a 6x6 system the time goes to the instructions issued and to the chain
/// from one column's pivot to the next (compare, divide, multiply, subtract). Columns as
/// 6-vectors make every elimination a whole-column two-lane SIMD operation (no masks, no row
/// swap), the constant loop bounds let the compiler unroll it all into straight code, the pivot
/// choice is a tournament of three rounds, and the back substitution has no division on its
/// chain.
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
        return Err(Singular {
            column: K,
            pivot: if best < 0.0 { f64::NAN } else { best },
            scale,
        });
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

/// Why a differential step failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StepError {
    /// The joint vector does not fit the model.
    #[error(transparent)]
    JointVector(#[from] JointVectorError),
    /// The arm does not have exactly 6 joints, so eq. (20) has no unique solution.
    #[error("the differential step needs a 6-joint arm, this one has {dof}")]
    NotSixJoints {
        /// The arm's number of joints.
        dof: usize,
    },
    /// The body Jacobian is singular at the current configuration.
    #[error(transparent)]
    Singular(#[from] Singular),
}

impl ArmModel {
    /// One step of eq. (20): solves `J_body(q) dq = xi_body` and updates `q <- q + dq` (the
    /// corrected Step 5 of Sec. 3.3). Returns `dq`.
    ///
    /// `xi_body` is the tool-frame differential (the paper's `Delta^k`, eq. 16b). The pose after
    /// the step is `T(q) (I + hat(xi)) + O(|xi|^2)`: the linearisation error is the open-loop
    /// drift of the paper (Sec. 4). On error `q` is left unchanged.
    ///
    /// The hot path of the planner: no allocation; timings in `docs/performance.md`. It leaves in `ws` the joint frames and tool pose at the `q` it
    /// was given (before the update), not the Jacobian: [`crate::ArmWorkspace::jacobian`] stays
    /// that of the last [`ArmModel::jacobian`] call.
    ///
    /// ```
    /// use approx::assert_relative_eq;
    /// use coop_kinematics::ArmWorkspace;
    /// use coop_se3::{Twist, exp_se3};
    /// use nalgebra::Vector3;
    /// let model = coop_kinematics::robots::rx90l();
    /// let mut ws = ArmWorkspace::new(&model);
    /// let mut q = [0.1, 0.5, 1.2, 0.2, 0.6, -0.3];
    /// let before = model.forward_kinematics(&mut ws, &q).unwrap();
    /// let xi = Twist::new(Vector3::new(1e-4, 0.0, -2e-4), Vector3::new(0.0, 1e-4, 0.0));
    /// model.differential_step(&mut ws, &mut q, &xi).unwrap();
    /// let after = model.forward_kinematics(&mut ws, &q).unwrap();
    /// // first order: the error is O(|xi|^2).
    /// assert_relative_eq!(after, before * exp_se3(&xi), epsilon = 1e-6);
    /// ```
    pub fn differential_step(
        &self,
        ws: &mut ArmWorkspace,
        q: &mut [f64],
        xi_body: &Twist,
    ) -> Result<Vector6<f64>, StepError> {
        if self.dof() != 6 {
            return Err(StepError::NotSixJoints { dof: self.dof() });
        }
        self.check_joint_vector(q)?;
        self.forward_kinematics_unchecked(ws, q);
        // `J_body dq = xi` premultiplied by `diag(R, R)`, `R` the tool's rotation: the same
        // solution (to rounding), but the columns are `[z_k x (p_tool - p_k); z_k]` straight from
        // the joint frames (the Jacobian in base axes, `Frame::BaseAligned`), and one twist is
        // rotated by `R` instead of twelve vectors by `R^T`. Built on the stack as the columns of
        // `[J | xi]`, which the solver takes as they are.
        let [j0, j1, j2, j3, j4, j5] = self.aligned_columns(ws)?;
        let [v, w] = rotate_to_base(ws, xi_body);
        let rhs = [v[0], v[1], v[2], w[0], w[1], w[2]];
        let dq = Vector6::from(match self.wrist_to_tool_array(ws) {
            // Two 3 x 3 blocks (Sec. 3.3.1 of Siciliano et al., see solve6_spherical_wrist).
            Some(r) => solve_wrist_columns(&[j0, j1, j2, j3, j4, j5], &r, &rhs)?,
            None => solve_columns(&mut [j0, j1, j2, j3, j4, j5, rhs])?,
        });
        for (qk, d) in q.iter_mut().zip(dq.iter()) {
            *qk += d;
        }
        Ok(dq)
    }

    /// The 6 x 6 Jacobian in base axes about the tool origin ([`crate::Frame::BaseAligned`]),
    /// from the joint frames of the last forward kinematics in `ws`: `diag(R, R) J_body`, with
    /// the same singular values as the body Jacobian (`R` is a rotation). With
    /// [`ArmModel::body_twist_in_base_axes`] it gives the step of eq. (20) without building the
    /// body Jacobian: `J_aligned dq = diag(R, R) xi_body`.
    pub fn base_aligned_jacobian6(&self, ws: &ArmWorkspace) -> Result<Matrix6<f64>, StepError> {
        let mut jacobian = Matrix6::zeros();
        self.base_aligned_jacobian6_into(ws, &mut jacobian)?;
        Ok(jacobian)
    }

    /// [`ArmModel::base_aligned_jacobian6`] written into `jacobian` (the hot path: no 288-byte
    /// value to move).
    #[inline]
    pub fn base_aligned_jacobian6_into(
        &self,
        ws: &ArmWorkspace,
        jacobian: &mut Matrix6<f64>,
    ) -> Result<(), StepError> {
        // nalgebra stores a matrix column by column, as the columns are kept here.
        jacobian
            .as_mut_slice()
            .copy_from_slice(self.aligned_columns(ws)?.as_flattened());
        Ok(())
    }

    /// The base-aligned Jacobian of an arm with any number of joints, written column by
    /// column into `columns` (`6 n` values, column-major as nalgebra stores a matrix; the
    /// redundant-arm step of `coop-planner` reads it into a zero-padded fixed-size matrix).
    /// Same columns as [`ArmModel::base_aligned_jacobian6`], from the frames of the last forward
    /// kinematics in `ws`.
    pub fn base_aligned_jacobian_columns_into(
        &self,
        ws: &ArmWorkspace,
        columns: &mut [f64],
    ) -> Result<(), StepError> {
        let n = self.dof();
        if columns.len() != 6 * n {
            return Err(StepError::JointVector(JointVectorError::WrongLength {
                expected: 6 * n,
                got: columns.len(),
            }));
        }
        let p = ws.base_from_tool.columns[3];
        for ((out, joint), (_, kind)) in columns
            .chunks_exact_mut(6)
            .zip(&ws.base_from_joint)
            .zip(&self.links)
        {
            out.copy_from_slice(&jacobian_column(&p, joint, *kind));
        }
        Ok(())
    }

    /// The tool origin minus the wrist centre, in base axes, at the last forward kinematics in
    /// `ws`, for an arm with a spherical wrist ([`ArmModel::has_spherical_wrist`]); `None`
    /// otherwise. With [`ArmModel::base_aligned_jacobian6`] it gives [`solve6_spherical_wrist`].
    #[inline]
    pub fn wrist_to_tool(&self, ws: &ArmWorkspace) -> Option<Vector3<f64>> {
        self.wrist_to_tool_array(ws).map(Vector3::from)
    }

    #[inline(always)]
    pub(crate) fn wrist_to_tool_array(&self, ws: &ArmWorkspace) -> Option<[f64; 3]> {
        let along = self.wrist_along_axis4?;
        let [_, _, z, o] = ws.base_from_joint.get(3)?.columns;
        let p = ws.base_from_tool.columns[3];
        Some(std::array::from_fn(|i| p[i] - (o[i] + along * z[i])))
    }

    /// `diag(R, R) xi_body`, `R` the tool rotation of the last forward kinematics in `ws`.
    pub fn body_twist_in_base_axes(&self, ws: &ArmWorkspace, xi_body: &Twist) -> Vector6<f64> {
        let [v, w] = rotate_to_base(ws, xi_body);
        Vector6::new(v[0], v[1], v[2], w[0], w[1], w[2])
    }

    /// The columns `[z_k x (p_tool - p_k); z_k]` (revolute) or `[z_k; 0]` (prismatic) of the
    /// base-aligned Jacobian, from the frames in `ws`.
    #[inline(always)]
    fn aligned_columns(&self, ws: &ArmWorkspace) -> Result<[[f64; 6]; 6], StepError> {
        let p = ws.base_from_tool.columns[3];
        // Fixed-size views (they fail only for n != 6): the columns are then an array literal
        // the compiler writes in place, with no zeroing or copying first.
        let (Ok(frames), Ok(links)) = (
            <&[_; 6]>::try_from(&ws.base_from_joint[..]),
            <&[_; 6]>::try_from(&self.links[..]),
        ) else {
            return Err(StepError::NotSixJoints { dof: self.dof() });
        };
        Ok([
            jacobian_column(&p, &frames[0], links[0].1),
            jacobian_column(&p, &frames[1], links[1].1),
            jacobian_column(&p, &frames[2], links[2].1),
            jacobian_column(&p, &frames[3], links[3].1),
            jacobian_column(&p, &frames[4], links[4].1),
            jacobian_column(&p, &frames[5], links[5].1),
        ])
    }
}

/// One column of the base-aligned Jacobian: `[z_k x (p_tool - p_k); z_k]` for a revolute
/// joint, `[z_k; 0]` for a prismatic one; `p` is the tool origin.
#[inline(always)]
fn jacobian_column(p: &[f64; 3], joint: &Affine, kind: JointKind) -> [f64; 6] {
    let [_, _, a, o] = joint.columns;
    match kind {
        JointKind::Revolute => {
            let d = [p[0] - o[0], p[1] - o[1], p[2] - o[2]];
            [
                a[1] * d[2] - a[2] * d[1],
                a[2] * d[0] - a[0] * d[2],
                a[0] * d[1] - a[1] * d[0],
                a[0],
                a[1],
                a[2],
            ]
        }
        JointKind::Prismatic => [a[0], a[1], a[2], 0.0, 0.0, 0.0],
    }
}

/// `[R v, R w]` for the body twist `[v; w]`, `R` the tool rotation in `ws`.
#[inline(always)]
fn rotate_to_base(ws: &ArmWorkspace, xi_body: &Twist) -> [[f64; 3]; 2] {
    let [x, y, z, _] = ws.base_from_tool.columns;
    let rotate = |v: &Vector3<f64>| {
        let mut out = [0.0; 3];
        for (i, o) in out.iter_mut().enumerate() {
            *o = x[i] * v.x + y[i] * v.y + z[i] * v.z;
        }
        out
    };
    [rotate(&xi_body.v), rotate(&xi_body.w)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_general_columns_are_the_base_aligned_jacobian_for_any_number_of_joints() {
        use crate::{Frame, robots};
        let cases: [(ArmModel, Vec<f64>); 3] = [
            (robots::rx90l(), vec![0.1, 0.5, 1.2, 0.2, 0.6, -0.3]),
            (robots::puma560(), vec![0.3, -0.4, 0.2, 1.0, 0.7, -1.1]),
            (robots::panda(), vec![0.1, -0.6, 0.2, -2.2, 0.1, 1.7, 0.8]),
        ];
        for (model, q) in cases {
            let mut ws = ArmWorkspace::new(&model);
            model.jacobian(&mut ws, &q, Frame::BaseAligned).unwrap();
            let reference = ws.jacobian().clone();
            model.forward_kinematics(&mut ws, &q).unwrap();
            let mut columns = vec![0.0; 6 * model.dof()];
            model
                .base_aligned_jacobian_columns_into(&ws, &mut columns)
                .unwrap();
            for (a, b) in columns.iter().zip(reference.as_slice()) {
                assert!((a - b).abs() < 1e-14, "{}: {a} vs {b}", model.name());
            }
            if model.dof() == 6 {
                let six = model.base_aligned_jacobian6(&ws).unwrap();
                assert_eq!(six.as_slice(), &columns[..]);
            }
            assert!(matches!(
                model.base_aligned_jacobian_columns_into(&ws, &mut columns[1..]),
                Err(StepError::JointVector(JointVectorError::WrongLength { .. }))
            ));
        }
    }

    #[test]
    fn solve6_reports_a_singular_matrix() {
        let mut a = Matrix6::identity();
        a[(3, 3)] = 0.0;
        let err = solve6(&a, &Vector6::repeat(1.0)).unwrap_err();
        assert_eq!(err.column, 3);
    }

    #[test]
    fn solve6_reports_nan_as_singular() {
        let mut a = Matrix6::identity();
        a[(0, 0)] = f64::NAN;
        assert!(solve6(&a, &Vector6::repeat(1.0)).is_err());
    }

    /// xorshift64*, uniform in [-1, 1).
    fn rng(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            let bits = state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
            bits as f64 / (1u64 << 52) as f64 - 1.0
        }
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
    fn the_step_solves_the_body_jacobian_system() {
        // differential_step solves the rotated system diag(R, R) J_body dq = diag(R, R) xi;
        // the solution must be that of J_body dq = xi.
        let model = crate::robots::rx90l();
        let mut ws = ArmWorkspace::new(&model);
        let mut next = rng(9);
        for _ in 0..200 {
            let q: Vec<f64> = (0..6).map(|_| 1.2 * next()).collect();
            let xi = Twist::new(
                Vector3::new(next(), next(), next()) * 1e-3,
                Vector3::new(next(), next(), next()) * 1e-3,
            );
            model.jacobian(&mut ws, &q, crate::Frame::Body).unwrap();
            let j: Matrix6<f64> = ws.jacobian().fixed_columns::<6>(0).into_owned();
            let Some(reference) = j.lu().solve(&xi.to_vector6()) else {
                continue;
            };
            let mut stepped = q.clone();
            let dq = model.differential_step(&mut ws, &mut stepped, &xi).unwrap();
            let condition = j.norm() * j.try_inverse().unwrap().norm();
            assert!((dq - reference).amax() <= 1e-15 * condition * reference.amax().max(1e-3));
            for ((after, before), d) in stepped.iter().zip(&q).zip(dq.iter()) {
                assert_eq!(*after, before + d);
            }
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

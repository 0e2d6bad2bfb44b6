//! The 6 x 6 solve of the differential step for an arm with a spherical wrist: two 3 x 3 blocks
//! instead of one elimination (Siciliano et al., Sec. 3.3.1).

use coop_se3::{Matrix6, Vector3, Vector6};

use super::{JointBlock, Singular};

/// Solves `a x = b` for the 6 x 6 base-aligned Jacobian `a` of an arm with a spherical wrist
/// ([`ArmModel::has_spherical_wrist`](crate::ArmModel::has_spherical_wrist)), `wrist_to_tool`
/// the tool origin minus the wrist centre (base axes,
/// [`ArmModel::wrist_to_tool`](crate::ArmModel::wrist_to_tool)): two 3 x 3 solves instead of
/// one 6 x 6.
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
/// below `64 eps` times the product of its column lengths is [`Singular::WristBlock`] (naming
/// the block and the distance of its first column from the plane of the other two), a NaN or
/// infinite entry [`Singular::NonFinite`]. The result is that of [`solve6`](crate::solve6) to rounding; the
/// linear parts of columns 4 to 6 of `a` (which vanish about `c`) are not read.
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
/// let r = model.wrist_to_tool(&ws).unwrap().unwrap();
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
    // other sizes, would stall the loads (store forwarding fails).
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
        JointBlock::Arm,
        columns,
    )?;
    let (z0, z1, z2) = (z(0), z(1), z(2));
    let wrist_rhs: [f64; 3] =
        std::array::from_fn(|i| w[i] - (z0[i] * x0 + z1[i] * x1 + z2[i] * x2));
    let [x3, x4, x5] = solve3(&[z(3), z(4), z(5)], &wrist_rhs, JointBlock::Wrist, columns)?;
    let x = [x0, x1, x2, x3, x4, x5];
    if x.iter().all(|x| x.is_finite()) {
        Ok(x)
    } else {
        Err(Singular::NonFinite)
    }
}

/// `a x = b` for a 3 x 3 `a` given by its columns, by the adjugate; [`Singular`] (for `block`
/// of the whole system `whole`) below the threshold of [`solve6_spherical_wrist`].
#[inline(always)]
fn solve3(
    a: &[[f64; 3]; 3],
    b: &[f64; 3],
    block: JointBlock,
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
    Err(block_error(block, det, volume, &c0, whole))
}

/// The error of a failed block test: a non-finite determinant or column is
/// [`Singular::NonFinite`].
#[cold]
#[inline(never)]
fn block_error(
    block: JointBlock,
    det: f64,
    volume: f64,
    c0: &[f64; 3],
    whole: &[[f64; 6]; 6],
) -> Singular {
    if !(det.is_finite() && volume.is_finite()) {
        return Singular::NonFinite;
    }
    Singular::WristBlock {
        block,
        distance: det.abs() / dot3(c0, c0).sqrt(),
        scale: largest_entry(whole),
    }
}

/// The largest |entry| of a 6 x 6 matrix given by its columns: only a failed solve reads it.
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

//! [`SphericalWristIk`]: the closed form's geometry, checked and precomputed once from a model
//! (the axes at `q = 0`, the shoulder point and wrist centre, the signs of the branch
//! definitions), and the branch of a configuration.

use std::f64::consts::PI;

use coop_se3::{Matrix3, Vector3};

use super::IkError;
use super::branch::{Branch, Elbow, Shoulder, wrist_label};
use super::subproblems::{Axis, line_intersection, sign, subproblem1, wrap_pi};
use crate::joint::JointKind;
use crate::model::ArmModel;
use crate::workspace::ArmWorkspace;

/// Relative tolerance of the geometric conditions checked by [`SphericalWristIk::new`]: angles
/// in radians, lengths relative to the arm's size.
const GEOMETRY_TOL: f64 = 1e-9;
/// A label value (see [`SphericalWristIk::branch_of`]; relative to the arm's size for the
/// shoulder value, a length, and to its square for the elbow value) beyond which its sign is
/// taken as settled while a raw solution is built: the label of the wrapped solution is the same
/// function at angles a multiple of `2 pi` away, which rounding moves by about `1e-15` (and
/// polishing, which follows, may not change a label).
pub(super) const LABEL_MARGIN: f64 = 1e-9;

/// Closed-form inverse kinematics of a 6R arm whose first two axes intersect and whose last three
/// axes meet in one point (a spherical wrist): up to eight exact solutions, labelled by branch.
///
/// # Method
///
/// Built once from a model ([`SphericalWristIk::new`]), for any DH or URDF description: at
/// `q = 0` each joint `k` gives its unit axis `w_k` and a point `p_k` on it (the joint frame's z
/// axis and origin), and the tool pose is `M`. With `S_k` the unit twist of that axis, the product
/// of exponentials
///
/// ```text
/// T(q) = exp([S1] q1) exp([S2] q2) ... exp([S6] q6) M
/// ```
///
/// is the model's forward kinematics. Let `s` be the intersection of axes 1 and 2 (the shoulder
/// point) and `c` that of axes 4, 5, 6 (the wrist centre) at `q = 0`. For a target `T`, joints 4
/// to 6 do not move `c`, so
///
/// 1. the wrist centre must go to `c_T = T M^-1 c`;
/// 2. joints 1 and 2 do not change distances from `s`, so `|exp([S3] q3) c - s| = |c_T - s|`
///    gives `q3` (Paden-Kahan subproblem 3, 0 to 2 solutions);
/// 3. `exp([S1] q1) exp([S2] q2) (exp([S3] q3) c) = c_T` gives `(q1, q2)` on the intersecting
///    axes 1 and 2 (subproblem 2, up to 2 solutions per `q3`);
/// 4. `R = (exp([S1] q1) exp([S2] q2) exp([S3] q3))^-1 T M^-1` is a rotation about `c`, equal to
///    `exp([S4] q4) exp([S5] q5) exp([S6] q6)`. Subproblem 2 on axes 4 and 5 applied to the
///    direction `w6` (which joint 6 does not move) gives `(q4, q5)` (2 solutions) and subproblem 1
///    on a direction normal to `w6` gives `q6`.
///
/// Every angle comes from `atan2`; cosines and square roots are clamped, so nothing is NaN at a
/// singularity. At the wrist singularity (axes 4 and 6 collinear to within `1e-11` rad) `q4` is
/// free: it is set to 0 ([`solve`](Self::solve)) or to the reference's `q4`
/// ([`solve_nearest`](Self::solve_nearest)) and `q6` takes up the rest; likewise `q1` when the
/// wrist centre is within `1e-11 L` of axis 1 (`L` below). Such a solution has a residual of at
/// most about `2e-11` instead of an angle made of rounding noise. Each angle is then wrapped into
/// its joint limits when adding a multiple of `2 pi` (up to `4 pi`) allows, else into
/// `(-pi, pi]`, and the residual `|log(T(q)^-1 T)|` is measured with the model's forward
/// kinematics (about `1e-14`; above `1e-12`, up to two Newton steps with the body Jacobian polish
/// a non-singular solution).
///
/// # Conditions ([`new`](Self::new))
///
/// Six revolute joints; axes 1 and 2 not parallel and intersecting; axes 4, 5, 6 through one
/// point with 4, 5 and 5, 6 not parallel; neither the wrist centre nor the shoulder point on
/// axis 3 (else joint 3 cannot change the shoulder-wrist distance). Tolerances: `1e-9` rad for
/// angles, `1e-9 L` for distances, `L` the largest distance from the first joint's origin to
/// another joint origin or to the tool.
///
/// # Branches
///
/// With `q` a configuration, `w_k(q)` the direction of axis `k` and `c(q)` the wrist centre at
/// `q`, `e(q)` any point on axis 3 at `q` (the elbow), and `x_b`, `y_b`, `z_b` the base frame's
/// axes (taken as front, left and up, REP 103):
///
/// ```text
/// u     = sigma_u w1,         sigma_u = sign(w1 . z_b)            "up" along axis 1
/// f(q)  = sigma_f (w1 x w2(q)) / |w1 x w2|,
///                             sigma_f = sign((w1 x w2(0)) . x_b)  "front" of link 1
/// l     = u x f(0)                                                "left" at q = 0
/// sigma_3 = sign(w3(0) . l)                                       axis 3 oriented to the left
///
/// Shoulder:  Right  iff  S = f(q) . (c(q) - s)  >= 0                          (S_sign = +1, else -1)
/// Elbow:     Up     iff  S_sign sigma_3 w3(q) . ((e(q) - s) x (c(q) - s))  >= 0
/// Wrist:     NoFlip iff  sin(q5 - q5_straight)  <= 0
/// ```
///
/// When a dot product in a `sigma` is below `1e-9` the next base axis is used: `x_b, y_b, z_b`
/// for `sigma_f`, `z_b, x_b, y_b` for `sigma_u`, and `l, u, f(0)` for `sigma_3`.
///
/// In words: the wrist centre is in front of (Right) or behind (Left) the plane through the
/// shoulder spanned by axis 1 and axis 2, "front" being the side link 1 faces (`+x_b` at
/// `q1 = 0`); the elbow is above (Up) or below (Down) the shoulder-wrist line, seen by an observer
/// at the shoulder who faces the wrist centre with `u` up: for a Left arm that observer faces
/// backwards, hence the factor `S_sign` (so "up" is physical for both shoulders, as in Lee's and
/// Corke's PUMA convention). `q5_straight` is the `q5` in `(-pi/2, pi/2]` at which axes 4 and 6
/// are collinear, or closest to it ([`q5_straight`](Self::q5_straight); 0 for the RX-90L and the
/// PUMA 560). All three quantities keep their meaning when a joint's sense is reversed in the
/// model, except the wrist one, which follows the sign of `q5` as the model defines it.
///
/// The three signs are the ones that tell apart the two solutions of each subproblem above
/// (`S` is the sign of `gamma` of step 3, the elbow product that of `sin(q3 - theta_0)` of step 2,
/// the wrist one that of `gamma` of step 4), so away from singularities the (up to) eight
/// solutions carry eight different labels, and [`branch_of`](Self::branch_of) gives back each
/// solution's label. At a singularity two solutions coincide and only one is returned.
///
/// For the PUMA 560 all three labels agree with Corke's `ikine_a` (Robotics Toolbox for Python
/// 1.5.0: `r`/`l`, `u`/`d`, `n`/`f`; Corke's `n` has `q5 <= 0`). On both sample arms
/// (`q5_straight = 0`) `NoFlip` means `q5` in `[-pi, 0]` (mod `2 pi`): for the RX-90L reaching
/// forward with its tool level or pointing down, that is the wrist bent down with `q4` near 0,
/// the configuration a cell designer picks, while `Flip` has the forearm rolled by half a turn.
///
/// ```
/// use coop_kinematics::ArmWorkspace;
/// use coop_kinematics::ik::{Branch, SphericalWristIk};
///
/// let model = coop_kinematics::robots::puma560();
/// let ik = SphericalWristIk::new(&model).unwrap();
/// let q = [0.3, 0.6, -2.4, 0.4, 0.7, -0.5];
/// let target = model.forward_kinematics(&mut ArmWorkspace::new(&model), &q).unwrap();
///
/// let solutions = ik.solve(&target).unwrap();
/// assert_eq!(solutions.len(), 8);
/// assert!(solutions.iter().all(|s| s.residual < 1e-12));
///
/// // The branch of q gives q back.
/// let branch = ik.branch_of(&q);
/// assert_eq!(branch, "right-up-flip".parse::<Branch>().unwrap());
/// let same = ik.solve_branch(&target, branch).unwrap();
/// assert!(same.q.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9));
///
/// // The solution nearest to a reference (within the joint limits).
/// let nearest = ik.solve_nearest(&target, &[0.25, 0.65, -2.3, 0.3, 0.8, -0.4]).unwrap();
/// assert_eq!(nearest.branch, branch);
/// ```
#[derive(Clone, Debug)]
pub struct SphericalWristIk<'m> {
    /// Borrowed, as `coop_planner::ArmStepper` borrows it: a solver is often built for one
    /// solve (each plan's Step 0), and a copy of the model would cost more than the solve's
    /// subproblems.
    pub(super) model: &'m ArmModel,
    pub(super) axes: [Axis; 6],
    /// Home tool pose `M` as rotation and translation.
    pub(super) home_r: Matrix3<f64>,
    pub(super) home_t: Vector3<f64>,
    pub(super) shoulder: Vector3<f64>,
    pub(super) wrist: Vector3<f64>,
    /// A unit vector normal to `w6` (for `q6`).
    pub(super) normal6: Vector3<f64>,
    pub(super) q5_straight: f64,
    pub(super) sigma_front: f64,
    pub(super) sigma_elbow: f64,
    pub(super) length_scale: f64,
}

impl<'m> SphericalWristIk<'m> {
    /// Precomputes the closed form for `model`, or [`IkError::NotApplicable`] naming the first
    /// condition (see [`SphericalWristIk`]) the arm fails.
    pub fn new(model: &'m ArmModel) -> Result<Self, IkError> {
        check_joints(model)?;
        let mut ws = ArmWorkspace::new(model);
        let home = model.forward_kinematics(&mut ws, &[0.0; 6])?;
        let axes: [Axis; 6] = std::array::from_fn(|k| {
            let frame = ws.base_from_joint(k);
            Axis {
                w: (frame.rotation * Vector3::z()).normalize(),
                p: frame.translation.vector,
            }
        });
        let home_r = home.rotation.to_rotation_matrix().into_inner();
        let home_t = home.translation.vector;

        let origin = axes[0].p;
        let length_scale = axes
            .iter()
            .map(|a| (a.p - origin).norm())
            .chain([(home_t - origin).norm()])
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        let (shoulder, wrist) = shoulder_and_wrist(&axes, GEOMETRY_TOL * length_scale)?;
        let (sigma_front, sigma_elbow) = orientation_signs(&axes);
        Ok(Self {
            model,
            axes,
            home_r,
            home_t,
            shoulder,
            wrist,
            normal6: normal_to(&axes[5].w),
            q5_straight: straight_wrist(&axes[3].w, &axes[4].w, &axes[5].w),
            sigma_front,
            sigma_elbow,
            length_scale,
        })
    }

    /// The model this solver was built from.
    pub fn model(&self) -> &'m ArmModel {
        self.model
    }

    /// The shoulder point `s`, where axes 1 and 2 meet (base frame; it does not move).
    pub fn shoulder_point(&self) -> Vector3<f64> {
        self.shoulder
    }

    /// The wrist centre `c` at `q = 0`, where axes 4, 5 and 6 meet (base frame).
    pub fn home_wrist_centre(&self) -> Vector3<f64> {
        self.wrist
    }

    /// The wrist centre at `q` (base frame): `exp([S1] q1) exp([S2] q2) exp([S3] q3) c`.
    ///
    /// # Panics
    ///
    /// If `q` has fewer than 3 entries.
    pub fn wrist_centre(&self, q: &[f64]) -> Vector3<f64> {
        let [a1, a2, a3, ..] = &self.axes;
        a1.apply(q[0], &a2.apply(q[1], &a3.apply(q[2], &self.wrist)))
    }

    /// `q5_straight`: the `q5` in `(-pi/2, pi/2]` at which axes 4 and 6 are collinear (or, on a
    /// wrist where they never are, closest to it).
    pub fn q5_straight(&self) -> f64 {
        self.q5_straight
    }

    /// The branch of the configuration `q`, by the definitions of [`SphericalWristIk`].
    ///
    /// # Panics
    ///
    /// If `q` does not have 6 entries.
    #[track_caller]
    pub fn branch_of(&self, q: &[f64]) -> Branch {
        assert_eq!(
            q.len(),
            6,
            "branch_of needs 6 joint values, got {}",
            q.len()
        );
        let [_, a2, a3, ..] = &self.axes;
        let c3 = a3.apply(q[2], &self.wrist) - self.shoulder;
        let (shoulder_value, elbow_value) = self.arm_label_values(&a2.rotation(q[1]), &c3);
        let shoulder = if shoulder_value >= 0.0 {
            Shoulder::Right
        } else {
            Shoulder::Left
        };
        let elbow = if elbow_value >= 0.0 {
            Elbow::Up
        } else {
            Elbow::Down
        };
        Branch {
            shoulder,
            elbow,
            wrist: wrist_label((q[4] - self.q5_straight).sin()),
        }
    }

    /// The values whose signs are the shoulder and elbow labels of [`branch_of`](Self::branch_of),
    /// from `R2(q2)` and `c3 = R3(q3) (c - p3) + p3 - s` (the wrist centre relative to the
    /// shoulder point before joints 1 and 2 turn it).
    fn arm_label_values(&self, r2: &Matrix3<f64>, c3: &Vector3<f64>) -> (f64, f64) {
        let [a1, a2, a3, ..] = &self.axes;
        // Joint 1 and joint 2 turn everything about s: f(q) . (c(q) - s) is
        // sigma_f (w1 x w2) . R2 (c3 - s) and the elbow product only depends on q3.
        let shoulder_value = self.sigma_front * a1.w.cross(&a2.w).dot(&(r2 * c3));
        let shoulder_sign = if shoulder_value >= 0.0 { 1.0 } else { -1.0 };
        let elbow_value =
            shoulder_sign * self.sigma_elbow * a3.w.dot(&(a3.p - self.shoulder).cross(c3));
        (shoulder_value, elbow_value)
    }

    /// Whether a solution with these `R2(q2)` and `c3` has, beyond [`LABEL_MARGIN`], a shoulder
    /// or elbow label other than `wanted`'s.
    pub(super) fn clearly_not_arm_branch(
        &self,
        r2: &Matrix3<f64>,
        c3: &Vector3<f64>,
        wanted: Branch,
    ) -> bool {
        let (shoulder_value, elbow_value) = self.arm_label_values(r2, c3);
        let clear_shoulder = shoulder_value.abs() > LABEL_MARGIN * self.length_scale;
        let shoulder_right = shoulder_value >= 0.0;
        if clear_shoulder && shoulder_right != (wanted.shoulder == Shoulder::Right) {
            return true;
        }
        // The elbow value's sign follows the shoulder's: only a clear shoulder decides it.
        clear_shoulder
            && elbow_value.abs() > LABEL_MARGIN * self.length_scale * self.length_scale
            && (elbow_value >= 0.0) != (wanted.elbow == Elbow::Up)
    }
}

/// The first condition on the joints that fails: six of them, all revolute.
fn check_joints(model: &ArmModel) -> Result<(), IkError> {
    let not_applicable = |reason: String| IkError::NotApplicable { reason };
    if model.dof() != 6 {
        return Err(not_applicable(format!(
            "it needs 6 joints, the arm has {}",
            model.dof()
        )));
    }
    if let Some((k, joint)) = model
        .joints()
        .iter()
        .enumerate()
        .find(|(_, j)| j.kind != JointKind::Revolute)
    {
        return Err(not_applicable(format!(
            "joint {} (`{}`) is {}, all six must be revolute",
            k + 1,
            joint.name,
            joint.kind.as_str()
        )));
    }
    Ok(())
}

/// The shoulder point (where axes 1 and 2 meet) and the wrist centre (where axes 4, 5 and 6
/// meet), or the first geometric condition of [`SphericalWristIk`] that fails, lengths to
/// `tol`.
fn shoulder_and_wrist(axes: &[Axis; 6], tol: f64) -> Result<(Vector3<f64>, Vector3<f64>), IkError> {
    let not_applicable = |reason: String| IkError::NotApplicable { reason };
    let non_parallel = |i: usize, j: usize| -> Result<(), IkError> {
        let sin = axes[i].w.cross(&axes[j].w).norm();
        if sin > GEOMETRY_TOL {
            Ok(())
        } else {
            Err(not_applicable(format!(
                "axes {} and {} are parallel (sin of their angle {sin:.3e})",
                i + 1,
                j + 1
            )))
        }
    };
    non_parallel(0, 1)?;
    let (shoulder, gap12) = line_intersection(&axes[0], &axes[1]);
    if gap12 > tol {
        return Err(not_applicable(format!(
            "axes 1 and 2 do not intersect (they are {gap12:.6e} m apart)"
        )));
    }
    non_parallel(3, 4)?;
    non_parallel(4, 5)?;
    let (wrist, gap45) = line_intersection(&axes[3], &axes[4]);
    if gap45 > tol {
        return Err(not_applicable(format!(
            "no spherical wrist: axes 4 and 5 do not intersect (they are {gap45:.6e} m apart)"
        )));
    }
    let gap6 = axes[5].distance_to(&wrist);
    if gap6 > tol {
        return Err(not_applicable(format!(
            "no spherical wrist: axis 6 misses the intersection of axes 4 and 5 by {gap6:.6e} m"
        )));
    }
    if axes[2].distance_to(&wrist) <= tol {
        return Err(not_applicable(
            "the wrist centre lies on axis 3, so joint 3 cannot change the shoulder-wrist distance"
                .into(),
        ));
    }
    if axes[2].distance_to(&shoulder) <= tol {
        return Err(not_applicable(
            "axis 3 passes through the shoulder point, so joint 3 cannot change the \
             shoulder-wrist distance"
                .into(),
        ));
    }
    Ok((shoulder, wrist))
}

/// `sigma_f` and `sigma_3` of the branch definitions of [`SphericalWristIk`].
fn orientation_signs(axes: &[Axis; 6]) -> (f64, f64) {
    let w = |k: usize| axes[k].w;
    let (w1, w2, w3) = (w(0), w(1), w(2));
    let base = [Vector3::x(), Vector3::y(), Vector3::z()];
    // First reference direction with a clear dot product decides the sign.
    let orient = |v: &Vector3<f64>, refs: [Vector3<f64>; 3]| -> f64 {
        refs.iter()
            .map(|r| v.dot(r))
            .find(|d| d.abs() >= GEOMETRY_TOL)
            .map_or(1.0, sign)
    };
    let n12 = w1.cross(&w2).normalize();
    let sigma_front = orient(&n12, base);
    let sigma_up = orient(&w1, [base[2], base[0], base[1]]);
    let up = w1 * sigma_up;
    let front = n12 * sigma_front;
    let left = up.cross(&front);
    let sigma_elbow = orient(&w3, [left, up, front]);
    (sigma_front, sigma_elbow)
}

/// `q5_straight`: the `q5` in `(-pi/2, pi/2]` at which axes 4 and 6 are collinear, or closest.
fn straight_wrist(w4: &Vector3<f64>, w5: &Vector3<f64>, w6: &Vector3<f64>) -> f64 {
    // q5 at which w4 . R5(q5) w6 is extreme, the straight wrist.
    let theta_max = subproblem1(w5, w6, w4);
    let offset = w4.dot(w5) * w5.dot(w6);
    let q5_straight = if offset > GEOMETRY_TOL {
        wrap_pi(theta_max)
    } else if offset < -GEOMETRY_TOL {
        wrap_pi(theta_max + PI)
    } else {
        // Both extremes are collinear: take the one in (-pi/2, pi/2].
        let t = wrap_pi(theta_max);
        if t > PI / 2.0 {
            t - PI
        } else if t <= -PI / 2.0 {
            t + PI
        } else {
            t
        }
    };
    // DH tables in degrees leave 1e-17 rad of rounding: a straight wrist at 0 is 0.
    if q5_straight.abs() < 1e-12 {
        0.0
    } else {
        q5_straight
    }
}

/// A unit vector normal to `w6`, from the base axis least aligned with it.
fn normal_to(w6: &Vector3<f64>) -> Vector3<f64> {
    let base = [Vector3::x(), Vector3::y(), Vector3::z()];
    let least = (0..3)
        .min_by(|&i, &j| w6[i].abs().total_cmp(&w6[j].abs()))
        .unwrap_or(0);
    w6.cross(&base[least]).normalize()
}

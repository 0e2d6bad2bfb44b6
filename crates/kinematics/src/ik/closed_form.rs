//! Closed-form inverse kinematics of 6R arms with a spherical wrist, by the product of
//! exponentials and the Paden-Kahan subproblems.
//!
//! See [`SphericalWristIk`] for the method, the conditions an arm must meet and the definition of
//! the eight solution branches.

use std::f64::consts::{PI, TAU};
use std::fmt;
use std::str::FromStr;

use coop_se3::{Isometry3, Matrix3, Matrix6, Vector3, log_se3, skew};

use super::IkError;
use crate::fk::{ArmWorkspace, Frame};
use crate::model::{ArmModel, JointKind};
use crate::step::solve6;

/// Relative tolerance of the geometric conditions checked by [`SphericalWristIk::new`]: angles
/// in radians, lengths relative to the arm's size.
const GEOMETRY_TOL: f64 = 1e-9;
/// Relative tolerance on reach: a target this far (relative to the arm's size) beyond the
/// workspace boundary is still solved, at the boundary, with its true residual.
const REACH_TOL: f64 = 1e-9;
/// Below this (relative) distance of the wrist centre from axis 1, or angle between axis 6 and
/// axis 4, the arm is taken as singular and joint 1 (joint 4) is set to its hint instead of to an
/// angle made of rounding noise. Doing so costs a residual of at most about twice this.
const SINGULAR_TOL: f64 = 1e-11;
/// Residual above which the closed-form result is polished by Newton steps.
const POLISH_ABOVE: f64 = 1e-12;
/// A label value (see [`SphericalWristIk::branch_of`]; relative to the arm's size for the
/// shoulder value, a length, and to its square for the elbow value) beyond which its sign is
/// taken as settled while a raw solution is built: the label of the wrapped solution is the same
/// function at angles a multiple of `2 pi` away, which rounding moves by about `1e-15` (and
/// polishing, which follows, may not change a label).
const LABEL_MARGIN: f64 = 1e-9;

/// The wrist label of the value `sin(q5 - q5_straight)`.
fn wrist_label(value: f64) -> Wrist {
    if value <= 0.0 {
        Wrist::NoFlip
    } else {
        Wrist::Flip
    }
}

/// Which side of the shoulder the wrist centre is on (see [`SphericalWristIk`] for the exact
/// definition). On an arm without shoulder offset, `Right` reaches to the front of link 1 and
/// `Left` over its back.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Shoulder {
    /// The wrist centre is behind the shoulder plane (lefty).
    Left,
    /// The wrist centre is in front of the shoulder plane (righty).
    Right,
}

/// Which side of the shoulder-wrist line the elbow is on (see [`SphericalWristIk`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Elbow {
    /// The elbow is above the shoulder-wrist line.
    Up,
    /// The elbow is below the shoulder-wrist line.
    Down,
}

/// Sign of joint 5 from its straight position (see [`SphericalWristIk`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Wrist {
    /// `sin(q5 - q5_straight) > 0`.
    Flip,
    /// `sin(q5 - q5_straight) <= 0`.
    NoFlip,
}

impl Shoulder {
    /// `"left"` or `"right"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Shoulder::Left => "left",
            Shoulder::Right => "right",
        }
    }
}

impl Elbow {
    /// `"up"` or `"down"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Elbow::Up => "up",
            Elbow::Down => "down",
        }
    }
}

impl Wrist {
    /// `"flip"` or `"noflip"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Wrist::Flip => "flip",
            Wrist::NoFlip => "noflip",
        }
    }
}

impl fmt::Display for Shoulder {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl fmt::Display for Elbow {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl fmt::Display for Wrist {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One of the (up to) eight solution branches of a 6R arm with a spherical wrist: shoulder,
/// elbow and wrist configuration, as defined in [`SphericalWristIk`].
///
/// Written and parsed as `shoulder-elbow-wrist`, e.g. `right-up-noflip`. Parsing ignores case and
/// also takes the one-letter forms `r-u-n` and `run` (`l`/`r`, `u`/`d`, `n`/`f`, the letters of
/// Corke's toolbox, with the same meaning for the PUMA 560, see [`SphericalWristIk`]).
///
/// ```
/// use coop_kinematics::ik::{Branch, Elbow, Shoulder, Wrist};
/// let branch: Branch = "left-up-flip".parse().unwrap();
/// assert_eq!(branch, Branch { shoulder: Shoulder::Left, elbow: Elbow::Up, wrist: Wrist::Flip });
/// assert_eq!(branch.to_string(), "left-up-flip");
/// assert_eq!("R-D-N".parse::<Branch>().unwrap().to_string(), "right-down-noflip");
/// assert_eq!(Branch::ALL[branch.index()], branch);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Branch {
    /// Shoulder configuration.
    pub shoulder: Shoulder,
    /// Elbow configuration.
    pub elbow: Elbow,
    /// Wrist configuration.
    pub wrist: Wrist,
}

impl Branch {
    /// The eight branches, in the order [`SphericalWristIk::solve`] returns them: right before
    /// left, up before down, noflip before flip.
    pub const ALL: [Branch; 8] = {
        use Elbow::{Down, Up};
        use Shoulder::{Left, Right};
        use Wrist::{Flip, NoFlip};
        [
            Branch {
                shoulder: Right,
                elbow: Up,
                wrist: NoFlip,
            },
            Branch {
                shoulder: Right,
                elbow: Up,
                wrist: Flip,
            },
            Branch {
                shoulder: Right,
                elbow: Down,
                wrist: NoFlip,
            },
            Branch {
                shoulder: Right,
                elbow: Down,
                wrist: Flip,
            },
            Branch {
                shoulder: Left,
                elbow: Up,
                wrist: NoFlip,
            },
            Branch {
                shoulder: Left,
                elbow: Up,
                wrist: Flip,
            },
            Branch {
                shoulder: Left,
                elbow: Down,
                wrist: NoFlip,
            },
            Branch {
                shoulder: Left,
                elbow: Down,
                wrist: Flip,
            },
        ]
    };

    /// Position of this branch in [`Branch::ALL`].
    pub fn index(self) -> usize {
        let shoulder = match self.shoulder {
            Shoulder::Right => 0,
            Shoulder::Left => 4,
        };
        let elbow = match self.elbow {
            Elbow::Up => 0,
            Elbow::Down => 2,
        };
        let wrist = match self.wrist {
            Wrist::NoFlip => 0,
            Wrist::Flip => 1,
        };
        shoulder + elbow + wrist
    }
}

impl fmt::Display for Branch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}-{}-{}", self.shoulder, self.elbow, self.wrist)
    }
}

impl FromStr for Branch {
    /// A message naming the text and the accepted forms.
    type Err = String;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let lower = text.trim().to_ascii_lowercase();
        let parts: Vec<&str> = if lower.contains('-') {
            lower.split('-').collect()
        } else if lower.len() == 3 && lower.is_ascii() {
            vec![&lower[0..1], &lower[1..2], &lower[2..3]]
        } else {
            Vec::new()
        };
        let bad = || {
            format!(
                "`{text}` is not an IK branch: expected shoulder-elbow-wrist, \
                 (left|right)-(up|down)-(noflip|flip), e.g. `right-up-noflip`, `r-u-n` or `run`"
            )
        };
        let [shoulder, elbow, wrist] = parts.as_slice() else {
            return Err(bad());
        };
        let shoulder = match *shoulder {
            "right" | "r" => Shoulder::Right,
            "left" | "l" => Shoulder::Left,
            _ => return Err(bad()),
        };
        let elbow = match *elbow {
            "up" | "u" => Elbow::Up,
            "down" | "d" => Elbow::Down,
            _ => return Err(bad()),
        };
        let wrist = match *wrist {
            "noflip" | "n" => Wrist::NoFlip,
            "flip" | "f" => Wrist::Flip,
            _ => return Err(bad()),
        };
        Ok(Branch {
            shoulder,
            elbow,
            wrist,
        })
    }
}

/// One closed-form solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BranchSolution {
    /// Joint angles (rad), each wrapped into its joint limits when a multiple of `2 pi` allows,
    /// else into `(-pi, pi]`.
    pub q: [f64; 6],
    /// The branch of `q` (what [`SphericalWristIk::branch_of`] returns for it).
    pub branch: Branch,
    /// `|log(base_from_tool(q)^-1 target)|` by the model's forward kinematics.
    pub residual: f64,
    /// `true` when every `q[k]` is inside joint `k`'s position limits.
    pub within_limits: bool,
}

/// A joint axis: unit direction `w` through point `p` (base frame, `q = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Axis {
    w: Vector3<f64>,
    p: Vector3<f64>,
}

impl Axis {
    /// Rotation matrix of `exp([S] angle)`.
    fn rotation(&self, angle: f64) -> Matrix3<f64> {
        rotation_about(&self.w, angle)
    }

    /// `exp([S] angle) x` for a point `x`.
    fn apply(&self, angle: f64, x: &Vector3<f64>) -> Vector3<f64> {
        self.rotation(angle) * (x - self.p) + self.p
    }

    /// Distance of the point `x` from this axis.
    fn distance_to(&self, x: &Vector3<f64>) -> f64 {
        let d = x - self.p;
        (d - self.w * self.w.dot(&d)).norm()
    }
}

/// Rodrigues: rotation by `angle` about the unit vector `w`.
fn rotation_about(w: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    let k = skew(w);
    Matrix3::identity() + k * s + k * k * (1.0 - c)
}

/// `x` wrapped into `(-pi, pi]`.
fn wrap_pi(x: f64) -> f64 {
    let y = x.rem_euclid(TAU);
    if y > PI { y - TAU } else { y }
}

/// `+1` for `x >= 0`, else `-1`.
fn sign(x: f64) -> f64 {
    if x >= 0.0 { 1.0 } else { -1.0 }
}

/// Paden-Kahan subproblem 1: the angle `theta` that turns `u` about the unit axis `w` closest to
/// `v` (exact when `w.u = w.v` and the projections have equal length). `atan2(0, 0) = 0` when
/// either vector lies on the axis.
fn subproblem1(w: &Vector3<f64>, u: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
    let up = u - w * w.dot(u);
    let vp = v - w * w.dot(v);
    f64::atan2(w.dot(&up.cross(&vp)), up.dot(&vp))
}

/// Result of subproblem 2: the two solutions `(theta1, theta2)` (equal when the circles touch).
#[derive(Clone, Copy, Debug)]
struct Sp2 {
    solutions: [(f64, f64); 2],
}

/// Paden-Kahan subproblem 2 on two intersecting axes through the origin (`u`, `v` relative to
/// the intersection point): `R(w1, theta1) R(w2, theta2) u = v`.
///
/// With `z = R(w2, theta2) u = R(w1, -theta1) v = alpha w1 + beta w2 + gamma (w1 x w2)`, returns
/// the two signs of `gamma`, or `Err(shortfall)` when `gamma^2 |w1 x w2|^2 < -slack` (no circle
/// intersection; `shortfall` is `sqrt(-gamma^2) |w1 x w2|`, a length). `w1 x w2 != 0` is a
/// precondition.
fn subproblem2(
    w1: &Vector3<f64>,
    w2: &Vector3<f64>,
    u: &Vector3<f64>,
    v: &Vector3<f64>,
    slack: f64,
) -> Result<Sp2, f64> {
    let c12 = w1.dot(w2);
    let n = w1.cross(w2);
    let n2 = n.norm_squared();
    let a = w1.dot(v);
    let b = w2.dot(u);
    let alpha = (a - c12 * b) / n2;
    let beta = (b - c12 * a) / n2;
    let in_plane = alpha * w1 + beta * w2;
    // z must lie on the circle of v about w1 (radius r1) and on that of u about w2 (radius r2).
    // Its distance from axis 1 is |beta (w2 - c12 w1) + gamma n|, so
    //   |gamma n|^2 = r1^2 - beta^2 |n|^2 = r2^2 - alpha^2 |n|^2.
    // Use the smaller circle: when it shrinks to a point (the wrist centre on axis 1, axes 4 and 6
    // collinear) the radius is then exact instead of a difference of squares of rounded norms,
    // which would turn 1e-16 of rounding into a 1e-8 error through the square root.
    let r1 = (v - w1 * a).norm_squared();
    let r2 = (u - w2 * b).norm_squared();
    let gamma_n2 = if r1 <= r2 {
        r1 - beta * beta * n2
    } else {
        r2 - alpha * alpha * n2
    };
    if gamma_n2 < -slack {
        return Err((-gamma_n2).sqrt());
    }
    let gamma = gamma_n2.max(0.0).sqrt() / n2.sqrt();
    let mut solutions = [(0.0, 0.0); 2];
    for (solution, sgn) in solutions.iter_mut().zip([1.0, -1.0]) {
        let z = in_plane + n * (sgn * gamma);
        let theta2 = subproblem1(w2, u, &z);
        let theta1 = subproblem1(w1, &z, v);
        *solution = (theta1, theta2);
    }
    Ok(Sp2 { solutions })
}

/// Closest points of two non-parallel lines; returns their midpoint and the distance between them.
fn line_intersection(a: &Axis, b: &Axis) -> (Vector3<f64>, f64) {
    let n = a.w.cross(&b.w);
    let n2 = n.norm_squared();
    let d = b.p - a.p;
    let ta = d.cross(&b.w).dot(&n) / n2;
    let tb = d.cross(&a.w).dot(&n) / n2;
    let pa = a.p + a.w * ta;
    let pb = b.p + b.w * tb;
    ((pa + pb) * 0.5, (pa - pb).norm())
}

/// Joints whose value is free at a singularity: taken from a reference when there is one.
#[derive(Clone, Copy, Debug, Default)]
struct Hints {
    q1: f64,
    q4: f64,
}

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
    /// solve (each plan's Step 0), and a copy of the model cost more than the solve's
    /// subproblems.
    model: &'m ArmModel,
    axes: [Axis; 6],
    /// Home tool pose `M` as rotation and translation.
    home_r: Matrix3<f64>,
    home_t: Vector3<f64>,
    shoulder: Vector3<f64>,
    wrist: Vector3<f64>,
    /// A unit vector normal to `w6` (for `q6`).
    normal6: Vector3<f64>,
    q5_straight: f64,
    sigma_front: f64,
    sigma_elbow: f64,
    length_scale: f64,
}

impl<'m> SphericalWristIk<'m> {
    /// Precomputes the closed form for `model`, or [`IkError::NotApplicable`] naming the first
    /// condition (see [`SphericalWristIk`]) the arm fails.
    pub fn new(model: &'m ArmModel) -> Result<Self, IkError> {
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
        let tol = GEOMETRY_TOL * length_scale;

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

        let w = |k: usize| axes[k].w;
        let (w1, w2, w3, w4, w5, w6) = (w(0), w(1), w(2), w(3), w(4), w(5));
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

        // q5 at which w4 . R5(q5) w6 is extreme, the straight wrist.
        let theta_max = subproblem1(&w5, &w6, &w4);
        let offset = w4.dot(&w5) * w5.dot(&w6);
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
        let q5_straight = if q5_straight.abs() < 1e-12 {
            0.0
        } else {
            q5_straight
        };

        let least = (0..3)
            .min_by(|&i, &j| w6[i].abs().total_cmp(&w6[j].abs()))
            .unwrap_or(0);
        let normal6 = w6.cross(&base[least]).normalize();

        Ok(Self {
            model,
            axes,
            home_r,
            home_t,
            shoulder,
            wrist,
            normal6,
            q5_straight,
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
    fn clearly_not_arm_branch(&self, r2: &Matrix3<f64>, c3: &Vector3<f64>, wanted: Branch) -> bool {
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

    /// Every solution for `base_from_tool` (up to 8, one per branch, in the order of
    /// [`Branch::ALL`]), whether within the joint limits or not ([`BranchSolution::within_limits`]).
    ///
    /// Errors: [`IkError::NonFiniteTarget`], or [`IkError::Unreachable`] when no configuration
    /// reaches the target (the reason gives the distances).
    pub fn solve(&self, base_from_tool: &Isometry3<f64>) -> Result<Vec<BranchSolution>, IkError> {
        self.solve_with(base_from_tool, Hints::default(), None)
    }

    /// The solution of one branch, within the joint limits or not.
    ///
    /// Errors as [`solve`](Self::solve), and [`IkError::NoSolution`] when the target is reachable
    /// but not in this branch (at a singularity, where it coincides with another branch, or on an
    /// arm whose geometry leaves out some branches).
    pub fn solve_branch(
        &self,
        base_from_tool: &Isometry3<f64>,
        branch: Branch,
    ) -> Result<BranchSolution, IkError> {
        let mut solutions = self.solve_with(base_from_tool, Hints::default(), Some(branch))?;
        match solutions.pop() {
            Some(solution) => Ok(solution),
            None => {
                let found: Vec<String> = self
                    .solve(base_from_tool)?
                    .iter()
                    .map(|s| s.branch.to_string())
                    .collect();
                Err(IkError::NoSolution {
                    reason: format!(
                        "in branch {branch}: the target is reached only in branches {}",
                        found.join(", ")
                    ),
                })
            }
        }
    }

    /// The solution within the joint limits nearest to `q_reference` (Euclidean joint distance),
    /// each angle shifted by the multiple of `2 pi` that brings it closest to the reference while
    /// inside its limits. At a singularity the free joint (1 or 4) takes the reference's value.
    ///
    /// Errors as [`solve`](Self::solve), [`IkError::JointVector`] for a reference that is not 6
    /// finite values, and [`IkError::NoSolution`] when every solution is outside the limits.
    pub fn solve_nearest(
        &self,
        base_from_tool: &Isometry3<f64>,
        q_reference: &[f64],
    ) -> Result<BranchSolution, IkError> {
        self.model.check_joint_vector(q_reference)?;
        let hints = Hints {
            q1: q_reference[0],
            q4: q_reference[3],
        };
        let solutions = self.solve_with(base_from_tool, hints, None)?;
        let count = solutions.len();
        let mut best: Option<(f64, BranchSolution)> = None;
        for solution in solutions {
            let mut q = solution.q;
            let mut fits = true;
            for ((qk, joint), &reference) in q.iter_mut().zip(self.model.joints()).zip(q_reference)
            {
                let limits = &joint.limits;
                // The shift of 2 pi k nearest to the reference, then the nearest inside the limits.
                let base = *qk + TAU * ((reference - *qk) / TAU).round();
                let candidate = [0.0, TAU, -TAU, 2.0 * TAU, -2.0 * TAU]
                    .iter()
                    .map(|shift| base + shift)
                    .filter(|x| limits.contains(*x))
                    .min_by(|a, b| (a - reference).abs().total_cmp(&(b - reference).abs()));
                match candidate {
                    Some(x) => *qk = x,
                    None => {
                        fits = false;
                        break;
                    }
                }
            }
            if !fits {
                continue;
            }
            let distance = q
                .iter()
                .zip(q_reference)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>();
            if best.as_ref().is_none_or(|(d, _)| distance < *d) {
                best = Some((
                    distance,
                    BranchSolution {
                        q,
                        within_limits: true,
                        ..solution
                    },
                ));
            }
        }
        match best {
            Some((_, solution)) => Ok(solution),
            None => Err(IkError::NoSolution {
                reason: format!("within the joint limits: all {count} solutions are outside them"),
            }),
        }
    }

    /// The solutions of `solve`, or with `only` those of that branch (none or one): a solution's
    /// label is read off its raw configuration (wrapped into the limits) before the residual,
    /// the costly part, is measured ([`finish`](Self::finish) keeps the label), so the other
    /// branches cost only their subproblems.
    fn solve_with(
        &self,
        base_from_tool: &Isometry3<f64>,
        hints: Hints,
        only: Option<Branch>,
    ) -> Result<Vec<BranchSolution>, IkError> {
        let finite = base_from_tool
            .translation
            .vector
            .iter()
            .all(|x| x.is_finite())
            && base_from_tool.rotation.coords.iter().all(|x| x.is_finite());
        if !finite {
            return Err(IkError::NonFiniteTarget);
        }
        let raw = self.raw_solutions(base_from_tool, hints, only)?;

        let mut ws = ArmWorkspace::new(self.model);
        let mut solutions: Vec<BranchSolution> = Vec::with_capacity(raw.len());
        for (mut q, singular) in raw {
            self.wrap_into_limits(&mut q);
            let branch = self.branch_of(&q);
            if only.is_some_and(|wanted| wanted != branch) {
                continue;
            }
            let solution = self.finish(&mut ws, base_from_tool, q, branch, !singular);
            match solutions.iter_mut().find(|s| s.branch == solution.branch) {
                // Two solutions with one label: they coincide (a singularity); keep the better.
                Some(existing) => {
                    if solution.residual < existing.residual {
                        *existing = solution;
                    }
                }
                None => solutions.push(solution),
            }
        }
        solutions.sort_by_key(|s| s.branch.index());
        Ok(solutions)
    }

    /// The unwrapped subproblem solutions (up to 8), each with `true` when a free joint was set
    /// to its hint (a singular solution, not to be polished). With `only`, the solutions whose
    /// label clearly differs are left out as soon as it is known (the shoulder and elbow labels
    /// after step 3, the wrist label after step 4), so that the wrist of the other branches is
    /// not solved; "clearly" is a margin far above the rounding by which
    /// [`branch_of`](Self::branch_of) of the wrapped solution can differ, so the solutions kept
    /// include every one that [`solve_with`](Self::solve_with) would label `only`. When that
    /// leaves none, the result is empty, not an error.
    fn raw_solutions(
        &self,
        target: &Isometry3<f64>,
        hints: Hints,
        only: Option<Branch>,
    ) -> Result<Vec<([f64; 6], bool)>, IkError> {
        let [a1, a2, a3, a4, a5, a6] = &self.axes;
        let s = self.shoulder;
        let scale = self.length_scale;

        // T M^-1.
        let target_r = target.rotation.to_rotation_matrix().into_inner();
        let tm_r = target_r * self.home_r.transpose();
        let tm_t = target.translation.vector - tm_r * self.home_t;
        let wrist_target = tm_r * self.wrist + tm_t;
        let v = wrist_target - s;
        let distance = v.norm();

        // Step 2, subproblem 3 on axis 3: |R3(q3)(c - p3) + p3 - s| = distance.
        let w3 = a3.w;
        let cp = self.wrist - a3.p;
        let sp = s - a3.p;
        let u3 = cp - w3 * w3.dot(&cp);
        let v3 = sp - w3 * w3.dot(&sp);
        let h = w3.dot(&(self.wrist - s));
        let (ru, rv) = (u3.norm(), v3.norm());
        let d_min = (h * h + (ru - rv) * (ru - rv)).sqrt();
        let d_max = (h * h + (ru + rv) * (ru + rv)).sqrt();
        let reach_tol = REACH_TOL * scale;
        if distance > d_max + reach_tol || distance < d_min - reach_tol {
            return Err(IkError::Unreachable {
                reason: format!(
                    "the wrist centre would be at ({:.4}, {:.4}, {:.4}), {distance:.6} m from the \
                     shoulder point; joint 3 only gives distances from {d_min:.6} to {d_max:.6} m",
                    wrist_target.x, wrist_target.y, wrist_target.z
                ),
            });
        }
        let planar2 = (distance * distance - h * h).max(0.0);
        let cos_phi = ((ru * ru + rv * rv - planar2) / (2.0 * ru * rv)).clamp(-1.0, 1.0);
        let phi = cos_phi.acos();
        let theta0 = f64::atan2(w3.dot(&u3.cross(&v3)), u3.dot(&v3));
        let q3s = [theta0 - phi, theta0 + phi];

        let mut raw = Vec::with_capacity(8);
        // Whether `only` left out a solution (then no solution left is no error here: the
        // caller tells apart an unreachable target from a missing branch).
        let mut pruned = false;
        let mut shortfall = f64::INFINITY;
        let mut orientation_shortfall = f64::INFINITY;
        let on_axis1 = a1.distance_to(&wrist_target) <= SINGULAR_TOL * scale;
        for q3 in q3s {
            // Step 3, subproblem 2 on axes 1 and 2 through s.
            let u = a3.apply(q3, &self.wrist) - s;
            let slack = 2.0 * reach_tol * u.norm().max(distance);
            let shoulder = match subproblem2(&a1.w, &a2.w, &u, &v, slack) {
                Ok(sp2) => sp2,
                Err(miss) => {
                    shortfall = shortfall.min(miss);
                    continue;
                }
            };
            let r3 = a3.rotation(q3);
            for (q1, q2) in shoulder.solutions {
                let q1 = if on_axis1 { hints.q1 } else { q1 };
                let r2 = a2.rotation(q2);
                if let Some(wanted) = only
                    && self.clearly_not_arm_branch(&r2, &u, wanted)
                {
                    pruned = true;
                    continue;
                }
                // Step 4: the wrist rotation R = (R1 R2 R3)^T (T M^-1).
                let r123 = a1.rotation(q1) * r2 * r3;
                let r = r123.transpose() * tm_r;
                let v6 = r * a6.w;
                let wrist = match subproblem2(&a4.w, &a5.w, &a6.w, &v6, 2.0 * REACH_TOL) {
                    Ok(sp2) => sp2,
                    Err(miss) => {
                        orientation_shortfall = orientation_shortfall.min(miss);
                        continue;
                    }
                };
                let singular = v6.cross(&a4.w).norm() <= SINGULAR_TOL;
                for (q4, q5) in wrist.solutions {
                    let (q4, q5) = if singular {
                        let z = a4.rotation(hints.q4).transpose() * v6;
                        (hints.q4, subproblem1(&a5.w, &a6.w, &z))
                    } else {
                        (q4, q5)
                    };
                    if let Some(wanted) = only {
                        let value = (q5 - self.q5_straight).sin();
                        if value.abs() > LABEL_MARGIN && wrist_label(value) != wanted.wrist {
                            pruned = true;
                            continue;
                        }
                    }
                    let r6 = (a4.rotation(q4) * a5.rotation(q5)).transpose() * r;
                    let q6 = subproblem1(&a6.w, &self.normal6, &(r6 * self.normal6));
                    raw.push(([q1, q2, q3, q4, q5, q6], on_axis1 || singular));
                }
            }
        }
        if raw.is_empty() && !pruned {
            let reason = if shortfall.is_finite() {
                format!(
                    "joints 1 and 2 cannot bring the wrist centre to ({:.4}, {:.4}, {:.4}) with \
                     either elbow solution (q3 = {:.6} or {:.6} rad); it misses by {shortfall:.3e} m",
                    wrist_target.x, wrist_target.y, wrist_target.z, q3s[0], q3s[1]
                )
            } else {
                format!(
                    "the wrist cannot turn axis 6 to the target direction (misses by \
                     {orientation_shortfall:.3e} rad)"
                )
            };
            return Err(IkError::Unreachable { reason });
        }
        Ok(raw)
    }

    /// Measures (and if needed and allowed, polishes) one raw solution, wrapped into the limits,
    /// of label `branch` (its [`branch_of`](Self::branch_of)). A polishing step that would change
    /// the label is refused: that only happens within rounding of a singularity, where two
    /// branches meet, and the label must stay the one [`solve_branch`](Self::solve_branch)
    /// picked the raw solution by. So the returned `q` has label `branch`, and its residual is
    /// that of `q` as returned (wrapped).
    fn finish(
        &self,
        ws: &mut ArmWorkspace,
        target: &Isometry3<f64>,
        wrapped: [f64; 6],
        branch: Branch,
        polish: bool,
    ) -> BranchSolution {
        let mut q = wrapped;
        let mut residual = self.residual(ws, &q, target);
        let mut steps = 0;
        while polish && residual > POLISH_ABOVE && steps < 2 {
            steps += 1;
            let Some(mut trial) = self.newton_step(ws, &q, target) else {
                break;
            };
            self.wrap_into_limits(&mut trial);
            let trial_residual = self.residual(ws, &trial, target);
            if trial_residual < residual && self.branch_of(&trial) == branch {
                q = trial;
                residual = trial_residual;
            } else {
                break;
            }
        }
        BranchSolution {
            q,
            branch,
            residual,
            within_limits: self.model.within_limits(&q),
        }
    }

    fn wrap_into_limits(&self, q: &mut [f64; 6]) {
        for (qk, joint) in q.iter_mut().zip(self.model.joints()) {
            let wrapped = wrap_pi(*qk);
            *qk = [0.0, TAU, -TAU, 2.0 * TAU, -2.0 * TAU]
                .iter()
                .map(|shift| wrapped + shift)
                .find(|x| joint.limits.contains(*x))
                .unwrap_or(wrapped);
        }
    }

    fn residual(&self, ws: &mut ArmWorkspace, q: &[f64; 6], target: &Isometry3<f64>) -> f64 {
        // q is 6 finite angles (from atan2), so the model's checks pass.
        self.model
            .pose_residual(ws, q, target)
            .unwrap_or(f64::INFINITY)
    }

    /// `q + J_body^-1 log(T(q)^-1 target)`, or `None` at a singular Jacobian.
    fn newton_step(
        &self,
        ws: &mut ArmWorkspace,
        q: &[f64; 6],
        target: &Isometry3<f64>,
    ) -> Option<[f64; 6]> {
        let reached = self.model.jacobian(ws, q, Frame::Body).ok()?;
        let error = log_se3(&(reached.inverse() * target)).to_vector6();
        let j: Matrix6<f64> = ws.jacobian().fixed_columns::<6>(0).into_owned();
        let dq = solve6(&j, &error).ok()?;
        let mut next = *q;
        for (qk, d) in next.iter_mut().zip(dq.iter()) {
            *qk += d;
        }
        next.iter().all(|x| x.is_finite()).then_some(next)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subproblem2_recovers_angles() {
        let w1 = Vector3::new(0.0, 0.0, 1.0);
        let w2 = Vector3::new(0.3, 1.0, 0.2).normalize();
        let u = Vector3::new(0.4, -0.2, 0.7);
        let (t1, t2) = (0.7, -1.9);
        let v = rotation_about(&w1, t1) * rotation_about(&w2, t2) * u;
        let sp2 = subproblem2(&w1, &w2, &u, &v, 1e-12).unwrap();
        assert!(
            sp2.solutions.iter().any(|&(a, b)| {
                (wrap_pi(a - t1)).abs() < 1e-12 && (wrap_pi(b - t2)).abs() < 1e-12
            })
        );
        for (a, b) in sp2.solutions {
            let reached = rotation_about(&w1, a) * rotation_about(&w2, b) * u;
            assert!((reached - v).norm() < 1e-12);
        }
    }

    #[test]
    fn wrap_pi_range() {
        assert_eq!(wrap_pi(PI), PI);
        assert_eq!(wrap_pi(-PI), PI);
        assert!((wrap_pi(3.0 * PI + 0.1) - (-PI + 0.1)).abs() < 1e-12);
        assert!((wrap_pi(-0.3) + 0.3).abs() < 1e-15);
    }
}

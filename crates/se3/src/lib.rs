//! SE(3) algebra for cooperative multi-arm motion planning.
//!
//! This crate builds on nalgebra's [`Isometry3`], [`UnitQuaternion`] and [`Rotation3`] and adds
//! what the differential planner of Sec. 3 of the paper needs: a [`Twist`] in the paper's order,
//! exp and log on SO(3) and SE(3) that stay accurate near angle 0 and near pi, the 6x6 adjoint, and
//! the paper's motion decomposition (eq. 12) and interpolation (eq. 9).
//!
//! # Conventions (the whole workspace keeps these)
//!
//! **Units.** Metres, radians, seconds. Degrees appear only in file fields whose name ends in
//! `_deg`, never in this API.
//!
//! **Poses.** A pose named `a_from_b` is the isometry that maps coordinates in frame `b` to frame
//! `a`:
//!
//! ```text
//! point_in_a = a_from_b * point_in_b,        a_from_c = a_from_b * b_from_c.
//! ```
//!
//! As a 4x4 matrix, `a_from_b = [R t; 0 1]`, where the columns of `R` are the axes of `b` and `t`
//! its origin, both written in `a` (the paper's `[n o a p]` of eq. 1).
//!
//! **Twists.** A twist is the 6-vector `xi = [v; w] = [dx, dy, dz, dphi_x, dphi_y, dphi_z]`, linear
//! part first, in the order of the paper's vector `D` (Sec. 3.2). Its hat is the 4x4 differential
//! matrix of eq. (15b):
//!
//! ```text
//!            [  0   -w_z   w_y   v_x ]
//! hat(xi) =  [ w_z    0   -w_x   v_y ]        vee(hat(xi)) = xi.
//!            [-w_y   w_x    0    v_z ]
//!            [  0     0     0     0  ]
//! ```
//!
//! **Perturbation side.** A *body* twist (tool frame, what the paper uses, eq. 15a and 16a)
//! perturbs on the right, a *spatial* twist (base or world frame) on the left:
//!
//! ```text
//! T(t + dt) = T(t) (I + hat(xi_body)),       T(t + dt) = (I + hat(xi_spatial)) T(t),
//! xi_spatial = Ad(T) xi_body.
//! ```
//!
//! For finite steps the same relations hold with `exp(hat(xi))` in place of `I + hat(xi)`.
//!
//! **Exponential and logarithm.** With `theta = |w|`, `W = hat(w)` (the 3x3 skew matrix):
//!
//! ```text
//! exp_so3(w) = I + sin(theta)/theta W + (1 - cos(theta))/theta^2 W^2         (Rodrigues)
//! exp_se3([v; w]) = [exp_so3(w)  V(w) v; 0 1],
//! V(w) = I + (1 - cos(theta))/theta^2 W + (theta - sin(theta))/theta^3 W^2,
//! ```
//!
//! and [`log_so3`] / [`log_se3`] invert them with the rotation angle in `[0, pi]`. Every
//! coefficient switches to its Taylor series near `theta = 0`; the rotation log goes through a unit
//! quaternion and `atan2`, so it keeps full precision near `theta = pi`, where the trace formula of
//! eq. (12b) loses half the digits.
//!
//! **Adjoint.** For `T = [R t; 0 1]` and twists in `[v; w]` order:
//!
//! ```text
//! Ad(T) = [ R   hat(t) R ]        Ad(T1 T2) = Ad(T1) Ad(T2),   T exp(xi) T^-1 = exp(Ad(T) xi).
//!         [ 0       R    ]
//! ```
//!
//! # Example
//!
//! ```
//! use approx::assert_relative_eq;
//! use coop_se3::{Twist, exp_se3, log_se3};
//! use nalgebra::Vector3;
//!
//! let xi = Twist::new(Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.0, 0.0, 1.0));
//! let tool_from_moved_tool = exp_se3(&xi);
//! assert_relative_eq!(log_se3(&tool_from_moved_tool).to_vector6(), xi.to_vector6(), epsilon = 1e-14);
//! ```

#![deny(missing_docs)]

mod adjoint;
mod exp_log;
mod matrix;
mod motion;
mod twist;

pub use adjoint::{adjoint, adjoint_inverse, transform_twist};
pub use exp_log::{
    exp_se3, exp_so3, inverse_left_jacobian_coefficient, left_jacobian_so3, log_se3, log_so3, skew,
    unskew,
};
pub use matrix::{NotRigid, isometry_from_matrix4, rotation_from_matrix3};
pub use motion::MotionDecomposition;
pub use nalgebra::{
    Isometry3, Matrix3, Matrix4, Matrix6, Rotation3, Translation3, Unit, UnitQuaternion, Vector3,
    Vector6,
};
pub use twist::Twist;

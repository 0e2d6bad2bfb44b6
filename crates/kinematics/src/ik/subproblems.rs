//! The geometry the closed form is made of: joint axes as lines, Rodrigues' rotation, and the
//! Paden-Kahan subproblems 1 and 2 (Murray, Li and Sastry, "A Mathematical Introduction to
//! Robotic Manipulation", CRC 1994, Ch. 3).

use std::f64::consts::{PI, TAU};

use coop_se3::{Matrix3, Vector3, skew};

/// A joint axis: unit direction `w` through point `p` (base frame, `q = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Axis {
    pub(super) w: Vector3<f64>,
    pub(super) p: Vector3<f64>,
}

impl Axis {
    /// Rotation matrix of `exp([S] angle)`.
    pub(super) fn rotation(&self, angle: f64) -> Matrix3<f64> {
        rotation_about(&self.w, angle)
    }

    /// `exp([S] angle) x` for a point `x`.
    pub(super) fn apply(&self, angle: f64, x: &Vector3<f64>) -> Vector3<f64> {
        self.rotation(angle) * (x - self.p) + self.p
    }

    /// Distance of the point `x` from this axis.
    pub(super) fn distance_to(&self, x: &Vector3<f64>) -> f64 {
        let d = x - self.p;
        (d - self.w * self.w.dot(&d)).norm()
    }
}

/// Rodrigues: rotation by `angle` about the unit vector `w`.
pub(super) fn rotation_about(w: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    let k = skew(w);
    Matrix3::identity() + k * s + k * k * (1.0 - c)
}

/// `x` wrapped into `(-pi, pi]`.
pub(super) fn wrap_pi(x: f64) -> f64 {
    let y = x.rem_euclid(TAU);
    if y > PI { y - TAU } else { y }
}

/// `+1` for `x >= 0`, else `-1`.
pub(super) fn sign(x: f64) -> f64 {
    if x >= 0.0 { 1.0 } else { -1.0 }
}

/// Paden-Kahan subproblem 1: the angle `theta` that turns `u` about the unit axis `w` closest to
/// `v` (exact when `w.u = w.v` and the projections have equal length). `atan2(0, 0) = 0` when
/// either vector lies on the axis.
pub(super) fn subproblem1(w: &Vector3<f64>, u: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
    let up = u - w * w.dot(u);
    let vp = v - w * w.dot(v);
    f64::atan2(w.dot(&up.cross(&vp)), up.dot(&vp))
}

/// Result of subproblem 2: the two solutions `(theta1, theta2)` (equal when the circles touch).
#[derive(Clone, Copy, Debug)]
pub(super) struct Sp2 {
    pub(super) solutions: [(f64, f64); 2],
}

/// Paden-Kahan subproblem 2 on two intersecting axes through the origin (`u`, `v` relative to
/// the intersection point): `R(w1, theta1) R(w2, theta2) u = v`.
///
/// With `z = R(w2, theta2) u = R(w1, -theta1) v = alpha w1 + beta w2 + gamma (w1 x w2)`, returns
/// the two signs of `gamma`, or `Err(shortfall)` when `gamma^2 |w1 x w2|^2 < -slack` (no circle
/// intersection; `shortfall` is `sqrt(-gamma^2) |w1 x w2|`, a length). `w1 x w2 != 0` is a
/// precondition.
pub(super) fn subproblem2(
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
pub(super) fn line_intersection(a: &Axis, b: &Axis) -> (Vector3<f64>, f64) {
    let n = a.w.cross(&b.w);
    let n2 = n.norm_squared();
    let d = b.p - a.p;
    let ta = d.cross(&b.w).dot(&n) / n2;
    let tb = d.cross(&a.w).dot(&n) / n2;
    let pa = a.p + a.w * ta;
    let pb = b.p + b.w * tb;
    ((pa + pb) * 0.5, (pa - pb).norm())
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

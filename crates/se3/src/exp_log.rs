//! Exponential and logarithm on SO(3) and SE(3), accurate near angle 0 and near pi.

use nalgebra::{Isometry3, Matrix3, Quaternion, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::Twist;

/// Below this angle the coefficients with cancellation, `(theta - sin)/theta^3` and the one of
/// `V^-1`, are evaluated by their Taylor series. The first omitted term is below
/// `theta^8 / 4e7 < 3e-16` here, while the closed forms lose `eps / theta^2` to cancellation.
const SERIES_ANGLE: f64 = 0.1;

/// The skew-symmetric matrix `hat(w)` with `hat(w) x = w x x`.
///
/// ```
/// use coop_se3::skew;
/// use nalgebra::Vector3;
/// let (w, x) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(-1.0, 0.5, 2.0));
/// assert_eq!(skew(&w) * x, w.cross(&x));
/// ```
pub fn skew(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// The vector of the skew part of `m`: `unskew(skew(w)) = w`, and the symmetric part of `m` is
/// ignored (`unskew(m) = vee((m - m^T) / 2)`).
pub fn unskew(m: &Matrix3<f64>) -> Vector3<f64> {
    0.5 * Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    )
}

/// `sin(x)/x`, exact to rounding at every x (the series is used where `x^4/120` is below eps).
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// `sin(theta)/theta`, `(1 - cos(theta))/theta^2`, `(theta - sin(theta))/theta^3`.
fn rodrigues_coefficients(theta: f64) -> (f64, f64, f64) {
    let half_sinc = sinc(0.5 * theta);
    // (1 - cos)/theta^2 = 2 sin^2(theta/2)/theta^2: no cancellation at any angle.
    let b = 0.5 * half_sinc * half_sinc;
    let t2 = theta * theta;
    let c = if theta < SERIES_ANGLE {
        1.0 / 6.0 - t2 / 120.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0))
    } else {
        (theta - theta.sin()) / (t2 * theta)
    };
    (sinc(theta), b, c)
}

/// The rotation `exp(hat(w))`: a rotation by `|w|` about `w / |w|` (Rodrigues' formula).
///
/// Exact to rounding for every `w`, including `w = 0`.
///
/// ```
/// use approx::assert_relative_eq;
/// use coop_se3::exp_so3;
/// use nalgebra::{Rotation3, Vector3};
/// let w = Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2);
/// assert_relative_eq!(exp_so3(&w), Rotation3::from_axis_angle(&Vector3::z_axis(), w.z), epsilon = 1e-15);
/// ```
pub fn exp_so3(w: &Vector3<f64>) -> Rotation3<f64> {
    let theta = w.norm();
    let (a, b, _) = rodrigues_coefficients(theta);
    let k = skew(w);
    Rotation3::from_matrix_unchecked(Matrix3::identity() + k * a + k * k * b)
}

/// The rotation vector `w = theta r` of `rotation`, with angle `theta = |w|` in `[0, pi]`.
///
/// Goes through the unit quaternion `(cos(theta/2), sin(theta/2) r)` and `atan2`, which is well
/// conditioned at every angle. At `theta = pi` the axis is defined up to its sign; the sign
/// returned is the one of the quaternion's vector part, so `exp_so3(log_so3(R)) = R` always.
///
/// ```
/// use approx::assert_relative_eq;
/// use coop_se3::{exp_so3, log_so3};
/// use nalgebra::Vector3;
/// let w = Vector3::new(1e-9, -2e-9, 0.5e-9);
/// assert_relative_eq!(log_so3(&exp_so3(&w)), w, epsilon = 1e-24);
/// ```
pub fn log_so3(rotation: &Rotation3<f64>) -> Vector3<f64> {
    log_unit_quaternion(&UnitQuaternion::from_rotation_matrix(rotation))
}

/// The rotation vector of a unit quaternion, angle in `[0, pi]`.
fn log_unit_quaternion(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let q: &Quaternion<f64> = q.as_ref();
    // q and -q are the same rotation; pick w >= 0 so that the angle lands in [0, pi].
    let (w, v) = if q.w < 0.0 {
        (-q.w, -q.imag())
    } else {
        (q.w, q.imag())
    };
    let s2 = v.norm_squared();
    if s2 < (ATAN_SERIES * ATAN_SERIES) * (w * w) {
        // theta = 2 atan(x), x = s / w, and theta / s = (2 / w) atan(x) / x with
        // atan(x) / x = 1 - x^2/3 + x^4/5 - x^6/7 + ...: for x below 1e-2 the first omitted
        // term, x^8 / 9, is below 1.2e-17, a tenth of an ulp, so this is atan2 to rounding
        // without its cost (a plan's steps and residuals are rotations of this size). Only
        // x^2 is needed, so no square root, and one division: the series is on the latency
        // chain of every step's residual.
        let r = 1.0 / w;
        let x2 = s2 * (r * r);
        let series = 1.0 - x2 * (1.0 / 3.0 - x2 * (1.0 / 5.0 - x2 * (1.0 / 7.0)));
        v * (2.0 * r * series)
    } else {
        let s = s2.sqrt();
        v * (2.0 * s.atan2(w) / s)
    }
}

/// Below this ratio of the quaternion's vector norm to its scalar part, `log_unit_quaternion`
/// takes the arctangent's series (angles below about 0.02 rad).
const ATAN_SERIES: f64 = 1e-2;

/// The left Jacobian of SO(3), `V(w) = I + (1 - cos)/theta^2 W + (theta - sin)/theta^3 W^2`,
/// which maps the linear part of a twist to the translation of its exponential.
pub fn left_jacobian_so3(w: &Vector3<f64>) -> Matrix3<f64> {
    let (_, b, c) = rodrigues_coefficients(w.norm());
    let k = skew(w);
    Matrix3::identity() + k * b + k * k * c
}

/// The pose `exp(hat(xi))` of a twist `xi = [v; w]`: the displacement reached by moving with
/// constant twist `xi` for unit time.
///
/// Read in a frame `a`, `a_from_moved = exp_se3(&xi)`; see the crate docs for the formula.
pub fn exp_se3(xi: &Twist) -> Isometry3<f64> {
    let rotation = exp_so3(&xi.w);
    let translation = left_jacobian_so3(&xi.w) * xi.v;
    Isometry3::from_parts(
        Translation3::from(translation),
        UnitQuaternion::from_rotation_matrix(&rotation),
    )
}

/// The twist `xi` with `exp_se3(xi) = pose`, rotation angle in `[0, pi]`.
///
/// Uses `V(w)^-1 = I - W/2 + (1/theta^2 - cot(theta/2) / (2 theta)) W^2`, whose last
/// coefficient is written with the half-angle cotangent so that it stays finite at `theta = pi`
/// (it equals `1/pi^2` there) and by its series `1/12 + theta^2/720` near 0.
///
/// ```
/// use approx::assert_relative_eq;
/// use coop_se3::{Twist, exp_se3, log_se3};
/// use nalgebra::Vector3;
/// let xi = Twist::new(Vector3::new(0.3, 0.0, -0.1), Vector3::new(0.0, std::f64::consts::PI, 0.0));
/// assert_relative_eq!(exp_se3(&log_se3(&exp_se3(&xi))), exp_se3(&xi), epsilon = 1e-14);
/// ```
pub fn log_se3(pose: &Isometry3<f64>) -> Twist {
    let w = log_unit_quaternion(&pose.rotation);
    let c = inverse_left_jacobian_coefficient(w.norm_squared());
    // V^-1 t = t - (w x t) / 2 + c w x (w x t): two cross products, not the 3 x 3 matrix
    // I - W / 2 + c W^2 and its product.
    let t = pose.translation.vector;
    let wt = w.cross(&t);
    Twist::new(t - wt * 0.5 + w.cross(&wt) * c, w)
}

/// The coefficient `c = 1/theta^2 - cot(theta/2) / (2 theta)` of
/// `V(w)^-1 = I - W/2 + c W^2` (the inverse of [`left_jacobian_so3`], `W` the cross-product
/// matrix of `w`), from `theta2 = |w|^2`, for angles up to `pi` (where it is `1/pi^2`); by its
/// series `1/12 + theta^2/720 + ...` below 0.1 rad.
#[inline]
pub fn inverse_left_jacobian_coefficient(theta2: f64) -> f64 {
    if theta2 < SERIES_ANGLE * SERIES_ANGLE {
        // from cot(x) = 1/x - x/3 - x^3/45 - 2x^5/945 - x^7/4725 - ..., x = theta/2; in
        // theta^2 only, with the constant divisions as products (no square root or division
        // on the chain).
        1.0 / 12.0
            + theta2 * (1.0 / 720.0) * (1.0 + theta2 * (1.0 / 42.0) * (1.0 + theta2 * (1.0 / 40.0)))
    } else {
        let theta = theta2.sqrt();
        let half = 0.5 * theta;
        1.0 / theta2 - half.cos() / (half.sin() * 2.0 * theta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    #[test]
    fn exp_so3_matches_nalgebra_axis_angle() {
        let axis = Vector3::new(1.0, -2.0, 0.5).normalize();
        for &angle in &[0.0, 1e-12, 1e-4, 0.3, 2.0, PI - 1e-9, PI] {
            let expected = Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(axis), angle);
            assert_relative_eq!(exp_so3(&(axis * angle)), expected, epsilon = 1e-15);
        }
    }

    #[test]
    fn log_so3_near_pi_keeps_the_angle() {
        let axis = Vector3::new(0.2, 0.3, -0.9).normalize();
        for &delta in &[0.0, 1e-12, 1e-9, 1e-6] {
            let angle = PI - delta;
            let w = log_so3(&exp_so3(&(axis * angle)));
            assert_relative_eq!(w.norm(), angle, epsilon = 1e-13);
            assert_relative_eq!(w.normalize().dot(&axis).abs(), 1.0, epsilon = 1e-12);
        }
    }

    /// The arctangent's series of `log_unit_quaternion` is `2 atan2(s, w)` to rounding over
    /// its whole range (s / w from 1e-9 up to the switch at 1e-2).
    #[test]
    fn atan_series_is_atan2_to_rounding() {
        let axis = Vector3::new(0.3, -0.8, 0.52).normalize();
        let mut worst: f64 = 0.0;
        for k in 0..=4000 {
            let ratio = 1e-9 * (ATAN_SERIES / 1e-9).powf(f64::from(k) / 4000.0);
            let half = ratio.atan();
            let q = UnitQuaternion::from_quaternion(Quaternion::from_parts(
                half.cos(),
                axis * half.sin(),
            ));
            let v = q.quaternion().imag();
            let (s, w) = (v.norm(), q.quaternion().scalar());
            let expected = v * (2.0 * s.atan2(w) / s);
            let got = log_unit_quaternion(&q);
            worst = worst.max((got - expected).norm() / expected.norm());
        }
        assert!(worst <= 4.0 * f64::EPSILON, "{worst:e}");
    }

    /// `V^-1 t` by cross products inverts the left Jacobian: the translation `V(w) t` of a pose
    /// with rotation vector `w` comes back as `t`, at angles on both sides of the series switch.
    #[test]
    fn log_se3_translation_is_the_inverse_left_jacobian() {
        for &theta in &[0.0, 1e-7, 0.05, 0.3, 2.0, 3.1] {
            let w = Vector3::new(0.6, -0.64, 0.48) * theta;
            let t = Vector3::new(0.3, 1.2, -0.7);
            let xi = log_se3(&Isometry3::from_parts(
                Translation3::from(left_jacobian_so3(&w) * t),
                UnitQuaternion::from_scaled_axis(w),
            ));
            assert_relative_eq!(xi.w, w, epsilon = 1e-15);
            assert_relative_eq!(xi.v, t, epsilon = 1e-14);
        }
    }

    /// The public coefficient makes `I - W/2 + c W^2` the inverse of the left Jacobian, on both
    /// sides of the series switch and up to a half turn, where it is `1/pi^2`.
    #[test]
    fn inverse_left_jacobian_coefficient_inverts_the_left_jacobian() {
        assert_eq!(inverse_left_jacobian_coefficient(0.0), 1.0 / 12.0);
        assert_relative_eq!(
            inverse_left_jacobian_coefficient(PI * PI),
            1.0 / (PI * PI),
            max_relative = 1e-15
        );
        for &theta in &[1e-8, 1e-3, 0.0999, 0.1001, 0.5, 2.0, 3.1] {
            let w = Vector3::new(0.6, -0.64, 0.48) * theta;
            let k = skew(&w);
            let c = inverse_left_jacobian_coefficient(theta * theta);
            let product = (Matrix3::identity() - k * 0.5 + k * k * c) * left_jacobian_so3(&w);
            assert_relative_eq!(product, Matrix3::identity(), epsilon = 1e-14);
        }
    }

    #[test]
    fn series_and_closed_forms_agree_at_the_switch() {
        // At the switch both branches must agree to a few ulps of the coefficient, else the
        // series is truncated too early or the closed form is used where it cancels.
        let below = rodrigues_coefficients(SERIES_ANGLE * (1.0 - 1e-15));
        let above = rodrigues_coefficients(SERIES_ANGLE * (1.0 + 1e-15));
        assert_relative_eq!(below.2, above.2, max_relative = 1e-13);
        let v_inv = |theta: f64| {
            let w = Vector3::new(theta, 0.0, 0.0);
            let pose = exp_se3(&Twist::new(Vector3::new(0.0, 1.0, 0.0), w));
            log_se3(&pose).v
        };
        assert_relative_eq!(
            v_inv(SERIES_ANGLE * (1.0 - 1e-15)),
            v_inv(SERIES_ANGLE * (1.0 + 1e-15)),
            epsilon = 1e-15
        );
    }

    #[test]
    fn log_se3_at_pi_is_finite_and_exact() {
        let xi = Twist::new(Vector3::new(0.1, 0.2, 0.3), Vector3::new(PI, 0.0, 0.0));
        let back = log_se3(&exp_se3(&xi));
        assert!(back.is_finite());
        assert_relative_eq!(exp_se3(&back), exp_se3(&xi), epsilon = 1e-14);
    }
}

//! The open-loop differential of each segment, `xi_k = log(G(tau_k)^-1 G(tau_k+1))` (eq. 15a),
//! in closed form.
//!
//! With `G(tau) = world_from_F(0) M(tau) F_from_master_grasp` (eq. 10) and `M(tau)` of eq. (9),
//! the segment is `F^-1 M(tau_k)^-1 M(tau_k+1) F`, and
//!
//! ```text
//! M(tau_k)^-1 M(tau_k+1) = [Rot(r, dtheta)  dtau R(theta)^T p; 0 1],  theta = tau_k phi, dtheta = dtau phi,
//! ```
//!
//! whose logarithm is `w = dtheta r`, `v = V(w)^-1 u`, `u = dtau R(theta)^T p`. Splitting
//! `p = a r + p_perp` (`a = r . p`) and writing `b = r x p`:
//!
//! ```text
//! R(theta)^T p = a r + cos(theta) p_perp - sin(theta) b,
//! V(w)^-1 u    = dtau [a r + (1 - c dtheta^2) e1 - (dtheta / 2) e2],
//!   e1 = cos(theta) p_perp - sin(theta) b,  e2 = cos(theta) b + sin(theta) p_perp,
//! ```
//!
//! (`r x u = dtau e2`, `w x (w x u) = -dtheta^2 dtau e1`, `c` of
//! [`inverse_left_jacobian_coefficient`]), and `Ad(F^-1) [v; w] = [R_F^T (v + w x t_F);
//! R_F^T w]`. Everything but `dtau` and `theta` is a constant of the motion, and `cos(theta)`,
//! `sin(theta)` come from `M(tau_k)`'s half turn ([`HalfTurn`]), which the planner keeps from
//! the instant before: the twist is about 40 floating-point operations, fewer than the product
//! of the two poses and a logarithm, and it does not wait for `M(tau_k+1)`'s sine and cosine. The arms of an instant share this
//! work, so it weighs most on plans of few arms (docs/performance.md, "Linear in m").
//!
//! The desired pose of each instant, `G(tau) = W M(tau) F` (W = `world_from_F(0)`, F =
//! `F_from_master_grasp`), is in closed form too ([`DesiredPoses`]). `M(tau)`'s quaternion is
//! `(cos h, sin h r)` with `h = theta / 2`, and quaternion products are bilinear, so
//!
//! ```text
//! q_G = q_W (cos h, sin h r) q_F = cos h (q_W q_F) + sin h (q_W (0, r) q_F),
//! t_G = W_t + R_W (a_F r + tau p + cos(theta) f_perp + sin(theta) r x t_F),
//! ```
//!
//! (`t_F = a_F r + f_perp`, `a_F = r . t_F`, Rodrigues' formula for `R(theta) t_F`). The two
//! constant quaternions are orthogonal (`<q_W q_F, q_W (0, r) q_F> = <1, (0, r)> = 0`), so `q_G`
//! is a unit quaternion to rounding. One `sin_cos` of `h` and about 40 operations replace
//! `M(tau)` and the two products of isometries, and `(cos h, sin h)` is all the segment's twist
//! needs of `M(tau_k)`.

use coop_se3::{
    Isometry3, Translation3, Twist, UnitQuaternion, Vector3, inverse_left_jacobian_coefficient,
};
use nalgebra::Quaternion;

use crate::problem::Motion;

/// `cos(theta / 2)` and `sin(theta / 2)` of `M(tau)`'s rotation angle `theta = tau phi`: all
/// that the closed forms need of `M(tau)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct HalfTurn {
    cos: f64,
    sin: f64,
}

impl HalfTurn {
    /// The half turn of the rotation angle `theta`.
    pub(crate) fn of(theta: f64) -> Self {
        let (sin, cos) = (0.5 * theta).sin_cos();
        Self { cos, sin }
    }

    /// `(cos(theta), sin(theta))`, by the double-angle formulas.
    fn full(self) -> (f64, f64) {
        let (c, s) = (self.cos, self.sin);
        (c * c - s * s, 2.0 * c * s)
    }
}

/// The constants of [`DesiredPoses::at`] for one motion (module docs).
#[derive(Clone, Copy, Debug)]
pub(crate) struct DesiredPoses {
    /// `phi`.
    angle: f64,
    /// `q_W q_F` and `q_W (0, r) q_F`.
    rotation_cos: Quaternion<f64>,
    rotation_sin: Quaternion<f64>,
    /// `W_t + a_F R_W r`, `R_W p`, `R_W f_perp` and `R_W (r x t_F)`.
    origin: Vector3<f64>,
    rate: Vector3<f64>,
    perp: Vector3<f64>,
    cross: Vector3<f64>,
}

impl DesiredPoses {
    pub(crate) fn new(motion: &Motion) -> Self {
        let d = &motion.decomposition;
        let (w, f) = (
            &motion.world_from_frame_initial,
            &motion.frame_from_master_grasp,
        );
        let r = d.axis.into_inner();
        let t_f = f.translation.vector;
        let a_f = r.dot(&t_f);
        let (q_w, q_f) = (w.rotation.quaternion(), f.rotation.quaternion());
        let to_world = |v: Vector3<f64>| w.rotation.transform_vector(&v);
        Self {
            angle: d.angle,
            rotation_cos: q_w * q_f,
            rotation_sin: q_w * Quaternion::from_imag(r) * q_f,
            origin: w.translation.vector + to_world(r * a_f),
            rate: to_world(d.translation),
            perp: to_world(t_f - r * a_f),
            cross: to_world(r.cross(&t_f)),
        }
    }

    /// `G(tau)` (eq. 10) and `M(tau)`'s half turn.
    pub(crate) fn at(&self, tau: f64) -> (Isometry3<f64>, HalfTurn) {
        let half = HalfTurn::of(tau * self.angle);
        let (cos, sin) = half.full();
        let rotation = self.rotation_cos * half.cos + self.rotation_sin * half.sin;
        let translation = self.origin + self.rate * tau + self.perp * cos + self.cross * sin;
        (
            Isometry3::from_parts(
                Translation3::from(translation),
                UnitQuaternion::new_unchecked(rotation),
            ),
            half,
        )
    }
}

/// The constants of [`SegmentTwists::twist`] for one motion.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SegmentTwists {
    /// `phi`.
    angle: f64,
    /// `R_F^T r`, `a R_F^T r`, `R_F^T p_perp`, `R_F^T b` and `R_F^T (r x t_F)`.
    axis_f: Vector3<f64>,
    along_f: Vector3<f64>,
    perp_f: Vector3<f64>,
    cross_f: Vector3<f64>,
    lever_f: Vector3<f64>,
}

impl SegmentTwists {
    pub(crate) fn new(motion: &Motion) -> Self {
        let d = &motion.decomposition;
        let f = &motion.frame_from_master_grasp;
        let r = d.axis.into_inner();
        let p = d.translation;
        let a = r.dot(&p);
        let to_f = |v: Vector3<f64>| f.rotation.inverse_transform_vector(&v);
        Self {
            angle: d.angle,
            axis_f: to_f(r),
            along_f: to_f(r * a),
            perp_f: to_f(p - r * a),
            cross_f: to_f(r.cross(&p)),
            lever_f: to_f(r.cross(&f.translation.vector)),
        }
    }

    /// `log(G(tau)^-1 G(tau + dtau))`, where `half` is `M(tau)`'s half turn, for `|dtau| <= 1`.
    pub(crate) fn twist(&self, half: HalfTurn, dtau: f64) -> Twist {
        let (cos, sin) = half.full();
        let dtheta = dtau * self.angle;
        let k1 = 1.0 - inverse_left_jacobian_coefficient(dtheta * dtheta) * dtheta * dtheta;
        let h = 0.5 * dtheta;
        let alpha = dtau * (k1 * cos - h * sin);
        let beta = -dtau * (k1 * sin + h * cos);
        Twist::new(
            self.along_f * dtau + self.lever_f * dtheta + self.perp_f * alpha + self.cross_f * beta,
            self.axis_f * dtheta,
        )
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;
    use coop_se3::{Isometry3, MotionDecomposition, Unit, log_se3};
    use proptest::prelude::*;
    use std::f64::consts::PI;

    fn vector3(scale: f64) -> impl Strategy<Value = Vector3<f64>> {
        prop::array::uniform3(-scale..scale).prop_map(Vector3::from)
    }

    fn pose() -> impl Strategy<Value = Isometry3<f64>> {
        (vector3(2.0), vector3(3.0)).prop_map(|(t, w)| Isometry3::new(t, w))
    }

    /// Motions with any axis, angles from 0 to pi (both ends included), any initial frame and
    /// any F.
    fn motion() -> impl Strategy<Value = Motion> {
        (
            pose(),
            pose(),
            vector3(1.5),
            vector3(1.0).prop_filter("an axis", |v| v.norm() > 1e-3),
            prop_oneof![Just(0.0), 0.0..1e-8f64, 0.0..PI, Just(PI)],
        )
            .prop_map(
                |(world_from_frame_initial, frame_from_master_grasp, translation, axis, angle)| {
                    Motion {
                        world_from_frame_initial,
                        decomposition: MotionDecomposition {
                            translation,
                            axis: Unit::new_normalize(axis),
                            angle,
                        },
                        frame_from_master_grasp,
                    }
                },
            )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        /// The closed form is the logarithm of the two poses of eq. (10), over motions with
        /// any axis, angles from 0 to pi (both ends included), any F and any segment of [0, 1].
        #[test]
        fn the_closed_form_is_the_log_of_the_segment(
            motion in motion(),
            tau in 0.0..1.0f64,
            dtau in prop_oneof![0.0..1e-5f64, 0.0..0.05f64, 0.0..1.0f64],
        ) {
            let angle = motion.decomposition.angle;
            let dtau = dtau.min(1.0 - tau);
            // A half turn's log is defined only up to the axis's sign.
            prop_assume!(dtau * angle < PI - 1e-6);
            let segments = SegmentTwists::new(&motion);
            let got = segments.twist(HalfTurn::of(tau * angle), dtau);
            let expected = log_se3(
                &(motion.world_from_master_grasp(tau).inverse()
                    * motion.world_from_master_grasp(tau + dtau)),
            );
            // The poses' rounding (products of isometries with translations up to a few m)
            // against the closed form's.
            let scale = 1.0
                + motion.frame_from_master_grasp.translation.vector.norm()
                + motion.decomposition.translation.norm();
            prop_assert!((got.w - expected.w).norm() <= 1e-14, "{got:?} vs {expected:?}");
            prop_assert!((got.v - expected.v).norm() <= 2e-14 * scale, "{got:?} vs {expected:?}");
        }

        /// The closed-form desired pose is `world_from_F(0) M(tau) F_from_master_grasp` of eq.
        /// (10), over the same motions and any tau in [0, 1] (both ends included), and its half
        /// turn is that of `M(tau)`'s quaternion.
        #[test]
        fn the_closed_form_pose_is_the_product_of_eq_10(
            motion in motion(),
            tau in prop_oneof![Just(0.0), 0.0..1.0f64, Just(1.0)],
        ) {
            let (got, half) = DesiredPoses::new(&motion).at(tau);
            let expected = motion.world_from_master_grasp(tau);
            let scale = 1.0
                + motion.world_from_frame_initial.translation.vector.norm()
                + motion.frame_from_master_grasp.translation.vector.norm()
                + motion.decomposition.translation.norm();
            let rotation_error = got.rotation.angle_to(&expected.rotation);
            prop_assert!(rotation_error <= 1e-15, "{got:?} vs {expected:?}");
            prop_assert!((got.rotation.norm() - 1.0).abs() <= 1e-15, "{got:?}");
            let translation_error = (got.translation.vector - expected.translation.vector).norm();
            prop_assert!(translation_error <= 1e-15 * scale, "{got:?} vs {expected:?}");
            let m = motion.decomposition.at(tau).rotation;
            prop_assert!((half.cos - m.w).abs() <= 1e-15, "{half:?} vs {m:?}");
            prop_assert!((half.sin - m.imag().norm()).abs() <= 1e-15, "{half:?} vs {m:?}");
        }
    }

    #[test]
    fn a_pure_translation_moves_along_p_seen_from_the_grasp_frame() {
        let frame_from_master_grasp =
            Isometry3::new(Vector3::new(0.1, 0.2, 0.3), Vector3::z() * 0.5);
        let motion = Motion {
            world_from_frame_initial: Isometry3::identity(),
            decomposition: MotionDecomposition {
                translation: Vector3::new(0.0, 0.0, 0.3),
                axis: Vector3::z_axis(),
                angle: 0.0,
            },
            frame_from_master_grasp,
        };
        let xi = SegmentTwists::new(&motion).twist(HalfTurn::of(0.0), 0.1);
        let expected = frame_from_master_grasp
            .rotation
            .inverse_transform_vector(&Vector3::new(0.0, 0.0, 0.03));
        assert!(
            (xi.v - expected).norm() < 1e-16 && xi.w.norm() == 0.0,
            "{xi:?}"
        );
    }
}

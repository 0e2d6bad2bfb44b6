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
//! `sin(theta)` come from `M(tau_k)`'s quaternion, which the planner has from the instant
//! before: the twist is about 40 floating-point operations (about 100 instructions an instant
//! by callgrind, where the product of the two poses and a logarithm took about 160), and it
//! does not wait for `M(tau_k+1)`'s sine and cosine. The arms of an instant share this work, so
//! it weighs most on plans of few arms (docs/performance.md, "Linear in m").

use coop_se3::{Twist, UnitQuaternion, Vector3, inverse_left_jacobian_coefficient};

use crate::Motion;

/// The constants of [`SegmentTwists::twist`] for one motion.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SegmentTwists {
    /// `r`, to read `sin(theta / 2)` off `M(tau_k)`'s quaternion.
    axis: Vector3<f64>,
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
            axis: r,
            angle: d.angle,
            axis_f: to_f(r),
            along_f: to_f(r * a),
            perp_f: to_f(p - r * a),
            cross_f: to_f(r.cross(&p)),
            lever_f: to_f(r.cross(&f.translation.vector)),
        }
    }

    /// `log(G(tau)^-1 G(tau + dtau))`, where `m_rotation` is `M(tau)`'s rotation
    /// (`motion.decomposition.at(tau).rotation`), for `|dtau| <= 1`.
    pub(crate) fn twist(&self, m_rotation: &UnitQuaternion<f64>, dtau: f64) -> Twist {
        // M(tau)'s quaternion is (cos(theta/2), sin(theta/2) r).
        let q = m_rotation.quaternion();
        let (w, s) = (q.w, q.imag().dot(&self.axis));
        let (cos, sin) = (w * w - s * s, 2.0 * w * s);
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

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        /// The closed form is the logarithm of the two poses of eq. (10), over motions with
        /// any axis, angles from 0 to pi (both ends included), any F and any segment of [0, 1].
        #[test]
        fn the_closed_form_is_the_log_of_the_segment(
            world_from_frame_initial in pose(),
            frame_from_master_grasp in pose(),
            translation in vector3(1.5),
            axis in vector3(1.0).prop_filter("an axis", |v| v.norm() > 1e-3),
            angle in prop_oneof![Just(0.0), 0.0..1e-8f64, 0.0..PI, Just(PI)],
            tau in 0.0..1.0f64,
            dtau in prop_oneof![0.0..1e-5f64, 0.0..0.05f64, 0.0..1.0f64],
        ) {
            let motion = Motion {
                world_from_frame_initial,
                decomposition: MotionDecomposition {
                    translation,
                    axis: Unit::new_normalize(axis),
                    angle,
                },
                frame_from_master_grasp,
            };
            let dtau = dtau.min(1.0 - tau);
            // A half turn's log is defined only up to the axis's sign.
            prop_assume!(dtau * angle < PI - 1e-6);
            let segments = SegmentTwists::new(&motion);
            let got = segments.twist(&motion.decomposition.at(tau).rotation, dtau);
            let expected = log_se3(
                &(motion.world_from_master_grasp(tau).inverse()
                    * motion.world_from_master_grasp(tau + dtau)),
            );
            // The poses' rounding (products of isometries with translations up to a few m)
            // against the closed form's.
            let scale = 1.0 + frame_from_master_grasp.translation.vector.norm() + translation.norm();
            prop_assert!((got.w - expected.w).norm() <= 1e-14, "{got:?} vs {expected:?}");
            prop_assert!((got.v - expected.v).norm() <= 2e-14 * scale, "{got:?} vs {expected:?}");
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
        let xi = SegmentTwists::new(&motion).twist(&UnitQuaternion::identity(), 0.1);
        let expected = frame_from_master_grasp
            .rotation
            .inverse_transform_vector(&Vector3::new(0.0, 0.0, 0.03));
        assert!(
            (xi.v - expected).norm() < 1e-16 && xi.w.norm() == 0.0,
            "{xi:?}"
        );
    }
}

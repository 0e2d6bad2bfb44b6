//! The paper's motion of the master grasp frame: decomposition (eq. 12a-c) and interpolation
//! M(tau) (eq. 9).

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::Twist;

/// The whole motion from an initial to a final frame, decomposed as in eq. (12a-c): a translation
/// `p` written in the initial frame, and a rotation by `angle` in `[0, pi]` about the unit `axis`,
/// also written in the initial frame.
///
/// The paper's eq. (12b) takes the angle from the trace, `phi = acos((tr(R) - 1) / 2)`, and eq.
/// (12c) the axis from the skew part of `R = R(0)^T R(t_f)`; that axis has length `2 sin(phi)` and
/// vanishes at `phi = 0` and `phi = pi`. This type takes both from the rotation's unit quaternion
/// instead ([`crate::log_so3`]), which is exact at every angle:
///
/// - at `phi = 0` every axis describes the motion; `axis` is then `+z` by convention;
/// - at `phi = pi` (to rounding) the axis is defined up to its sign, and the sign is chosen so
///   that its largest component is positive. Rotating by pi about `r` or `-r` ends at the same
///   frame but passes through different intermediate frames, so the choice is made once, here.
///
/// (The OCR text of eq. 12c prints the first component as `a(0)^T n(t_f) - o(0)^T a(t_f)`; from
/// `R_32 - R_23` it is `a(0)^T o(t_f) - o(0)^T a(t_f)`.)
///
/// ```
/// use approx::assert_relative_eq;
/// use coop_se3::MotionDecomposition;
/// use nalgebra::{Isometry3, Vector3};
/// let world_from_initial = Isometry3::new(Vector3::new(0.5, 0.0, 0.8), Vector3::zeros());
/// // the paper's task: 0.30 m up and 40 degrees about x.
/// let initial_from_final = Isometry3::new(Vector3::new(0.0, 0.0, 0.3), Vector3::x() * 40f64.to_radians());
/// let world_from_final = world_from_initial * initial_from_final;
/// let motion = MotionDecomposition::between(&world_from_initial, &world_from_final);
/// assert_relative_eq!(motion.angle, 40f64.to_radians(), epsilon = 1e-15);
/// assert_relative_eq!(motion.axis.into_inner(), Vector3::x(), epsilon = 1e-15);
/// assert_relative_eq!(world_from_initial * motion.at(1.0), world_from_final, epsilon = 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MotionDecomposition {
    /// `p = [x, y, z]` of eq. (12a): the displacement of the origin, in the initial frame.
    pub translation: Vector3<f64>,
    /// `r` of eq. (12c), normalised: the rotation axis, in the initial frame.
    pub axis: Unit<Vector3<f64>>,
    /// `phi` of eq. (12b), in `[0, pi]`.
    pub angle: f64,
}

impl MotionDecomposition {
    /// Decomposes the motion taking `world_from_initial` to `world_from_final` (eq. 12a-c): the
    /// relative pose `initial_from_final = world_from_initial^-1 world_from_final`.
    pub fn between(world_from_initial: &Isometry3<f64>, world_from_final: &Isometry3<f64>) -> Self {
        Self::from_relative(&(world_from_initial.inverse() * world_from_final))
    }

    /// Decomposes a relative motion `initial_from_final` (the value of M at tau = 1).
    pub fn from_relative(initial_from_final: &Isometry3<f64>) -> Self {
        let q = initial_from_final.rotation;
        // q and -q are the same rotation; w >= 0 puts phi = 2 atan2(|imag|, w) in [0, pi].
        let (w, imag) = if q.w < 0.0 {
            (-q.w, -q.imag())
        } else {
            (q.w, q.imag())
        };
        let s = imag.norm();
        let angle = 2.0 * s.atan2(w);
        let axis = if s == 0.0 {
            Vector3::z_axis()
        } else {
            let mut axis = imag / s;
            // w = cos(phi/2) ~ eps means phi = pi to rounding: both signs are the same rotation
            // (to within 2 w rad), so the sign is fixed by a rule rather than by rounding noise.
            if w <= 4.0 * f64::EPSILON {
                let largest = axis.iamax();
                if axis[largest] < 0.0 {
                    axis = -axis;
                }
            }
            Unit::new_normalize(axis)
        };
        Self {
            translation: initial_from_final.translation.vector,
            axis,
            angle,
        }
    }

    /// The motion of eq. (9) at normalised time `tau = t / t_f`:
    /// `M(tau) = [Rot(r, tau phi)  tau p; 0 1]`, so `M(0) = I` and `M(1)` is the whole motion.
    ///
    /// Translation and rotation are interpolated independently, as the paper does (not along a
    /// screw). The master grasp frame at `tau` is `world_from_initial * M(tau)` (eq. 10).
    /// Any finite `tau` is accepted; values outside `[0, 1]` extrapolate.
    pub fn at(&self, tau: f64) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(self.translation * tau),
            UnitQuaternion::from_axis_angle(&self.axis, self.angle * tau),
        )
    }

    /// The body velocity `(M(tau)^-1 dM/dtau)^vee = [R(tau)^T p; phi r]` of eq. (9): the
    /// translation's constant rate `p` seen from the turning frame, and the constant rotation
    /// rate about the fixed axis `r` (which `R(tau)` leaves unchanged). Per unit of `tau`.
    pub fn body_velocity(&self, tau: f64) -> Twist {
        let rotation = UnitQuaternion::from_axis_angle(&self.axis, self.angle * tau);
        Twist::new(
            rotation.inverse_transform_vector(&self.translation),
            self.axis.into_inner() * self.angle,
        )
    }

    /// The whole motion, `M(1) = initial_from_final`.
    pub fn total(&self) -> Isometry3<f64> {
        self.at(1.0)
    }

    /// The rotation vector `phi r`, in the initial frame.
    pub fn rotation_vector(&self) -> Vector3<f64> {
        self.axis.into_inner() * self.angle
    }
}

#[cfg(test)]
mod tests {
    use super::MotionDecomposition;
    use crate::{Isometry3, Translation3, UnitQuaternion, Vector3};

    /// `phi r` is nalgebra's scaled axis of the motion's rotation (an independent log of SO(3)).
    #[test]
    fn the_rotation_vector_is_the_scaled_axis_of_the_rotation() {
        let rotation = UnitQuaternion::from_euler_angles(0.3, -0.5, 1.1);
        let motion = Isometry3::from_parts(Translation3::new(0.2, -0.1, 0.4), rotation);
        let decomposition = MotionDecomposition::from_relative(&motion);
        let difference = decomposition.rotation_vector() - rotation.scaled_axis();
        assert!(difference.norm() < 1e-14, "{difference}");
        let none = MotionDecomposition::from_relative(&Isometry3::translation(1.0, 0.0, 0.0));
        assert_eq!(none.rotation_vector(), Vector3::zeros());
    }
}

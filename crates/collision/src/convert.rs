//! nalgebra (the workspace's algebra) to and from glam (parry's), at the crate's edge only.

use coop_se3::{Isometry3, Translation3, UnitQuaternion, Vector3};
use nalgebra::Quaternion;
use parry3d_f64::math::{Pose, Rot3, Vector};

/// A glam vector of a nalgebra one.
pub fn vector(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// A nalgebra vector of a glam one.
pub fn vector3(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// A parry pose of a nalgebra isometry (same rotation, same translation).
pub fn pose(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        vector(&iso.translation.vector),
        Rot3::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// A nalgebra isometry of a parry pose.
pub fn isometry(pose: &Pose) -> Isometry3<f64> {
    let r = pose.rotation;
    Isometry3::from_parts(
        Translation3::from(vector3(pose.translation)),
        UnitQuaternion::new_normalize(Quaternion::new(r.w, r.x, r.y, r.z)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_pose_maps_points_as_its_isometry_does_and_comes_back() {
        let iso = Isometry3::from_parts(
            Translation3::new(0.3, -1.2, 2.5),
            UnitQuaternion::from_euler_angles(0.4, -1.1, 2.9),
        );
        let p = Vector3::new(-0.7, 0.2, 1.9);
        let mapped = pose(&iso).transform_point(vector(&p));
        let want = (iso * nalgebra::Point3::from(p)).coords;
        assert_relative_eq!(vector3(mapped), want, epsilon = 1e-15);
        let back = isometry(&pose(&iso));
        assert_relative_eq!(back.to_homogeneous(), iso.to_homogeneous(), epsilon = 1e-15);
    }
}

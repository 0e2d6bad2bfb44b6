//! The spherical wrist of a 6-joint arm, a geometric property of the model: where the axes of
//! joints 4, 5 and 6 meet, read from the joint frames at `q = 0`.

use coop_se3::Vector3;

use crate::joint::JointKind;
use crate::link::{Affine, Link};

/// Where the wrist centre lies on joint 4's axis (the distance from joint 4's frame origin),
/// when joints 4 to 6 of a 6-joint chain are revolute with axes meeting in one point to `1e-13`
/// of the arm's size; `None` otherwise.
///
/// The axes are read at `q = 0`: each wrist axis is fixed in the link before it, so where they
/// meet does not depend on `q`. The frames at `q = 0` are the products of the fixed link
/// transforms, by the same product forward kinematics takes (so `sin 0 = 0`, `cos 0 = 1`).
pub(crate) fn wrist_along_axis4(links: &[(Link, JointKind)], last_from_tool: &Link) -> Option<f64> {
    if links.len() != 6
        || links[3..]
            .iter()
            .any(|(_, kind)| *kind != JointKind::Revolute)
    {
        return None;
    }
    let mut frames = [Affine::IDENTITY; 6];
    let mut frame = Affine::IDENTITY;
    for ((link, kind), out) in links.iter().zip(&mut frames) {
        frame = link.joint_frame(&frame, *kind, 0.0, (0.0, 1.0));
        *out = frame;
    }
    let tool = last_from_tool.after(&frame);
    let axis = |k: usize| (frames[k].origin(), frames[k].axis(2));
    let size = frames
        .iter()
        .map(|f| f.origin().norm())
        .chain([tool.origin().norm()])
        .fold(0.0, f64::max);
    let tolerance = 1e-13 * size.max(1.0);
    let ((o4, z4), (o5, z5), (o6, z6)) = (axis(3), axis(4), axis(5));
    // The point of axis 4 nearest to axis 5 (Eberly's closest points of two lines): with
    // d = o5 - o4, t = (d . z4 - (z4 . z5)(d . z5)) / (1 - (z4 . z5)^2) for unit z4, z5.
    let cosine = z4.dot(&z5);
    let sine2 = 1.0 - cosine * cosine;
    if sine2 < 1e-12 {
        return None; // parallel: no single point
    }
    let d = o5 - o4;
    let t = (d.dot(&z4) - cosine * d.dot(&z5)) / sine2;
    let centre = o4 + z4 * t;
    let off_axis = |o: &Vector3<f64>, z: &Vector3<f64>| (centre - o).cross(z).norm();
    (off_axis(&o5, &z5) <= tolerance && off_axis(&o6, &z6) <= tolerance && t.is_finite())
        .then_some(t)
}

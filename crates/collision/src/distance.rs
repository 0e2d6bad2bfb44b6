//! Distances between two bodies placed in the world: a cheap lower bound from their bounding
//! spheres (the broad phase), and the exact signed distance by parry (negative: the depth of
//! penetration).

use coop_se3::Isometry3;
use nalgebra::Point3;
use parry3d_f64::math::Pose;
use parry3d_f64::query;
use parry3d_f64::shape::Shape;

use crate::convert::pose;
use crate::scene::Prepared;

/// A lower bound of the distance between `a` at `world_from_a` and `b` at `world_from_b`: their
/// spheres' gap, or for the floor the sphere's height above it.
pub(crate) fn lower_bound(
    a: &Prepared,
    world_from_a: &Isometry3<f64>,
    b: &Prepared,
    world_from_b: &Isometry3<f64>,
) -> f64 {
    let centre = |x: &Prepared, frame: &Isometry3<f64>| frame * Point3::from(x.sphere.centre);
    match (a.floor, b.floor) {
        (true, true) => f64::INFINITY,
        (true, false) => height(world_from_a, &centre(b, world_from_b)) - b.sphere.radius,
        (false, true) => height(world_from_b, &centre(a, world_from_a)) - a.sphere.radius,
        (false, false) => {
            (centre(a, world_from_a) - centre(b, world_from_b)).norm()
                - a.sphere.radius
                - b.sphere.radius
        }
    }
}

/// A point's height above the floor placed at `world_from_floor` (its z = 0 plane).
fn height(world_from_floor: &Isometry3<f64>, point: &Point3<f64>) -> f64 {
    (world_from_floor.inverse() * point).z
}

/// The distance between two shapes (0 when they touch or overlap). Convex pairs go to GJK:
/// parry's own box-box distance (`distance_cuboid_cuboid`) takes the points a separating axis
/// projects to, which can be far from the closest pair (tens of millimetres too far for two
/// boxes a few millimetres apart), and a distance too large is a collision missed.
fn separation(pose_a: &Pose, a: &dyn Shape, pose_b: &Pose, b: &dyn Shape) -> f64 {
    match (a.as_support_map(), b.as_support_map()) {
        (Some(sa), Some(sb)) => {
            query::details::distance_support_map_support_map(&pose_a.inv_mul(pose_b), sa, sb)
        }
        // A half-space with a convex shape: exact in parry (the support point's height).
        _ => query::distance(pose_a, a, pose_b, b).map_or(f64::INFINITY, |d| d.distance),
    }
}

/// The signed distance between the bodies (the smallest over their parts): positive apart,
/// negative by the penetration depth.
pub(crate) fn signed_distance(
    a: &Prepared,
    world_from_a: &Isometry3<f64>,
    b: &Prepared,
    world_from_b: &Isometry3<f64>,
) -> f64 {
    let mut smallest = f64::INFINITY;
    for (frame_from_pa, pa) in &a.parts {
        let pose_a = pose(&(world_from_a * frame_from_pa));
        for (frame_from_pb, pb) in &b.parts {
            let pose_b = pose(&(world_from_b * frame_from_pb));
            let d = separation(&pose_a, pa.as_ref(), &pose_b, pb.as_ref());
            let d = if d > 0.0 {
                d
            } else {
                query::contact(&pose_a, pa.as_ref(), &pose_b, pb.as_ref(), 0.0)
                    .ok()
                    .flatten()
                    .map_or(0.0, |c| c.dist.min(0.0))
            };
            smallest = smallest.min(d);
        }
    }
    smallest
}

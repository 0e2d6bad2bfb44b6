//! Distances of the check against closed forms: box-box, capsule-box, sphere-sphere and
//! sphere-box, apart and overlapping (the signed distance's depth).

#![allow(clippy::unwrap_used)]

use coop_collision::{Attachment, Body, Checker, Role, Scene, Shape};
use coop_se3::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// The check's smallest clearance between two bodies fixed at `pa` and `pb`, one on an arm's
/// base so that the pair is checked (two world bodies never are).
fn clearance(sa: Shape, pa: Isometry3<f64>, sb: Shape, pb: Isometry3<f64>) -> f64 {
    let arm = coop_collision::SceneArm {
        name: "R".into(),
        model: coop_kinematics::robots::rx90l(),
        world_from_base: Isometry3::identity(),
    };
    let bodies = [
        Body {
            name: "a".into(),
            attachment: Attachment::Base { arm: 0 },
            role: Role::Link,
            parts: vec![(pa, sa)],
        },
        Body {
            name: "b".into(),
            attachment: Attachment::World,
            role: Role::Obstacle,
            parts: vec![(pb, sb)],
        },
    ];
    let scene = Scene::new(vec![arm], &bodies, &[], 0.0).unwrap();
    let mut checker = Checker::new(&scene);
    checker.visit(0.0, &[[0.0; 6]]).unwrap();
    checker.report().min_clearance
}

fn at(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::translation(x, y, z)
}

#[test]
fn box_box_apart_along_an_axis_and_corner_to_corner() {
    let b = |s: [f64; 3]| Shape::Box { size: s };
    // 0.2-wide and 0.4-wide boxes, centres 1 m apart on x: gap 1 - 0.1 - 0.2.
    let d = clearance(
        b([0.2, 0.2, 0.2]),
        at(0.0, 0.0, 0.0),
        b([0.4, 0.4, 0.4]),
        at(1.0, 0.0, 0.0),
    );
    assert!((d - 0.7).abs() < 1e-12, "{d}");
    // Corner to corner: offsets of 1 on every axis, gaps (1 - 0.3) each: sqrt(3) * 0.7.
    let d = clearance(
        b([0.2, 0.2, 0.2]),
        at(0.0, 0.0, 0.0),
        b([0.4, 0.4, 0.4]),
        at(1.0, 1.0, 1.0),
    );
    assert!((d - 3f64.sqrt() * 0.7).abs() < 1e-9, "{d}");
    // Overlapping by 0.1 along x: depth 0.1.
    let d = clearance(
        b([0.2, 0.2, 0.2]),
        at(0.0, 0.0, 0.0),
        b([0.4, 0.4, 0.4]),
        at(0.2, 0.0, 0.0),
    );
    assert!((d + 0.1).abs() < 1e-9, "{d}");
}

#[test]
fn capsule_box_is_the_segment_to_box_distance_less_the_radius() {
    // A capsule along z from (0, 0, -1) to (0, 0, 1), radius 0.05, beside a unit cube turned
    // 45 degrees about z and centred at (2, 0, 0): its nearest edge is at x = 2 - sqrt(2)/2.
    let capsule = Shape::Capsule {
        a: Vector3::new(0.0, 0.0, -1.0),
        b: Vector3::new(0.0, 0.0, 1.0),
        radius: 0.05,
    };
    let turned = Isometry3::from_parts(
        Translation3::new(2.0, 0.0, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_4),
    );
    let d = clearance(
        capsule,
        Isometry3::identity(),
        Shape::Box { size: [1.0; 3] },
        turned,
    );
    let want = 2.0 - 2f64.sqrt() / 2.0 - 0.05;
    assert!((d - want).abs() < 1e-9, "{d} vs {want}");
}

#[test]
fn sphere_sphere_and_sphere_box_apart_and_inside() {
    let s = |r: f64| Shape::Sphere { radius: r };
    let d = clearance(s(0.3), at(0.0, 0.0, 0.0), s(0.2), at(0.0, 3.0, 4.0));
    assert!((d - 4.5).abs() < 1e-12, "{d}");
    let d = clearance(s(0.3), at(0.0, 0.0, 0.0), s(0.2), at(0.4, 0.0, 0.0));
    assert!((d + 0.1).abs() < 1e-12, "{d}");
    // A sphere off a cube's corner: distance to the corner less the radius.
    let d = clearance(
        s(0.1),
        at(1.0, 1.0, 1.0),
        Shape::Box { size: [1.0; 3] },
        at(0.0, 0.0, 0.0),
    );
    assert!((d - (3f64.sqrt() * 0.5 - 0.1)).abs() < 1e-9, "{d}");
}

#[test]
fn the_floor_is_a_half_space_at_its_height() {
    let d = clearance(
        Shape::Sphere { radius: 0.1 },
        at(0.5, -0.3, 0.35),
        Shape::HalfSpace,
        at(0.0, 0.0, 0.2),
    );
    assert!((d - 0.05).abs() < 1e-12, "{d}");
}

/// Below a raised floor the depth is the height under it (closed form), for a sphere and a box,
/// with the floor as either body of the pair.
#[test]
fn under_a_raised_floor_the_depth_is_the_height_below_it() {
    let floor = at(0.3, 0.1, 0.5);
    let sphere = || Shape::Sphere { radius: 0.1 };
    let cube = || Shape::Box { size: [0.2; 3] };
    for (shape, centre_z, depth) in [(sphere(), 0.3, 0.3), (cube(), 0.35, 0.25)] {
        let d = clearance(
            shape.clone(),
            at(0.5, -0.3, centre_z),
            Shape::HalfSpace,
            floor,
        );
        assert!((d + depth).abs() < 1e-12, "{shape:?}: {d}");
        let d = clearance(
            Shape::HalfSpace,
            floor,
            shape.clone(),
            at(0.5, -0.3, centre_z),
        );
        assert!((d + depth).abs() < 1e-12, "{shape:?}, floor first: {d}");
    }
}

#[test]
fn bad_sizes_name_the_body() {
    let arm = coop_collision::SceneArm {
        name: "R".into(),
        model: coop_kinematics::robots::rx90l(),
        world_from_base: Isometry3::identity(),
    };
    let body = Body {
        name: "obstacle:beam".into(),
        attachment: Attachment::World,
        role: Role::Obstacle,
        parts: vec![(
            Isometry3::identity(),
            Shape::Box {
                size: [0.8, -0.4, 0.1],
            },
        )],
    };
    let error = Scene::new(vec![arm], &[body], &[], 0.0).unwrap_err();
    assert_eq!(
        error.to_string(),
        "body `obstacle:beam`: box size = -0.4 (give a positive, finite number of metres)"
    );
}

/// Points spread over a box's surface (a 9 x 9 grid on each face), in the world.
fn surface(size: [f64; 3], pose: &Isometry3<f64>) -> Vec<nalgebra::Point3<f64>> {
    let mut points = Vec::new();
    for axis in 0..3 {
        for side in [-0.5, 0.5] {
            for i in 0..9 {
                for j in 0..9 {
                    let (u, v) = (i as f64 / 8.0 - 0.5, j as f64 / 8.0 - 0.5);
                    let mut p = [0.0; 3];
                    p[axis] = side * size[axis];
                    p[(axis + 1) % 3] = u * size[(axis + 1) % 3];
                    p[(axis + 2) % 3] = v * size[(axis + 2) % 3];
                    points.push(pose * nalgebra::Point3::from(p));
                }
            }
        }
    }
    points
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 64, ..Default::default() })]

    /// Two boxes apart: the check's distance is never above the closest pair of their sampled
    /// surface points (an upper bound of the true distance). Parry's own box-box distance fails
    /// this (it can return the distance of two points far from the closest ones), so coop
    /// measures boxes by GJK.
    #[test]
    fn box_distances_are_never_above_a_sampled_pair(
        size_a in proptest::array::uniform3(0.05..1.0f64),
        size_b in proptest::array::uniform3(0.05..1.0f64),
        offset in proptest::array::uniform3(-1.5..1.5f64),
        rpy_a in proptest::array::uniform3(-3.1..3.1f64),
        rpy_b in proptest::array::uniform3(-3.1..3.1f64),
    ) {
        let pa = Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_euler_angles(rpy_a[0], rpy_a[1], rpy_a[2]));
        let pb = Isometry3::from_parts(Translation3::from(Vector3::from(offset)), UnitQuaternion::from_euler_angles(rpy_b[0], rpy_b[1], rpy_b[2]));
        let d = clearance(Shape::Box { size: size_a }, pa, Shape::Box { size: size_b }, pb);
        let (sa, sb) = (surface(size_a, &pa), surface(size_b, &pb));
        let sampled = sa.iter().flat_map(|p| sb.iter().map(move |q| (p - q).norm())).fold(f64::INFINITY, f64::min);
        proptest::prop_assert!(d <= sampled + 1e-9, "check {d}, sampled pair {sampled}");
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 256, ..Default::default() })]

    /// The same, for the case parry's box-box distance gets wrong: a thin plate tilted under a
    /// box, a few millimetres apart, faces nearly parallel (the fixture of
    /// `tasks/paper-fixture.toml`).
    #[test]
    fn a_tilted_plate_just_under_a_box_is_measured_to_its_closest_pair(
        tilt in 0.3..0.8f64,
        gap in 0.001..0.02f64,
        shift in -0.1..0.1f64,
    ) {
        let plate = [1.8, 0.8, 0.04];
        let pa = Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_euler_angles(tilt, 0.0, 0.0));
        // The plate's highest point: its +y top edge.
        let top = 0.4 * tilt.sin() + 0.02 * tilt.cos();
        let edge_y = 0.4 * tilt.cos() - 0.02 * tilt.sin();
        let block = [0.4, 0.2, 0.06];
        let pb = Isometry3::translation(0.4 + shift, edge_y, top + gap + 0.03);
        let d = clearance(Shape::Box { size: plate }, pa, Shape::Box { size: block }, pb);
        proptest::prop_assert!((d - gap).abs() < 1e-6, "check {d}, gap {gap}");
    }
}

/// The eight corners of a box of full extents `size`, centred, as a convex hull (a box that goes
/// through GJK and EPA rather than the box-box closed form).
fn box_hull(size: [f64; 3]) -> Shape {
    let h = size.map(|s| s / 2.0);
    let points = (0..8)
        .map(|k| {
            let sign = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
            Vector3::new(sign(1) * h[0], sign(2) * h[1], sign(4) * h[2])
        })
        .collect();
    Shape::ConvexHull { points }
}

/// Two identical boxes at the same pose: the smallest translation that separates them is along
/// the axis of least extent, by half the two extents there (closed form: depth = min_i
/// (h_a,i + h_b,i) for coincident centres and axes).
#[test]
fn coincident_boxes_are_as_deep_as_their_thinnest_axis() {
    let size = [0.4, 0.3, 0.1];
    let pose = Isometry3::from_parts(
        Translation3::new(0.3, -0.2, 0.5),
        UnitQuaternion::from_euler_angles(0.3, -0.2, 0.7),
    );
    let depth = 0.1; // min_i (size_i / 2 + size_i / 2)
    let boxes = clearance(Shape::Box { size }, pose, Shape::Box { size }, pose);
    assert!((boxes + depth).abs() < 1e-9, "Box with Box: {boxes}");
    let hulls = clearance(box_hull(size), pose, box_hull(size), pose);
    assert!(
        (hulls + depth).abs() < 1e-9,
        "hull with hull (EPA): {hulls}"
    );
    let mixed = clearance(Shape::Box { size }, pose, box_hull(size), pose);
    assert!((mixed + depth).abs() < 1e-9, "Box with hull (EPA): {mixed}");
}

/// Two coincident capsules of radius r: separated by a shift of 2r across their axis. Their
/// difference is curved, where EPA stops on a polytope close to it: the depth reported is the
/// support along EPA's normal, the length of a translation that does separate them, so it is
/// never below the closed form, and within 1 mm of it (0.09 mm here).
#[test]
fn coincident_capsules_are_as_deep_as_their_diameter() {
    let capsule = Shape::Capsule {
        a: Vector3::new(0.0, 0.0, -0.3),
        b: Vector3::new(0.0, 0.0, 0.3),
        radius: 0.07,
    };
    let pose = Isometry3::from_parts(
        Translation3::new(0.2, 0.1, 0.4),
        UnitQuaternion::from_euler_angles(0.5, 0.1, -0.4),
    );
    let d = clearance(capsule.clone(), pose, capsule, pose);
    assert!(d <= -0.14 + 1e-12 && d > -0.14 - 1e-3, "{d}");
}

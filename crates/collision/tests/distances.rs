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
    checker.visit(0.0, &[[0.0; 6]]);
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

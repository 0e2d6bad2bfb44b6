//! The clearance gradient of an arm against central differences of the distance it measures:
//! apart (GJK), overlapping (EPA) and above the floor, on RX-90L arms with link capsules.

#![allow(clippy::unwrap_used)]

use coop_collision::{
    Attachment, Body, ClearanceGradient, MeshPaths, Role, Scene, SceneArm, Shape, arm_bodies,
};
use coop_kinematics::{ArmModel, ModelSource};
use coop_se3::{Isometry3, Vector3};
use proptest::prelude::*;

fn rx90l_with_radii() -> ArmModel {
    let ModelSource::Dh(mut table) = coop_kinematics::robots::rx90l().source().clone() else {
        unreachable!("the RX-90L is a DH table")
    };
    for (joint, r) in table
        .joints
        .iter_mut()
        .zip([0.1, 0.08, 0.0, 0.06, 0.0, 0.04])
    {
        joint.radius = (r > 0.0).then_some(r);
    }
    table.to_model().unwrap()
}

fn obstacle(name: &str, pose: Isometry3<f64>, shape: Shape) -> Body {
    Body {
        name: format!("obstacle:{name}"),
        attachment: Attachment::World,
        role: if matches!(shape, Shape::HalfSpace) {
            Role::Floor
        } else {
            Role::Obstacle
        },
        parts: vec![(pose, shape)],
    }
}

/// One RX-90L, 0.3 m off the world origin, with `extra` fixed bodies.
fn scene(extra: Vec<Body>) -> Scene {
    let arm = SceneArm {
        name: "R".into(),
        model: rx90l_with_radii(),
        world_from_base: Isometry3::translation(0.3, 0.0, 0.0),
    };
    let mut bodies = arm_bodies(&arm.model, 0, "R", &MeshPaths::default()).unwrap();
    bodies.extend(extra);
    Scene::new(vec![arm], &bodies, &[], 0.0).unwrap()
}

fn obstacles() -> Vec<Body> {
    vec![
        obstacle(
            "box",
            Isometry3::translation(1.0, 0.0, 1.2),
            Shape::Box {
                size: [0.2, 0.3, 0.2],
            },
        ),
        obstacle(
            "bar",
            Isometry3::translation(-0.3, 0.3, 1.0),
            Shape::Capsule {
                a: [0.0, -0.5, 0.0].into(),
                b: [0.0, 0.5, 0.0].into(),
                radius: 0.05,
            },
        ),
        obstacle(
            "ball",
            Isometry3::translation(0.6, -0.6, 0.6),
            Shape::Sphere { radius: 0.15 },
        ),
    ]
}

/// The nearest distance and body pair at `q`, and the gradient there.
fn at(g: &mut ClearanceGradient<'_>, q: &[f64]) -> Option<(f64, String, String, Vec<f64>)> {
    let mut grad = vec![0.0; q.len()];
    let n = g.gradient(0, q, &mut grad).unwrap()?;
    Some((n.distance, n.body.into(), n.obstacle.into(), grad))
}

/// The gradient against central differences with step `h`, where the nearest pair is the same
/// at both ends of every difference; the number of joints compared.
fn compare(g: &mut ClearanceGradient<'_>, q: &[f64], h: f64, tolerance: f64) -> usize {
    let (d, a, b, grad) = at(g, q).unwrap();
    let mut compared = 0;
    for j in 0..q.len() {
        let moved = |s: f64| {
            let mut v = q.to_vec();
            v[j] += s;
            v
        };
        let (plus, minus) = (at(g, &moved(h)).unwrap(), at(g, &moved(-h)).unwrap());
        if (&plus.1, &plus.2, &minus.1, &minus.2) != (&a, &b, &a, &b) {
            continue;
        }
        let fd = (plus.0 - minus.0) / (2.0 * h);
        assert!(
            (fd - grad[j]).abs() <= tolerance * (1.0 + grad[j].abs()),
            "joint {}: gradient {} vs central difference {fd} ({a} to {b} at {d} m, q = {q:?})",
            j + 1,
            grad[j]
        );
        compared += 1;
    }
    compared
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn the_gradient_is_the_derivative_of_the_nearest_distance(
        q in prop::collection::vec(-2.5..2.5f64, 6),
    ) {
        let scene = scene(obstacles());
        let mut g = ClearanceGradient::new(&scene);
        // GJK meets the cores' closest points exactly (polytopes: segments, points, boxes):
        // with a step of 1e-5 rad the difference's truncation (h^2 d''' / 6) is near 1e-10.
        compare(&mut g, &q, 1e-5, 1e-8);
    }
}

#[test]
fn overlapping_bodies_have_the_gradient_of_their_depth() {
    // A ball beside the arm, then a smaller one centred 0.04 m inside the arm's nearest point.
    let q = [0.3, -0.4, 0.5, 0.2, 0.6, -0.1];
    let ball = |c: Vector3<f64>, r: f64| {
        obstacle(
            "ball",
            Isometry3::translation(c.x, c.y, c.z),
            Shape::Sphere { radius: r },
        )
    };
    let apart = scene(vec![ball(Vector3::new(0.9, -0.5, 0.9), 0.1)]);
    let mut g = ClearanceGradient::new(&apart);
    let mut grad = vec![0.0; 6];
    let near = g.gradient(0, &q, &mut grad).unwrap().unwrap();
    assert!(near.distance > 0.0, "{near:?}");
    let inside = scene(vec![ball(near.point + 0.04 * near.normal, 0.08)]);
    let mut g = ClearanceGradient::new(&inside);
    let (d, body, _, grad) = at(&mut g, &q).unwrap();
    assert!(
        d < -0.05,
        "{body}: {d} m should be a penetration of about 0.12 m"
    );
    assert!(grad.iter().any(|x| x.abs() > 0.05), "{grad:?}");
    assert_eq!(compare(&mut g, &q, 1e-6, 1e-4), 6, "{body}");
}

#[test]
fn above_the_floor_the_gradient_is_the_lowest_point_rising() {
    let floor = obstacle(
        "floor",
        Isometry3::translation(0.0, 0.0, -0.1),
        Shape::HalfSpace,
    );
    let scene = scene(vec![floor]);
    let mut g = ClearanceGradient::new(&scene);
    // The arm reaching down and out, its wrist lowest.
    let q = [0.2, 1.2, 0.6, 0.3, 0.9, 0.0];
    let (d, body, obstacle, grad) = at(&mut g, &q).unwrap();
    assert_eq!(obstacle, "obstacle:floor");
    assert!(d > 0.0 && d < 0.8, "{body}: {d} m");
    // Turning about the vertical base axis does not change any height.
    assert!(grad[0].abs() < 1e-12, "{grad:?}");
    assert!(compare(&mut g, &q, 1e-6, 1e-5) >= 4);
}

#[test]
fn a_scene_without_fixed_bodies_has_no_gradient() {
    let scene = scene(Vec::new());
    let mut g = ClearanceGradient::new(&scene);
    assert!(!g.has_pairs(0));
    let mut grad = vec![1.0; 6];
    assert!(g.gradient(0, &[0.0; 6], &mut grad).unwrap().is_none());
    assert_eq!(grad, [0.0; 6]);
    assert!(g.gradient(0, &[0.0; 5], &mut grad).is_err());
    assert!(g.gradient(1, &[0.0; 6], &mut grad).is_err());
}

#[test]
fn the_floor_distance_falls_by_the_floors_rise_into_penetration() {
    // The arm's lowest point stays where it is: the distance is its height above the floor,
    // positive or (the floor raised past it) negative.
    let q = [0.2, 1.2, 0.6, 0.3, 0.9, 0.0];
    let mut lowest = Vec::new();
    for h in [-1.0, -0.1, 0.2, 0.5] {
        let floor = obstacle(
            "floor",
            Isometry3::translation(0.0, 0.0, h),
            Shape::HalfSpace,
        );
        let scene = scene(vec![floor]);
        let mut g = ClearanceGradient::new(&scene);
        let mut grad = vec![0.0; 6];
        let n = g.gradient(0, &q, &mut grad).unwrap().unwrap();
        assert!((n.normal - Vector3::z()).norm() < 1e-12, "{n:?}");
        lowest.push((n.distance + h, n.point.z));
    }
    for (height, z) in &lowest {
        assert!(
            (height - lowest[0].0).abs() < 1e-12 && (z - height).abs() < 1e-12,
            "{lowest:?}"
        );
    }
    assert!(lowest[0].0 > 0.2 && lowest[0].0 < 0.5, "{lowest:?}");
}

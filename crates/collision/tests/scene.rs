//! What may touch and what may not, on RX-90L arms with link capsules; and the check's cost
//! falling with the clearance.

#![allow(clippy::unwrap_used)]

use coop_collision::{
    Attachment, Body, Checker, MeshPaths, Role, Scene, SceneArm, Shape, arm_bodies,
};
use coop_kinematics::{ArmModel, ModelSource};
use coop_se3::Isometry3;

const RADII: [f64; 6] = [0.1, 0.08, 0.0, 0.06, 0.0, 0.04];

/// The RX-90L with capsules of `RADII` on its links (0: none).
fn rx90l_with_radii() -> ArmModel {
    let ModelSource::Dh(mut table) = coop_kinematics::robots::rx90l().source().clone() else {
        unreachable!("the RX-90L is a DH table")
    };
    for (joint, &r) in table.joints.iter_mut().zip(&RADII) {
        joint.radius = (r > 0.0).then_some(r);
    }
    table.to_model().unwrap()
}

fn rx90l(name: &str, world_from_base: Isometry3<f64>) -> SceneArm {
    SceneArm {
        name: name.into(),
        model: rx90l_with_radii(),
        world_from_base,
    }
}

fn links(arms: &[SceneArm]) -> Vec<Body> {
    arms.iter()
        .enumerate()
        .flat_map(|(i, a)| arm_bodies(&a.model, i, &a.name, &MeshPaths::default()).unwrap())
        .collect()
}

#[test]
fn adjacent_links_skip_the_links_without_geometry_and_the_rest_is_checked() {
    let arms = vec![rx90l("R1", Isometry3::identity())];
    let bodies = links(&arms);
    let names: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
    // Links 3 and 5 of the RX-90L have no length (the elbow and the wrist centre).
    assert_eq!(names, ["R1/link_1", "R1/link_2", "R1/link_4", "R1/link_6"]);
    let scene = Scene::new(arms, &bodies, &[], 0.0).unwrap();
    let pairs: Vec<(&str, &str)> = scene.pairs().collect();
    // 1-2, 2-4 and 4-6 are adjacent (nothing between them); 1-4, 1-6 and 2-6 are checked.
    assert_eq!(
        pairs,
        [
            ("R1/link_1", "R1/link_4"),
            ("R1/link_1", "R1/link_6"),
            ("R1/link_2", "R1/link_6")
        ]
    );
}

#[test]
fn two_arms_on_one_base_collide_at_the_first_instant() {
    let arms = vec![
        rx90l("R1", Isometry3::identity()),
        rx90l("R2", Isometry3::identity()),
    ];
    let bodies = links(&arms);
    let scene = Scene::new(arms, &bodies, &[], 0.0).unwrap();
    let mut checker = Checker::new(&scene);
    let q = [0.1, -0.2, 0.4, 0.0, 0.3, 0.0];
    checker.visit(0.0, &[q, q]).unwrap();
    let report = checker.report();
    let first = &report.collisions[0];
    assert!(
        first.a.starts_with("R1/") && first.b.starts_with("R2/"),
        "{first:?}"
    );
    assert_eq!(first.t_first, 0.0);
    assert!(report.min_clearance < 0.0);
}

#[test]
fn the_object_may_touch_the_hands_the_floor_the_bases_and_allowed_pairs_are_left_out() {
    let arms = vec![
        rx90l("R1", Isometry3::identity()),
        rx90l("R2", Isometry3::translation(2.0, 0.0, 0.0)),
    ];
    let mut bodies = links(&arms);
    bodies.push(Body {
        name: "R1/tool".into(),
        attachment: Attachment::Tool { arm: 0 },
        role: Role::Tool,
        parts: vec![(
            Isometry3::identity(),
            Shape::Box {
                size: [0.1, 0.1, 0.05],
            },
        )],
    });
    bodies.push(Body {
        name: "object".into(),
        attachment: Attachment::Tool { arm: 0 },
        role: Role::Object,
        parts: vec![(
            Isometry3::identity(),
            Shape::Box {
                size: [1.0, 0.5, 0.02],
            },
        )],
    });
    bodies.push(Body {
        name: "floor".into(),
        attachment: Attachment::World,
        role: Role::Floor,
        parts: vec![(Isometry3::identity(), Shape::HalfSpace)],
    });
    let allow = [("R2/link_4".to_owned(), "object".to_owned())];
    let scene = Scene::new(arms, &bodies, &allow, 0.0).unwrap();
    let pairs: Vec<(&str, &str)> = scene.pairs().collect();
    let has = |a: &str, b: &str| pairs.contains(&(a, b)) || pairs.contains(&(b, a));
    for hand in ["R1/link_6", "R1/tool", "R2/link_6", "R2/link_4"] {
        assert!(!has(hand, "object"), "{hand}");
    }
    assert!(has("R1/link_4", "object") && has("R2/link_2", "object"));
    assert!(!has("R1/link_1", "floor") && !has("R2/link_1", "floor"));
    assert!(has("R1/link_2", "floor") && has("object", "floor"));
    // An allowed pair must name bodies that are there.
    let wrong = [("R2/link_9".to_owned(), "object".to_owned())];
    let scene = Scene::new(
        vec![rx90l("R1", Isometry3::identity())],
        &bodies[..4],
        &wrong,
        0.0,
    );
    assert!(
        scene
            .unwrap_err()
            .to_string()
            .contains("no body is named `R2/link_9`")
    );
}

/// Exact distance queries of a sweep of joint 2 across the vertical, in `n` instants, with a
/// ball `gap` above the arm's top at the vertical.
fn evaluations(gap: f64, n: usize) -> u64 {
    let arms = vec![rx90l("R1", Isometry3::identity())];
    let mut bodies = links(&arms);
    // Straight up, the flange is at 1.605 m and link 6's capsule ends 0.04 m above it.
    let at = Isometry3::translation(0.0, 0.0, 1.605 + 0.04 + 0.05 + gap);
    bodies.push(Body {
        name: "obstacle:ball".into(),
        attachment: Attachment::World,
        role: Role::Obstacle,
        parts: vec![(at, Shape::Sphere { radius: 0.05 })],
    });
    let scene = Scene::new(arms, &bodies, &[], 0.0).unwrap();
    let mut checker = Checker::new(&scene);
    for k in 0..=n {
        let s = k as f64 / n as f64;
        checker
            .visit(s, &[[0.0, 0.6 * s - 0.3, 0.0, 0.0, 0.0, 0.0]])
            .unwrap();
    }
    let report = checker.report();
    assert!(report.collisions.is_empty(), "{report:?}");
    let (a, b, t) = report.closest.clone().unwrap();
    assert_eq!((a.as_str(), b.as_str()), ("R1/link_6", "obstacle:ball"));
    // The closest approach is the gap, at the vertical: measured to within the 1 % tolerance
    // (joint 2 turns 0.6 rad: 1 % of the gap is reached about 0.05 rad off the vertical).
    let min = report.min_clearance;
    assert!(
        gap - 1e-12 <= min && min <= gap / (1.0 - 0.01),
        "{report:?}"
    );
    assert!((t - 0.5).abs() < 0.1, "{report:?}");
    report.evaluations
}

#[test]
fn the_checks_cost_falls_with_the_clearance_not_with_n() {
    let (near, far) = (evaluations(0.002, 4000), evaluations(0.2, 4000));
    assert!(far * 4 < near, "far {far}, near {near}");
    // Ten times the instants: about as many queries for the far ball, not ten times.
    let far_fine = evaluations(0.2, 40_000);
    assert!(far_fine < 2 * far, "{far_fine} vs {far}");
}

#[test]
fn a_configuration_that_does_not_fit_is_refused_not_a_panic() {
    let arms = vec![rx90l("R1", Isometry3::identity())];
    let bodies = links(&arms);
    let scene = Scene::new(arms, &bodies, &[], 0.0).unwrap();
    let mut checker = Checker::new(&scene);
    let error = checker.visit(0.0, &[[0.0; 5]]).unwrap_err();
    assert_eq!(
        error.to_string(),
        "arm 0: 5 joint values given, the arm has 6 (0: no such arm)"
    );
    assert!(checker.visit(0.0, &[[0.0; 6], [0.0; 6]]).is_err());
    assert!(checker.visit(0.0, &[[0.0; 6]]).is_ok());
}

#[test]
fn clearance_at_refuses_a_configuration_that_does_not_fit_as_visit_does() {
    let arms = vec![rx90l("R1", Isometry3::identity())];
    let bodies = links(&arms);
    let scene = Scene::new(arms, &bodies, &[], 0.0).unwrap();
    let mut checker = Checker::new(&scene);
    let error = checker.clearance_at(&[[0.0; 5]]).unwrap_err();
    assert_eq!(
        error.to_string(),
        "arm 0: 5 joint values given, the arm has 6 (0: no such arm)"
    );
    let error = checker.clearance_at(&[[0.0; 6], [0.0; 6]]).unwrap_err();
    assert_eq!(
        error.to_string(),
        "arm 1: 6 joint values given, the arm has 0 (0: no such arm)"
    );
    assert!(
        checker
            .clearance_at(&[[0.1, -0.2, 0.4, 0.0, 0.3, 0.0]])
            .unwrap()
            .unwrap()
            > 0.0
    );
}

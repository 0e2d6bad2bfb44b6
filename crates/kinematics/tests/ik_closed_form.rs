//! Closed-form IK of 6R arms with a spherical wrist (`SphericalWristIk`): round trips on the
//! sample arms (DH and URDF) and on a general oblique arm, branch labels, singularities, errors.

mod common;

use common::{Rng, random_q};
use std::f64::consts::{PI, TAU};

use coop_kinematics::ik::{Branch, BranchSolution, IkError, SphericalWristIk};
use coop_kinematics::robots::{self, PUMA560_URDF, RX90L_URDF};
use coop_kinematics::{ArmModel, ArmWorkspace, JointLimits, arm_from_urdf_str};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// SplitMix64: a tiny seeded generator, enough for test sampling.
/// A configuration inside the limits (`[-pi, pi]` for an unbounded joint).
fn configuration(rng: &mut Rng, model: &ArmModel) -> [f64; 6] {
    let q = random_q(model, rng);
    std::array::from_fn(|k| q[k])
}

fn wrap(x: f64) -> f64 {
    let y = x.rem_euclid(TAU);
    if y > PI { y - TAU } else { y }
}

/// Largest joint difference modulo `2 pi`.
fn distance_mod_2pi(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| wrap(x - y).abs())
        .fold(0.0, f64::max)
}

/// Translation error (m) and rotation error (rad) between two poses.
fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    let dt = (a.translation.vector - b.translation.vector).norm();
    let dr = a.rotation.angle_to(&b.rotation);
    (dt, dr)
}

fn urdf(text: &str) -> ArmModel {
    arm_from_urdf_str(text, &Default::default()).expect("sample URDF loads")
}

fn iso(t: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// A 6R arm with no special angle anywhere: axes 1 and 2 meet at an oblique angle, axis 3 is
/// skew to both, and the wrist axes meet in one point at oblique angles (not orthogonal).
fn general_arm() -> ArmModel {
    let free = JointLimits::UNBOUNDED;
    ArmModel::builder("general oblique arm")
        .revolute("j1", iso([0.05, -0.02, 0.1], [0.1, -0.05, 0.3]), free)
        // origin on axis 1 (the z of joint 1's frame), axis tilted: axes 1 and 2 meet.
        .revolute("j2", iso([0.0, 0.0, 0.35], [1.2, 0.2, -0.4]), free)
        .revolute("j3", iso([0.4, 0.05, 0.12], [0.15, -0.1, 0.25]), free)
        .revolute("j4", iso([0.03, 0.1, -0.05], [-1.3, 0.1, 0.2]), free)
        // origin on axis 4; joint 6 at the same point: a spherical wrist with oblique axes.
        .revolute("j5", iso([0.0, 0.0, 0.5], [1.1, 0.3, -0.2]), free)
        .revolute("j6", iso([0.0, 0.0, 0.0], [-0.9, 0.4, 0.6]), free)
        .flange(iso([0.02, -0.03, 0.1], [0.2, 0.1, 0.3]))
        .build()
        .expect("a valid model")
}

/// The same arm with the sense of joint `k` reversed (its frame turned by pi about x): the pose
/// at `q` with `q[k]` negated is the pose of the original at `q`.
fn reverse_joint(model: &ArmModel, k: usize) -> ArmModel {
    let flip = Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), PI),
    );
    let mut builder = ArmModel::builder("reversed");
    for (i, joint) in model.joints().iter().enumerate() {
        let mut previous_from_joint = joint.previous_from_joint;
        let mut limits = joint.limits;
        if i == k {
            previous_from_joint *= flip;
            limits = JointLimits {
                lower: -limits.upper,
                upper: -limits.lower,
                ..limits
            };
        }
        if i == k + 1 {
            previous_from_joint = flip.inverse() * previous_from_joint;
        }
        builder = builder.joint(&joint.name, joint.kind, previous_from_joint, limits);
    }
    let mut flange = *model.last_from_flange();
    if k + 1 == model.dof() {
        flange = flip.inverse() * flange;
    }
    builder
        .flange(flange)
        .tool(*model.flange_from_tool())
        .build()
        .expect("a valid model")
}

fn sample_models() -> Vec<(&'static str, ArmModel)> {
    vec![
        ("rx90l", robots::rx90l()),
        ("puma560", robots::puma560()),
        ("rx90l urdf", urdf(RX90L_URDF)),
        ("puma560 urdf", urdf(PUMA560_URDF)),
        (
            "rx90l with tool",
            robots::rx90l().with_tool(iso([0.03, -0.02, 0.15], [0.3, -0.2, 0.5])),
        ),
    ]
}

/// Checks every returned solution of `target`, and that `solve_branch` gives each branch's
/// solution bit for bit (it finishes the raw solution of that branch alone) and `NoSolution`
/// for a branch `solve` does not return; returns them.
fn check_solutions(
    name: &str,
    model: &ArmModel,
    ik: &SphericalWristIk,
    ws: &mut ArmWorkspace,
    target: &Isometry3<f64>,
) -> Vec<BranchSolution> {
    let solutions = ik
        .solve(target)
        .unwrap_or_else(|e| panic!("{name}: {e} for {target}"));
    assert!(!solutions.is_empty() && solutions.len() <= 8);
    for (i, solution) in solutions.iter().enumerate() {
        assert!(
            solution.q.iter().all(|x| x.is_finite()),
            "{name}: {solution:?}"
        );
        assert!(solution.residual <= 1e-10, "{name}: residual {solution:?}");
        let reached = model
            .forward_kinematics(ws, &solution.q)
            .expect("6 finite joint values");
        let (dt, dr) = pose_error(&reached, target);
        assert!(
            dt <= 1e-10 && dr <= 1e-10,
            "{name}: pose error {dt:e} m {dr:e} rad, {solution:?}"
        );
        assert_eq!(
            ik.branch_of(&solution.q),
            solution.branch,
            "{name}: label of {solution:?}"
        );
        assert_eq!(solution.within_limits, model.within_limits(&solution.q));
        if i > 0 {
            assert!(
                solutions[i - 1].branch.index() < solution.branch.index(),
                "{name}: order"
            );
        }
    }
    for branch in Branch::ALL {
        match (
            solutions.iter().find(|s| s.branch == branch),
            ik.solve_branch(target, branch),
        ) {
            (Some(expected), Ok(solution)) => assert_eq!(solution, *expected, "{name}: {branch}"),
            (None, Err(IkError::NoSolution { .. })) => {}
            (expected, got) => {
                panic!("{name}: {branch}: solve has {expected:?}, solve_branch {got:?}")
            }
        }
    }
    solutions
}

#[test]
fn round_trip_on_the_sample_arms() {
    let mut rng = Rng::new(0x5eed_0001);
    for (name, model) in sample_models() {
        let ik = SphericalWristIk::new(&model).unwrap();
        assert_eq!(ik.q5_straight(), 0.0, "{name}");
        let mut ws = ArmWorkspace::new(&model);
        let mut regular = 0;
        for _ in 0..1000 {
            let q = configuration(&mut rng, &model);
            let target = model.forward_kinematics(&mut ws, &q).unwrap();
            let solutions = check_solutions(name, &model, &ik, &mut ws, &target);
            let sigma_min = model.conditioning(&mut ws, &q).unwrap().sigma_min();
            if sigma_min <= 1e-3 {
                continue;
            }
            regular += 1;
            assert_eq!(solutions.len(), 8, "{name}: q = {q:?} gives {solutions:?}");
            for (i, a) in solutions.iter().enumerate() {
                for b in &solutions[..i] {
                    assert_ne!(a.branch, b.branch);
                    assert!(
                        distance_mod_2pi(&a.q, &b.q) > 1e-6,
                        "{name}: {a:?} == {b:?}"
                    );
                }
            }
            let branch = ik.branch_of(&q);
            let own = solutions.iter().find(|s| s.branch == branch).unwrap();
            assert!(
                distance_mod_2pi(&own.q, &q) < 1e-9,
                "{name}: {q:?} came back as {own:?}"
            );
            assert!(own.within_limits, "{name}: {own:?}");
            assert_eq!(ik.solve_branch(&target, branch).unwrap(), *own);
        }
        assert!(regular > 700, "{name}: only {regular} regular samples");
    }
}

#[test]
fn round_trip_on_a_general_oblique_arm() {
    let model = general_arm();
    let ik = SphericalWristIk::new(&model).unwrap();
    let mut ws = ArmWorkspace::new(&model);
    let mut rng = Rng::new(0x5eed_0002);
    let mut regular = 0;
    for _ in 0..1000 {
        let q = configuration(&mut rng, &model);
        let target = model.forward_kinematics(&mut ws, &q).unwrap();
        let solutions = check_solutions("general", &model, &ik, &mut ws, &target);
        if model.conditioning(&mut ws, &q).unwrap().sigma_min() <= 1e-3 {
            continue;
        }
        regular += 1;
        let branch = ik.branch_of(&q);
        let own = solutions.iter().find(|s| s.branch == branch).unwrap();
        assert!(
            distance_mod_2pi(&own.q, &q) < 1e-9,
            "{q:?} came back as {own:?}"
        );
    }
    assert!(regular > 700);
}

#[test]
fn dh_and_urdf_models_agree_on_branches() {
    let pairs = [
        (robots::rx90l(), urdf(RX90L_URDF)),
        (robots::puma560(), urdf(PUMA560_URDF)),
    ];
    let mut rng = Rng::new(0x5eed_0003);
    for (dh, from_urdf) in pairs {
        let (a, b) = (
            SphericalWristIk::new(&dh).unwrap(),
            SphericalWristIk::new(&from_urdf).unwrap(),
        );
        for _ in 0..300 {
            let q = configuration(&mut rng, &dh);
            assert_eq!(a.branch_of(&q), b.branch_of(&q), "{}: {q:?}", dh.name());
        }
    }
}

#[test]
fn reversing_a_joint_sense_keeps_shoulder_and_elbow_labels() {
    let mut rng = Rng::new(0x5eed_0004);
    for model in [robots::rx90l(), robots::puma560()] {
        let ik = SphericalWristIk::new(&model).unwrap();
        let mut ws = ArmWorkspace::new(&model);
        for k in 0..6 {
            let reversed = reverse_joint(&model, k);
            let ik_reversed = SphericalWristIk::new(&reversed).unwrap();
            let mut ws_reversed = ArmWorkspace::new(&reversed);
            for _ in 0..50 {
                let q = configuration(&mut rng, &model);
                let mut q_reversed = q;
                q_reversed[k] = -q[k];
                let pose = model.forward_kinematics(&mut ws, &q).unwrap();
                let pose_reversed = reversed
                    .forward_kinematics(&mut ws_reversed, &q_reversed)
                    .unwrap();
                let (dt, dr) = pose_error(&pose, &pose_reversed);
                assert!(dt < 1e-12 && dr < 1e-12);
                let (a, b) = (ik.branch_of(&q), ik_reversed.branch_of(&q_reversed));
                assert_eq!(
                    (a.shoulder, a.elbow),
                    (b.shoulder, b.elbow),
                    "joint {k}, {q:?}"
                );
                // The wrist label follows the sign of q5 as modelled.
                if k != 4 {
                    assert_eq!(a.wrist, b.wrist, "joint {k}, {q:?}");
                } else if (q[4] - ik.q5_straight()).sin().abs() > 1e-9 {
                    assert_ne!(a.wrist, b.wrist);
                }
            }
        }
    }
}

/// A configuration and Corke's eight solutions for its pose.
type CorkeCase = ([f64; 6], [(&'static str, [f64; 6]); 8]);

/// Solutions of Corke's `Puma560().ikine_a(T, config)` (Robotics Toolbox for Python 1.5.0,
/// pedestal `links[0].d = 0` as in `robots/puma560.toml`) for `T = fkine(q)`.
const CORKE_PUMA560: [CorkeCase; 2] = [
    (
        [0.3, 0.6, -2.4, 0.4, 0.7, -0.5],
        [
            (
                "run",
                [0.3, 0.6, -2.4, -2.741592653589794, -0.7, 2.641592653589794],
            ),
            ("ruf", [0.3, 0.6, -2.4, 0.4, 0.7, -0.499999999999999]),
            (
                "rdn",
                [
                    0.3,
                    -0.276698696950253,
                    -0.647636820893628,
                    -0.88012934258033,
                    -0.33149637504435,
                    0.665264941011903,
                ],
            ),
            (
                "rdf",
                [
                    0.3,
                    -0.276698696950253,
                    -0.647636820893628,
                    2.261463311009464,
                    0.33149637504435,
                    -2.47632771257789,
                ],
            ),
            (
                "lun",
                [
                    3.057782618321647,
                    2.541592653589793,
                    -0.647636820893628,
                    -0.143022573992704,
                    -0.746321449692684,
                    -3.065803496218804,
                ],
            ),
            (
                "luf",
                [
                    3.057782618321647,
                    2.541592653589793,
                    -0.647636820893628,
                    2.998570079597089,
                    0.746321449692684,
                    0.075789157370989,
                ],
            ),
            (
                "ldn",
                [
                    3.057782618321647,
                    -2.864893956639539,
                    -2.4,
                    -2.514078343665094,
                    -0.165578806932757,
                    -0.650530609246363,
                ],
            ),
            (
                "ldf",
                [
                    3.057782618321647,
                    -2.864893956639539,
                    -2.4,
                    0.627514309924699,
                    0.165578806932757,
                    2.49106204434343,
                ],
            ),
        ],
    ),
    (
        [-1.1, 2.0, -0.3, -0.8, -1.2, 2.2],
        [
            (
                "run",
                [
                    2.523596104681074,
                    1.141592653589793,
                    -2.747636820893626,
                    2.584677428883523,
                    -0.821693264760445,
                    1.828280268999364,
                ],
            ),
            (
                "ruf",
                [
                    2.523596104681074,
                    1.141592653589793,
                    -2.747636820893626,
                    -0.55691522470627,
                    0.821693264760445,
                    -1.313312384590429,
                ],
            ),
            (
                "rdn",
                [
                    2.523596104681074,
                    -0.083000412404989,
                    -0.3,
                    0.734793291717784,
                    -0.615473712524378,
                    -2.349986814339476,
                ],
            ),
            (
                "rdf",
                [
                    2.523596104681074,
                    -0.083000412404989,
                    -0.3,
                    -2.406799361872009,
                    0.615473712524378,
                    0.791605839250317,
                ],
            ),
            ("lun", [-1.1, 2.0, -0.3, -0.8, -1.2, 2.2]),
            (
                "luf",
                [-1.1, 2.0, -0.3, 2.341592653589793, 1.2, -0.941592653589793],
            ),
            (
                "ldn",
                [
                    -1.1,
                    -3.058592241184804,
                    -2.747636820893627,
                    -1.747478933893707,
                    -0.746641056111266,
                    -2.630868429258238,
                ],
            ),
            (
                "ldf",
                [
                    -1.1,
                    -3.058592241184804,
                    -2.747636820893627,
                    1.394113719696086,
                    0.746641056111266,
                    0.510724224331556,
                ],
            ),
        ],
    ),
];

#[test]
fn puma560_branches_match_corke_ikine_a_letters() {
    let model = robots::puma560();
    let ik = SphericalWristIk::new(&model).unwrap();
    let mut ws = ArmWorkspace::new(&model);
    for (q, corke) in CORKE_PUMA560 {
        let target = model.forward_kinematics(&mut ws, &q).unwrap();
        for (config, expected) in corke {
            // Corke's letters are ours: `n` has q5 <= 0, as our NoFlip.
            let branch: Branch = config.parse().unwrap();
            let solution = ik.solve_branch(&target, branch).unwrap();
            assert!(
                distance_mod_2pi(&solution.q, &expected) < 1e-9,
                "Corke {config} = {expected:?}, ours {branch} = {:?}",
                solution.q
            );
        }
    }
}

#[test]
fn front_reaching_arms_are_right_and_elbow_up_is_above() {
    // RX-90L: upper arm leaning forward, forearm bent down to the front: elbow above the line.
    let model = robots::rx90l();
    let ik = SphericalWristIk::new(&model).unwrap();
    assert_eq!(
        ik.branch_of(&[0.0, 0.3, 1.2, 0.1, 0.5, 0.0]).to_string(),
        "right-up-flip"
    );
    assert_eq!(
        ik.branch_of(&[0.0, 1.4, -1.2, 0.1, -0.5, 0.0]).to_string(),
        "right-down-noflip"
    );
    // The same shape turned about axis 1 by pi: the arm reaches backwards.
    assert_eq!(
        ik.branch_of(&[PI, -0.3, -1.2, 0.1, 0.5, 0.0]).to_string(),
        "left-up-flip"
    );
    // PUMA 560: Corke's qn (upper arm 45 deg up, forearm bent down) and qz (forearm up).
    let model = robots::puma560();
    let ik = SphericalWristIk::new(&model).unwrap();
    assert_eq!(
        ik.branch_of(&[0.0, PI / 4.0, -PI, 0.0, PI / 4.0, 0.0])
            .to_string(),
        "right-up-flip"
    );
    assert_eq!(
        ik.branch_of(&[0.0, 0.0, 0.0, 0.0, -0.1, 0.0]).to_string(),
        "right-down-noflip"
    );
}

#[test]
fn solve_nearest_returns_the_configuration_the_target_came_from() {
    let mut rng = Rng::new(0x5eed_0005);
    for (name, model) in sample_models() {
        let ik = SphericalWristIk::new(&model).unwrap();
        let mut ws = ArmWorkspace::new(&model);
        for _ in 0..200 {
            let q = configuration(&mut rng, &model);
            if model.conditioning(&mut ws, &q).unwrap().sigma_min() <= 1e-3 {
                continue;
            }
            let target = model.forward_kinematics(&mut ws, &q).unwrap();
            let nearest = ik.solve_nearest(&target, &q).unwrap();
            let error = nearest
                .q
                .iter()
                .zip(&q)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(error < 1e-9, "{name}: {q:?} gave {nearest:?}");
            assert!(nearest.within_limits && model.within_limits(&nearest.q));
            assert_eq!(nearest.branch, ik.branch_of(&q));
        }
    }
}

#[test]
fn solve_nearest_without_a_solution_in_the_limits() {
    // RX-90L with joint 1 limited to +-0.1 rad; the target needs q1 = 1 (or 1 - pi).
    let base = robots::rx90l();
    let mut builder = ArmModel::builder("rx90l, joint 1 limited");
    for (k, joint) in base.joints().iter().enumerate() {
        let limits = if k == 0 {
            JointLimits::position(-0.1, 0.1)
        } else {
            joint.limits
        };
        builder = builder.joint(&joint.name, joint.kind, joint.previous_from_joint, limits);
    }
    let model = builder.flange(*base.last_from_flange()).build().unwrap();
    let ik = SphericalWristIk::new(&model).unwrap();
    let q = [1.0, 0.4, 0.9, 0.3, 0.6, -0.2];
    let target = model
        .forward_kinematics(&mut ArmWorkspace::new(&model), &q)
        .unwrap();
    assert!(matches!(
        ik.solve_nearest(&target, &q),
        Err(IkError::NoSolution { .. })
    ));
    let all = ik.solve(&target).unwrap();
    assert_eq!(all.len(), 8);
    assert!(all.iter().all(|s| !s.within_limits));
    // A reference of the wrong length.
    assert!(matches!(
        ik.solve_nearest(&target, &q[..5]),
        Err(IkError::JointVector(_))
    ));
}

#[test]
fn wrist_singularity_gives_finite_exact_solutions() {
    let mut rng = Rng::new(0x5eed_0006);
    for (name, model) in sample_models() {
        let ik = SphericalWristIk::new(&model).unwrap();
        let mut ws = ArmWorkspace::new(&model);
        for _ in 0..100 {
            let mut q = configuration(&mut rng, &model);
            q[4] = 0.0;
            let target = model.forward_kinematics(&mut ws, &q).unwrap();
            let solutions = check_solutions(name, &model, &ik, &mut ws, &target);
            // The singular solution has q4 = 0 (its two wrist solutions coincide: one is kept).
            assert!(solutions.len() < 8, "{name}: {solutions:?}");
            assert!(
                solutions
                    .iter()
                    .any(|s| s.q[3] == 0.0 && s.q[4].abs() < 1e-9),
                "{name}"
            );
            // With a reference, q4 is the reference's and q comes back exactly.
            let nearest = ik.solve_nearest(&target, &q).unwrap();
            assert!(nearest.residual <= 1e-10);
            assert!(
                distance_mod_2pi(&nearest.q, &q) < 1e-9,
                "{name}: {q:?} gave {nearest:?}"
            );
            // The branch that coincides with another one is reported as NoSolution.
            let missing = Branch::ALL
                .iter()
                .find(|b| solutions.iter().all(|s| s.branch != **b));
            let missing = *missing.unwrap();
            assert!(matches!(
                ik.solve_branch(&target, missing),
                Err(IkError::NoSolution { .. })
            ));
        }
    }
}

#[test]
fn stretched_elbow_and_shoulder_singularity_give_finite_exact_solutions() {
    let mut rng = Rng::new(0x5eed_0007);
    let puma_straight = 0.0203f64.atan2(0.4318) - PI / 2.0;
    for (name, model, q3) in [
        ("rx90l", robots::rx90l(), 0.0),
        ("rx90l urdf", urdf(RX90L_URDF), 0.0),
        ("puma560", robots::puma560(), puma_straight),
        ("puma560 urdf", urdf(PUMA560_URDF), puma_straight),
    ] {
        let ik = SphericalWristIk::new(&model).unwrap();
        let mut ws = ArmWorkspace::new(&model);
        for _ in 0..100 {
            let mut q = configuration(&mut rng, &model);
            q[2] = q3;
            // Away from the wrist singularity, which would amplify the 1e-8 uncertainty of q3
            // (the shoulder-wrist distance is stationary in q3 here).
            if q[4].sin().abs() < 0.2 {
                continue;
            }
            let target = model.forward_kinematics(&mut ws, &q).unwrap();
            let solutions = check_solutions(name, &model, &ik, &mut ws, &target);
            let closest = solutions
                .iter()
                .map(|s| distance_mod_2pi(&s.q, &q))
                .fold(f64::INFINITY, f64::min);
            assert!(closest < 1e-6, "{name}: {q:?} not among {solutions:?}");
        }
    }
    // RX-90L with the wrist centre on axis 1: q1 is free, the reference's is kept.
    let model = robots::rx90l();
    let ik = SphericalWristIk::new(&model).unwrap();
    let mut ws = ArmWorkspace::new(&model);
    for q2 in [0.0, 0.5, -0.9] {
        let q3 = -(0.45 * f64::sin(q2) / 0.65).asin() - q2;
        let q = [0.7, q2, q3, 0.4, -0.8, 1.1];
        let target = model.forward_kinematics(&mut ws, &q).unwrap();
        assert!(ik.wrist_centre(&q).xy().norm() < 1e-12);
        check_solutions("rx90l shoulder", &model, &ik, &mut ws, &target);
        let nearest = ik.solve_nearest(&target, &q).unwrap();
        assert!(
            distance_mod_2pi(&nearest.q, &q) < 1e-9,
            "{q:?} gave {nearest:?}"
        );
    }
    // Everything singular at once: the RX-90L at q = 0 (straight up, wrist straight).
    let target = model.forward_kinematics(&mut ws, &[0.0; 6]).unwrap();
    let solutions = check_solutions("rx90l home", &model, &ik, &mut ws, &target);
    assert!(
        solutions
            .iter()
            .any(|s| distance_mod_2pi(&s.q, &[0.0; 6]) < 1e-6)
    );
}

#[test]
fn unreachable_and_non_finite_targets() {
    for model in [robots::rx90l(), robots::puma560()] {
        let ik = SphericalWristIk::new(&model).unwrap();
        let far = Isometry3::translation(5.0, 0.0, 0.0);
        match ik.solve(&far) {
            Err(IkError::Unreachable { reason }) => {
                assert!(reason.contains("from the shoulder point"), "{reason}")
            }
            other => panic!("expected Unreachable, got {other:?}"),
        }
        assert!(matches!(
            ik.solve_branch(&far, Branch::ALL[0]),
            Err(IkError::Unreachable { .. })
        ));
        assert!(matches!(
            ik.solve_nearest(&far, &[0.0; 6]),
            Err(IkError::Unreachable { .. })
        ));
        let nan = Isometry3::translation(f64::NAN, 0.0, 0.5);
        assert!(matches!(ik.solve(&nan), Err(IkError::NonFiniteTarget)));
        let mut bad_rotation = Isometry3::identity();
        bad_rotation.rotation =
            UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(f64::INFINITY, 0.0, 0.0, 0.0));
        assert!(matches!(
            ik.solve(&bad_rotation),
            Err(IkError::NonFiniteTarget)
        ));
    }
    // PUMA 560: the wrist centre on axis 1 is in reach of joint 3 but not of the shoulder offset.
    let model = robots::puma560();
    let ik = SphericalWristIk::new(&model).unwrap();
    match ik.solve(&Isometry3::translation(0.0, 0.0, 0.3)) {
        Err(IkError::Unreachable { reason }) => {
            assert!(reason.contains("joints 1 and 2"), "{reason}")
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
}

#[test]
fn arms_the_closed_form_does_not_apply_to() {
    let reason = |model: &ArmModel| match SphericalWristIk::new(model) {
        Err(IkError::NotApplicable { reason }) => reason,
        other => panic!("expected NotApplicable, got {other:?}"),
    };
    let planar = ArmModel::builder("planar 2R")
        .revolute("shoulder", Isometry3::identity(), JointLimits::UNBOUNDED)
        .revolute(
            "elbow",
            Isometry3::translation(1.0, 0.0, 0.0),
            JointLimits::UNBOUNDED,
        )
        .flange(Isometry3::translation(1.0, 0.0, 0.0))
        .build()
        .unwrap();
    assert!(reason(&planar).contains("6 joints"));

    // The RX-90L with joint 5 moved 0.1 m off axis 4 (a UR-like offset wrist).
    let base = robots::rx90l();
    let rebuilt = |edit: &dyn Fn(usize, Isometry3<f64>) -> Isometry3<f64>,
                   prismatic: Option<usize>| {
        let mut builder = ArmModel::builder("edited");
        for (k, joint) in base.joints().iter().enumerate() {
            let kind = if prismatic == Some(k) {
                coop_kinematics::JointKind::Prismatic
            } else {
                joint.kind
            };
            builder = builder.joint(
                &joint.name,
                kind,
                edit(k, joint.previous_from_joint),
                joint.limits,
            );
        }
        builder.flange(*base.last_from_flange()).build().unwrap()
    };
    let offset_wrist = rebuilt(
        &|k, p| {
            if k == 4 {
                Isometry3::translation(0.1, 0.0, 0.0) * p
            } else {
                p
            }
        },
        None,
    );
    assert!(
        reason(&offset_wrist).contains("axes 4 and 5 do not intersect"),
        "{}",
        reason(&offset_wrist)
    );
    let offset6 = rebuilt(
        &|k, p| {
            if k == 5 {
                Isometry3::translation(0.0, 0.0, 0.05) * p * iso([0.0; 3], [0.3, 0.0, 0.0])
            } else {
                p
            }
        },
        None,
    );
    assert!(reason(&offset6).contains("axis 6"), "{}", reason(&offset6));
    let shoulder_offset = rebuilt(
        &|k, p| {
            if k == 1 {
                Isometry3::translation(0.1, 0.0, 0.0) * p
            } else {
                p
            }
        },
        None,
    );
    assert!(reason(&shoulder_offset).contains("axes 1 and 2 do not intersect"));
    let prismatic = rebuilt(&|_, p| p, Some(2));
    assert!(reason(&prismatic).contains("prismatic"));
    // Elbow joint 3 turned to point through the wrist centre (axis 3 along the forearm).
    let axis3_through_wrist = rebuilt(
        &|k, p| {
            if k == 2 {
                p * iso([0.0; 3], [PI / 2.0, 0.0, 0.0])
            } else if k == 3 {
                iso([0.0; 3], [-PI / 2.0, 0.0, 0.0]) * p
            } else {
                p
            }
        },
        None,
    );
    assert!(
        reason(&axis3_through_wrist).contains("wrist centre lies on axis 3"),
        "{}",
        reason(&axis3_through_wrist)
    );
}

#[test]
fn branch_names_round_trip() {
    for (i, branch) in Branch::ALL.iter().enumerate() {
        assert_eq!(branch.index(), i);
        let text = branch.to_string();
        assert_eq!(text.parse::<Branch>().unwrap(), *branch);
        let short: String = text
            .split('-')
            .map(|p| &p[..1])
            .collect::<Vec<_>>()
            .join("-");
        assert_eq!(short.parse::<Branch>().unwrap(), *branch);
        assert_eq!(short.replace('-', "").parse::<Branch>().unwrap(), *branch);
        assert_eq!(text.to_uppercase().parse::<Branch>().unwrap(), *branch);
    }
    assert_eq!(Branch::ALL[0].to_string(), "right-up-noflip");
    for bad in [
        "",
        "right-up",
        "right-up-noflip-x",
        "rux",
        "middle-up-flip",
        "right--flip",
    ] {
        assert!(bad.parse::<Branch>().is_err(), "{bad}");
    }
}

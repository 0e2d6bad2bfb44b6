//! Numeric IK (damped least squares / Levenberg-Marquardt) and the differential step of eq. (20).

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use approx::assert_relative_eq;
use common::{ODD_AXES_URDF, Rng, random_q};
use coop_kinematics::ik::{IkError, IkSettings};
use coop_kinematics::{ArmWorkspace, ChainSelection, StepError, arm_from_urdf_str, robots};
use coop_se3::{Isometry3, Twist, Vector3, exp_se3, log_se3};

#[test]
fn converges_from_seeds_near_a_solution() {
    let mut rng = Rng::new(21);
    let odd = arm_from_urdf_str(ODD_AXES_URDF, &ChainSelection::default()).unwrap();
    for model in [robots::rx90l(), robots::puma560(), odd] {
        let mut ws = ArmWorkspace::new(&model);
        let mut converged = 0;
        for _ in 0..200 {
            let goal = random_q(&model, &mut rng);
            let target = model.forward_kinematics(&mut ws, &goal).unwrap();
            let mut q: Vec<f64> = goal.iter().map(|g| g + rng.uniform(-0.1, 0.1)).collect();
            let settings = IkSettings {
                respect_limits: false,
                ..IkSettings::default()
            };
            let report = model.solve_ik(&mut ws, &target, &mut q, &settings).unwrap();
            assert!(report.residual <= 1e-12);
            let reached = model.forward_kinematics(&mut ws, &q).unwrap();
            assert!(log_se3(&(reached.inverse() * target)).norm() <= 1e-12);
            converged += 1;
        }
        assert_eq!(converged, 200);
    }
}

#[test]
fn an_unreachable_target_returns_the_best_estimate() {
    let model = robots::rx90l();
    let mut ws = ArmWorkspace::new(&model);
    // 3 m away: beyond the 1.185 m reach.
    let target = Isometry3::translation(3.0, 0.0, 0.5);
    let mut q = vec![0.1, 0.5, 0.5, 0.0, 0.5, 0.0];
    let error = model
        .solve_ik(&mut ws, &target, &mut q, &IkSettings::default())
        .unwrap_err();
    let IkError::NotConverged {
        best,
        residual,
        iterations,
    } = error
    else {
        panic!("{error}")
    };
    assert_eq!(best, q);
    assert!(residual.is_finite() && residual > 1.0);
    assert!(iterations > 0);
    // the best estimate is stretched towards the target: its flange is at the arm's full reach.
    let reached = model.forward_kinematics(&mut ws, &best).unwrap();
    let start = model
        .forward_kinematics(&mut ws, &[0.1, 0.5, 0.5, 0.0, 0.5, 0.0])
        .unwrap();
    assert!(
        (reached.translation.vector - target.translation.vector).norm()
            < (start.translation.vector - target.translation.vector).norm()
    );
    assert!(best.iter().all(|x| x.is_finite()));
}

#[test]
fn iterates_stay_within_the_joint_limits() {
    let model = robots::rx90l();
    let mut ws = ArmWorkspace::new(&model);
    // A pose reachable only with joint 5 beyond its -105 deg limit.
    let outside = [0.0, 0.3, 0.8, 0.0, (-130.0f64).to_radians(), 0.0];
    let target = model.forward_kinematics(&mut ws, &outside).unwrap();
    let mut q = vec![0.0, 0.3, 0.8, 0.0, (-100.0f64).to_radians(), 0.0];
    let result = model.solve_ik(
        &mut ws,
        &target,
        &mut q,
        &IkSettings {
            max_iterations: 50,
            ..IkSettings::default()
        },
    );
    assert!(model.within_limits(&q), "{q:?}");
    if let Ok(report) = result {
        // another configuration inside the limits may reach it; then it must be exact.
        assert!(report.residual <= 1e-12);
    }
}

#[test]
fn non_finite_targets_and_seeds_are_errors() {
    let model = robots::puma560();
    let mut ws = ArmWorkspace::new(&model);
    let mut q = vec![0.0; 6];
    let nan = Isometry3::translation(f64::NAN, 0.0, 0.0);
    assert_eq!(
        model.solve_ik(&mut ws, &nan, &mut q, &IkSettings::default()),
        Err(IkError::NonFiniteTarget)
    );
    let mut short = vec![0.0; 5];
    assert!(matches!(
        model.solve_ik(
            &mut ws,
            &Isometry3::identity(),
            &mut short,
            &IkSettings::default()
        ),
        Err(IkError::JointVector(_))
    ));
}

#[test]
fn differential_step_is_first_order_accurate() {
    // Halving the differential must quarter the pose error of one step: the open-loop drift of
    // the paper (Sec. 4) is a second-order effect.
    let model = robots::puma560();
    let mut ws = ArmWorkspace::new(&model);
    let q0 = [0.3, -0.4, 0.5, 0.6, -0.7, 0.8];
    let base = Twist::new(
        Vector3::new(1e-3, -2e-3, 1.5e-3),
        Vector3::new(2e-3, 1e-3, -3e-3),
    );
    let mut errors = Vec::new();
    for scale in [1.0, 0.5, 0.25] {
        let xi = base * scale;
        let mut q = q0;
        let before = model.forward_kinematics(&mut ws, &q).unwrap();
        model.differential_step(&mut ws, &mut q, &xi).unwrap();
        let after = model.forward_kinematics(&mut ws, &q).unwrap();
        errors.push(log_se3(&((before * exp_se3(&xi)).inverse() * after)).norm());
    }
    assert_relative_eq!(errors[0] / errors[1], 4.0, max_relative = 0.05);
    assert_relative_eq!(errors[1] / errors[2], 4.0, max_relative = 0.05);
}

#[test]
fn differential_step_reports_a_singular_jacobian_and_leaves_q() {
    let model = robots::rx90l();
    let mut ws = ArmWorkspace::new(&model);
    let mut q = [0.0; 6];
    let xi = Twist::new(Vector3::new(1e-3, 0.0, 0.0), Vector3::zeros());
    assert!(matches!(
        model.differential_step(&mut ws, &mut q, &xi),
        Err(StepError::Singular(_))
    ));
    assert_eq!(q, [0.0; 6]);
}

#[test]
fn differential_step_needs_six_joints() {
    let chain = ChainSelection {
        base_link: Some("link_1".into()),
        tip_link: Some("link_4".into()),
    };
    let model = arm_from_urdf_str(robots::RX90L_URDF, &chain).unwrap();
    let mut ws = ArmWorkspace::new(&model);
    let mut q = [0.1, 0.2, 0.3];
    assert_eq!(
        model.differential_step(&mut ws, &mut q, &Twist::zero()),
        Err(StepError::JointCount {
            dof: 3,
            min: 6,
            max: 6
        })
    );
}

//! Unit tests of the per-arm step against the kinematics crate and nalgebra.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

use super::*;
use coop_kinematics::robots;
use coop_se3::Vector3;

#[test]
fn a_step_is_the_kinematics_differential_step_and_sigma_stays_bracketed() {
    for model in [robots::rx90l(), robots::puma560()] {
        let q0 = [0.1, 0.5, 1.2, 0.2, 0.6, -0.3];
        let (mut arm, sigma) = ArmStepper::new(&model, &q0).unwrap();
        assert_eq!(sigma, ArmStepper::exact_sigma_min(&model, &q0).unwrap());
        let mut ws = ArmWorkspace::new(&model);
        let mut q = q0;
        let xi = Twist::new(
            Vector3::new(2e-4, -1e-4, 3e-4),
            Vector3::new(5e-4, 0.0, -4e-4),
        );
        for _ in 0..300 {
            let reported = arm.sigma_min(0.02, 1e-4);
            let exact = ArmStepper::exact_sigma_min(&model, arm.q()).unwrap();
            assert!(reported <= exact * (1.0 + 1e-12), "{reported} > {exact}");
            assert!(
                reported >= exact * 0.98 * (1.0 - 1e-12),
                "{reported} << {exact}"
            );
            arm.step(&xi).unwrap();
            model.differential_step(&mut ws, &mut q, &xi).unwrap();
            for (a, b) in arm.q().iter().zip(&q) {
                assert!((a - b).abs() < 1e-12, "{a} vs {b}");
            }
            let fk = model.forward_kinematics(&mut ws, &q).unwrap();
            assert!(
                (arm.base_from_tool().translation.vector - fk.translation.vector).norm() < 1e-12
            );
        }
    }
}

/// A 7-joint arm with the Franka Panda's joint frames (its URDF origins, as in
/// robots/panda.urdf) and its joint limits.
fn seven_joints() -> ArmModel {
    use coop_kinematics::JointLimits;
    use std::f64::consts::FRAC_PI_2 as H;
    let frame = |x: f64, y: f64, z: f64, roll: f64| {
        Isometry3::new(Vector3::new(x, y, z), Vector3::x() * roll)
    };
    let limits = [
        (-2.8973, 2.8973),
        (-1.7628, 1.7628),
        (-2.8973, 2.8973),
        (-3.0718, -0.0698),
        (-2.8973, 2.8973),
        (-0.0175, 3.7525),
        (-2.8973, 2.8973),
    ];
    let origins = [
        frame(0.0, 0.0, 0.333, 0.0),
        frame(0.0, 0.0, 0.0, -H),
        frame(0.0, -0.316, 0.0, H),
        frame(0.0825, 0.0, 0.0, H),
        frame(-0.0825, 0.384, 0.0, -H),
        frame(0.0, 0.0, 0.0, H),
        frame(0.088, 0.0, 0.0, H),
    ];
    let mut builder = ArmModel::builder("panda-like");
    for (k, (origin, (lower, upper))) in origins.iter().zip(limits).enumerate() {
        builder = builder.revolute(
            &format!("joint{}", k + 1),
            *origin,
            JointLimits::position(lower, upper),
        );
    }
    builder
        .flange(Isometry3::translation(0.0, 0.0, 0.107))
        .build()
        .unwrap()
}

const PANDA_READY: [f64; 7] = [0.1, -0.6, 0.2, -2.2, 0.1, 1.7, 0.8];

/// The body Jacobian (6 x 7) in base axes at `q`, from coop-kinematics' general routine.
fn aligned(model: &ArmModel, q: &[f64]) -> nalgebra::Matrix6xX<f64> {
    let mut ws = ArmWorkspace::new(model);
    model.forward_kinematics(&mut ws, q).unwrap();
    let mut columns = vec![0.0; 6 * model.dof()];
    model
        .base_aligned_jacobian_columns_into(&ws, &mut columns)
        .unwrap();
    nalgebra::Matrix6xX::from_column_slice(&columns)
}

#[test]
fn a_redundant_step_is_the_least_norm_solution_and_sigma_is_the_jacobians() {
    let model = seven_joints();
    let (mut arm, sigma) = ArmStepper::new(&model, &PANDA_READY).unwrap();
    let j = aligned(&model, &PANDA_READY);
    let exact = j.singular_values().min();
    assert!((sigma - exact).abs() <= 1e-12 * exact, "{sigma} vs {exact}");
    assert_eq!(
        sigma,
        ArmStepper::exact_sigma_min(&model, &PANDA_READY).unwrap()
    );
    // J^+ from nalgebra's SVD (Moore-Penrose), applied to the same base-axes twist.
    let xi = Twist::new(
        Vector3::new(2e-4, -1e-4, 3e-4),
        Vector3::new(5e-4, 0.0, -4e-4),
    );
    let rhs = model.body_twist_in_base_axes(&arm.ws, &xi);
    let expected = j.clone().pseudo_inverse(1e-12).unwrap() * rhs;
    arm.step(&xi).unwrap();
    for (k, (q, q0)) in arm.q().iter().zip(&PANDA_READY).enumerate() {
        assert!(
            (q - q0 - expected[k]).abs() < 1e-13,
            "joint {k}: {} vs {}",
            q - q0,
            expected[k]
        );
    }
}

#[test]
fn newton_on_a_redundant_arm_converges_and_the_null_space_keeps_the_tool() {
    let model = seven_joints();
    let (mut arm, _) = ArmStepper::new(&model, &PANDA_READY).unwrap();
    let start = *arm.base_from_tool();
    let target = Isometry3::new(Vector3::new(0.02, -0.01, 0.015), Vector3::y() * 0.05) * start;
    for _ in 0..8 {
        arm.step(&arm.residual(&target)).unwrap();
    }
    assert!(arm.residual(&target).norm() < 1e-13);
    // The null-space motion alone moves the tool by O(weight^2) and lowers
    // H = 1/2 sum ((q - c) / r)^2.
    let h = |q: &[f64]| {
        model
            .joints()
            .iter()
            .zip(q)
            .map(|(joint, &q)| {
                let (lo, hi) = (joint.limits.lower, joint.limits.upper);
                (2.0 * (q - 0.5 * (lo + hi)) / (hi - lo)).powi(2) / 2.0
            })
            .sum::<f64>()
    };
    let before = h(arm.q());
    let weight = 1e-3;
    arm.step_with_null_space(&Twist::zero(), weight).unwrap();
    let moved = arm.residual(&target).norm();
    assert!(moved < 10.0 * weight * weight, "the tool moved {moved}");
    assert!(moved > 0.0);
    assert!(h(arm.q()) < before, "{} >= {before}", h(arm.q()));
    // A six-joint arm has no null space: the weight changes nothing.
    let six = robots::rx90l();
    let q6 = [0.1, 0.5, 1.2, 0.2, 0.6, -0.3];
    let (mut a, _) = ArmStepper::new(&six, &q6).unwrap();
    let (mut b, _) = ArmStepper::new(&six, &q6).unwrap();
    a.step(&Twist::zero()).unwrap();
    b.step_with_null_space(&Twist::zero(), 0.5).unwrap();
    assert_eq!(a.q(), b.q());
}

#[test]
fn damped_rates_exist_at_a_singularity_and_stay_bounded() {
    // RX-90L straight up: elbow stretched and wrist axes aligned, J singular.
    for model in [robots::rx90l(), seven_joints()] {
        let q0: Vec<f64> = if model.dof() == 6 {
            vec![0.0; 6]
        } else {
            // Nearly stretched (joint 4 at its limit nearest 0): at the elbow singularity.
            vec![0.0, 0.0, 0.0, -0.0698, 0.0, 0.0, 0.0]
        };
        let (mut arm, _) = ArmStepper::new(&model, &q0).unwrap();
        let xi = Twist::new(
            Vector3::new(1e-3, 2e-3, -1e-3),
            Vector3::new(0.0, 1e-3, 0.0),
        );
        let lambda = 0.02;
        arm.set_damping(lambda);
        arm.step(&xi).unwrap();
        let dq: f64 = arm
            .q()
            .iter()
            .zip(&q0)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        // |J^T (J J^T + l^2)^-1| <= 1 / (2 l), and the twist in base axes has the same norm.
        assert!(dq <= xi.norm() / (2.0 * lambda) * (1.0 + 1e-12), "{dq}");
        assert!(dq > 0.0);
    }
    // Far from a singularity a small damping changes the step by O(lambda^2 / sigma^2).
    let model = robots::rx90l();
    let q0 = [0.1, 0.5, 1.2, 0.2, 0.6, -0.3];
    let xi = Twist::new(
        Vector3::new(2e-4, -1e-4, 3e-4),
        Vector3::new(5e-4, 0.0, -4e-4),
    );
    let (mut exact, sigma) = ArmStepper::new(&model, &q0).unwrap();
    let (mut damped, _) = ArmStepper::new(&model, &q0).unwrap();
    damped.set_damping(1e-3);
    exact.step(&xi).unwrap();
    damped.step(&xi).unwrap();
    let gap: f64 = exact
        .q()
        .iter()
        .zip(damped.q())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let size: f64 = exact
        .q()
        .iter()
        .zip(&q0)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        gap <= 2.0 * size * (1e-3 / sigma).powi(2),
        "{gap} vs {size}"
    );
    assert!(gap > 0.0);
    // Damping 0 is the exact solve again.
    damped.set_damping(0.0);
    let (mut again, _) = ArmStepper::new(&model, damped.q()).unwrap();
    damped.step(&xi).unwrap();
    again.step(&xi).unwrap();
    assert_eq!(damped.q(), again.q());
}

#[test]
fn five_joints_are_refused() {
    let six = robots::rx90l();
    let joints = six.joints();
    let mut builder = ArmModel::builder("five");
    for joint in &joints[..5] {
        builder = builder.revolute(&joint.name, joint.previous_from_joint, joint.limits);
    }
    let five = builder.build().unwrap();
    assert!(matches!(
        ArmStepper::new(&five, &[0.1; 5]),
        Err(StepError::JointCount { dof: 5, .. })
    ));
}

#[test]
fn a_singular_jacobian_leaves_the_state_unchanged() {
    let model = robots::rx90l();
    // Straight up: elbow stretched and wrist axes aligned.
    let (mut arm, sigma) = ArmStepper::new(&model, &[0.0; 6]).unwrap();
    assert!(sigma < 1e-12);
    let before = arm.q().to_vec();
    let xi = Twist::new(Vector3::new(1e-3, 0.0, 0.0), Vector3::zeros());
    assert!(matches!(arm.step(&xi), Err(StepError::Singular(_))));
    assert_eq!(arm.q(), &before[..]);
}

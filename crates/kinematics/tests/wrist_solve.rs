//! The two-block solve of arms with a spherical wrist (`solve6_spherical_wrist`, Siciliano et
//! al. 2009, Sec. 3.3.1) against nalgebra's LU of the whole 6 x 6 system: which arms have a
//! spherical wrist, agreement to the system's condition number, and the singularities of each
//! block.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use common::ODD_AXES_URDF;
use coop_kinematics::linalg::JointBlock;
use coop_kinematics::{
    ArmModel, ArmWorkspace, ChainSelection, Singular, StepError, arm_from_urdf_str, robots, solve6,
    solve6_spherical_wrist,
};
use coop_se3::{Isometry3, Twist, Vector3};
use nalgebra::{Matrix6, Vector6};
use proptest::prelude::*;

fn wrist_arms() -> Vec<ArmModel> {
    vec![
        robots::rx90l(),
        robots::puma560(),
        arm_from_urdf_str(robots::RX90L_URDF, &ChainSelection::default()).unwrap(),
        arm_from_urdf_str(robots::PUMA560_URDF, &ChainSelection::default()).unwrap(),
    ]
}

/// `model` with joint `k`'s frame moved by `offset` (metres, in the previous joint's frame).
fn moved_joint(model: &ArmModel, k: usize, offset: Vector3<f64>) -> ArmModel {
    let mut builder = ArmModel::builder("moved");
    for (i, joint) in model.joints().iter().enumerate() {
        let mut origin = joint.previous_from_joint;
        if i == k {
            origin.translation.vector += offset;
        }
        builder = builder.revolute(&joint.name, origin, joint.limits);
    }
    builder.flange(*model.last_from_flange()).build().unwrap()
}

#[test]
fn the_sample_arms_have_a_spherical_wrist_and_others_do_not() {
    for model in wrist_arms() {
        assert!(model.has_spherical_wrist(), "{}", model.name());
        // A tool does not move the wrist centre.
        let tooled = model.with_tool(Isometry3::translation(0.01, 0.02, 0.15));
        assert!(tooled.has_spherical_wrist());
    }
    assert!(!robots::panda().has_spherical_wrist());
    let odd = arm_from_urdf_str(ODD_AXES_URDF, &ChainSelection::default()).unwrap();
    assert!(!odd.has_spherical_wrist());
    // Axis 6 a micrometre off the wrist centre, or axis 5 off axis 4: no longer spherical.
    let rx90l = robots::rx90l();
    for k in [4, 5] {
        let off = moved_joint(&rx90l, k, Vector3::new(1e-6, 1e-6, 0.0));
        assert!(!off.has_spherical_wrist(), "joint {}", k + 1);
    }
    // Moving joint 6's frame along its own axis keeps the wrist spherical.
    let axis6 = rx90l.joints()[5].previous_from_joint.rotation * Vector3::z();
    assert!(moved_joint(&rx90l, 5, axis6 * 1e-3).has_spherical_wrist());
}

/// The base-aligned Jacobian and wrist offset at `q`.
fn system(model: &ArmModel, q: &[f64]) -> (Matrix6<f64>, Vector3<f64>) {
    let mut ws = ArmWorkspace::new(model);
    model.forward_kinematics(&mut ws, q).unwrap();
    (
        model.base_aligned_jacobian6(&ws).unwrap(),
        model.wrist_to_tool(&ws).unwrap().unwrap(),
    )
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    /// Any configuration inside the limits (near-singular ones included) and any right-hand
    /// side: the block solve equals LU to 1e-15 times the condition number, relative.
    #[test]
    fn the_block_solve_is_the_lu_solution(
        arm in 0usize..4,
        unit_q in prop::array::uniform6(0.0f64..1.0),
        b in prop::array::uniform6(-1.0f64..1.0),
    ) {
        let model = &wrist_arms()[arm];
        let q: Vec<f64> = model
            .joints()
            .iter()
            .zip(unit_q)
            .map(|(j, u)| {
                let (lo, hi) = (j.limits.lower.max(-3.0), j.limits.upper.min(3.0));
                lo + (hi - lo) * u
            })
            .collect();
        let (j, r) = system(model, &q);
        let b = Vector6::from(b);
        let Some(inverse) = j.try_inverse() else { return Ok(()) };
        let condition = j.norm() * inverse.norm();
        prop_assume!(condition < 1e10);
        let reference = j.lu().solve(&b).unwrap();
        let x = solve6_spherical_wrist(&j, &r, &b).unwrap();
        let gap = (x - reference).amax();
        prop_assert!(
            gap <= 1e-15 * condition * reference.amax(),
            "gap {gap:e}, condition {condition:e}"
        );
        let y = solve6(&j, &b).unwrap();
        prop_assert!((x - y).amax() <= 1e-15 * condition * reference.amax());
    }
}

#[test]
fn each_block_reports_its_singularity() {
    let model = robots::rx90l();
    let b = Vector6::new(1e-3, 2e-3, -1e-3, 0.0, 1e-3, 0.0);
    // Wrist straight (q5 = 0): axes 4 and 6 aligned, the wrist block is singular.
    let (j, r) = system(&model, &[0.1, 0.5, 1.2, 0.2, 0.0, -0.3]);
    let wrist = solve6_spherical_wrist(&j, &r, &b).unwrap_err();
    assert!(
        matches!(wrist, Singular::WristBlock { block: JointBlock::Wrist, distance, .. } if distance < 1e-12),
        "{wrist:?}"
    );
    // Elbow stretched (q3 = 0 on the RX-90L) with the wrist bent: the arm block.
    let (j, r) = system(&model, &[0.1, 0.5, 0.0, 0.2, 0.8, -0.3]);
    let arm = solve6_spherical_wrist(&j, &r, &b).unwrap_err();
    assert!(
        matches!(arm, Singular::WristBlock { block: JointBlock::Arm, scale, .. } if scale > 0.1),
        "{arm:?}"
    );
    // A NaN anywhere the solve reads, or in the right-hand side, is an error, never a NaN.
    let (j, r) = system(&model, &[0.1, 0.5, 1.2, 0.2, 0.6, -0.3]);
    for row in 0..6 {
        for column in 0..6 {
            let mut bad = j;
            bad[(row, column)] = f64::NAN;
            let result = solve6_spherical_wrist(&bad, &r, &b);
            // Rows 0-2 of columns 4-6 are not read (their part about the wrist centre is 0).
            if column >= 3 && row < 3 {
                assert_eq!(result, solve6_spherical_wrist(&j, &r, &b));
            } else {
                assert_eq!(result, Err(Singular::NonFinite), "NaN at ({row}, {column})");
            }
        }
    }
    let mut nan_b = b;
    nan_b[4] = f64::NAN;
    assert_eq!(
        solve6_spherical_wrist(&j, &r, &nan_b),
        Err(Singular::NonFinite)
    );
}

#[test]
fn the_differential_step_takes_the_block_solve_and_stays_exact() {
    // differential_step of an arm with a spherical wrist solves by blocks; the result is the
    // body-Jacobian LU solution to rounding, and a singular wrist is still refused.
    for model in wrist_arms() {
        let mut ws = ArmWorkspace::new(&model);
        let q = [0.3, -0.4, 0.2, 1.0, 0.7, -1.1];
        let xi = Twist::new(
            Vector3::new(2e-4, -1e-4, 3e-4),
            Vector3::new(5e-4, 0.0, -4e-4),
        );
        model
            .jacobian(&mut ws, &q, coop_kinematics::Frame::Body)
            .unwrap();
        let body: Matrix6<f64> = ws.jacobian().fixed_columns::<6>(0).into_owned();
        let reference = body.lu().solve(&xi.to_vector6()).unwrap();
        let mut stepped = q;
        let dq = model.differential_step(&mut ws, &mut stepped, &xi).unwrap();
        assert!((dq - reference).amax() <= 1e-13 * reference.amax());
        let mut straight = [0.3, -0.4, 0.2, 1.0, 0.0, -1.1];
        assert!(matches!(
            model.differential_step(&mut ws, &mut straight, &xi),
            Err(StepError::Singular(Singular::WristBlock {
                block: JointBlock::Wrist,
                ..
            }))
        ));
    }
}

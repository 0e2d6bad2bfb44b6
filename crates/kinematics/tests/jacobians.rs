//! Body, spatial and base-aligned Jacobians against central finite differences of FK through the
//! log map, for DH and URDF models, including prismatic joints and oblique axes.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use approx::assert_relative_eq;
use common::{ODD_AXES_URDF, Rng, random_q};
use coop_kinematics::{
    ArmModel, ArmWorkspace, ChainSelection, Conditioning, Frame, arm_from_urdf_str, robots,
};
use coop_se3::{adjoint, log_se3};
use nalgebra::{Matrix6xX, Vector6};

fn finite_difference(model: &ArmModel, q: &[f64], frame: Frame) -> Matrix6xX<f64> {
    let h = 1e-6;
    let mut ws = ArmWorkspace::new(model);
    let t = model.forward_kinematics(&mut ws, q).unwrap();
    let mut jacobian = Matrix6xX::zeros(model.dof());
    for k in 0..model.dof() {
        let mut moved = |delta: f64| {
            let mut qk = q.to_vec();
            qk[k] += delta;
            let tk = model.forward_kinematics(&mut ws, &qk).unwrap();
            match frame {
                Frame::Body => log_se3(&(t.inverse() * tk)).to_vector6(),
                Frame::Spatial => log_se3(&(tk * t.inverse())).to_vector6(),
                Frame::BaseAligned => {
                    let w = log_se3(&(tk * t.inverse())).w;
                    let v = tk.translation.vector - t.translation.vector;
                    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
                }
            }
        };
        let column = (moved(h) - moved(-h)) / (2.0 * h);
        jacobian.set_column(k, &column);
    }
    jacobian
}

fn models() -> Vec<ArmModel> {
    vec![
        robots::rx90l(),
        robots::puma560(),
        arm_from_urdf_str(robots::RX90L_URDF, &ChainSelection::default()).unwrap(),
        arm_from_urdf_str(robots::PUMA560_URDF, &ChainSelection::default()).unwrap(),
        arm_from_urdf_str(ODD_AXES_URDF, &ChainSelection::default()).unwrap(),
    ]
}

#[test]
fn jacobians_equal_central_differences() {
    let mut rng = Rng::new(11);
    for model in models() {
        let mut ws = ArmWorkspace::new(&model);
        for _ in 0..50 {
            let q = random_q(&model, &mut rng);
            for frame in [Frame::Body, Frame::Spatial, Frame::BaseAligned] {
                model.jacobian(&mut ws, &q, frame).unwrap();
                let numeric = finite_difference(&model, &q, frame);
                assert_relative_eq!(ws.jacobian().clone(), numeric, epsilon = 1e-7);
            }
        }
    }
}

#[test]
fn the_base_aligned_6x6_matches_the_jacobian_and_rotates_body_twists() {
    // `base_aligned_jacobian6` reads the same matrix as `Frame::BaseAligned` from the frames of
    // the last FK, equal to diag(R, R) J_body; a body twist mapped by `body_twist_in_base_axes`
    // then gives the same joint step as the body system.
    let mut rng = Rng::new(13);
    for model in models().into_iter().filter(|m| m.dof() == 6) {
        let mut ws = ArmWorkspace::new(&model);
        for _ in 0..20 {
            let q = random_q(&model, &mut rng);
            let tool = model.jacobian(&mut ws, &q, Frame::Body).unwrap();
            let body = ws.jacobian().fixed_columns::<6>(0).into_owned();
            model.jacobian(&mut ws, &q, Frame::BaseAligned).unwrap();
            let aligned = model.base_aligned_jacobian6(&ws).unwrap();
            assert_eq!(aligned, ws.jacobian().fixed_columns::<6>(0).into_owned());
            let r = tool.rotation.to_rotation_matrix().into_inner();
            let mut diag = nalgebra::Matrix6::zeros();
            diag.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
            diag.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
            assert_relative_eq!(aligned, diag * body, epsilon = 1e-12);
            let xi = coop_se3::Twist::new(
                nalgebra::Vector3::new(0.1, -0.2, 0.3),
                nalgebra::Vector3::new(-0.3, 0.2, 0.1),
            );
            assert_relative_eq!(
                model.body_twist_in_base_axes(&ws, &xi),
                diag * xi.to_vector6(),
                epsilon = 1e-14
            );
        }
    }
}

#[test]
fn spatial_jacobian_is_the_adjoint_of_the_body_jacobian() {
    let mut rng = Rng::new(12);
    for model in models() {
        let mut ws = ArmWorkspace::new(&model);
        let q = random_q(&model, &mut rng);
        let tool = model.jacobian(&mut ws, &q, Frame::Body).unwrap();
        let body = ws.jacobian().clone();
        model.jacobian(&mut ws, &q, Frame::Spatial).unwrap();
        assert_relative_eq!(
            adjoint(&tool) * body,
            ws.jacobian().clone(),
            epsilon = 1e-12
        );
    }
}

#[test]
fn odd_urdf_has_the_expected_chain() {
    let model = arm_from_urdf_str(ODD_AXES_URDF, &ChainSelection::default()).unwrap();
    let names: Vec<_> = model.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["j1", "j2", "j3", "j4", "j5", "j6"]);
    assert_eq!(
        model.joints()[1].kind,
        coop_kinematics::JointKind::Prismatic
    );
    assert!(model.joints()[2].limits.upper.is_infinite());
    assert_eq!(model.joints()[0].limits.velocity, Some(2.0));
}

#[test]
fn rx90l_is_singular_straight_up_and_well_conditioned_bent() {
    let model = robots::rx90l();
    let mut ws = ArmWorkspace::new(&model);
    let straight = model.conditioning(&mut ws, &[0.0; 6]).unwrap();
    assert!(straight.sigma_min() < 1e-12, "{straight:?}");
    assert!(straight.manipulability() < 1e-12);
    let bent = model
        .conditioning(&mut ws, &[0.0, 0.5, 1.2, 0.0, 0.8, 0.0])
        .unwrap();
    assert!(bent.sigma_min() > 1e-2, "{bent:?}");
    // sigma_min of the square case agrees with the general SVD.
    model
        .jacobian(&mut ws, &[0.0, 0.5, 1.2, 0.0, 0.8, 0.0], Frame::Body)
        .unwrap();
    let square = Conditioning::of_square(&ws.jacobian().fixed_columns::<6>(0).into_owned());
    assert_relative_eq!(square.sigma_min(), bent.sigma_min(), epsilon = 1e-12);
    // manipulability = sqrt(det(J J^T)).
    let j = ws.jacobian();
    assert_relative_eq!(
        bent.manipulability(),
        (j * j.transpose()).determinant().sqrt(),
        epsilon = 1e-10
    );
}

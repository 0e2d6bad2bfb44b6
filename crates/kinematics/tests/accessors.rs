//! The small public measures that no algorithm of the crate calls, each against an independent
//! computation: the condition number against nalgebra's SVD of a Jacobian built column by
//! column, the closed-form solver's fixed points against forward kinematics.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

use approx::assert_relative_eq;
use coop_kinematics::ik::SphericalWristIk;
use coop_kinematics::{ArmWorkspace, Frame, robots};

#[test]
fn the_condition_number_is_the_ratio_of_the_extreme_singular_values() {
    let model = robots::puma560();
    let mut ws = ArmWorkspace::new(&model);
    let q = [0.3, -0.7, 0.9, 0.4, 1.1, -0.2];
    let conditioning = model.conditioning(&mut ws, &q).unwrap();
    model.jacobian(&mut ws, &q, Frame::Body).unwrap();
    let sigma = ws.jacobian().clone().svd(false, false).singular_values;
    assert_relative_eq!(
        conditioning.condition_number(),
        sigma.max() / sigma.min(),
        max_relative = 1e-12
    );
    // At an exact wrist singularity (q5 = 0) the ratio is very large: sigma_min is rounding.
    let singular = model
        .conditioning(&mut ws, &[0.3, -0.7, 0.9, 0.4, 0.0, -0.2])
        .unwrap();
    assert!(
        singular.condition_number() > 1e12,
        "{}",
        singular.condition_number()
    );
}

#[test]
fn the_shoulder_and_the_home_wrist_centre_are_where_the_axes_meet() {
    // Corke's PUMA 560 (standard DH, d6 = 0): axes 1 and 2 meet at the base origin, and at
    // q = 0 the wrist centre is the flange origin, (0.4521, -0.15005, 0.4318) m.
    let model = robots::puma560();
    let ik = SphericalWristIk::new(&model).unwrap();
    assert_relative_eq!(ik.shoulder_point().norm(), 0.0, epsilon = 1e-12);
    let mut ws = ArmWorkspace::new(&model);
    let flange = model.forward_kinematics(&mut ws, &[0.0; 6]).unwrap();
    assert_relative_eq!(
        ik.home_wrist_centre(),
        flange.translation.vector,
        epsilon = 1e-12
    );
}

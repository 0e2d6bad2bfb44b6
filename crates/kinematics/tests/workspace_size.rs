//! A workspace made for another arm is an error in every build (release included), never a
//! result computed over the joints the two arms happen to share.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

use coop_kinematics::ik::IkSettings;
use coop_kinematics::{ArmWorkspace, Frame, JointVectorError, StepError, robots};
use coop_se3::Twist;

const WRONG: JointVectorError = JointVectorError::WorkspaceSize {
    expected: 6,
    got: 7,
};

#[test]
fn a_workspace_of_a_seven_joint_arm_is_refused_by_every_algorithm_of_a_six_joint_one() {
    let six = robots::rx90l();
    let mut ws = ArmWorkspace::new(&robots::panda());
    let q = [0.1, 0.5, 1.2, 0.2, 0.6, -0.3];
    assert_eq!(six.forward_kinematics(&mut ws, &q), Err(WRONG));
    assert_eq!(six.jacobian(&mut ws, &q, Frame::Body), Err(WRONG));
    assert_eq!(six.conditioning(&mut ws, &q), Err(WRONG));
    let mut stepped = q;
    assert_eq!(
        six.differential_step(&mut ws, &mut stepped, &Twist::zero()),
        Err(StepError::JointVector(WRONG))
    );
    assert_eq!(stepped, q);
    assert_eq!(
        six.base_aligned_jacobian6(&ws),
        Err(StepError::JointVector(JointVectorError::WorkspaceSize {
            expected: 6,
            got: 7
        }))
    );
    let mut columns = [0.0; 36];
    assert_eq!(
        six.base_aligned_jacobian_columns_into(&ws, &mut columns),
        Err(StepError::JointVector(WRONG))
    );
    assert_eq!(six.wrist_to_tool(&ws), Err(StepError::JointVector(WRONG)));
    let target = six
        .forward_kinematics(&mut ArmWorkspace::new(&six), &q)
        .unwrap();
    let mut seed = q;
    assert!(matches!(
        six.solve_ik(&mut ws, &target, &mut seed, &IkSettings::default()),
        Err(coop_kinematics::ik::IkError::JointVector(e)) if e == WRONG
    ));
}

#[test]
fn a_smaller_workspace_is_refused_too() {
    let seven = robots::panda();
    let mut ws = ArmWorkspace::new(&robots::rx90l());
    let q = [0.1, -0.6, 0.2, -2.2, 0.1, 1.7, 0.8];
    assert_eq!(
        seven.forward_kinematics(&mut ws, &q),
        Err(JointVectorError::WorkspaceSize {
            expected: 7,
            got: 6
        })
    );
}

#[test]
fn joint_counts_name_the_range_the_step_takes() {
    let seven = robots::panda();
    let mut ws = ArmWorkspace::new(&seven);
    let mut q = [0.0; 7];
    let error = seven
        .differential_step(&mut ws, &mut q, &Twist::zero())
        .unwrap_err();
    assert_eq!(
        error,
        StepError::JointCount {
            dof: 7,
            min: 6,
            max: 6
        }
    );
    assert_eq!(
        error.to_string(),
        "the differential step needs 6 joints, this arm has 7"
    );
}

//! The Franka Emika Panda (`robots/panda.urdf`, from example-robot-data 6.0.0, Apache-2.0): a
//! 7-joint chain from `panda_link0` to the flange `panda_link8`, the limits of the file, forward
//! kinematics against Pinocchio, and the body Jacobian against central differences and Pinocchio.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use approx::assert_relative_eq;
use common::robot_path;
use coop_kinematics::{
    ArmModel, ArmWorkspace, ChainSelection, Frame, JointKind, ModelSource, load_robot,
};
use coop_se3::{Matrix3, Vector3, log_se3, log_so3, rotation_from_matrix3};
use nalgebra::Matrix6xX;
use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_4};

fn panda() -> ArmModel {
    load_robot(&robot_path("panda.urdf"), &ChainSelection::default()).unwrap()
}

#[test]
fn the_default_chain_is_the_seven_arm_joints_to_the_flange() {
    let model = panda();
    assert_eq!(model.name(), "panda");
    assert_eq!(model.dof(), 7);
    let names: Vec<_> = model.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "panda_joint1",
            "panda_joint2",
            "panda_joint3",
            "panda_joint4",
            "panda_joint5",
            "panda_joint6",
            "panda_joint7"
        ]
    );
    assert!(model.joints().iter().all(|j| j.kind == JointKind::Revolute));
    assert_eq!(
        model.source(),
        &ModelSource::Urdf {
            base_link: "panda_link0".into(),
            tip_link: "panda_link8".into(),
        }
    );
    // The fixed panda_joint8 (0.107 m along z of link 7) is folded into the flange.
    let link7 = load_robot(
        &robot_path("panda.urdf"),
        &ChainSelection {
            base_link: None,
            tip_link: Some("panda_link7".into()),
        },
    )
    .unwrap();
    assert_eq!(link7.dof(), 7);
    let q = [0.3, -0.4, 0.5, -1.6, 0.7, 1.8, -0.9];
    let flange = model
        .forward_kinematics(&mut ArmWorkspace::new(&model), &q)
        .unwrap();
    let seventh = link7
        .forward_kinematics(&mut ArmWorkspace::new(&link7), &q)
        .unwrap();
    let seventh_from_flange = seventh.inverse() * flange;
    assert_relative_eq!(
        seventh_from_flange.translation.vector,
        Vector3::new(0.0, 0.0, 0.107),
        epsilon = 1e-15
    );
    assert_relative_eq!(seventh_from_flange.rotation.angle(), 0.0, epsilon = 1e-15);
}

#[test]
fn limits_are_those_of_the_file() {
    // (lower, upper) rad and velocity rad/s of panda_joint1..7, as written in robots/panda.urdf
    // (franka_ros's joint_limits.yaml has the same numbers). The file has no accelerations.
    let expected = [
        (-2.8973, 2.8973, 2.175),
        (-1.7628, 1.7628, 2.175),
        (-2.8973, 2.8973, 2.175),
        (-3.0718, -0.0698, 2.175),
        (-2.8973, 2.8973, 2.61),
        (-0.0175, 3.7525, 2.61),
        (-2.8973, 2.8973, 2.61),
    ];
    let model = panda();
    for (joint, (lower, upper, velocity)) in model.joints().iter().zip(expected) {
        assert_eq!(joint.limits.lower, lower, "{}", joint.name);
        assert_eq!(joint.limits.upper, upper, "{}", joint.name);
        assert_eq!(joint.limits.velocity, Some(velocity), "{}", joint.name);
        assert_eq!(joint.limits.acceleration, None, "{}", joint.name);
    }
}

/// `base_from_flange` (panda_link0 to panda_link8) at five configurations, computed with
/// Pinocchio 4.1.0 (PyPI `pin` 4.1.0) from this same file:
///
/// ```python
/// model = pinocchio.buildModelFromUrdf("robots/panda.urdf"); data = model.createData()
/// pinocchio.framesForwardKinematics(model, data, numpy.array(q))
/// M = data.oMf[model.getFrameId("panda_link8")]   # M.translation, M.rotation, printed with repr
/// ```
///
/// Over 300 random configurations within the limits, coop differs from Pinocchio by at most
/// 3.8e-16 m and 1.1e-15 rad, and from roboticstoolbox-python 1.5.0 by at most 3.4e-16 m and
/// 5.1e-16 rad, both for `rtb.models.DH.Panda()` (Franka's modified DH with its `tool` set to
/// `SE3()`: DH frame 7, d7 = 0.107, is panda_link8) and for
/// `rtb.models.URDF.Panda().fkine(q, end="panda_link8")` (rtb-data's own copy of the URDF).
/// Entries of order 1e-16 are rounding in Pinocchio's products (their exact value is 0).
#[allow(clippy::type_complexity)]
const PINOCCHIO_POSES: [([f64; 7], [f64; 3], [[f64; 3]; 3]); 5] = [
    // q = 0: the arm straight up, flange at (0.088, 0, 0.333 + 0.316 + 0.384 - 0.107) facing
    // down. Joint 4's range (-3.0718 .. -0.0698) excludes 0; the pose is still well defined.
    (
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.088, -3.241851231905457e-17, 0.9259999999999999],
        [
            [1.0, 0.0, 0.0],
            [0.0, -1.0, -4.440892098500626e-16],
            [0.0, 4.440892098500626e-16, -1.0],
        ],
    ),
    // the toolbox's `qr` (ready) configuration (q7 = pi/4).
    (
        [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, FRAC_PI_4],
        [
            0.47372404011176217,
            -1.8935524425153898e-16,
            0.5155132061520507,
        ],
        [
            [0.7035741925769522, -0.7035741925769523, 0.09983341664682799],
            [
                -FRAC_1_SQRT_2, // Pinocchio: -0.7071067811865476, the same f64
                -0.7071067811865475,
                -4.3634629030108337e-16,
            ],
            [
                0.07059288589999434,
                -0.07059288589999371,
                -0.9950041652780257,
            ],
        ],
    ),
    (
        [0.0, 0.0, 0.0, -1.5, 0.0, 1.9, 0.8],
        [
            0.5824233858176511,
            -8.389473347134914e-17,
            0.6941717096000849,
        ],
        [
            [0.6417093742397793, -0.6607287141379385, 0.3894183423086504],
            [
                -0.7173560908995227,
                -0.6967067093471655,
                -4.2656122945025856e-16,
            ],
            [0.2713103718292882, -0.2793516197631054, -0.9210609940028851],
        ],
    ),
    (
        [0.9, 0.6, -1.2, -1.1, 2.1, 0.5, -2.4],
        [0.517068835750454, 0.24877450717725547, 0.7044347723296689],
        [
            [
                -0.5460239962338067,
                0.24691353588461756,
                -0.8005569944318891,
            ],
            [-0.565721932613568, 0.5961372099197263, 0.5697184584591708],
            [0.6179130120792355, 0.7639725994733583, -0.18582081895494548],
        ],
    ),
    // every joint near a limit.
    (
        [-2.8, -1.7, 2.7, -3.0, -2.6, 3.6, 2.8],
        [
            -0.13517457947957015,
            -0.039716631200516946,
            0.21446440209028625,
        ],
        [
            [
                -0.18313559799876467,
                0.16726127282792963,
                -0.968754364819904,
            ],
            [
                -0.6369751958767591,
                -0.7707802596058807,
                -0.01266456630348389,
            ],
            [-0.7488150322899503, 0.6147531683642401, 0.24769858579073253],
        ],
    ),
];

#[test]
fn forward_kinematics_matches_pinocchio() {
    let model = panda();
    let mut ws = ArmWorkspace::new(&model);
    for (q, position, rotation) in PINOCCHIO_POSES {
        let flange = model.forward_kinematics(&mut ws, &q).unwrap();
        let dp = (flange.translation.vector - Vector3::from(position)).norm();
        // The rotation error is the angle of R_coop^T R_pinocchio (rotation_from_matrix3 checks
        // that the reference is a rotation).
        let reference = rotation_from_matrix3(&Matrix3::from_fn(|i, j| rotation[i][j])).unwrap();
        let dr = log_so3(&(flange.rotation.to_rotation_matrix().inverse() * reference)).norm();
        assert!(
            dp <= 1e-9 && dr <= 1e-9,
            "q = {q:?}: position differs by {dp:e} m, rotation by {dr:e} rad"
        );
    }
}

/// The body Jacobian (rows `[v; w]` in the flange frame) at q = (0.9, 0.6, -1.2, -1.1, 2.1, 0.5,
/// -2.4), from Pinocchio 4.1.0 on this file:
/// `pinocchio.computeFrameJacobian(model, data, q, model.getFrameId("panda_link8"), pinocchio.LOCAL)`
/// (LOCAL: the frame's twist in its own axes, the same convention as coop's `Frame::Body`).
const PINOCCHIO_BODY_JACOBIAN: [[f64; 7]; 6] = [
    [
        -0.15668033048497343,
        -0.6096900866640452,
        -0.2326272834575932,
        0.13729270191072357,
        0.0868144443519671,
        -0.07890112756291327,
        0.0,
    ],
    [
        0.2468181798756277,
        -0.163970774563984,
        0.058541906681298474,
        0.2632217262164077,
        0.0947741157869048,
        0.07227456031897314,
        0.0,
    ],
    [
        0.4937418317781249,
        0.076860557387677,
        0.22798109663283933,
        0.20976888695499096,
        -3.6687822878878697e-17,
        -0.088,
        0.0,
    ],
    [
        0.6179130120792354,
        0.07605689697033785,
        0.06811946924063805,
        0.8996083380207606,
        -0.35352537923671634,
        -0.675463180551151,
        0.0,
    ],
    [
        0.7639725994733583,
        0.17715081513347164,
        0.9808686082302966,
        -0.13941833579978496,
        0.32383429914304324,
        -0.7373937155412454,
        0.0,
    ],
    [
        -0.18582081895494548,
        0.9812405093150149,
        -0.18236367867186434,
        -0.4138446155338296,
        -0.8775825618903728,
        2.220446049250313e-16,
        1.0,
    ],
];

#[test]
fn body_jacobian_matches_central_differences_and_pinocchio() {
    let model = panda();
    let mut ws = ArmWorkspace::new(&model);
    let q = [0.9, 0.6, -1.2, -1.1, 2.1, 0.5, -2.4];
    let flange = model.forward_kinematics(&mut ws, &q).unwrap();
    // Column k: d/dq_k of log(T(q)^-1 T(q + h e_k)), central differences (as in jacobians.rs).
    let h = 1e-6;
    let mut numeric = Matrix6xX::zeros(model.dof());
    for k in 0..model.dof() {
        let mut moved = |delta: f64| {
            let mut qk = q;
            qk[k] += delta;
            let tk = model.forward_kinematics(&mut ws, &qk).unwrap();
            log_se3(&(flange.inverse() * tk)).to_vector6()
        };
        let column = (moved(h) - moved(-h)) / (2.0 * h);
        numeric.set_column(k, &column);
    }
    model.jacobian(&mut ws, &q, Frame::Body).unwrap();
    let jacobian = ws.jacobian().clone();
    assert_eq!((jacobian.nrows(), jacobian.ncols()), (6, 7));
    assert_relative_eq!(jacobian, numeric, epsilon = 1e-7);
    let pinocchio = Matrix6xX::from_fn(7, |i, j| PINOCCHIO_BODY_JACOBIAN[i][j]);
    assert_relative_eq!(jacobian, pinocchio, epsilon = 1e-9);
}

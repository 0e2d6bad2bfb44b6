//! The sample robots: DH and URDF descriptions agree, and published reference poses hold.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use approx::assert_relative_eq;
use common::{Rng, random_q, robot_path};
use coop_kinematics::{ArmModel, ArmWorkspace, ChainSelection, load_robot, robots};
use coop_se3::{Isometry3, Matrix4, Vector3, log_se3};

fn load(file: &str) -> ArmModel {
    load_robot(&robot_path(file), &ChainSelection::default()).unwrap()
}

/// Largest position and rotation difference between two models' tool poses over `samples`
/// random configurations within the limits.
fn max_difference(a: &ArmModel, b: &ArmModel, samples: usize, seed: u64) -> (f64, f64) {
    let (mut wa, mut wb) = (ArmWorkspace::new(a), ArmWorkspace::new(b));
    let mut rng = Rng::new(seed);
    let (mut dp, mut dr) = (0.0f64, 0.0f64);
    for _ in 0..samples {
        let q = random_q(a, &mut rng);
        let ta = a.forward_kinematics(&mut wa, &q).unwrap();
        let tb = b.forward_kinematics(&mut wb, &q).unwrap();
        dp = dp.max((ta.translation.vector - tb.translation.vector).norm());
        dr = dr.max(ta.rotation.angle_to(&tb.rotation));
    }
    (dp, dr)
}

#[test]
fn rx90l_toml_and_urdf_agree_at_1000_configurations() {
    let (dp, dr) = max_difference(&load("rx90l.toml"), &load("rx90l.urdf"), 1000, 1);
    assert!(
        dp <= 1e-12 && dr <= 1e-12,
        "position {dp:e} m, rotation {dr:e} rad"
    );
}

#[test]
fn puma560_toml_and_urdf_agree_at_1000_configurations() {
    let (dp, dr) = max_difference(&load("puma560.toml"), &load("puma560.urdf"), 1000, 2);
    assert!(
        dp <= 1e-12 && dr <= 1e-12,
        "position {dp:e} m, rotation {dr:e} rad"
    );
}

#[test]
fn embedded_models_equal_the_files() {
    assert_eq!(robots::rx90l(), load("rx90l.toml"));
    assert_eq!(robots::puma560(), load("puma560.toml"));
}

#[test]
fn rx90l_flange_is_1605_mm_above_the_base_plate_at_zero() {
    for model in [load("rx90l.toml"), load("rx90l.urdf")] {
        let tool = model
            .forward_kinematics(&mut ArmWorkspace::new(&model), &[0.0; 6])
            .unwrap();
        assert_relative_eq!(
            tool.translation.vector,
            Vector3::new(0.0, 0.0, 0.420 + 0.450 + 0.650 + 0.085),
            epsilon = 1e-12
        );
        assert_relative_eq!(tool.rotation.angle(), 0.0, epsilon = 1e-12);
    }
}

/// Reference poses of Corke's Robotics Toolbox for the PUMA 560 (standard DH, d1 = 0):
/// `p560.fkine(qz)`, `fkine(qr)`, `fkine(qs)` (P. Corke, Robotics, Vision and Control, 2nd ed.,
/// Sec. 7.1.2, and the toolbox's `Puma560` model).
#[test]
fn puma560_matches_corke_reference_poses() {
    let deg = |d: [f64; 6]| d.map(f64::to_radians);
    for model in [load("puma560.toml"), load("puma560.urdf")] {
        let mut ws = ArmWorkspace::new(&model);
        let qz = model.forward_kinematics(&mut ws, &[0.0; 6]).unwrap();
        assert_relative_eq!(
            qz.translation.vector,
            Vector3::new(0.4521, -0.15005, 0.4318),
            epsilon = 1e-12
        );
        assert_relative_eq!(qz.rotation.angle(), 0.0, epsilon = 1e-12);
        let qr = model
            .forward_kinematics(&mut ws, &deg([0.0, 90.0, -90.0, 0.0, 0.0, 0.0]))
            .unwrap();
        assert_relative_eq!(
            qr.translation.vector,
            Vector3::new(0.0203, -0.15005, 0.8636),
            epsilon = 1e-12
        );
        let qs = model
            .forward_kinematics(&mut ws, &deg([0.0, 0.0, -90.0, 0.0, 0.0, 0.0]))
            .unwrap();
        assert_relative_eq!(
            qs.translation.vector,
            Vector3::new(0.8636, -0.15005, -0.0203),
            epsilon = 1e-12
        );
    }
}

fn rz(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(
        c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    )
}
fn rx(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(
        1.0, 0.0, 0.0, 0.0, 0.0, c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0,
    )
}
fn translation(x: f64, y: f64, z: f64) -> Matrix4<f64> {
    Isometry3::translation(x, y, z).to_homogeneous()
}

#[test]
fn standard_and_modified_dh_follow_their_textbook_products() {
    // Independent 4x4 products: standard A = Rz(theta) Tz(d) Tx(a) Rx(alpha) (Corke, RVC eq. 7.2);
    // modified A = Rx(alpha) Tx(a) Rz(theta) Tz(d) (Craig, Introduction to Robotics, eq. 3.6).
    // One prismatic joint in each table.
    let rows: [(&str, f64, f64, f64, f64); 4] = [
        ("revolute", 0.1, 30.0, 0.2, 10.0),
        ("prismatic", 0.3, -90.0, 0.05, 20.0),
        ("revolute", 0.0, 90.0, 0.4, -45.0),
        ("revolute", 0.25, 0.0, 0.0, 0.0),
    ];
    let mut rng = Rng::new(3);
    for convention in ["standard", "modified"] {
        let mut text = format!("[robot]\nname = \"t\"\nconvention = \"{convention}\"\n");
        for (kind, a, alpha, d, theta) in rows {
            text += &format!(
                "[[joints]]\ntype = \"{kind}\"\na = {a}\nalpha_deg = {alpha}\nd = {d}\ntheta_deg = {theta}\n"
            );
        }
        let model = coop_kinematics::arm_from_dh_toml_str(&text).unwrap();
        let mut ws = ArmWorkspace::new(&model);
        for _ in 0..100 {
            let q: Vec<f64> = (0..4).map(|_| rng.uniform(-2.0, 2.0)).collect();
            let mut expected = Matrix4::identity();
            for (k, (kind, a, alpha, d, theta)) in rows.iter().enumerate() {
                let (theta, d) = if *kind == "revolute" {
                    (theta.to_radians() + q[k], *d)
                } else {
                    (theta.to_radians(), d + q[k])
                };
                let alpha = alpha.to_radians();
                expected *= if convention == "standard" {
                    rz(theta) * translation(0.0, 0.0, d) * translation(*a, 0.0, 0.0) * rx(alpha)
                } else {
                    rx(alpha) * translation(*a, 0.0, 0.0) * rz(theta) * translation(0.0, 0.0, d)
                };
            }
            let tool = model.forward_kinematics(&mut ws, &q).unwrap();
            assert_relative_eq!(tool.to_homogeneous(), expected, epsilon = 1e-14);
        }
    }
}

#[test]
fn length_unit_mm_scales_lengths_not_angles() {
    let metres = robots::rx90l();
    let text = robots::RX90L_TOML
        .replace("length_unit = \"m\"", "length_unit = \"mm\"")
        .replace("d = 0.420", "d = 420.0")
        .replace("a = 0.450", "a = 450.0")
        .replace("d = 0.650", "d = 650.0")
        .replace("d = 0.085", "d = 85.0");
    let millimetres = coop_kinematics::arm_from_dh_toml_str(&text).unwrap();
    let (dp, dr) = max_difference(&metres, &millimetres, 50, 4);
    assert!(dp < 1e-12 && dr < 1e-12);
}

#[test]
fn tool_transform_sits_on_the_flange() {
    let flange_from_tool = Isometry3::new(Vector3::new(0.0, 0.0, 0.2), Vector3::new(0.0, 0.3, 0.0));
    let bare = robots::rx90l();
    let tooled = bare.with_tool(flange_from_tool);
    let q = [0.2, -0.4, 0.9, 0.3, -0.5, 1.0];
    let flange = bare
        .forward_kinematics(&mut ArmWorkspace::new(&bare), &q)
        .unwrap();
    let tool = tooled
        .forward_kinematics(&mut ArmWorkspace::new(&tooled), &q)
        .unwrap();
    assert!(log_se3(&((flange * flange_from_tool).inverse() * tool)).norm() < 1e-14);
}

#[test]
fn joint_frames_have_their_axes_along_z() {
    // Joint 1 of the RX-90L turns about the base z axis through the origin; joint 2 about a
    // horizontal axis 0.420 m up.
    let model = robots::rx90l();
    let mut ws = ArmWorkspace::new(&model);
    model.forward_kinematics(&mut ws, &[0.0; 6]).unwrap();
    let j1 = ws.base_from_joint(0);
    assert_relative_eq!(j1.rotation * Vector3::z(), Vector3::z(), epsilon = 1e-15);
    let j2 = ws.base_from_joint(1);
    assert_relative_eq!((j2.rotation * Vector3::z()).z, 0.0, epsilon = 1e-15);
    assert_relative_eq!(j2.translation.z, 0.420, epsilon = 1e-15);
    let origins: Vec<_> = ws.joint_origins().collect();
    assert_eq!(origins.len(), 6);
}

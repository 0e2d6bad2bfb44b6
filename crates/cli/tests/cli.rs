//! The `coop` command, run as a user runs it.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use common::*;

#[test]
fn robot_prints_the_dh_table() {
    let out = stdout(&coop(&["robot", "robots/puma560.toml"]));
    assert!(out.contains("6 joints (RRRRRR), standard DH"), "{out}");
    assert!(
        out.contains("0.4318") && out.contains("0.15005") && out.contains("90.0°"),
        "{out}"
    );
    assert_eq!(
        out.lines().filter(|l| l.contains("revolute")).count(),
        6,
        "{out}"
    );
}

#[test]
fn robot_prints_a_urdf_chain_and_json() {
    let out = stdout(&coop(&["robot", "robots/rx90l.urdf"]));
    assert!(out.contains("chain base_link -> flange"), "{out}");
    let value = json(&coop(&["robot", "robots/rx90l.urdf", "--json"]));
    assert_eq!(value["dof"], 6);
    assert_eq!(value["joints"][0]["name"], "joint_1");
    assert_eq!(value["base_link"], "base_link");
    assert_eq!(value["tip_link"], "flange");
    // The tool pose at q = 0 is what `coop fk` gives there.
    let fk = json(&coop(&[
        "fk",
        "robots/rx90l.urdf",
        "0",
        "0",
        "0",
        "0",
        "0",
        "0",
        "--json",
    ]));
    let tool = &value["tool_at_zero"];
    for i in 0..3 {
        let (got, want) = (
            tool["position"][i].as_f64().unwrap(),
            fk["position"][i].as_f64().unwrap(),
        );
        assert!((got - want).abs() < 1e-12, "{tool} vs {fk}");
    }
    let q = &tool["quaternion"];
    let norm: f64 = ["w", "x", "y", "z"]
        .iter()
        .map(|c| q[c].as_f64().unwrap().powi(2))
        .sum();
    assert!((norm - 1.0).abs() < 1e-12, "{tool}");
    assert_eq!(tool["rpy"].as_array().unwrap().len(), 3, "{tool}");
    let dh = json(&coop(&["robot", "robots/puma560.toml", "--json"]));
    assert!(
        dh["base_link"].is_null() && dh["tip_link"].is_null(),
        "{dh}"
    );
    assert!(dh["tool_at_zero"]["position"].is_array(), "{dh}");
}

#[test]
fn fk_json_has_position_rotation_and_matrix() {
    let value = json(&coop(&[
        "fk",
        "robots/puma560.toml",
        "0",
        "90",
        "-90",
        "0",
        "0",
        "0",
        "--deg",
        "--json",
    ]));
    let position: Vec<f64> = serde_json::from_value(value["position"].clone()).unwrap();
    approx::assert_relative_eq!(
        position.as_slice(),
        [0.0203, -0.15005, 0.8636].as_slice(),
        epsilon = 1e-12
    );
    let matrix: Vec<Vec<f64>> = serde_json::from_value(value["matrix"].clone()).unwrap();
    assert_eq!(matrix.len(), 4);
    assert_eq!(matrix[3], vec![0.0, 0.0, 0.0, 1.0]);
    let rotation: Vec<Vec<f64>> = serde_json::from_value(value["rotation"].clone()).unwrap();
    assert_eq!(rotation.len(), 3);
    assert_eq!(rotation[0][..], matrix[0][..3]);
}

/// `R = Rz(yaw) Ry(pitch) Rx(roll)` and the quaternion's matrix (closed forms, written out here
/// apart from the code under test) both give back `rotation`; the rpy stay in radians under
/// `--deg`.
#[test]
fn fk_json_rpy_and_quaternion_give_the_rotation() {
    let value = json(&coop(&[
        "fk",
        "robots/rx90l.toml",
        "10",
        "-35",
        "70",
        "20",
        "45",
        "-60",
        "--deg",
        "--json",
    ]));
    let rotation: Vec<Vec<f64>> = serde_json::from_value(value["rotation"].clone()).unwrap();
    let [r, p, y]: [f64; 3] = serde_json::from_value(value["rpy"].clone()).unwrap();
    let (sr, cr, sp, cp, sy, cy) = (r.sin(), r.cos(), p.sin(), p.cos(), y.sin(), y.cos());
    let from_rpy = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ];
    let q = &value["quaternion"];
    let [w, x, yq, z] = ["w", "x", "y", "z"].map(|k| q[k].as_f64().unwrap());
    assert!((w * w + x * x + yq * yq + z * z - 1.0).abs() < 1e-12, "{q}");
    let from_quaternion = [
        [
            1.0 - 2.0 * (yq * yq + z * z),
            2.0 * (x * yq - w * z),
            2.0 * (x * z + w * yq),
        ],
        [
            2.0 * (x * yq + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (yq * z - w * x),
        ],
        [
            2.0 * (x * z - w * yq),
            2.0 * (yq * z + w * x),
            1.0 - 2.0 * (x * x + yq * yq),
        ],
    ];
    for i in 0..3 {
        for j in 0..3 {
            assert!(
                (from_rpy[i][j] - rotation[i][j]).abs() < 1e-12,
                "rpy {i}{j}"
            );
            assert!(
                (from_quaternion[i][j] - rotation[i][j]).abs() < 1e-12,
                "quat {i}{j}"
            );
        }
    }
}

#[test]
fn fk_of_the_rx90l_at_zero_is_1605_mm_up() {
    let out = stdout(&coop(&[
        "fk",
        "robots/rx90l.toml",
        "0",
        "0",
        "0",
        "0",
        "0",
        "0",
    ]));
    assert!(
        out.contains("[0.000000000, 0.000000000, 1.605000000]"),
        "{out}"
    );
}

#[test]
fn fk_of_a_urdf_sub_chain() {
    let value = json(&coop(&[
        "fk",
        "robots/rx90l.urdf",
        "0",
        "0",
        "0",
        "--tip",
        "link_3",
        "--json",
    ]));
    let z = value["position"][2].as_f64().unwrap();
    approx::assert_relative_eq!(z, 0.420 + 0.450, epsilon = 1e-12);
}

#[test]
fn ik_all_branches_reproduce_the_target() {
    let value = json(&coop(&[
        "ik",
        "robots/rx90l.toml",
        "0.6",
        "0.2",
        "0.5",
        "180",
        "10",
        "0",
        "--deg",
        "--all-branches",
        "--json",
    ]));
    let solutions = value["solutions"].as_array().unwrap();
    assert_eq!(solutions.len(), 8, "{value}");
    for s in solutions {
        assert!(s["residual"].as_f64().unwrap() < 1e-10);
        let q: Vec<String> = s["q"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap().to_string())
            .collect();
        let mut args = vec!["fk", "robots/rx90l.toml"];
        args.extend(q.iter().map(String::as_str));
        args.extend(["--deg", "--json"]);
        let pose = json(&coop(&args));
        let p: Vec<f64> = serde_json::from_value(pose["position"].clone()).unwrap();
        approx::assert_relative_eq!(p.as_slice(), [0.6, 0.2, 0.5].as_slice(), epsilon = 1e-9);
    }
}

#[test]
fn ik_named_branch_and_nearest() {
    let value = json(&coop(&[
        "ik",
        "robots/puma560.toml",
        "0.5",
        "-0.15",
        "0.3",
        "0",
        "90",
        "0",
        "--deg",
        "--branch",
        "right-up-noflip",
        "--json",
    ]));
    assert_eq!(value["solutions"].as_array().unwrap().len(), 1);
    assert_eq!(value["solutions"][0]["branch"], "right-up-noflip");
    let out = stdout(&coop(&[
        "ik",
        "robots/rx90l.urdf",
        "0.6",
        "0.2",
        "0.5",
        "3.14159",
        "0",
        "0",
    ]));
    assert_eq!(out.lines().count(), 1, "{out}");
}

#[test]
fn bad_input_exits_non_zero_with_a_message() {
    let stderr = failure(&coop(&["fk", "robots/rx90l.toml", "0", "0", "0"]));
    assert!(
        stderr.contains("expected 6 joint values, got 3"),
        "{stderr}"
    );
    let stderr = failure(&coop(&["robot", "robots/missing.toml"]));
    assert!(stderr.contains("robots/missing.toml"), "{stderr}");
    let stderr = failure(&coop(&[
        "robot",
        "crates/kinematics/tests/bad_inputs/several_leaves.urdf",
    ]));
    assert!(stderr.contains("--tip"), "{stderr}");
    let stderr = failure(&coop(&[
        "ik",
        "robots/rx90l.toml",
        "5",
        "0",
        "0",
        "0",
        "0",
        "0",
    ]));
    assert!(stderr.contains("out of reach"), "{stderr}");
    let stderr = failure(&coop(&[
        "fk",
        "robots/rx90l.toml",
        "0",
        "0",
        "nan",
        "0",
        "0",
        "0",
    ]));
    assert!(stderr.contains("not finite"), "{stderr}");
    let stderr = failure(&coop(&[
        "ik",
        "robots/rx90l.toml",
        "0.6",
        "0",
        "0.5",
        "0",
        "0",
        "0",
        "--branch",
        "sideways",
    ]));
    assert!(stderr.contains("sideways"), "{stderr}");
}

#[test]
fn every_bad_robot_file_is_refused_without_a_panic() {
    let dir = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../kinematics/tests/bad_inputs"
    );
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "expect") {
            continue;
        }
        let stderr = failure(&coop(&["robot", path.to_str().unwrap()]));
        let name = path.file_name().unwrap().to_str().unwrap();
        assert!(
            stderr.starts_with("error: ") && stderr.contains(name),
            "{stderr}"
        );
        count += 1;
    }
    assert!(count >= 20);
}

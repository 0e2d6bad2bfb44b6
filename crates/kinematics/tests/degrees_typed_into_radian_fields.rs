//! A DH table with degrees typed into a radian field (`alpha = -90`, `lower = -160`,
//! `[base] rpy = [0, 0, 180]`) is refused with the task files' "were degrees meant?" message,
//! naming the field; the same values in the `_deg` fields, a prismatic joint's lengths and
//! the robot files of the repository load.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

use std::path::Path;

use coop_kinematics::{RobotFileErrorKind, dh_table_from_toml, load_robot};

/// A one-joint revolute table with `joint` and `extra` (tables after the joint) spliced in.
fn table(joint: &str, extra: &str) -> String {
    format!(
        "[robot]\nname = \"t\"\nconvention = \"standard\"\n\n[[joints]]\ntype = \"revolute\"\n\
         a = 0.1\nd = 0.2\n{joint}\n{extra}"
    )
}

fn field_error(text: &str) -> (String, String) {
    match dh_table_from_toml(text) {
        Err(RobotFileErrorKind::Field { field, message }) => (field, message),
        other => panic!("expected a field error, got {other:?}\n{text}"),
    }
}

#[test]
fn every_radian_field_refuses_more_than_a_full_turn() {
    let cases = [
        (
            "alpha = -90.0",
            "",
            "joints[0].alpha",
            "-90 rad",
            "alpha_deg",
        ),
        (
            "alpha = 0.0\ntheta = 180.0",
            "",
            "joints[0].theta",
            "180 rad",
            "theta_deg",
        ),
        (
            "alpha = 0.0\nlower = -160.0",
            "",
            "joints[0].lower",
            "-160 rad",
            "lower_deg",
        ),
        (
            "alpha = 0.0\nupper = 170.0",
            "",
            "joints[0].upper",
            "170 rad",
            "upper_deg",
        ),
        (
            "alpha = 0.0",
            "[base]\nrpy = [0.0, 0.0, 180.0]",
            "base.rpy[2]",
            "180 rad",
            "rpy_deg",
        ),
        (
            "alpha = 0.0",
            "[tool]\nrpy = [90.0, 0.0, 0.0]",
            "tool.rpy[0]",
            "90 rad",
            "rpy_deg",
        ),
    ];
    for (joint, extra, field, value, advice) in cases {
        let (f, message) = field_error(&table(joint, extra));
        assert_eq!(f, field, "{message}");
        assert!(
            message.starts_with(&format!(
                "{value} is more than a full turn: were degrees meant? Write `{advice}`"
            )),
            "{field}: {message}"
        );
    }
}

#[test]
fn degrees_lengths_full_turns_and_open_limits_still_load() {
    let fine = [
        (
            "alpha_deg = -90.0\ntheta_deg = 180.0\nlower_deg = -360.0",
            "",
        ),
        ("alpha = -1.5707963267948966\nupper = 6.283185307179586", ""),
        ("alpha = 0.0\nlower = -inf\nupper = inf", ""),
        ("alpha = 0.0", "[base]\nrpy_deg = [0.0, 0.0, 180.0]"),
    ];
    for (joint, extra) in fine {
        let text = table(joint, extra);
        dh_table_from_toml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    }
    // A prismatic joint's limits are lengths: 7 (m) is not an angle.
    let prismatic = table("alpha = 0.0\nlower = 0.0\nupper = 7.0", "").replacen(
        "type = \"revolute\"",
        "type = \"prismatic\"",
        1,
    );
    dh_table_from_toml(&prismatic).unwrap();
}

#[test]
fn every_robot_file_of_the_repository_loads() {
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots");
    let mut count = 0;
    for entry in std::fs::read_dir(&robots).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml" || e == "urdf") {
            load_robot(&path, &Default::default())
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            count += 1;
        }
    }
    assert!(count >= 5, "{count} robot files");
}

//! `coop ik` says what the numbers alone do not: a solution at a singularity is one of infinitely
//! many, `--all-branches` tells why it lists fewer than 8, and every q has its unit.

#![allow(clippy::unwrap_used)]

mod common;
use common::{coop, coop_in, json, scratch, stdout};

/// The pose (x y z m, roll pitch yaw deg) that `coop fk` gives for `q` (deg) on the RX-90L.
fn pose_at(q: &[&str]) -> Vec<String> {
    let args = [&["fk", "robots/rx90l.toml"][..], q, &["--deg", "--json"]].concat();
    let fk = json(&coop(&args));
    let position = (0..3).map(|i| fk["position"][i].as_f64().unwrap());
    let rpy = (0..3).map(|i| fk["rpy"][i].as_f64().unwrap().to_degrees());
    position.chain(rpy).map(|v| format!("{v:?}")).collect()
}

fn ik(pose: &[String], extra: &[&str]) -> std::process::Output {
    let pose: Vec<&str> = pose.iter().map(String::as_str).collect();
    coop(&[&["ik", "robots/rx90l.toml"][..], &pose, &["--deg"], extra].concat())
}

#[test]
fn a_target_at_a_wrist_singularity_is_said_to_be_one_of_infinitely_many() {
    // q5 = 0 on the RX-90L: axes 4 and 6 aligned.
    let singular = pose_at(&["20", "-30", "60", "0", "0", "0"]);
    let output = ik(&singular, &[]);
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    stdout(&output);
    assert!(stderr.contains("wrist singularity"), "{stderr}");
    assert!(stderr.contains("infinitely many"), "{stderr}");
    let all = ik(&singular, &["--all-branches"]);
    let listed = stdout(&all).lines().count();
    let stderr = String::from_utf8_lossy(&all.stderr).into_owned();
    assert!(listed < 8, "{listed} branches");
    assert!(
        stderr.contains(&format!("{listed} of 8 branches")) && stderr.contains("coincide"),
        "{stderr}"
    );
    let solutions = json(&ik(&singular, &["--json"]))["solutions"].clone();
    assert_eq!(solutions[0]["singular"], serde_json::json!(["wrist"]));

    // Away from it: all 8 branches, no note.
    let regular = pose_at(&["20", "-30", "60", "10", "40", "0"]);
    let output = ik(&regular, &["--all-branches"]);
    assert_eq!(stdout(&output).lines().count(), 8);
    assert!(
        output.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let solutions = json(&ik(&regular, &["--json"]))["solutions"].clone();
    assert_eq!(solutions[0]["singular"], serde_json::json!([]));
}

#[test]
fn every_q_has_its_unit_in_the_table_and_the_json() {
    let regular = pose_at(&["20", "-30", "60", "10", "40", "0"]);
    let value = json(&ik(&regular, &["--json"]));
    assert_eq!(
        value["units"],
        serde_json::json!(["deg", "deg", "deg", "deg", "deg", "deg"])
    );
    assert!(stdout(&ik(&regular, &[])).contains("q (deg)"));

    // A revolute-prismatic-revolute arm (numeric IK): the prismatic value in metres.
    let dir = scratch("ik-units");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("rpr.toml"),
        r#"[robot]
name = "RPR"
convention = "standard"

[[joints]]
type = "revolute"
a = 0.0
alpha_deg = -90.0
d = 0.0
theta = 0.0

[[joints]]
type = "prismatic"
a = 0.0
alpha = 0.0
d = 0.3
theta = 0.0
lower = 0.0
upper = 0.5

[[joints]]
type = "revolute"
a = 0.1
alpha = 0.0
d = 0.0
theta = 0.0
"#,
    )
    .unwrap();
    let fk = json(&coop_in(
        &dir,
        &["fk", "rpr.toml", "10", "0.2", "30", "--deg", "--json"],
    ));
    let p: Vec<String> = (0..3)
        .map(|i| fk["position"][i].as_f64().unwrap().to_string())
        .chain((0..3).map(|i| fk["rpy"][i].as_f64().unwrap().to_degrees().to_string()))
        .collect();
    let args = |extra: &[&'static str]| -> Vec<String> {
        let head = ["ik", "rpr.toml"].map(String::from);
        let tail = ["--deg", "--near", "5", "0.1", "20"].map(String::from);
        head.into_iter()
            .chain(p.iter().cloned())
            .chain(tail)
            .chain(extra.iter().map(|s| (*s).to_owned()))
            .collect()
    };
    let run = |extra: &[&'static str]| {
        let owned = args(extra);
        let refs: Vec<&str> = owned.iter().map(String::as_str).collect();
        coop_in(&dir, &refs)
    };
    let value = json(&run(&["--json"]));
    assert_eq!(value["units"], serde_json::json!(["deg", "m", "deg"]));
    let text = stdout(&run(&[]));
    assert!(text.contains("q (deg, m, deg)"), "{text}");
}

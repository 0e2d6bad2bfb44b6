//! The collision check as `coop plan` and `coop check` show it: the `clearance (mm)` column,
//! the `--json` fields, and `coop check` failing on the first collision with the pair, the time
//! and the depth.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;
use std::path::PathBuf;

use common::*;

/// The bar fixture of `crates/coop/tests/collision`, edited, in a scratch directory.
fn bar_task(name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let fixtures = PathBuf::from(REPO).join("crates/coop/tests/collision");
    let dir = scratch(name);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(
        fixtures.join("rx90l-capsules.toml"),
        dir.join("rx90l-capsules.toml"),
    )
    .unwrap();
    let text = std::fs::read_to_string(fixtures.join("bar.toml")).unwrap();
    let path = dir.join("bar.toml");
    std::fs::write(&path, edit(text)).unwrap();
    path
}

fn low_beam(t: String) -> String {
    t.replace(
        "pose = { xyz = [1.0, 0.0, 1.1] }",
        "pose = { xyz = [1.0, 0.0, 0.7] }",
    )
}

#[test]
fn plan_json_gives_the_clearance_the_closest_pair_and_each_collision() {
    let clear = bar_task("collision-clear", |t| t);
    let run = &json(&coop(&["plan", clear.to_str().unwrap(), "--json"]))["runs"][0];
    assert!(run["min_clearance_m"].as_f64().unwrap() > 0.0, "{run}");
    assert_eq!(run["closest_pair"].as_array().unwrap().len(), 2);
    assert_eq!(run["collisions"], serde_json::json!([]));

    let hit = bar_task("collision-hit", low_beam);
    let run = &json(&coop(&["plan", hit.to_str().unwrap(), "--json"]))["runs"][0];
    assert!(run["min_clearance_m"].as_f64().unwrap() < 0.0, "{run}");
    let first = &run["collisions"][0];
    assert_eq!(
        (first["a"].as_str(), first["b"].as_str()),
        (Some("object"), Some("obstacle:beam"))
    );
    for key in ["t_first", "t_last", "depth_max_m"] {
        assert!(first[key].as_f64().is_some(), "{key}: {first}");
    }
    // The table: the column, and the collision under it.
    let text = stdout(&coop(&["plan", hit.to_str().unwrap()]));
    assert!(text.contains("clearance (mm)"), "{text}");
    assert!(
        text.contains("collision: `object` and `obstacle:beam` from t = "),
        "{text}"
    );
}

#[test]
fn a_task_without_a_check_has_no_clearance_column_and_null_fields() {
    // The Panda's URDF has no <collision> elements, and the task asks for no check.
    let text = stdout(&coop(&[
        "plan",
        "tasks/two-pandas-tray.toml",
        "--steps",
        "40",
    ]));
    assert!(!text.contains("clearance"), "{text}");
    let run = &json(&coop(&[
        "plan",
        "tasks/two-pandas-tray.toml",
        "--steps",
        "40",
        "--json",
    ]))["runs"][0];
    assert!(
        run["min_clearance_m"].is_null() && run["collisions"].is_null(),
        "{run}"
    );
}

#[test]
fn check_fails_on_the_first_collision_naming_the_pair_time_and_depth() {
    let one_base = bar_task("collision-one-base", |t| {
        t.replace(
            "base = { xyz = [2.0, 0.0, 0.0], rpy_deg = [0.0, 0.0, 180.0] }",
            "base = { xyz = [0.0, 0.0, 0.0] }",
        )
        .replace(
            "master_grasp_from_grasp = { xyz = [0.0, 0.8, 0.0], rpy_deg = [0.0, 0.0, 180.0] }",
            "master_grasp_from_grasp = { xyz = [0.0, 0.3, 0.0] }",
        )
    });
    let stderr = failure(&coop(&[
        "check",
        one_base.to_str().unwrap(),
        "--steps",
        "50",
    ]));
    assert!(stderr.contains("collision: `left/"), "{stderr}");
    assert!(stderr.contains("and `right/"), "{stderr}");
    assert!(stderr.contains("from t = 0.000"), "{stderr}");
    assert!(stderr.contains("mm inside it"), "{stderr}");
    // Clear of the beam: success, with the smallest clearance said.
    let clear = bar_task("collision-check-clear", |t| t);
    let text = stdout(&coop(&["check", clear.to_str().unwrap(), "--steps", "50"]));
    assert!(text.contains("no collision: smallest clearance"), "{text}");
}

#[test]
fn a_report_of_a_checked_task_has_the_clearance_figure_and_others_do_not() {
    let dir = scratch("collision-report");
    stdout(&coop(&[
        "report",
        "tasks/paper-fixture.toml",
        "--steps",
        "40,400",
        "--mode",
        "newton",
        "--out",
        dir.to_str().unwrap(),
    ]));
    let svg = std::fs::read_to_string(dir.join("clearance.svg")).unwrap();
    // One curve per run, and the margin in the legend.
    assert_eq!(curves(&svg), 2, "{svg}");
    assert!(texts(&svg).iter().any(|t| t == "margin"));
    assert!(
        std::fs::read_to_string(dir.join("report.html"))
            .unwrap()
            .contains("clearance")
    );
    // The Panda's URDF has no <collision> elements: no check, no figure.
    let plain = scratch("collision-report-none");
    stdout(&coop(&[
        "report",
        "tasks/two-pandas-tray.toml",
        "--steps",
        "40",
        "--mode",
        "newton",
        "--out",
        plain.to_str().unwrap(),
    ]));
    assert!(!plain.join("clearance.svg").exists());
}

//! The `coop plan` table says what the JSON says: sigma_min keeps its magnitude, and the title's
//! t_f is the one the runs used.

#![allow(clippy::unwrap_used)]

mod common;
use common::{coop, json, stdout};

/// The cells of the table row whose first cell is `first`, keyed by the header's cells.
fn row(table: &str, first: &str) -> Vec<(String, String)> {
    let cells = |line: &str| -> Vec<String> {
        line.trim_matches(|c| c == '│' || c == ' ')
            .split(['┆', '│'])
            .map(|c| c.trim().to_owned())
            .collect()
    };
    let header = table.lines().find(|l| l.contains("┆ mode")).unwrap();
    let values = table
        .lines()
        .find(|l| cells(l).first().map(String::as_str) == Some(first))
        .unwrap();
    cells(header).into_iter().zip(cells(values)).collect()
}

#[test]
fn sigma_min_cells_keep_the_magnitude_of_the_json_value() {
    let args = [
        "plan",
        "tasks/wrist-singularity.toml",
        "--steps",
        "400",
        "--mode",
        "newton",
    ];
    let text = stdout(&coop(&args));
    let run = &json(&coop(&[&args[..], &["--json"]].concat()))["runs"][0];
    let cells = row(&text, "400");
    for (i, arm) in ["R1", "R2"].iter().enumerate() {
        let want = run["sigma_min"][i].as_f64().unwrap();
        let cell = &cells
            .iter()
            .find(|(h, _)| h == &format!("σ_min {arm}"))
            .unwrap()
            .1;
        let shown: f64 = cell.parse().unwrap();
        // Three significant digits at least: within half a unit of the third.
        assert!(
            (shown - want).abs() <= 5e-3 * want,
            "{arm}: table {cell}, JSON {want:e}"
        );
    }
    // The near-singular arm is the case a fixed four decimals printed as 0.0000.
    assert!(run["sigma_min"][1].as_f64().unwrap() < 1e-4);
}

#[test]
fn the_title_gives_the_t_f_that_fastest_chose() {
    let args = [
        "plan",
        "tasks/paper-rx90l.toml",
        "--steps",
        "40",
        "--mode",
        "open-loop",
        "--fastest",
    ];
    let text = stdout(&coop(&args));
    let run = &json(&coop(&[&args[..], &["--json"]].concat()))["runs"][0];
    let chosen = run["duration_s"].as_f64().unwrap();
    let title = text.lines().next().unwrap();
    assert!(
        chosen != 3.0,
        "the task's t_f is 3 s; --fastest chose {chosen}"
    );
    assert!(!title.contains("t_f = 3 s"), "{title}");
    let cell = &row(&text, "40")
        .into_iter()
        .find(|(h, _)| h == "t_f (s)")
        .unwrap()
        .1
        .clone();
    assert!(title.contains(&format!("t_f = {cell} s")), "{title}");
    // Without --fastest, the task's t_f.
    let plain = stdout(&coop(&["plan", "tasks/paper-rx90l.toml", "--steps", "40"]));
    assert!(
        plain.lines().next().unwrap().contains("t_f = 3 s"),
        "{plain}"
    );
}

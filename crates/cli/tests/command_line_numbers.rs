//! Numbers on the command line (issue 20, item 6): negative numbers in any notation numpy prints
//! (`-1e-3`, `-.5`, `-1E+2`, `-0.0`) are values wherever the command takes numbers, not flags
//! (before, `coop fk robots/rx90l.toml -1e-3 0 0 0 0 0` failed with "unexpected argument
//! '-1'"); unknown flags are still refused; `--threads` above the CPUs is capped with a note.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use common::{coop, failure, json, stdout};

#[test]
fn fk_takes_negative_numbers_in_any_notation_as_the_same_values() {
    let numpy = json(&coop(&[
        "fk",
        "robots/rx90l.toml",
        "-1e-3",
        "-.5",
        "-1E+2",
        "-0.0",
        "-2.5e-1",
        "0.3",
        "--json",
    ]));
    let plain = json(&coop(&[
        "fk",
        "robots/rx90l.toml",
        "-0.001",
        "-0.5",
        "-100",
        "-0",
        "-0.25",
        "0.3",
        "--json",
    ]));
    assert_eq!(numpy, plain);
    let at_zero = json(&coop(&[
        "fk",
        "robots/rx90l.toml",
        "0",
        "0",
        "0",
        "0",
        "0",
        "0",
        "--json",
    ]));
    assert_ne!(numpy, at_zero);
}

#[test]
fn flags_after_the_numbers_still_count_and_unknown_ones_are_refused() {
    let text = stdout(&coop(&[
        "fk",
        "robots/rx90l.toml",
        "-1e-3",
        "0",
        "0",
        "0",
        "0",
        "0",
        "--deg",
    ]));
    assert!(text.contains("position"), "{text}");
    for args in [
        &[
            "fk",
            "robots/rx90l.toml",
            "-1e-3",
            "0",
            "0",
            "0",
            "0",
            "0",
            "--bogus",
        ][..],
        &[
            "fk",
            "robots/rx90l.toml",
            "--bogus",
            "0",
            "0",
            "0",
            "0",
            "0",
            "0",
        ][..],
        &[
            "ik",
            "robots/rx90l.toml",
            "0.5",
            "0",
            "0.8",
            "0",
            "3.1",
            "0",
            "--bogus",
        ][..],
    ] {
        let e = failure(&coop(args));
        assert!(e.contains("--bogus"), "{args:?}: {e}");
    }
}

#[test]
fn ik_takes_negative_numbers_in_the_pose_and_near() {
    let text = stdout(&coop(&[
        "ik",
        "robots/rx90l.toml",
        "0.5",
        "-.2",
        "0.8",
        "-0.0",
        "3.14159",
        "-1e-3",
        "--near",
        "-1e-1",
        "-0E+0",
        "0",
        "0",
        "0",
        "0",
    ]));
    assert!(text.contains("residual"), "{text}");
}

#[test]
fn threads_above_the_cpus_are_capped_with_a_note() {
    let output = coop(&[
        "plan",
        "tasks/paper-rx90l.toml",
        "--steps",
        "10",
        "--threads",
        "999",
        "--json",
    ]);
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    let capped = json(&output);
    assert!(stderr.contains("note: --threads 999"), "{stderr}");
    let cpus = std::thread::available_parallelism().unwrap();
    assert!(
        stderr.contains(&format!("running {cpus} threads")),
        "{stderr}"
    );
    let serial = json(&coop(&[
        "plan",
        "tasks/paper-rx90l.toml",
        "--steps",
        "10",
        "--threads",
        "1",
        "--json",
    ]));
    assert_eq!(strip_times(capped), strip_times(serial));
}

/// The plan's JSON without its wall times.
fn strip_times(mut value: serde_json::Value) -> serde_json::Value {
    match &mut value {
        serde_json::Value::Object(map) => {
            map.retain(|key, _| key != "elapsed_s");
            for v in map.values_mut() {
                *v = strip_times(v.take());
            }
        }
        serde_json::Value::Array(items) => {
            for v in items.iter_mut() {
                *v = strip_times(v.take());
            }
        }
        _ => {}
    }
    value
}

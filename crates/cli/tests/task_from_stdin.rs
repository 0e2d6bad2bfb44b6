//! `coop plan -` and `coop check -` read the task from standard input (issue 20, item 4): robot
//! paths are relative to the current directory and errors name the source `<stdin>`. Before, `-`
//! was taken as a file name and refused.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

use common::{REPO, coop, failure, stdout};

/// `coop ARGS` at the repository root with `input` piped to its standard input.
fn coop_with_stdin(args: &[&str], input: &[u8]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_coop"))
        .args(args)
        .current_dir(REPO)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    // A command that stops reading early closes the pipe: that is its answer, not a test error.
    let _ = stdin.write_all(input);
    drop(stdin);
    child.wait_with_output().unwrap()
}

/// A 4-arm ring task whose robot path is relative to the repository root.
fn ring_task() -> Vec<u8> {
    let output = coop(&[
        "generate",
        "ring",
        "--arms",
        "4",
        "--robot",
        "robots/rx90l.toml",
    ]);
    stdout(&output).into_bytes()
}

#[test]
fn plan_reads_the_task_from_stdin() {
    let output = coop_with_stdin(&["plan", "-", "--steps", "20", "--json"], &ring_task());
    let json: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    assert_eq!(json["runs"][0]["steps"], 20, "{json}");
}

/// The README's `coop generate ring --arms 4 | coop plan -`, from the repository's root.
#[test]
fn a_generated_ring_pipes_into_plan() {
    let generated = coop(&["generate", "ring", "--arms", "4"]);
    let output = coop_with_stdin(&["plan", "-", "--steps", "20"], &generated.stdout);
    assert!(stdout(&output).contains("20"));
}

#[test]
fn check_reads_the_task_from_stdin() {
    stdout(&coop_with_stdin(
        &["check", "-", "--steps", "20"],
        &ring_task(),
    ));
}

#[test]
fn a_bad_task_on_stdin_is_named_stdin() {
    let e = failure(&coop_with_stdin(&["plan", "-"], b"name = 3\n"));
    assert!(e.contains("<stdin>"), "{e}");
}

#[test]
fn stdin_keeps_the_task_size_limit() {
    let big = vec![b'#'; coop::task::MAX_TASK_FILE_BYTES + 10];
    let e = failure(&coop_with_stdin(&["plan", "-"], &big));
    assert!(e.contains("<stdin>") && e.contains("limit"), "{e}");
    assert!(Path::new(REPO).join("robots/rx90l.toml").is_file());
}

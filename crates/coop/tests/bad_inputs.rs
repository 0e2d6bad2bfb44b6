//! The task-file half of the bad-input catalogue: every file in `tests/bad_inputs/` is wrong in
//! one way. The `.expect` file beside it names the error kind (`kind Task::Field`,
//! `kind Task::Robot::Field`, `kind Plan::Singular`, ...) and, on `contains` lines, the texts the
//! message must hold: the field, arm, joint or step at fault (`cli-contains` lines: what the
//! binary adds, checked by `tests/plan_cli.rs` only). (The robot-file half lives in
//! `crates/kinematics/tests/bad_inputs/`; `tests/plan_cli.rs` runs these files through the binary.)

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

use std::path::{Path, PathBuf};

use coop::task::{TaskErrorKind, load_task};

/// The variant name at the start of a `Debug` rendering: `Field { .. }` -> `Field`.
fn variant(debug: impl std::fmt::Debug) -> String {
    let text = format!("{debug:?}");
    text.split(|c: char| !c.is_alphanumeric())
        .next()
        .unwrap()
        .to_owned()
}

/// The kind and message of the first error the task meets: loading it, or planning any of its
/// runs (each N and mode of the file, in order).
fn first_error(path: &Path) -> Option<(String, String)> {
    let task = match load_task(path) {
        Ok(task) => task,
        Err(e) => {
            let kind = match &e.kind {
                TaskErrorKind::Robot { error, .. } => {
                    format!("Task::Robot::{}", variant(&error.kind))
                }
                TaskErrorKind::Grasp(g) => format!("Task::Grasp::{}", variant(g)),
                other => format!("Task::{}", variant(other)),
            };
            return Some((kind, e.to_string()));
        }
    };
    for &mode in &task.modes {
        for &n in &task.steps {
            if let Err(e) = task.plan(n, mode) {
                return Some((format!("Plan::{}", variant(&e)), coop::error_chain(&e)));
            }
        }
    }
    None
}

fn catalogue() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_bad_task_gives_its_expected_error_kind_and_place() {
    let files = catalogue();
    for path in &files {
        let expect = std::fs::read_to_string(path.with_extension("expect"))
            .unwrap_or_else(|_| panic!("{} has no .expect file", path.display()));
        let kind = expect
            .lines()
            .find_map(|l| l.strip_prefix("kind "))
            .unwrap_or_else(|| panic!("{}.expect has no kind line", path.display()));
        let contains: Vec<&str> = expect
            .lines()
            .filter_map(|l| l.strip_prefix("contains "))
            .collect();
        assert!(!contains.is_empty(), "{}: no contains line", path.display());
        let (found, message) = std::panic::catch_unwind(|| first_error(path))
            .unwrap_or_else(|_| panic!("{} made coop panic", path.display()))
            .unwrap_or_else(|| panic!("{} loaded and planned without error", path.display()));
        assert_eq!(found, kind.trim(), "{}: {message}", path.display());
        for text in &contains {
            assert!(
                message.contains(text.trim()),
                "{}: `{message}` lacks `{text}`",
                path.display()
            );
        }
        // A task error names the file; a planner error names the arm and step (the binary adds
        // the task and file in front, as tests/plan_cli.rs checks).
        if kind.starts_with("Task::") {
            let file_name = path.file_name().unwrap().to_str().unwrap();
            assert!(
                message.contains(file_name),
                "the message names the file: {message}"
            );
        }
        // A NaN in a message is a computation gone wrong, unless the file's own NaN is quoted.
        if !contains.iter().any(|c| c.contains("NaN")) {
            assert!(!message.contains("NaN"), "{}: {message}", path.display());
        }
    }
    assert!(files.len() >= 40, "only {} bad tasks", files.len());
}

/// A FIFO as the task file (issue 20, item 4) is `NotAFile` before it is opened (opening it
/// would block until a writer came).
#[test]
fn a_fifo_is_not_a_task_file() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("task-fifo");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("task.toml");
    let status = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(status.success());
    // On a thread, so that a blocked open fails the test after 10 s instead of hanging it.
    let (send, receive) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        // The receiver is gone only after a timeout, which has already failed the test.
        let _ = send.send(load_task(&fifo));
    });
    let e = receive
        .recv_timeout(std::time::Duration::from_secs(10))
        .expect("load_task still blocked after 10 s")
        .unwrap_err();
    assert_eq!(
        e.kind,
        TaskErrorKind::NotAFile {
            found: "a FIFO (named pipe)"
        },
        "{e}"
    );
}

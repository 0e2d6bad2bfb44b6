//! Paths that name something other than a regular file (issue 20, item 4): a FIFO, directly or
//! through a symbolic link, as a robot file, a task file or an arm's robot in a task, is refused
//! at once with a message that says what the path names. Before, opening the FIFO blocked
//! forever. Each run is killed after 10 s, failing the test, so a hang cannot stall the suite.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::REPO;

/// A fresh directory with a FIFO `pipe.toml`, `pipe.urdf`, and links to them.
fn fifo_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("not-a-file")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for file in ["pipe.toml", "pipe.urdf"] {
        let status = Command::new("mkfifo").arg(dir.join(file)).status().unwrap();
        assert!(status.success(), "mkfifo {file}");
    }
    std::os::unix::fs::symlink(dir.join("pipe.toml"), dir.join("link.toml")).unwrap();
    std::os::unix::fs::symlink(dir.join("pipe.urdf"), dir.join("link.urdf")).unwrap();
    dir
}

/// `coop ARGS` at the repository root, killed (failing the test) if it runs past 10 s; its exit
/// status and standard error.
fn run_with_timeout(args: &[&str]) -> (Option<i32>, String) {
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_coop"))
        .args(args)
        .current_dir(REPO)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > Duration::from_secs(10) {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("coop {args:?} still ran after 10 s");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let mut stderr = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut stderr).unwrap();
    (status.code(), stderr)
}

fn assert_refused(args: &[&str], expected: &str) {
    let (code, stderr) = run_with_timeout(args);
    assert_eq!(code, Some(1), "coop {args:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.contains(expected), "coop {args:?}: {stderr}");
}

#[test]
fn a_fifo_robot_file_is_refused_without_hanging() {
    let dir = fifo_dir("robot");
    for file in ["pipe.toml", "pipe.urdf", "link.toml", "link.urdf"] {
        let path = dir.join(file);
        assert_refused(
            &["robot", path.to_str().unwrap()],
            "not a regular file but a FIFO (named pipe): a robot file must be a regular file",
        );
    }
    let path = dir.join("pipe.toml");
    assert_refused(
        &["fk", path.to_str().unwrap(), "0", "0", "0", "0", "0", "0"],
        "not a regular file but a FIFO",
    );
}

#[test]
fn a_fifo_task_file_is_refused_without_hanging() {
    let dir = fifo_dir("task");
    for file in ["pipe.toml", "link.toml"] {
        let path = dir.join(file);
        assert_refused(
            &["plan", path.to_str().unwrap()],
            "not a regular file but a FIFO (named pipe): a task file must be a regular file",
        );
    }
}

#[test]
fn a_fifo_as_an_arms_robot_is_refused_naming_the_arm() {
    let dir = fifo_dir("arm-robot");
    let paper = std::fs::read_to_string(format!("{REPO}/tasks/paper-rx90l.toml")).unwrap();
    let robots = std::fs::canonicalize(format!("{REPO}/robots")).unwrap();
    let robots = robots.to_str().unwrap();
    // The first arm's robot is the FIFO; the others stay the real file.
    let task = paper
        .replacen("\"../robots/rx90l.toml\"", "\"pipe.toml\"", 1)
        .replace("\"../robots/", &format!("\"{robots}/"));
    let path = dir.join("task.toml");
    std::fs::write(&path, task).unwrap();
    assert_refused(&["plan", path.to_str().unwrap()], "arms[0].robot");
    assert_refused(&["plan", path.to_str().unwrap()], "a FIFO (named pipe)");
}

#[test]
fn a_directory_or_a_device_is_refused_and_a_link_to_a_file_still_loads() {
    assert_refused(&["robot", "robots"], "not a regular file but a directory");
    assert_refused(&["plan", "tasks"], "not a regular file but a directory");
    assert_refused(
        &["robot", "/dev/null"],
        "not a regular file but a character device",
    );
    let dir = fifo_dir("link-to-file");
    let link = dir.join("rx90l.toml");
    std::os::unix::fs::symlink(
        std::fs::canonicalize(format!("{REPO}/robots/rx90l.toml")).unwrap(),
        &link,
    )
    .unwrap();
    let (code, stderr) = run_with_timeout(&["robot", link.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{stderr}");
}

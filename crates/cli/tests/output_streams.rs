//! Standard output that is closed early (`coop ... | head -c1`) or full (`> /dev/full`): every
//! command writes through one writer, so a closed pipe ends quietly and a write error is a clear
//! error with exit status 1 (issue 20, item 1). Before, `fk`, `ik` and `robot` panicked with
//! exit status 101 ("failed printing to stdout").

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use std::fs::File;
use std::process::{Command, Stdio};

use common::REPO;

/// Commands that print, each with enough output to fill a line or more.
const COMMANDS: &[&[&str]] = &[
    &["robot", "robots/rx90l.urdf", "--json"],
    &["robot", "robots/rx90l.toml"],
    &["fk", "robots/rx90l.toml", "0", "0", "0", "0", "0", "0"],
    &[
        "fk",
        "robots/rx90l.toml",
        "0",
        "0",
        "0",
        "0",
        "0",
        "0",
        "--json",
    ],
    &[
        "ik",
        "robots/rx90l.toml",
        "0.5",
        "0.2",
        "0.8",
        "0",
        "3.14159",
        "0",
        "--all-branches",
    ],
    &[
        "ik",
        "robots/rx90l.toml",
        "0.5",
        "0.2",
        "0.8",
        "0",
        "3.14159",
        "0",
        "--json",
    ],
    &["generate", "ring", "--arms", "3"],
];

fn coop_command(args: &[&str]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_coop"));
    command.args(args).current_dir(REPO).stderr(Stdio::piped());
    command
}

#[test]
fn full_stdout_is_an_error_naming_stdout_with_status_1() {
    for args in COMMANDS {
        let full = File::create("/dev/full").unwrap();
        let output = coop_command(args)
            .stdout(Stdio::from(full))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(
            stderr.contains("cannot write to stdout"),
            "{args:?}: {stderr}"
        );
    }
}

#[test]
fn closed_stdout_ends_quietly() {
    for args in COMMANDS {
        let mut child = coop_command(args).stdout(Stdio::piped()).spawn().unwrap();
        // Close the read end before the child has loaded its robot and written a byte.
        drop(child.stdout.take());
        let output = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(0), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
}

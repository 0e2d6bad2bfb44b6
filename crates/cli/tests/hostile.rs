//! Hostile files (issue "Reliability", point 3): each is refused within 1 s and under 200 MB of
//! address space, with a short message that says what is wrong. The binary runs under
//! `prlimit --as` (util-linux), so a parser that tried to build a 100 MB DOM or expand a billion
//! entities would die of the limit instead of passing.
//!
//! The time bound is a hang guard with a wide margin (each refusal takes milliseconds), not a
//! speed measurement; speed lives in the criterion benches.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::REPO;

/// 200 MB of address space: the memory bound.
const ADDRESS_SPACE_BYTES: u64 = 200 * 1024 * 1024;

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("hostile")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `coop ARGS` at the repository root under the memory limit; returns its standard error
/// and how long it ran. Fails if it runs past 10 s (then it is killed) or succeeds.
fn refused(args: &[&str]) -> (String, Duration) {
    let start = Instant::now();
    let mut child = Command::new("prlimit")
        .arg(format!("--as={ADDRESS_SPACE_BYTES}"))
        .arg("--")
        .arg(env!("CARGO_BIN_EXE_coop"))
        .args(args)
        .current_dir(REPO)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("prlimit (util-linux) runs the binary under a memory limit");
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > Duration::from_secs(10) {
            child.kill().unwrap();
            panic!("coop {args:?} still ran after 10 s");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let elapsed = start.elapsed();
    let mut stderr = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut stderr).unwrap();
    assert_eq!(status.code(), Some(1), "coop {args:?}: {status}: {stderr}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        !stderr.contains("memory allocation"),
        "ran out of memory: {stderr}"
    );
    // A clear message is a short one: no megabytes of quoted source.
    assert!(stderr.len() < 2000, "{} bytes of message", stderr.len());
    (stderr, elapsed)
}

fn assert_refused(args: &[&str], expected: &str) {
    let (stderr, elapsed) = refused(args);
    assert!(stderr.contains(expected), "coop {args:?}: {stderr}");
    assert!(
        elapsed < Duration::from_secs(1),
        "coop {args:?} took {elapsed:?}"
    );
}

#[test]
fn an_entity_expansion_urdf_is_refused() {
    let file = format!("{REPO}/crates/kinematics/tests/bad_inputs/billion_laughs.urdf");
    assert_refused(&["robot", &file], "declares XML entities");
}

#[test]
fn a_100_mb_urdf_is_refused_unread() {
    let path = scratch("big-urdf").join("big.urdf");
    let text = std::fs::read_to_string(format!("{REPO}/robots/rx90l.urdf")).unwrap();
    let end = text.rfind("</robot>").unwrap();
    let mut file = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    file.write_all(&text.as_bytes()[..end]).unwrap();
    let padding = format!("<!-- {} -->\n", "x".repeat(1000));
    for _ in 0..100_000 {
        file.write_all(padding.as_bytes()).unwrap();
    }
    file.write_all(b"</robot>\n").unwrap();
    drop(file);
    assert!(std::fs::metadata(&path).unwrap().len() > 100_000_000);
    assert_refused(
        &["robot", path.to_str().unwrap()],
        "above coop's limit of 2097152 bytes (2 MiB) for a robot file",
    );
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn a_urdf_of_a_hundred_thousand_links_is_refused_before_parsing() {
    let path = scratch("many-links").join("links.urdf");
    let links: String = (0..100_000)
        .map(|i| format!("<link name=\"{i}\"/>"))
        .collect();
    std::fs::write(&path, format!("<robot name=\"r\">{links}</robot>")).unwrap();
    assert!(std::fs::metadata(&path).unwrap().len() < 2 << 20);
    assert_refused(
        &["robot", path.to_str().unwrap()],
        "the URDF has 100000 links and 0 joints, above coop's limit of 10000",
    );
}

#[test]
fn an_endless_device_is_refused_before_it_is_read() {
    // Not a regular file (issue 20, item 4): refused before it is opened, not after the limit.
    assert_refused(
        &["robot", "/dev/zero"],
        "not a regular file but a character device",
    );
    assert_refused(
        &["plan", "/dev/zero"],
        "not a regular file but a character device",
    );
}

#[test]
fn a_trillion_steps_are_refused_in_the_file_and_on_the_command_line() {
    let file = format!("{REPO}/crates/coop/tests/bad_inputs/steps_1e12.toml");
    assert_refused(
        &["plan", &file],
        "task.steps: the number of steps N must be at most 10000000 (10^7), got 1000000000000",
    );
    assert_refused(
        &["plan", "tasks/paper-rx90l.toml", "--steps", "1000000000000"],
        "--steps: the number of steps N must be at most 10000000",
    );
}

#[test]
fn deeply_nested_toml_is_refused() {
    let dir = scratch("deep-toml");
    let depth = 100_000;
    for (name, text) in [
        (
            "arrays.toml",
            format!("a = {}{}\n", "[".repeat(depth), "]".repeat(depth)),
        ),
        (
            "tables.toml",
            format!("a = {}1{}\n", "{b = ".repeat(depth), "}".repeat(depth)),
        ),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        assert_refused(
            &["plan", path.to_str().unwrap()],
            "cannot recurse further; max recursion depth met",
        );
        assert_refused(
            &["robot", path.to_str().unwrap()],
            "cannot recurse further; max recursion depth met",
        );
    }
}

#[test]
fn three_hundred_arms_are_refused() {
    let file = format!("{REPO}/crates/coop/tests/bad_inputs/too_many_arms.toml");
    assert_refused(&["plan", &file], "above coop's limit of 256");
}

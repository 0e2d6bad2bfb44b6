//! `coop generate ring` (the arm-count tasks) and parallel batches of `coop plan` (`--threads`,
//! `RAYON_NUM_THREADS`): the same figures and files as a serial batch, in the same order.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::*;
use std::time::Instant;

use coop::generate::{check_ring, ring_task};
use coop::planner::Mode;
use coop::task::Task;

fn ring(arms: usize) -> Task {
    Task::from_toml_str(
        &ring_task(arms, None).unwrap(),
        &Path::new(REPO).join("tasks"),
    )
    .unwrap()
}

#[test]
fn ring_tasks_plan_in_every_mode_for_2_to_64_arms() {
    for m in [2, 3, 4, 8, 16, 64] {
        let start = Instant::now();
        let task = ring(m);
        assert_eq!(task.system.len(), m);
        for mode in [Mode::OpenLoop, Mode::ClosedLoop, Mode::Newton] {
            let summary = task
                .plan(20, mode)
                .unwrap_or_else(|e| panic!("m = {m}, {mode}: {e}"))
                .summary;
            assert_eq!(summary.sigma_min.len(), m);
            assert!(
                summary.sigma_min.iter().all(|&s| s > 0.02),
                "m = {m}, {mode}: {:?}",
                summary.sigma_min
            );
            if mode == Mode::Newton {
                let metrics = &summary.metrics;
                assert!(
                    metrics.eps_p.max <= 1e-9 && metrics.eps_o.max <= 1e-9,
                    "m = {m}: eps_p {} eps_o {}",
                    metrics.eps_p.max,
                    metrics.eps_o.max
                );
            }
        }
        eprintln!(
            "m = {m}: 3 modes, N = 20, {:.3} s",
            start.elapsed().as_secs_f64()
        );
    }
}

#[test]
fn ring_geometry_spaces_the_bases_and_points_every_tool_at_the_disc() {
    for m in [2, 3, 4, 8, 16, 64] {
        let g = check_ring(m, None).unwrap();
        let task = ring(m);
        let arms = task.system.arms();
        let start = task.motion.world_from_master_grasp(0.0);
        for (i, arm) in arms.iter().enumerate() {
            let base = arm.world_from_base.translation.vector;
            let next = arms[(i + 1) % m].world_from_base.translation.vector;
            assert!((base.norm() - g.radius).abs() < 1e-8, "m = {m}, arm {i}");
            assert!((base - next).norm() >= 0.75, "m = {m}, arm {i}");
            // The grasp, seen from the base: 0.85 m straight ahead (base x faces the centre),
            // 0.35 m up, the tool's z axis (its approach) along base x, at the disc.
            let tool = task.system.desired_base_from_tool(i, &start);
            let p = tool.translation.vector;
            assert!(
                (p.x - 0.85).abs() < 1e-8 && p.y.abs() < 1e-8,
                "m = {m}: {p}"
            );
            assert!((p.z - 0.35).abs() < 1e-8, "m = {m}: {p}");
            let approach = tool.rotation * coop::se3::Vector3::z();
            assert!((approach.x - 1.0).abs() < 1e-8, "m = {m}: {approach}");
        }
    }
}

#[test]
fn ring_8_in_tasks_is_what_the_command_generates() {
    let file = std::fs::read_to_string(Path::new(REPO).join("tasks/ring-8.toml")).unwrap();
    assert_eq!(file, ring_task(8, None).unwrap());
    // On stdout the robot path is relative to the current directory: in tasks/, the file's.
    let tasks = Path::new(REPO).join("tasks");
    let args = [
        "generate",
        "ring",
        "--arms",
        "8",
        "--robot",
        "../robots/rx90l.toml",
    ];
    assert_eq!(stdout(&coop_in(&tasks, &args)), file);
}

/// Issue 20, item 5: the default robot was written as `../robots/rx90l.toml` whatever `--out`
/// named, so a task written outside `tasks/` (or piped from the repository's root) did not load.
#[test]
fn generate_out_of_tasks_writes_a_robot_path_that_resolves() {
    let dir = scratch("generate-ring-default-robot");
    let out = dir.join("x.toml");
    stdout(&coop(&[
        "generate",
        "ring",
        "--arms",
        "16",
        "--out",
        out.to_str().unwrap(),
    ]));
    let plan = coop(&[
        "plan",
        out.to_str().unwrap(),
        "--steps",
        "20",
        "--mode",
        "newton",
    ]);
    stdout(&plan);
    // And from another directory, for a file written relative to it.
    let plan = coop_in(
        &dir,
        &["plan", "x.toml", "--steps", "20", "--mode", "newton"],
    );
    stdout(&plan);
}

/// Run outside the repository without `--robot`, the default robot is not there: the task is
/// written, and standard error says so, with the option to give.
#[test]
fn generate_away_from_the_default_robot_says_so() {
    let dir = scratch("generate-ring-away");
    std::fs::create_dir_all(&dir).unwrap();
    let output = coop_in(
        &dir,
        &["generate", "ring", "--arms", "4", "--out", "x.toml"],
    );
    stdout(&output);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("is not in the current directory") && stderr.contains("--robot"),
        "{stderr}"
    );
    // From the repository's root: no note.
    let here = coop(&["generate", "ring", "--arms", "4"]);
    stdout(&here);
    assert!(
        here.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&here.stderr)
    );
}

#[test]
fn generate_writes_the_file_and_the_robot_path_relative_to_it() {
    let dir = scratch("generate-ring");
    let out = dir.join("nested/ring-3.toml");
    let robot = Path::new(REPO).join("robots/rx90l.urdf");
    stdout(&coop(&[
        "generate",
        "ring",
        "--arms",
        "3",
        "--radius",
        "1.6",
        "--robot",
        robot.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]));
    let text = std::fs::read_to_string(&out).unwrap();
    let line = text.lines().find(|l| l.starts_with("robot = ")).unwrap();
    let relative = line.trim_start_matches("robot = ").trim_matches('"');
    assert!(Path::new(relative).is_relative(), "{line}");
    assert_eq!(
        std::fs::canonicalize(out.parent().unwrap().join(relative)).unwrap(),
        std::fs::canonicalize(&robot).unwrap()
    );
    assert!(text.contains("--radius 1.6"), "{text}");
    let task = coop::task::load_task(&out).unwrap();
    assert_eq!(task.system.len(), 3);
    task.plan(20, Mode::Newton).unwrap();
}

#[test]
fn generate_refuses_bad_arguments_and_names_the_option() {
    let e = failure(&coop(&["generate", "ring", "--arms", "1"]));
    assert!(e.contains("--arms 1"), "{e}");
    let e = failure(&coop(&["generate", "ring", "--arms", "257"]));
    assert!(e.contains("--arms 257: a task has at most 256 arms"), "{e}");
    let e = failure(&coop(&[
        "generate", "ring", "--arms", "4", "--radius", "0.9",
    ]));
    assert!(e.contains("--radius 0.9"), "{e}");
    let e = failure(&coop(&[
        "generate", "ring", "--arms", "64", "--radius", "3",
    ]));
    assert!(e.contains("apart"), "{e}");
}

/// The `--json` runs without their wall times, as text.
fn json_without_times(output: &Output) -> Vec<String> {
    let value: serde_json::Value = serde_json::from_str(&stdout(output)).unwrap();
    value["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            let mut r = r.clone();
            assert!(r.as_object_mut().unwrap().remove("elapsed_s").is_some());
            r.to_string()
        })
        .collect()
}

const BATCH: [&str; 6] = [
    "--steps",
    "30,10,20,10",
    "--mode",
    "newton,open-loop,closed-loop",
    "--json",
    "--out",
];

fn batch(out: &Path, extra: &[&str], env: &[(&str, Option<&str>)]) -> Vec<String> {
    let mut args = vec!["plan", "tasks/ring-8.toml"];
    args.extend(BATCH);
    args.push(out.to_str().unwrap());
    args.extend(extra);
    json_without_times(&coop_in_env(Path::new(REPO), &args, env))
}

fn csv_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let path = e.unwrap().path();
            let name = path.file_name().unwrap().to_str().unwrap().to_owned();
            (name, std::fs::read(&path).unwrap())
        })
        .collect();
    files.sort();
    files
}

#[test]
fn parallel_batches_are_bit_identical_to_serial_ones_and_keep_the_order() {
    let dirs: Vec<PathBuf> = (0..5).map(|i| scratch(&format!("batch-{i}"))).collect();
    let runs = [
        batch(&dirs[0], &[], &[("RAYON_NUM_THREADS", Some("1"))]),
        batch(&dirs[1], &[], &[("RAYON_NUM_THREADS", None)]),
        batch(&dirs[2], &["--threads", "1"], &[]),
        batch(&dirs[3], &["--threads", "2"], &[]),
        batch(&dirs[4], &["--threads", "2", "--no-pin"], &[]),
    ];
    // Mode-major, in the order given, duplicates kept.
    let order: Vec<(u64, String)> = runs[0]
        .iter()
        .map(|r| {
            let v: serde_json::Value = serde_json::from_str(r).unwrap();
            (
                v["steps"].as_u64().unwrap(),
                v["mode"].as_str().unwrap().to_owned(),
            )
        })
        .collect();
    let mut expected = Vec::new();
    for mode in ["newton", "open-loop", "closed-loop"] {
        for n in [30, 10, 20, 10] {
            expected.push((n, mode.to_owned()));
        }
    }
    assert_eq!(order, expected);
    for other in &runs[1..] {
        assert_eq!(other, &runs[0]);
    }
    let files = csv_files(&dirs[0]);
    // 3 modes x 3 distinct N x 2 CSV files, and task.json; no temporary file left behind.
    assert_eq!(
        files.len(),
        19,
        "{:?}",
        files.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    assert!(files.iter().all(|(name, _)| !name.starts_with('.')));
    for dir in &dirs[1..] {
        let other = csv_files(dir);
        assert_eq!(other.len(), files.len());
        for ((name, bytes), (other_name, other_bytes)) in files.iter().zip(&other) {
            assert_eq!(name, other_name);
            if name.ends_with(".csv") {
                assert!(bytes == other_bytes, "{name} differs in {}", dir.display());
            }
        }
    }
}

#[test]
fn threads_must_be_at_least_1() {
    let e = failure(&coop(&["plan", "tasks/ring-8.toml", "--threads", "0"]));
    assert!(e.contains("--threads"), "{e}");
}

//! Running the `coop` binary as a user runs it, shared by the command-line tests.

#![allow(dead_code, clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository root.
pub const REPO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// `coop ARGS` in `dir`, with environment variables set (`Some`) or removed (`None`).
pub fn coop_in_env(dir: &Path, args: &[&str], env: &[(&str, Option<&str>)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_coop"));
    command.args(args).current_dir(dir);
    for (key, value) in env {
        match value {
            Some(v) => command.env(key, v),
            None => command.env_remove(key),
        };
    }
    command.output().unwrap()
}

/// `coop ARGS` in `dir`.
pub fn coop_in(dir: &Path, args: &[&str]) -> Output {
    coop_in_env(dir, args, &[])
}

/// `coop ARGS` at the repository root.
pub fn coop(args: &[&str]) -> Output {
    coop_in(Path::new(REPO), args)
}

/// The standard output of a run that must succeed.
pub fn stdout(output: &Output) -> String {
    assert!(
        output.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout.clone()).unwrap()
}

/// The standard error of a run that must fail, without a panic.
pub fn failure(output: &Output) -> String {
    assert!(
        !output.status.success(),
        "expected failure, got: {}",
        String::from_utf8_lossy(&output.stdout)
    );
    let stderr = String::from_utf8(output.stderr.clone()).unwrap();
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

/// The JSON printed by a run that must succeed.
pub fn json(output: &Output) -> serde_json::Value {
    serde_json::from_str(&stdout(output)).unwrap()
}

/// A fresh, empty directory for one test's outputs.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The curves of a plotters SVG: its 2-pixel polylines (axes, ticks, grid and limits are 1).
pub fn curves(svg: &str) -> usize {
    svg.split("<polyline")
        .skip(1)
        .filter(|element| {
            let tag = &element[..element.find('>').unwrap()];
            tag.contains("stroke-width=\"2\"")
        })
        .count()
}

/// The texts of an SVG (`<text ...>TEXT</text>`).
pub fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .map(|t| {
            let start = t.find('>').unwrap() + 1;
            let end = t.find("</text>").unwrap();
            t[start..end].trim().to_owned()
        })
        .collect()
}

/// The JSON block of report.html that its 3D view animates.
pub fn scene(html: &str) -> serde_json::Value {
    let open = "<script type=\"application/json\" id=\"coop-data\">";
    let start = html.find(open).unwrap() + open.len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).unwrap()
}

/// `tasks/NAME.toml` of the repository, loaded by the library.
pub fn repo_task(name: &str) -> coop::task::Task {
    coop::task::load_task(&Path::new(REPO).join("tasks").join(format!("{name}.toml"))).unwrap()
}

/// Plans `task` for `steps` in `mode` into a collector, with the limit check of `coop plan`.
pub fn plan_and_check(
    task: &coop::task::Task,
    steps: usize,
    mode: coop::planner::Mode,
) -> (
    coop::planner::RunSummary,
    coop::planner::PlanCollector,
    coop::planner::LimitCheck,
) {
    let mut collector = coop::planner::PlanCollector::default();
    let run = task.plan_visited(steps, mode, &mut collector).unwrap();
    (run.summary, collector, run.limits)
}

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

/// The value of attribute `name` in the tag `tag` (the text from `<` to `>`).
pub fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    Some(&tag[start..start + tag[start..].find('"')?])
}

/// The tags of the elements `<element ...>` of an SVG: their attributes, each after a space.
pub fn tags<'a>(svg: &'a str, element: &str) -> Vec<&'a str> {
    let open = format!("<{element} ");
    svg.match_indices(&open)
        .map(|(i, _)| {
            let start = i + open.len() - 1;
            let tag = &svg[start..start + svg[start..].find('>').unwrap()];
            tag.strip_suffix('/').unwrap_or(tag)
        })
        .collect()
}

/// Display pixels per user unit of an SVG: its `width` over its `viewBox` width (a figure may
/// be drawn on a finer grid than it is shown at).
pub fn pixels_per_unit(svg: &str) -> f64 {
    let root = tags(svg, "svg")[0];
    let width: f64 = attribute(root, "width").unwrap().parse().unwrap();
    let view: Vec<f64> = attribute(root, "viewBox")
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    width / view[2]
}

/// A plotters curve: its stroke colour and its vertices in display pixels.
pub struct Curve {
    /// `stroke`, as `#RRGGBB`.
    pub colour: String,
    /// The vertices, in display pixels.
    pub points: Vec<(f64, f64)>,
}

/// The curves of a plotters SVG: its polylines of more than two vertices drawn 2 display pixels
/// wide (axes, ticks, grid and limits are 1 pixel; legend swatches have two vertices).
pub fn curve_list(svg: &str) -> Vec<Curve> {
    let scale = pixels_per_unit(svg);
    tags(svg, "polyline")
        .into_iter()
        .filter(|tag| {
            attribute(tag, "stroke-width").and_then(|w| w.parse::<f64>().ok()) == Some(2.0 / scale)
        })
        .map(|tag| Curve {
            colour: attribute(tag, "stroke").unwrap().to_owned(),
            points: attribute(tag, "points")
                .unwrap()
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (
                        x.parse::<f64>().unwrap() * scale,
                        y.parse::<f64>().unwrap() * scale,
                    )
                })
                .collect(),
        })
        .filter(|c| c.points.len() > 2)
        .collect()
}

/// The number of curves of a plotters SVG ([`curve_list`]).
pub fn curves(svg: &str) -> usize {
    curve_list(svg).len()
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

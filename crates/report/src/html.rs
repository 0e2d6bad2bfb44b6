//! `report.html`: one self-contained page per report: the task
//! summary, the result table, the SVG figures, and a 3D animation of the plan drawn by three.js.
//!
//! Self-contained means the page opens offline from a `file://` URL: the figures are `data:`
//! images, three.js (vendored in `crates/report/assets/three/`, see its SOURCE.md) is embedded as
//! `data:` modules behind an import map, the plan's poses are a JSON block, and a
//! Content-Security-Policy forbids every fetch, so a page that reached for the network would fail
//! loudly in the browser test (`crates/cli/tests/browser/`) rather than work by luck.
//!
//! All kinematics happens here, in Rust: each frame carries the world positions of every joint
//! origin and the tool poses, computed by the same forward kinematics as the plan. The page's
//! script (`assets/report/viewer.js`) only places meshes.

use std::fmt::Write as _;
use std::path::Path;

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD as BASE64;
use coop::report_data::{Series, arm_geometry, grasp_from_object, workspaces};
use coop::se3::Isometry3;
use coop::task::Task;
use serde::Serialize;

use crate::palette::{hex, palette};
use crate::{REPORT_HTML, ReportError};

const THREE_CORE: &str = include_str!("../assets/three/three.core.min.js");
const THREE_MODULE: &str = include_str!("../assets/three/three.module.min.js");
const ORBIT_CONTROLS: &str = include_str!("../assets/three/OrbitControls.js");
const VIEWER: &str = include_str!("../assets/report/viewer.js");
const STYLE: &str = include_str!("../assets/report/report.css");

/// The vendored three.js release (assets/three/SOURCE.md).
pub const THREE_VERSION: &str = "0.185.1";

/// How `three.module.min.js` imports its core, and the bare name the import map gives it (a
/// relative specifier has no base to resolve against inside a `data:` URL).
const CORE_IMPORT: &str = "\"./three.core.min.js\"";
const CORE_SPECIFIER: &str = "three/core";

#[derive(Serialize)]
struct SceneArm<'a> {
    name: &'a str,
    /// The arm's colour, as its curve's in the sigma_min figure.
    colour: String,
}

#[derive(Serialize)]
struct SceneFrame {
    t: f64,
    eps_p_mm: f64,
    eps_o_deg: f64,
    /// Per arm: x, y, z of its base, each joint origin and its tool point, flattened (m).
    points: Vec<Vec<f64>>,
    /// Per arm: the tool pose as x, y, z, qx, qy, qz, qw.
    tools: Vec<[f64; 7]>,
    /// The object box's pose (x, y, z, qx, qy, qz, qw); absent without an `[object] size`.
    #[serde(skip_serializing_if = "Option::is_none")]
    object: Option<[f64; 7]>,
    /// Reached by a degraded step (damped and slowed near a singularity); absent otherwise.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    degraded: bool,
}

#[derive(Serialize)]
struct Scene<'a> {
    task: &'a str,
    run: &'a str,
    arms: Vec<SceneArm<'a>>,
    object_size: Option<[f64; 3]>,
    frames: Vec<SceneFrame>,
}

/// Micrometres and millionths of a quaternion unit: far below what a screen shows, and it keeps
/// a 301-frame animation of three arms near 200 kB.
fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

fn pose7(pose: &Isometry3<f64>) -> [f64; 7] {
    let (p, q) = (pose.translation.vector, pose.rotation.coords);
    [p.x, p.y, p.z, q.x, q.y, q.z, q.w].map(round6)
}

/// The animation of the last run (the one the joint figures and Fig. 6 show).
fn scene<'a>(task: &'a Task, run: &'a Series) -> Result<Scene<'a>, ReportError> {
    let mut ws = workspaces(task);
    let object = grasp_from_object(task, run);
    let mut frames = Vec::with_capacity(run.frames.len());
    for f in &run.frames {
        let arms = arm_geometry(task, &mut ws, &f.q)?;
        frames.push(SceneFrame {
            t: f.t,
            // Exactly zero at t = 0: kept, the page prints it as 0.
            eps_p_mm: f.eps_p_mm,
            eps_o_deg: f.eps_o_deg,
            points: arms
                .iter()
                .map(|(points, _)| {
                    points
                        .iter()
                        .flat_map(|p| [p.x, p.y, p.z])
                        .map(round6)
                        .collect()
                })
                .collect(),
            tools: arms.iter().map(|(_, tool)| pose7(tool)).collect(),
            object: object
                .as_ref()
                .map(|(offset, _)| pose7(&(f.desired_world_from_master_grasp * offset))),
            degraded: f.degraded,
        });
    }
    Ok(Scene {
        task: &task.name,
        run: &run.label,
        arms: task
            .arms
            .iter()
            .zip(palette(task.arms.len()))
            .map(|(arm, colour)| SceneArm {
                name: &arm.name,
                colour: hex(colour),
            })
            .collect(),
        object_size: object.map(|(_, size)| size),
        frames,
    })
}

/// Text for HTML element content and attribute values.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

fn data_url(mime: &str, bytes: &[u8]) -> String {
    format!("data:{mime};base64,{}", BASE64.encode(bytes))
}

/// The import map that lets the page's module say `import ... from 'three'` with no network.
fn import_map() -> Result<String, ReportError> {
    // The one change to the vendored files (assets/three/SOURCE.md); checked so that a
    // three.js update that moves the import is caught here, not in a blank page.
    if !THREE_MODULE.contains(CORE_IMPORT) {
        return Err(ReportError::Assets(
            "the vendored three.module.min.js no longer imports its core as the import map expects",
        ));
    }
    // It imports from its core and re-exports it: both name the same file.
    let module = THREE_MODULE.replace(CORE_IMPORT, &format!("\"{CORE_SPECIFIER}\""));
    let js = |text: &str| data_url("text/javascript", text.as_bytes());
    let map = serde_json::json!({
        "imports": {
            CORE_SPECIFIER: js(THREE_CORE),
            "three": js(&module),
            "three/addons/controls/OrbitControls.js": js(ORBIT_CONTROLS),
        }
    });
    Ok(map.to_string())
}

/// JSON inside a `<script>` element: `<` escaped so no `</script>` or `<!--` can end or
/// change the element (JSON allows `\u003c` wherever `<` may stand, which is inside strings).
fn script_json<T: Serialize>(value: &T) -> Result<String, ReportError> {
    Ok(serde_json::to_string(value)?.replace('<', "\\u003c"))
}

fn format_mm(x: f64) -> String {
    if x == 0.0 {
        "0".to_owned()
    } else {
        format!("{x:.3e}")
    }
}

/// The task summary: one row per arm, then the motion and object.
fn summary_tables(task: &Task) -> String {
    let mut html = String::from(
        "<table><thead><tr><th>arm</th><th>robot</th><th>joints</th>\
         <th>base x, y, z (m)</th><th>role</th></tr></thead><tbody>",
    );
    let master = task.system.master();
    for (i, (arm, system_arm)) in task.arms.iter().zip(task.system.arms()).enumerate() {
        let b = system_arm.world_from_base.translation.vector;
        let _ = write!(
            html,
            "<tr><td>{}</td><td>{} ({})</td><td>{}</td><td>{:.3}, {:.3}, {:.3}</td><td>{}</td></tr>",
            escape(&arm.name),
            escape(system_arm.model.name()),
            escape(&arm.robot_file.display().to_string()),
            system_arm.model.dof(),
            b.x,
            b.y,
            b.z,
            if i == master { "master" } else { "slave" }
        );
    }
    html += "</tbody></table>";
    let object = match task.object.as_ref().and_then(|o| o.size) {
        Some([a, b, c]) => format!("a box of {a} x {b} x {c} m"),
        None => "no [object] size: drawn as the polygon of the tool points".to_owned(),
    };
    let _ = write!(
        html,
        "<p>t_f = {} s, {} time profile; object: {}.</p>",
        task.config.duration,
        task.config.time_scaling,
        escape(&object)
    );
    html
}

/// One row per run: errors, conditioning and the joint-limit check.
fn results_table(task: &Task, runs: &[Series]) -> String {
    let mut html = String::from(
        "<table><thead><tr><th>mode</th><th>N</th><th>max eps_p (mm)</th>\
         <th>final eps_p (mm)</th><th>max eps_o (deg)</th><th>smallest sigma_min (m)</th>\
         <th>joint limits</th></tr></thead><tbody>",
    );
    for run in runs {
        let Some(summary) = &run.summary else {
            continue;
        };
        let metrics = &summary.metrics;
        let sigma: Vec<String> = task
            .arms
            .iter()
            .zip(&summary.sigma_min)
            .map(|(arm, s)| format!("{} {s:.4}", escape(&arm.name)))
            .collect();
        let limits = match &run.violation {
            Some(v) => format!("<span class=\"bad\">crossed: {}</span>", escape(v)),
            None => "within".to_owned(),
        };
        let _ = write!(
            html,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            run.mode,
            run.n,
            format_mm(metrics.eps_p.max * 1e3),
            format_mm(metrics.eps_p.last * 1e3),
            format_mm(metrics.eps_o.max.to_degrees()),
            sigma.join(", "),
            limits
        );
    }
    html += "</tbody></table>";
    html
}

/// Writes [`REPORT_HTML`] into `dir` from the runs and the SVG figures `svgs` already in `dir`.
pub fn write(
    task: &Task,
    runs: &[Series],
    dir: &Path,
    svgs: &[&String],
) -> Result<(), ReportError> {
    let Some(last) = runs.last() else {
        return Err(ReportError::NoRuns);
    };
    let scene = scene(task, last)?;
    let mut figures = String::new();
    for name in svgs {
        let file = dir.join(name);
        let bytes = std::fs::read(&file).map_err(|source| ReportError::Read {
            path: file.clone(),
            source,
        })?;
        let _ = write!(
            figures,
            "<figure><img alt=\"{0}\" src=\"{1}\"><figcaption>{0}</figcaption></figure>",
            escape(name),
            data_url("image/svg+xml", &bytes)
        );
    }
    if VIEWER.contains("</script") {
        return Err(ReportError::Assets(
            "viewer.js must not contain a closing script tag",
        ));
    }
    let title = escape(&task.name);
    let description = if task.description.is_empty() {
        String::new()
    } else {
        format!("<p>{}</p>", escape(&task.description))
    };
    let html = format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="default-src 'none'; script-src 'unsafe-inline' data:; style-src 'unsafe-inline'; img-src data:">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>coop report: {title}</title>
<style>{STYLE}</style>
<script type="importmap">{import_map}</script>
</head>
<body>
<h1>coop report: {title}</h1>
{description}
<p class="source">Task file {source}; written by coop {version}.</p>
<h2>Arms and motion</h2>
{summary}
<h2>Results</h2>
{results}
<h2>The plan in 3D ({run})</h2>
<div id="viewer"><p id="viewer-status">Loading the 3D view...</p></div>
<div id="controls">
<button id="play" type="button">Play</button>
<input id="time" type="range" min="0" max="0" step="1" value="0" aria-label="instant">
<span id="readout"></span>
</div>
<p class="hint">Drag to orbit, wheel to zoom, right-drag to pan. Poses are the plan's own
(forward kinematics of the planned joints at {frames} instants); the box rides on the desired
master grasp.</p>
<h2>Figures</h2>
<div id="figures">{figures}</div>
<p class="source">3D view: three.js {three} (MIT licence), embedded.</p>
<script type="application/json" id="coop-data">{data}</script>
<script type="module">{VIEWER}</script>
</body>
</html>
"#,
        import_map = import_map()?,
        source = escape(&task.source.display().to_string()),
        version = env!("CARGO_PKG_VERSION"),
        summary = summary_tables(task),
        results = results_table(task, runs),
        run = escape(&last.label),
        frames = scene.frames.len(),
        three = THREE_VERSION,
        data = script_json(&scene)?,
    );
    Ok(coop::files::write_atomically(
        dir,
        REPORT_HTML,
        html.as_bytes(),
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escape_covers_the_html_specials() {
        assert_eq!(
            escape(r#"<a href="x">'&'</a>"#),
            "&lt;a href=&quot;x&quot;&gt;&#39;&amp;&#39;&lt;/a&gt;"
        );
    }

    #[test]
    fn script_json_cannot_close_its_element() {
        let text = script_json(&"</script><!--").unwrap();
        assert!(!text.contains('<'));
        assert_eq!(
            serde_json::from_str::<String>(&text).unwrap(),
            "</script><!--"
        );
    }

    #[test]
    fn the_import_map_leaves_no_relative_import() {
        let map: serde_json::Value = serde_json::from_str(&import_map().unwrap()).unwrap();
        let three = map["imports"]["three"].as_str().unwrap();
        let encoded = three.strip_prefix("data:text/javascript;base64,").unwrap();
        let module = String::from_utf8(BASE64.decode(encoded).unwrap()).unwrap();
        assert!(!module.contains("from\"./"));
        assert_eq!(
            module.matches("\"three/core\"").count(),
            THREE_MODULE.matches(CORE_IMPORT).count()
        );
        assert!(map["imports"][CORE_SPECIFIER].is_string());
    }
}

//! The collision check in `report.html`'s text: each run's smallest clearance in the results
//! table, and under the 3D view the pairs that collided in the run it shows, with their
//! intervals and the frames at which they are drawn red.

use std::fmt::Write as _;

use coop::report_data::Series;

use crate::bodies::{SceneBody, SceneContact};
use crate::html::escape;

/// The results table's cell for a run's check: the smallest clearance (mm; negative: the
/// deepest penetration) and how many pairs collided; `None` for a task without a check.
pub(crate) fn clearance_cell(run: &Series) -> Option<String> {
    let report = run.collisions.as_ref()?;
    if !report.min_clearance.is_finite() {
        return Some("no pair checked".to_owned());
    }
    let mm = format!("{:.1}", report.min_clearance * 1e3);
    Some(match report.collisions.len() {
        0 => mm,
        n => format!(
            "<span class=\"bad\">{mm}, {n} pair{} colliding</span>",
            if n == 1 { "" } else { "s" }
        ),
    })
}

/// The paragraph under the 3D view: what is drawn of the check and the shown run's contacts.
pub(crate) fn contact_list(
    run: &Series,
    bodies: &[SceneBody],
    contacts: &[SceneContact],
    times: &[f64],
) -> String {
    if run.collisions.is_none() {
        return String::new();
    }
    let mut html = String::from(
        "<p class=\"hint\">The collision check's bodies are drawn as it measures them (links, \
         tools, the object, obstacles, the floor); a body is red at the frames where it is \
         closer than the margin to a body it may not touch, measured exactly at that frame's \
         instant.</p>",
    );
    if contacts.is_empty() {
        html += "<p>No collision in this run.</p>";
        return html;
    }
    html += "<p>Collisions in this run:</p><ul class=\"contacts\">";
    for c in contacts {
        let name = |k: usize| escape(&bodies[k].name);
        let _ = write!(html, "<li>{} / {}: ", name(c.a), name(c.b));
        if let (Some(t0), Some(t1), Some(depth)) = (c.t_first, c.t_last, c.depth_max_m) {
            let _ = write!(
                html,
                "t = {t0:.3} to {t1:.3} s, up to {:.1} mm deep; ",
                depth * 1e3
            );
        }
        if c.frames.is_empty() {
            html += "between the instants shown, so drawn at none of them</li>";
            continue;
        }
        let ranges: Vec<String> = c
            .frames
            .iter()
            .map(|&[a, b]| {
                if a == b {
                    format!("{:.3}", times[a])
                } else {
                    format!("{:.3} to {:.3}", times[a], times[b])
                }
            })
            .collect();
        let _ = write!(html, "red at t = {} s</li>", ranges.join(", "));
    }
    html += "</ul>";
    html
}

//! The 3D view's data in `report.html`: one JSON block whose arrays of numbers are packed, each
//! a base64 string of little-endian binary numbers that the page's script (`assets/report/
//! viewer.js`) reads back with a `DataView`:
//!
//! - `t`, `eps_p_mm`, `eps_o_deg`: one `f64` per frame (s, mm, deg), exact;
//! - `points`: per frame, per arm, x, y, z of its base, each joint origin and its tool point
//!   (`arms[i].points` of them), `f32` (m);
//! - `tools`: per frame, per arm, the tool pose as x, y, z, qx, qy, qz, qw, `f32`;
//! - `object` (absent without an `[object] size`): per frame, the box's pose, the same 7 `f32`;
//! - `bodies`, `links`, `contacts`: the collision check's bodies with their shapes, the link
//!   frames' rotations per frame (quaternions as `i16`, 3e-5 per component: under 0.1 mm at
//!   1 m from the joint, a tenth of a pixel at most, for drawing only), and the pairs in contact
//!   with the frames they are in contact at ([`crate::bodies`]); empty for a task without a
//!   check.
//!
//! `f32` keeps 24 bits: a position within 4 m of the world origin to 0.25 um, a quaternion
//! component to 6e-8, far below what a screen shows, at a quarter of JSON's bytes. `degraded`
//! lists the frames reached by a degraded step (damped and slowed near a singularity).
//!
//! All kinematics happens here, in Rust: the world positions of every joint origin and the tool
//! poses come from the same forward kinematics as the plan; the page only places meshes.

use std::io;

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD as BASE64;
use coop::report_data::{Series, arm_geometry, grasp_from_object, workspaces};
use coop::se3::Isometry3;
use coop::task::Task;
use serde::Serialize;

use crate::ReportError;
use crate::bodies::{SceneBody, SceneContact, bodies, pack_links};
use crate::palette::{hex, palette};

#[derive(Serialize)]
struct SceneArm<'a> {
    name: &'a str,
    /// The arm's colour, as its curve's in the sigma_min figure.
    colour: String,
    /// Points per frame: its base, each joint origin, its tool point.
    points: usize,
}

/// What the page animates (the module doc gives the packed fields).
#[derive(Serialize)]
pub(crate) struct Scene<'a> {
    task: &'a str,
    run: &'a str,
    arms: Vec<SceneArm<'a>>,
    object_size: Option<[f64; 3]>,
    /// The number of frames.
    pub frames: usize,
    t: String,
    eps_p_mm: String,
    eps_o_deg: String,
    points: String,
    tools: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    object: Option<String>,
    degraded: Vec<usize>,
    /// The collision check's bodies (none without a check).
    pub(crate) bodies: Vec<SceneBody>,
    #[serde(skip_serializing_if = "String::is_empty")]
    links: String,
    /// The pairs that collided in this run, with the frames they are in contact at.
    pub(crate) contacts: Vec<SceneContact>,
}

/// Numbers as little-endian bytes, `f64`, `f32` or `u32`.
#[derive(Default)]
pub(crate) struct Packed(Vec<u8>);

impl Packed {
    pub(crate) fn f64(&mut self, x: f64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }

    pub(crate) fn f32s(&mut self, xs: impl IntoIterator<Item = f64>) {
        for x in xs {
            // Rounding to the nearest f32 is the point (module doc).
            self.0.extend_from_slice(&(x as f32).to_le_bytes());
        }
    }

    /// Numbers in [-1, 1] as `i16` of `round(32767 x)`: 3e-5 per number, for what only needs
    /// to look right (a rotation drawn, not measured).
    pub(crate) fn snorm16s(&mut self, xs: impl IntoIterator<Item = f64>) {
        for x in xs {
            // In range after the clamp, so the cast neither wraps nor saturates.
            let v = (x.clamp(-1.0, 1.0) * 32767.0).round() as i16;
            self.0.extend_from_slice(&v.to_le_bytes());
        }
    }

    pub(crate) fn u32s(&mut self, xs: impl IntoIterator<Item = u32>) {
        for x in xs {
            self.0.extend_from_slice(&x.to_le_bytes());
        }
    }

    pub(crate) fn base64(&self) -> String {
        BASE64.encode(&self.0)
    }
}

/// x, y, z, qx, qy, qz, qw of a pose.
pub(crate) fn pose7(pose: &Isometry3<f64>) -> [f64; 7] {
    let (p, q) = (pose.translation.vector, pose.rotation.coords);
    [p.x, p.y, p.z, q.x, q.y, q.z, q.w]
}

/// The animation of the last run (the one the joint figures and Fig. 6 show).
pub(crate) fn scene<'a>(task: &'a Task, run: &'a Series) -> Result<Scene<'a>, ReportError> {
    let mut ws = workspaces(task);
    let object = grasp_from_object(task, run);
    let [
        mut t,
        mut eps_p,
        mut eps_o,
        mut points,
        mut tools,
        mut poses,
        mut links,
    ] = std::array::from_fn(|_| Packed::default());
    let drawn = bodies(task, &run.frames, run.collisions.as_ref());
    let mut counts = vec![0; task.arms.len()];
    let mut degraded = Vec::new();
    for (k, f) in run.frames.iter().enumerate() {
        for (i, (joints, tool)) in arm_geometry(task, &mut ws, &f.q)?.iter().enumerate() {
            counts[i] = joints.len();
            points.f32s(joints.iter().flat_map(|p| [p.x, p.y, p.z]));
            tools.f32s(pose7(tool));
        }
        pack_links(task, &ws, &drawn.slots, &mut links);
        if let Some((offset, _)) = &object {
            poses.f32s(pose7(&(f.desired_world_from_master_grasp * offset)));
        }
        t.f64(f.t);
        // Exactly zero at t = 0: kept, the page prints it as 0.
        eps_p.f64(f.eps_p_mm);
        eps_o.f64(f.eps_o_deg);
        if f.degraded {
            degraded.push(k);
        }
    }
    Ok(Scene {
        task: &task.name,
        run: &run.label,
        arms: task
            .arms
            .iter()
            .zip(palette(task.arms.len()))
            .zip(counts)
            .map(|((arm, colour), points)| SceneArm {
                name: &arm.name,
                colour: hex(colour),
                points,
            })
            .collect(),
        object_size: object.as_ref().map(|(_, size)| *size),
        frames: run.frames.len(),
        t: t.base64(),
        eps_p_mm: eps_p.base64(),
        eps_o_deg: eps_o.base64(),
        points: points.base64(),
        tools: tools.base64(),
        object: object.map(|_| poses.base64()),
        degraded,
        bodies: drawn.bodies,
        links: links.base64(),
        contacts: drawn.contacts,
    })
}

/// JSON for the inside of a `<script>` element: `<` written as `\u003c`, so that no
/// `</script>` or `<!--` can end or change the element (in JSON `<` can only stand inside
/// strings, where `\u003c` means the same).
struct ScriptSafe;

impl serde_json::ser::Formatter for ScriptSafe {
    fn write_string_fragment<W: ?Sized + io::Write>(
        &mut self,
        writer: &mut W,
        fragment: &str,
    ) -> io::Result<()> {
        let mut parts = fragment.split('<');
        if let Some(first) = parts.next() {
            writer.write_all(first.as_bytes())?;
        }
        for part in parts {
            writer.write_all(b"\\u003c")?;
            writer.write_all(part.as_bytes())?;
        }
        Ok(())
    }
}

/// Writes `value` as JSON for a `<script>` element ([`ScriptSafe`]).
pub(crate) fn write_script_json<W: io::Write, T: Serialize>(
    writer: W,
    value: &T,
) -> serde_json::Result<()> {
    value.serialize(&mut serde_json::Serializer::with_formatter(
        writer, ScriptSafe,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn script_json_cannot_close_its_element() {
        let mut text = Vec::new();
        write_script_json(&mut text, &serde_json::json!({"a<b": "</script><!--"})).unwrap();
        let text = String::from_utf8(text).unwrap();
        assert!(!text.contains('<'), "{text}");
        let back: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(back["a<b"], "</script><!--");
    }

    #[test]
    fn packed_numbers_read_back_little_endian() {
        let mut packed = Packed::default();
        packed.f64(0.1);
        packed.f32s([1.5, -2.0]);
        let bytes = BASE64.decode(packed.base64()).unwrap();
        assert_eq!(bytes.len(), 8 + 4 + 4);
        assert_eq!(f64::from_le_bytes(bytes[..8].try_into().unwrap()), 0.1);
        assert_eq!(f32::from_le_bytes(bytes[8..12].try_into().unwrap()), 1.5);
        assert_eq!(f32::from_le_bytes(bytes[12..].try_into().unwrap()), -2.0);
    }
}

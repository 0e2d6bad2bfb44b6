//! The collision check's bodies in the 3D view: every body of [`Task::collision_bodies`] (the
//! arms' links and tools, the object, the obstacles, the floor) with its shapes, so that what
//! is checked is what is seen, and the pairs in contact at each frame, so that the page can
//! draw a colliding body red at exactly the instants it collides.
//!
//! A body's shapes are JSON (a handful of numbers each; a convex hull's vertices as packed
//! `f32` and its triangles as packed little-endian `u32`, base64 as the scene's other arrays).
//! Bodies that move are placed per frame from the scene's packed poses: a link's joint frame at
//! its joint origin (`points`) turned by its rotation in `links` (per frame, per link frame,
//! x, y, z, w as `i16` of 32767 times each: drawn, never measured), a tool's (and the object's) at the arm's `tools` pose; a base's and
//! an obstacle's pose is fixed.

use coop::collision::{Attachment, Body, CollisionReport, Role, Shape};
use coop::kinematics::ArmWorkspace;
use coop::report_data::Frame;
use coop::se3::Isometry3;
use coop::task::Task;
use serde::Serialize;

use crate::scene::{Packed, pose7};

/// What a body moves with, as the page reads it.
#[derive(Serialize, Debug, PartialEq)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub(crate) enum Attach {
    /// Fixed: at `pose` (world_from_frame: x, y, z, qx, qy, qz, qw).
    Fixed { pose: [f64; 7] },
    /// Joint `joint` of arm `arm`: its origin is the arm's point `1 + joint`, its rotation the
    /// frame's `slot`-th quaternion of `links`.
    Link {
        arm: usize,
        joint: usize,
        slot: usize,
    },
    /// Arm `arm`'s tool frame (its `tools` pose).
    Tool { arm: usize },
}

/// One shape of a body, in its frame.
#[derive(Serialize, Debug, PartialEq)]
#[serde(tag = "shape", rename_all = "lowercase")]
pub(crate) enum PartShape {
    /// Full extents.
    Box { size: [f64; 3] },
    /// Centred.
    Sphere { radius: f64 },
    /// Along z, centred.
    Cylinder { radius: f64, length: f64 },
    /// Around the segment from `a` to `b`.
    Capsule {
        a: [f64; 3],
        b: [f64; 3],
        radius: f64,
    },
    /// Parry's convex hull, as the check measures it: `vertices` packed `f32` x, y, z,
    /// `triangles` packed `u32` indices, three per face.
    Hull { vertices: String, triangles: String },
    /// The floor: the plane z = 0 of its frame (the page sizes it to the scene).
    Floor,
}

/// A shape at its pose in the body's frame.
#[derive(Serialize, Debug, PartialEq)]
pub(crate) struct Part {
    pose: [f64; 7],
    #[serde(flatten)]
    pub(crate) shape: PartShape,
}

/// A body as the page draws it.
#[derive(Serialize, Debug, PartialEq)]
pub(crate) struct SceneBody {
    /// Its name in the check: `ARM/LINK`, `ARM/tool`, `object`, `obstacle:NAME`, `floor`.
    pub(crate) name: String,
    /// `link`, `tool`, `object`, `obstacle` or `floor` (its colour).
    pub(crate) role: &'static str,
    pub(crate) attach: Attach,
    pub(crate) parts: Vec<Part>,
}

/// A pair of bodies that collided in the run shown.
#[derive(Serialize, Debug, PartialEq)]
pub(crate) struct SceneContact {
    /// The two bodies (positions in `bodies`).
    pub(crate) a: usize,
    pub(crate) b: usize,
    /// The check's interval and depth ([`CollisionReport::collisions`]): the first instant
    /// closer than the margin (located by bisection within its segment) and the last (s),
    /// the deepest (m); absent for a pair found at a frame only (which the check also finds).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) t_first: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) t_last: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) depth_max_m: Option<f64>,
    /// The frames at which the pair is in contact, measured exactly at each frame's instant:
    /// inclusive ranges `[first, last]` of frame numbers (none: the contact falls between the
    /// instants shown).
    pub(crate) frames: Vec<[usize; 2]>,
}

/// The bodies, link frames and contacts of a run's scene.
pub(crate) struct Bodies {
    pub(crate) bodies: Vec<SceneBody>,
    /// The link frames placed per frame: (arm, joint), in slot order.
    pub(crate) slots: Vec<(usize, usize)>,
    pub(crate) contacts: Vec<SceneContact>,
}

fn role(role: Role) -> &'static str {
    match role {
        Role::Link => "link",
        Role::Tool => "tool",
        Role::Object => "object",
        Role::Obstacle => "obstacle",
        Role::Floor => "floor",
    }
}

fn part_shape(shape: &Shape) -> PartShape {
    match shape {
        Shape::Box { size } => PartShape::Box { size: *size },
        Shape::Sphere { radius } => PartShape::Sphere { radius: *radius },
        Shape::Cylinder { radius, length } => PartShape::Cylinder {
            radius: *radius,
            length: *length,
        },
        Shape::Capsule { a, b, radius } => PartShape::Capsule {
            a: [a.x, a.y, a.z],
            b: [b.x, b.y, b.z],
            radius: *radius,
        },
        Shape::ConvexHull { .. } => {
            // The task loaded, so its hulls are not degenerate (Shape::parry checked them).
            let (vertices, triangles) = shape.hull_triangles().unwrap_or_default();
            let mut v = Packed::default();
            v.f32s(vertices.iter().flat_map(|p| [p.x, p.y, p.z]));
            let mut t = Packed::default();
            t.u32s(triangles.iter().flatten().copied());
            PartShape::Hull {
                vertices: v.base64(),
                triangles: t.base64(),
            }
        }
        Shape::HalfSpace => PartShape::Floor,
    }
}

/// The task's collision bodies for the page, and the contacts of the run: `frames` as the run
/// recorded them (each with its pairs in contact), `report` the check's findings.
pub(crate) fn bodies(task: &Task, frames: &[Frame], report: Option<&CollisionReport>) -> Bodies {
    let list = task.collision_bodies().unwrap_or_default();
    let mut slots = Vec::new();
    let bodies = list
        .iter()
        .map(|body| scene_body(task, body, &mut slots))
        .collect();
    Bodies {
        bodies,
        slots,
        contacts: contacts(&list, frames, report),
    }
}

fn scene_body(task: &Task, body: &Body, slots: &mut Vec<(usize, usize)>) -> SceneBody {
    let attach = match body.attachment {
        Attachment::World => Attach::Fixed {
            pose: pose7(&Isometry3::identity()),
        },
        Attachment::Base { arm } => Attach::Fixed {
            pose: pose7(&task.system.arms()[arm].world_from_base),
        },
        Attachment::Link { arm, joint } => {
            let slot = slots
                .iter()
                .position(|&s| s == (arm, joint))
                .unwrap_or_else(|| {
                    slots.push((arm, joint));
                    slots.len() - 1
                });
            Attach::Link { arm, joint, slot }
        }
        Attachment::Tool { arm } => Attach::Tool { arm },
    };
    SceneBody {
        name: body.name.clone(),
        role: role(body.role),
        attach,
        parts: body
            .parts
            .iter()
            .map(|(pose, shape)| Part {
                pose: pose7(pose),
                shape: part_shape(shape),
            })
            .collect(),
    }
}

/// Every pair in contact at a frame or in the check's report, with the report's interval and
/// the frames' ranges, by first contact.
fn contacts(
    list: &[Body],
    frames: &[Frame],
    report: Option<&CollisionReport>,
) -> Vec<SceneContact> {
    let index = |name: &str| list.iter().position(|b| b.name == name);
    let mut out: Vec<SceneContact> = Vec::new();
    let entry = |out: &mut Vec<SceneContact>, a: usize, b: usize| {
        let (a, b) = (a.min(b), a.max(b));
        if let Some(k) = out.iter().position(|c| (c.a, c.b) == (a, b)) {
            return k;
        }
        out.push(SceneContact {
            a,
            b,
            t_first: None,
            t_last: None,
            depth_max_m: None,
            frames: Vec::new(),
        });
        out.len() - 1
    };
    for contact in report.map(|r| r.collisions.as_slice()).unwrap_or_default() {
        if let (Some(a), Some(b)) = (index(&contact.a), index(&contact.b)) {
            let k = entry(&mut out, a, b);
            out[k].t_first = Some(contact.t_first);
            out[k].t_last = Some(contact.t_last);
            out[k].depth_max_m = Some(contact.depth_max);
        }
    }
    for (f, frame) in frames.iter().enumerate() {
        for &(a, b) in &frame.contacts {
            let k = entry(&mut out, a, b);
            let ranges = &mut out[k].frames;
            match ranges.last_mut() {
                Some(last) if last[1] + 1 == f => last[1] = f,
                _ => ranges.push([f, f]),
            }
        }
    }
    out
}

/// The rotation of every link frame of `slots` in the world, x, y, z, w (`i16`), appended to
/// `links`:
/// to call right after [`coop::report_data::arm_geometry`] evaluated `workspaces` at the frame.
pub(crate) fn pack_links(
    task: &Task,
    workspaces: &[ArmWorkspace],
    slots: &[(usize, usize)],
    links: &mut Packed,
) {
    for &(arm, joint) in slots {
        let world_from_joint =
            task.system.arms()[arm].world_from_base * workspaces[arm].base_from_joint(joint);
        let q = world_from_joint.rotation.coords;
        links.snorm16s([q.x, q.y, q.z, q.w]);
    }
}

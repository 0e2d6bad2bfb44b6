//! Bodies: named rigid parts attached to the world, to an arm's base, to one of its joints or to
//! its tool; an arm's bodies from its robot file's collision geometry.

use coop_kinematics::{ArmModel, GeometryShape};
use coop_se3::Isometry3;

use crate::error::CollisionError;
use crate::mesh::{MeshPaths, mesh_vertices};
use crate::shape::Shape;

/// What a body moves with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Attachment {
    /// Fixed in the world (obstacles, the floor).
    World,
    /// Fixed to arm `arm`'s base.
    Base {
        /// The arm (position in the scene's arm list).
        arm: usize,
    },
    /// Moving with joint `joint` (from 0) of arm `arm`: placed in that joint's frame
    /// (`ArmWorkspace::base_from_joint`).
    Link {
        /// The arm.
        arm: usize,
        /// The joint, from 0.
        joint: usize,
    },
    /// Fixed to arm `arm`'s tool frame (a gripper; the object, held by the master).
    Tool {
        /// The arm.
        arm: usize,
    },
}

impl Attachment {
    /// The arm it moves with, if any.
    pub fn arm(self) -> Option<usize> {
        match self {
            Attachment::World => None,
            Attachment::Base { arm } | Attachment::Link { arm, .. } | Attachment::Tool { arm } => {
                Some(arm)
            }
        }
    }
}

/// What kind of thing a body is, for the rules of what may touch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// A link or the base of an arm.
    Link,
    /// An arm's tool (gripper).
    Tool,
    /// The object the arms carry.
    Object,
    /// An obstacle of the task.
    Obstacle,
    /// The floor plane.
    Floor,
}

/// A named rigid body made of one or more shapes.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// `ARM/LINK`, `ARM/tool`, `object`, `obstacle:NAME` or `floor`.
    pub name: String,
    /// What it moves with.
    pub attachment: Attachment,
    /// Its kind.
    pub role: Role,
    /// Its shapes, each with its pose in the attachment's frame.
    pub parts: Vec<(Isometry3<f64>, Shape)>,
}

/// The bodies of arm `arm` (named `ARM/LINK`) from its model's collision geometry (a DH table's
/// link capsules, a URDF's `<collision>` elements), meshes found through `meshes` and read as
/// their convex hulls.
pub fn arm_bodies(
    model: &ArmModel,
    arm: usize,
    arm_name: &str,
    meshes: &MeshPaths,
) -> Result<Vec<Body>, CollisionError> {
    let geometry = model
        .collision_geometry()
        .map_err(|e| CollisionError::Geometry {
            arm: arm_name.to_owned(),
            source: e.clone(),
        })?;
    let mut bodies = Vec::with_capacity(geometry.len());
    for link in geometry {
        let mut parts = Vec::with_capacity(link.parts.len());
        for (pose, shape) in &link.parts {
            parts.push((*pose, shape_of(shape, meshes)?));
        }
        bodies.push(Body {
            name: format!("{arm_name}/{}", link.link),
            attachment: match link.joint {
                Some(joint) => Attachment::Link { arm, joint },
                None => Attachment::Base { arm },
            },
            role: Role::Link,
            parts,
        });
    }
    Ok(bodies)
}

fn shape_of(shape: &GeometryShape, meshes: &MeshPaths) -> Result<Shape, CollisionError> {
    Ok(match shape {
        GeometryShape::Box { size } => Shape::Box { size: *size },
        GeometryShape::Cylinder { radius, length } => Shape::Cylinder {
            radius: *radius,
            length: *length,
        },
        GeometryShape::Sphere { radius } => Shape::Sphere { radius: *radius },
        GeometryShape::Capsule { a, b, radius } => Shape::Capsule {
            a: *a,
            b: *b,
            radius: *radius,
        },
        GeometryShape::Mesh { filename, scale } => Shape::ConvexHull {
            points: mesh_vertices(&meshes.resolve(filename)?, *scale)?,
        },
    })
}

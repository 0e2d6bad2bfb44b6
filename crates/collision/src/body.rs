//! Bodies: named rigid parts attached to the world, to an arm's base, to one of its joints or to
//! its tool; and the capsules a DH table's links get.

use coop_kinematics::ArmModel;
use coop_se3::{Isometry3, Vector3};

use crate::error::CollisionError;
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

/// Below this length (m) a DH link segment has no capsule (the joint frames coincide there).
const MIN_SEGMENT: f64 = 1e-9;

/// The capsules of an arm's links from its joint frames: link k (`ARM/link_{k+1}`) moves with
/// joint k and runs from joint k's origin to the next joint's (the flange after the last), first
/// along joint k's axis, then across: for a DH row, the `d` then the `a` of the table, so an
/// L-shaped link is two capsules. `radii[k]` is link k's radius; a radius of 0 (or a link of no
/// length) gives no body.
pub fn link_capsules(
    model: &ArmModel,
    arm: usize,
    arm_name: &str,
    radii: &[f64],
) -> Result<Vec<Body>, CollisionError> {
    let joints = model.joints();
    if radii.len() != joints.len() {
        return Err(CollisionError::RadiusCount {
            arm: arm_name.to_owned(),
            given: radii.len(),
            joints: joints.len(),
        });
    }
    let mut bodies = Vec::new();
    for (k, &radius) in radii.iter().enumerate() {
        let name = format!("{arm_name}/link_{}", k + 1);
        if radius == 0.0 {
            continue;
        }
        if !(radius.is_finite() && radius > 0.0) {
            return Err(CollisionError::BadSize {
                body: name,
                what: "link radius",
                value: radius,
            });
        }
        let next = match joints.get(k + 1) {
            Some(joint) => joint.previous_from_joint.translation.vector,
            None => model.last_from_flange().translation.vector,
        };
        let corner = Vector3::new(0.0, 0.0, next.z);
        let parts: Vec<_> = [(Vector3::zeros(), corner), (corner, next)]
            .into_iter()
            .filter(|(a, b)| (b - a).norm() > MIN_SEGMENT)
            .map(|(a, b)| (Isometry3::identity(), Shape::Capsule { a, b, radius }))
            .collect();
        if !parts.is_empty() {
            bodies.push(Body {
                name,
                attachment: Attachment::Link { arm, joint: k },
                role: Role::Link,
                parts,
            });
        }
    }
    Ok(bodies)
}

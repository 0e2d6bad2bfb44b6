//! Collision geometry as a robot file gives it: shapes placed on the arm's links, as data
//! (`coop-collision` turns them into the shapes it measures). A DH table gives a capsule radius
//! per link; a URDF its links' `<collision>` elements.

use coop_se3::{Isometry3, Vector3};

use crate::model::ArmModel;

/// One collision shape, in its own frame (metres), as URDF defines them.
#[derive(Clone, Debug, PartialEq)]
pub enum GeometryShape {
    /// A box of full extents `size`, centred.
    Box {
        /// Full extents along x, y, z.
        size: [f64; 3],
    },
    /// A cylinder along z, centred.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Full length.
        length: f64,
    },
    /// A sphere, centred.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// The points within `radius` of the segment from `a` to `b` (URDF's capsule along z of
    /// `length`: `a = (0, 0, -length/2)`, `b = (0, 0, length/2)`).
    Capsule {
        /// One end.
        a: Vector3<f64>,
        /// The other end.
        b: Vector3<f64>,
        /// Radius.
        radius: f64,
    },
    /// A mesh file (`filename` as written: a path or `package://NAME/...`), scaled.
    Mesh {
        /// The file as the robot file names it.
        filename: String,
        /// Scale along x, y, z.
        scale: [f64; 3],
    },
}

/// The collision geometry of one link of the chain.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkGeometry {
    /// The link's name: the URDF link, or `link_1` ... `link_n` for a DH table's links.
    pub link: String,
    /// The moving joint it moves with (from 0), or `None` for links fixed to the base.
    pub joint: Option<usize>,
    /// Its shapes, each with its pose in that joint's frame (the base frame for `None`).
    pub parts: Vec<(Isometry3<f64>, GeometryShape)>,
}

/// Collision geometry the robot file gives but coop cannot read (the link and what is wrong).
/// The model still loads: the geometry is needed only by a collision check.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("link `{link}`: {message}")]
pub struct GeometryError {
    /// The link.
    pub link: String,
    /// What is wrong (the element and field).
    pub message: String,
}

/// Below this length (m) a DH link segment has no capsule (the joint frames coincide there).
const MIN_SEGMENT: f64 = 1e-9;

/// The capsules of a DH table's links: link k (`link_{k+1}`, radius `radii[k]`) moves with
/// joint k and runs from joint k's origin to the next joint's (the flange after the last),
/// first along joint k's axis, then across: for a DH row, the `d` then the `a` of the table, so
/// an L-shaped link is two capsules. A radius of `None` or a link of no length gives no
/// geometry. (After a prismatic joint, the part of `d` its variable adds is not covered.)
pub(crate) fn dh_capsules(model: &ArmModel, radii: &[Option<f64>]) -> Vec<LinkGeometry> {
    let joints = model.joints();
    let mut links = Vec::new();
    for (k, radius) in radii.iter().enumerate() {
        let Some(radius) = *radius else {
            continue;
        };
        let next = match joints.get(k + 1) {
            Some(joint) => joint.previous_from_joint.translation.vector,
            None => model.last_from_flange().translation.vector,
        };
        let corner = Vector3::new(0.0, 0.0, next.z);
        let parts: Vec<_> = [(Vector3::zeros(), corner), (corner, next)]
            .into_iter()
            .filter(|(a, b)| (b - a).norm() > MIN_SEGMENT)
            .map(|(a, b)| {
                (
                    Isometry3::identity(),
                    GeometryShape::Capsule { a, b, radius },
                )
            })
            .collect();
        if !parts.is_empty() {
            links.push(LinkGeometry {
                link: format!("link_{}", k + 1),
                joint: Some(k),
                parts,
            });
        }
    }
    links
}

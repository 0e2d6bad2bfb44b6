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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // tests fail loudly on purpose

    use super::*;
    use crate::robot_file::arm_from_dh_toml_str;
    use crate::workspace::ArmWorkspace;

    const PUMA_LIKE: &str = r#"
        [robot]
        name = "two links"
        convention = "standard"
        [[joints]]
        type = "revolute"
        a = 0.0
        alpha_deg = -90.0
        d = 0.6
        radius = 0.1
        [[joints]]
        type = "revolute"
        a = 0.43
        alpha = 0.0
        d = 0.15
        radius = 0.05
    "#;

    #[test]
    fn dh_capsules_run_from_joint_to_joint_along_d_then_a() {
        let model = arm_from_dh_toml_str(PUMA_LIKE).unwrap();
        let geometry = model.collision_geometry().unwrap();
        assert_eq!(geometry.len(), 2);
        // Link 1 is d only; link 2 is d then a: two capsules.
        assert_eq!(geometry[0].parts.len(), 1);
        assert_eq!(geometry[1].parts.len(), 2);
        let q = [0.4, -1.1];
        let mut ws = ArmWorkspace::new(&model);
        let flange = model.forward_kinematics(&mut ws, &q).unwrap();
        let ends = |k: usize| -> Vec<nalgebra::Point3<f64>> {
            geometry[k]
                .parts
                .iter()
                .flat_map(|(pose, shape)| match shape {
                    GeometryShape::Capsule { a, b, .. } => {
                        [a, b].map(|p| ws.base_from_joint(k) * pose * nalgebra::Point3::from(*p))
                    }
                    other => panic!("{other:?}"),
                })
                .collect()
        };
        // Each link starts at its joint's origin and ends at the next joint's (the flange).
        let origins: Vec<_> = ws.joint_origins().collect();
        let link1 = ends(0);
        assert!((link1[0].coords - origins[0]).norm() < 1e-12);
        assert!((link1[1].coords - origins[1]).norm() < 1e-12);
        let link2 = ends(1);
        assert!((link2[0].coords - origins[1]).norm() < 1e-12);
        assert!(
            (link2[1] - link2[2]).norm() < 1e-12,
            "the two capsules meet at the corner"
        );
        assert!((link2[3].coords - flange.translation.vector).norm() < 1e-12);
    }

    #[test]
    fn a_radius_must_be_a_positive_length() {
        let text = PUMA_LIKE.replace("radius = 0.05", "radius = -0.05");
        let error = arm_from_dh_toml_str(&text).unwrap_err();
        assert!(error.to_string().contains("joints[1].radius"), "{error}");
    }
}

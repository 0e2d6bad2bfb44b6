//! The sample robots' collision geometry: each DH file's link capsules (`radius` per joint) and
//! its URDF twin's `<collision>` elements (a cylinder and two end spheres per capsule, whose
//! union is that capsule) are the same volumes at every configuration.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use common::{Rng, random_q, robot_path};
use coop_kinematics::{ArmModel, ArmWorkspace, ChainSelection, GeometryShape, load_robot};
use nalgebra::{Point3, Vector3};

/// Segment ends and radii agree to this (m): both files hold the same decimal lengths, so only
/// rounding separates them.
const TOLERANCE: f64 = 1e-9;

fn load(file: &str) -> ArmModel {
    load_robot(&robot_path(file), &ChainSelection::default()).unwrap()
}

/// One link's volume in the base frame: capsules (ends, radius) and spheres (centre, radius).
#[derive(Debug, Default)]
struct Volumes {
    capsules: Vec<(Vector3<f64>, Vector3<f64>, f64)>,
    spheres: Vec<(Vector3<f64>, f64)>,
}

/// Every link's volumes at `q`, by link name (sorted), cylinders read as capsules without their
/// caps (the caps must then be spheres of their own).
fn volumes(model: &ArmModel, q: &[f64]) -> Vec<(String, Volumes)> {
    let mut ws = ArmWorkspace::new(model);
    model.forward_kinematics(&mut ws, q).unwrap();
    let mut out: Vec<(String, Volumes)> = Vec::new();
    for link in model.collision_geometry().unwrap() {
        let frame = ws.base_from_joint(link.joint.unwrap());
        let mut v = Volumes::default();
        for (pose, shape) in &link.parts {
            let at = |p: Vector3<f64>| (frame * pose * Point3::from(p)).coords;
            match shape {
                GeometryShape::Capsule { a, b, radius } => {
                    v.capsules.push((at(*a), at(*b), *radius));
                }
                GeometryShape::Cylinder { radius, length } => {
                    let half = Vector3::new(0.0, 0.0, length / 2.0);
                    v.capsules.push((at(-half), at(half), *radius));
                }
                GeometryShape::Sphere { radius } => v.spheres.push((at(Vector3::zeros()), *radius)),
                other => panic!("link {}: {other:?} is not a capsule's part", link.link),
            }
        }
        out.push((link.link.clone(), v));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

fn same_segment(
    a: &(Vector3<f64>, Vector3<f64>, f64),
    b: &(Vector3<f64>, Vector3<f64>, f64),
) -> bool {
    let close = |x: &Vector3<f64>, y: &Vector3<f64>| (x - y).norm() <= TOLERANCE;
    (a.2 - b.2).abs() <= TOLERANCE
        && ((close(&a.0, &b.0) && close(&a.1, &b.1)) || (close(&a.0, &b.1) && close(&a.1, &b.0)))
}

/// At 500 random configurations within the limits: the same links; each DH capsule is a URDF
/// cylinder with the same axis ends and radius, capped by spheres of that radius at both ends;
/// and the URDF holds nothing else.
fn dh_and_urdf_volumes_agree(dh: &str, urdf: &str, seed: u64) {
    let (dh, urdf) = (load(dh), load(urdf));
    let mut rng = Rng::new(seed);
    for _ in 0..500 {
        let q = random_q(&dh, &mut rng);
        let (a, b) = (volumes(&dh, &q), volumes(&urdf, &q));
        let names = |v: &[(String, Volumes)]| v.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
        assert_eq!(names(&a), names(&b), "the links with geometry");
        for ((link, d), (_, u)) in a.iter().zip(&b) {
            assert!(d.spheres.is_empty(), "{link}: a DH link is capsules only");
            assert!(
                !d.capsules.is_empty(),
                "{link}: a DH link with no capsule is left out"
            );
            assert_eq!(d.capsules.len(), u.capsules.len(), "{link} at {q:?}");
            assert_eq!(
                u.spheres.len(),
                2 * u.capsules.len(),
                "{link}: two caps per cylinder"
            );
            for capsule in &d.capsules {
                assert!(
                    u.capsules.iter().any(|c| same_segment(c, capsule)),
                    "{link}: no URDF cylinder on the DH capsule {capsule:?} at q = {q:?}"
                );
                for end in [capsule.0, capsule.1] {
                    assert!(
                        u.spheres.iter().any(|(c, r)| {
                            (c - end).norm() <= TOLERANCE && (r - capsule.2).abs() <= TOLERANCE
                        }),
                        "{link}: no sphere of radius {} capping {end:?} at q = {q:?}",
                        capsule.2
                    );
                }
            }
        }
    }
}

#[test]
fn rx90l_urdf_collision_is_the_dh_capsules() {
    dh_and_urdf_volumes_agree("rx90l.toml", "rx90l.urdf", 21);
}

#[test]
fn puma560_urdf_collision_is_the_dh_capsules() {
    dh_and_urdf_volumes_agree("puma560.toml", "puma560.urdf", 22);
}

/// The radii the robot files give (docs/robots.md says where each comes from), so that a change
/// to one is a change to the docs too.
#[test]
fn the_radii_are_the_documented_ones() {
    let radii = |file: &str| -> Vec<(String, f64)> {
        load(file)
            .collision_geometry()
            .unwrap()
            .iter()
            .map(|l| match &l.parts[0].1 {
                GeometryShape::Capsule { radius, .. } => (l.link.clone(), *radius),
                other => panic!("{other:?}"),
            })
            .collect()
    };
    let named = |v: &[(&str, f64)]| {
        v.iter()
            .map(|(n, r)| (n.to_string(), *r))
            .collect::<Vec<_>>()
    };
    assert_eq!(
        radii("rx90l.toml"),
        named(&[
            ("link_1", 0.150),
            ("link_2", 0.167),
            ("link_4", 0.063),
            ("link_6", 0.044)
        ])
    );
    assert_eq!(
        radii("puma560.toml"),
        named(&[("link_2", 0.167), ("link_4", 0.063)])
    );
}

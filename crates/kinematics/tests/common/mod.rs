//! Fixtures shared by the integration tests: a seeded generator and random configurations.

#![allow(dead_code)]

use coop_kinematics::{ArmModel, JointKind};

/// The workspace's one seeded generator.
pub use coop_testkit::SplitMix64 as Rng;

/// A configuration drawn uniformly within the joint limits (within [-pi, pi] or [-1, 1] m where
/// a joint is unbounded).
pub fn random_q(model: &ArmModel, rng: &mut Rng) -> Vec<f64> {
    model
        .joints()
        .iter()
        .map(|j| {
            let span = if j.kind == JointKind::Revolute {
                std::f64::consts::PI
            } else {
                1.0
            };
            let lo = j.limits.lower.max(-span);
            let hi = j.limits.upper.min(span);
            rng.uniform(lo, hi)
        })
        .collect()
}

pub fn robot_path(file: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../robots")
        .join(file)
}

/// A URDF with a prismatic joint, axes not along a coordinate axis, rpy origins, a fixed joint in
/// the middle and a continuous joint.
pub const ODD_AXES_URDF: &str = r#"<?xml version="1.0"?>
<robot name="odd">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l2b"/><link name="l3"/>
  <link name="l4"/><link name="l5"/><link name="l6"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0.1 -0.2 0.3"/><axis xyz="0.3 -0.4 0.866"/>
    <limit lower="-3" upper="3" effort="1" velocity="2"/></joint>
  <joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.1 0.05 0.2" rpy="0 0.5 0"/><axis xyz="1 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="1" velocity="0.3"/></joint>
  <joint name="fixed_mid" type="fixed"><parent link="l2"/><child link="l2b"/>
    <origin xyz="0 0.1 0" rpy="0.7 0 -0.2"/></joint>
  <joint name="j3" type="continuous"><parent link="l2b"/><child link="l3"/>
    <origin xyz="0.4 0 0" rpy="0 0 1.2"/><axis xyz="0 -1 0"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.3 0.02 -0.01" rpy="-0.3 0.2 0.1"/><axis xyz="0 0 -1"/>
    <limit lower="-2" upper="2" effort="1" velocity="2"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="-0.5 0.5 0.7071"/>
    <limit lower="-2" upper="2" effort="1" velocity="2"/></joint>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/>
    <origin xyz="0.05 0 0.1" rpy="1 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="2"/></joint>
  <joint name="tool" type="fixed"><parent link="l6"/><child link="tip"/>
    <origin xyz="0 0 0.12" rpy="0 0.3 0"/></joint>
</robot>"#;

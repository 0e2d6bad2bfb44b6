//! The paper's Sec. 4 system, shared by the planner tests.

#![allow(dead_code)]

use coop_grasp::{CooperativeArm, CooperativeSystem, paper_tool_from_grasp};
use coop_kinematics::robots;
use coop_planner::Motion;
use coop_se3::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::f64::consts::PI;

/// A pose at (x, y, 0) turned by pi about z: the paper's S_1, S_2 and K_B*, K_C* (eq. 21).
pub fn turned(x: f64, y: f64) -> Isometry3<f64> {
    Isometry3::new(Vector3::new(x, y, 0.0), Vector3::z() * PI)
}

/// The paper's three RX-90L (h = 3.6 m, b = 0.2 m, beta = 0.2 m, 3 alpha = 1.8 m), and its
/// motion: +0.30 m along world z and 40 deg about the world x axis through A.
pub fn paper_system() -> (CooperativeSystem, Motion) {
    let (h, b, beta, three_alpha) = (3.6, 0.2, 0.2, 1.8);
    let arm = |name: &str, world_from_base| {
        CooperativeArm::new(
            name,
            robots::rx90l(),
            world_from_base,
            paper_tool_from_grasp(),
        )
    };
    let arms = vec![
        arm("R1", Isometry3::identity()),
        arm("R2", turned(h, b)),
        arm("R3", turned(h, -b)),
    ];
    // eq. (21): K_B*, K_C*.
    let k = vec![
        Isometry3::identity(),
        turned(-beta, three_alpha),
        turned(beta, three_alpha),
    ];
    let system = CooperativeSystem::new(arms, 0, k).unwrap();
    // A at t = 0: x_A = -y_world, y_A = +x_world, z_A = +z_world.
    let grasp0 = Isometry3::new(Vector3::new(0.9, 0.0, 0.2), Vector3::z() * (-PI / 2.0));
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 40f64.to_radians());
    let grasp1 = Isometry3::from_parts(
        Translation3::from(grasp0.translation.vector + Vector3::new(0.0, 0.0, 0.3)),
        rotation * grasp0.rotation,
    );
    (system, Motion::on_master_grasp(&grasp0, &grasp1))
}

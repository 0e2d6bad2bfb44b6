//! What one plan is asked for: the prescribed [`Motion`] (eq. 9-12) and the [`Problem`] that
//! puts it together with the cooperative system and the arms' initial configurations.

use coop_grasp::CooperativeSystem;
use coop_se3::{Isometry3, MotionDecomposition, Twist, transform_twist};

use crate::initial::InitialConfiguration;

/// One planning problem: the arms, the motion of the object and how Step 0 finds each arm's
/// initial configuration (one entry per arm, in the system's order).
#[derive(Clone, Copy, Debug)]
pub struct Problem<'a> {
    /// The arms, their bases and grasps.
    pub system: &'a CooperativeSystem,
    /// The prescribed motion of the object.
    pub motion: &'a Motion,
    /// Each arm's initial configuration (Step 0), one per arm.
    pub initial: &'a [InitialConfiguration],
}

/// The prescribed motion: a frame F rigidly attached to the object (the master's grasp frame in
/// the paper, or e.g. the object's centre) follows eq. (9)-(10),
/// `world_from_F(tau) = world_from_F(0) M(tau)`, and the master grasp frame rides on it:
/// `G^A(tau) = world_from_F(tau) F_from_master_grasp`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// `world_from_F(0)`.
    pub world_from_frame_initial: Isometry3<f64>,
    /// `M(tau)`: the decomposition of eq. (12), in F's initial frame.
    pub decomposition: MotionDecomposition,
    /// The master grasp frame in F (the identity when F is the master grasp frame).
    pub frame_from_master_grasp: Isometry3<f64>,
}

impl Motion {
    /// The paper's motion: the master grasp frame goes from `initial` to `final_` (both
    /// `world_from_master_grasp`).
    pub fn on_master_grasp(initial: &Isometry3<f64>, final_: &Isometry3<f64>) -> Self {
        Self::on_frame(initial, final_, Isometry3::identity())
    }

    /// A motion of the frame F from `initial` to `final_` (both `world_from_F`), with the master
    /// grasp frame at `frame_from_master_grasp` in F.
    pub fn on_frame(
        initial: &Isometry3<f64>,
        final_: &Isometry3<f64>,
        frame_from_master_grasp: Isometry3<f64>,
    ) -> Self {
        Self {
            world_from_frame_initial: *initial,
            decomposition: MotionDecomposition::between(initial, final_),
            frame_from_master_grasp,
        }
    }

    /// `G^A(tau)`, the master grasp frame in the world at normalised time `tau` (eq. 10).
    pub fn world_from_master_grasp(&self, tau: f64) -> Isometry3<f64> {
        self.world_from_frame_initial * self.decomposition.at(tau) * self.frame_from_master_grasp
    }

    /// The master grasp frame's body velocity `(G^-1 dG/dtau)^vee` at `tau`: M's body velocity
    /// ([`MotionDecomposition::body_velocity`]) carried to the grasp frame,
    /// `Ad(F_from_master_grasp^-1) V_M(tau)`. Per unit of `tau`.
    pub fn master_grasp_body_velocity(&self, tau: f64) -> Twist {
        transform_twist(
            &self.frame_from_master_grasp.inverse(),
            &self.decomposition.body_velocity(tau),
        )
    }

    /// The same motion for `system` with arm `new_master` as master: F is unchanged, the master
    /// grasp frame in F becomes `F_from_master_grasp K_new_master*`.
    #[track_caller]
    pub fn for_master(&self, system: &CooperativeSystem, new_master: usize) -> Self {
        Self {
            frame_from_master_grasp: self.frame_from_master_grasp
                * system.master_grasp_from_grasp(new_master),
            ..*self
        }
    }
}

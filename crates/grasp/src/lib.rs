//! The cooperative system of coop: m >= 2 arms holding one object rigidly (Sec. 2-3 of the paper).
//!
//! # Frames and the paper's symbols
//!
//! | name here | paper | meaning |
//! |---|---|---|
//! | `world_from_base` | `S_i` (eq. 2) | robot i's base in the world |
//! | `base_from_tool` | `H^Si`, `H^M` (eq. 3a) | arm i's tool in its base (forward kinematics) |
//! | `tool_from_grasp` | `Theta` (eq. 3b) | grasp frame `Q_i` in the tool frame |
//! | `world_from_master_grasp` | `G^A(t)` (eq. 10) | the master's grasp frame in the world |
//! | `master_grasp_from_grasp` | `K_i*` (eq. 13, 21) | arm i's grasp frame in the master's grasp frame |
//!
//! The grasp is rigid, so for every arm i and every instant (eq. 13, 14, 17):
//!
//! ```text
//! world_from_base_i * base_from_tool_i = world_from_master_grasp * master_grasp_from_grasp_i * grasp_from_tool_i
//! ```
//!
//! with `grasp_from_tool = tool_from_grasp^-1` (the paper's `Theta` is its own inverse).
//!
//! # Differentials (eq. 18a, b)
//!
//! If the master grasp frame moves by the body differential `Delta` (eq. 15a,
//! `G(t + dt) = G(t) (I + Delta)`), arm i's tool moves by the body differential
//!
//! ```text
//! Delta^i = X_i^-1 Delta X_i,   X_i = master_grasp_from_tool_i = K_i* Theta^-1,
//! xi_i = Ad(X_i^-1) xi = Ad(tool_from_master_grasp_i) xi.
//! ```
//!
//! For the master `K* = I` and this is eq. (18a), `Delta^M = Theta Delta Theta`; for a slave it is
//! eq. (18b), `Delta^Si = Theta K_i*^-1 Delta K_i* Theta`: the adjoint of `(K_i* Theta)^-1`
//! (with `Theta^-1 = Theta`). [`CooperativeSystem::tool_twist`] computes it.
//!
//! ```
//! use approx::assert_relative_eq;
//! use coop_grasp::{CooperativeArm, CooperativeSystem, paper_tool_from_grasp};
//! use coop_kinematics::robots;
//! use coop_se3::{Isometry3, Twist, Vector3, exp_se3};
//!
//! // Two RX-90L facing each other, grasping the two ends of a 1 m bar.
//! let arm = |name: &str, world_from_base| CooperativeArm::new(name, robots::rx90l(), world_from_base, paper_tool_from_grasp());
//! let arms = vec![
//!     arm("left", Isometry3::identity()),
//!     arm("right", Isometry3::new(Vector3::new(2.0, 0.0, 0.0), Vector3::z() * std::f64::consts::PI)),
//! ];
//! let k = Isometry3::new(Vector3::new(0.0, 1.0, 0.0), Vector3::z() * std::f64::consts::PI);
//! let system = CooperativeSystem::new(arms, 0, vec![Isometry3::identity(), k]).unwrap();
//! // eq. (18b) keeps the relative tool pose: both tools move with the object.
//! let xi = Twist::new(Vector3::new(1e-3, 0.0, 2e-3), Vector3::new(0.0, 1e-3, 0.0));
//! let mg = Isometry3::new(Vector3::new(0.5, 0.0, 0.4), Vector3::zeros());
//! let moved = mg * exp_se3(&xi);
//! for i in 0..2 {
//!     let before = system.desired_world_from_tool(i, &mg);
//!     let after = system.desired_world_from_tool(i, &moved);
//!     assert_relative_eq!(before * exp_se3(&system.tool_twist(i, &xi)), after, epsilon = 1e-14);
//! }
//! ```

#![deny(missing_docs)]

use coop_kinematics::ArmModel;
use coop_se3::{
    Isometry3, Matrix3, Matrix6, Twist, UnitQuaternion, adjoint, rotation_from_matrix3,
};

/// The paper's `Theta` of eq. (3b): the grasp frame in the tool frame,
/// `x_grasp = -x_tool`, `y_grasp = z_tool`, `z_grasp = y_tool` (its own inverse).
///
/// ```
/// use approx::assert_relative_eq;
/// let theta = coop_grasp::paper_tool_from_grasp();
/// assert_relative_eq!(theta * theta, coop_se3::Isometry3::identity(), epsilon = 1e-15);
/// ```
pub fn paper_tool_from_grasp() -> Isometry3<f64> {
    #[rustfmt::skip]
    let m = Matrix3::new(
        -1.0, 0.0, 0.0,
        0.0, 0.0, 1.0,
        0.0, 1.0, 0.0,
    );
    // The matrix is exactly orthonormal with det +1; the check cannot fail.
    let rotation = rotation_from_matrix3(&m).unwrap_or_else(|_| coop_se3::Rotation3::identity());
    Isometry3::from_parts(
        Default::default(),
        UnitQuaternion::from_rotation_matrix(&rotation),
    )
}

/// One arm of a cooperative system: its model, where its base stands and how its tool holds the
/// object.
#[derive(Clone, Debug)]
pub struct CooperativeArm {
    /// A name for messages and outputs (unique in the system).
    pub name: String,
    /// The arm's kinematic model (its tool frame is the paper's end-effector frame).
    pub model: ArmModel,
    /// `S_i`: the base in the world.
    pub world_from_base: Isometry3<f64>,
    /// `Theta`: the grasp frame in the tool frame.
    pub tool_from_grasp: Isometry3<f64>,
}

impl CooperativeArm {
    /// An arm named `name`.
    pub fn new(
        name: &str,
        model: ArmModel,
        world_from_base: Isometry3<f64>,
        tool_from_grasp: Isometry3<f64>,
    ) -> Self {
        Self {
            name: name.to_owned(),
            model,
            world_from_base,
            tool_from_grasp,
        }
    }
}

/// A system that cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GraspError {
    /// Fewer than two arms.
    #[error("a cooperative system needs at least 2 arms, got {count}")]
    TooFewArms {
        /// The number given.
        count: usize,
    },
    /// The master index is not an arm.
    #[error("master {master} is not one of the {count} arms")]
    UnknownMaster {
        /// The index given.
        master: usize,
        /// Number of arms.
        count: usize,
    },
    /// Grasp list and arm list differ in length.
    #[error("{grasps} grasps given for {arms} arms")]
    GraspCount {
        /// Number of grasps.
        grasps: usize,
        /// Number of arms.
        arms: usize,
    },
    /// Two arms share a name.
    #[error("two arms are named `{name}`")]
    DuplicateName {
        /// The repeated name.
        name: String,
    },
    /// A pose has a non-finite entry.
    #[error("arm `{arm}`: {field} is not finite")]
    NonFinite {
        /// Arm name.
        arm: String,
        /// Which pose.
        field: &'static str,
    },
    /// The master's own grasp offset is not the identity.
    #[error(
        "the master's master_grasp_from_grasp must be the identity (its grasp frame is the reference)"
    )]
    MasterOffset,
}

fn finite(pose: &Isometry3<f64>) -> bool {
    pose.translation
        .vector
        .iter()
        .chain(pose.rotation.coords.iter())
        .all(|x| x.is_finite())
}

/// The cooperative system: m >= 2 arms, one master, and every arm's grasp relative to the master's.
#[derive(Clone, Debug)]
pub struct CooperativeSystem {
    arms: Vec<CooperativeArm>,
    master: usize,
    master_grasp_from_grasp: Vec<Isometry3<f64>>,
    // Derived: X_i^-1 = tool_from_master_grasp_i, and its adjoint matrix, eq. (18): the planner
    // maps a twist through it for every arm at every step, and the 6 x 6 product costs less
    // than rotating two vectors by the quaternion (`transform_twist`).
    tool_from_master_grasp: Vec<Isometry3<f64>>,
    tool_twist_adjoint: Vec<Matrix6<f64>>,
}

impl CooperativeSystem {
    /// A system in the paper's terms: `master_grasp_from_grasp[i]` is `K_i*` (the identity for the
    /// master).
    pub fn new(
        arms: Vec<CooperativeArm>,
        master: usize,
        master_grasp_from_grasp: Vec<Isometry3<f64>>,
    ) -> Result<Self, GraspError> {
        if arms.len() < 2 {
            return Err(GraspError::TooFewArms { count: arms.len() });
        }
        if master >= arms.len() {
            return Err(GraspError::UnknownMaster {
                master,
                count: arms.len(),
            });
        }
        if master_grasp_from_grasp.len() != arms.len() {
            return Err(GraspError::GraspCount {
                grasps: master_grasp_from_grasp.len(),
                arms: arms.len(),
            });
        }
        for (i, arm) in arms.iter().enumerate() {
            if arms[..i].iter().any(|a| a.name == arm.name) {
                return Err(GraspError::DuplicateName {
                    name: arm.name.clone(),
                });
            }
            for (field, pose) in [
                ("world_from_base", &arm.world_from_base),
                ("tool_from_grasp", &arm.tool_from_grasp),
                ("master_grasp_from_grasp", &master_grasp_from_grasp[i]),
            ] {
                if !finite(pose) {
                    return Err(GraspError::NonFinite {
                        arm: arm.name.clone(),
                        field,
                    });
                }
            }
        }
        let k = &master_grasp_from_grasp[master];
        if k.translation.vector.norm() > 1e-12 || k.rotation.angle() > 1e-12 {
            return Err(GraspError::MasterOffset);
        }
        let tool_from_master_grasp = arms
            .iter()
            .zip(&master_grasp_from_grasp)
            .map(|(arm, k)| (k * arm.tool_from_grasp.inverse()).inverse())
            .collect::<Vec<_>>();
        let tool_twist_adjoint = tool_from_master_grasp.iter().map(adjoint).collect();
        Ok(Self {
            arms,
            master,
            master_grasp_from_grasp,
            tool_from_master_grasp,
            tool_twist_adjoint,
        })
    }

    /// A system described object-centrically: `object_from_grasp[i]` is arm i's grasp frame in the
    /// object frame. Equivalent to [`CooperativeSystem::new`] with
    /// `K_i* = object_from_grasp[master]^-1 object_from_grasp[i]`.
    pub fn from_object(
        arms: Vec<CooperativeArm>,
        master: usize,
        object_from_grasp: &[Isometry3<f64>],
    ) -> Result<Self, GraspError> {
        if object_from_grasp.len() != arms.len() {
            return Err(GraspError::GraspCount {
                grasps: object_from_grasp.len(),
                arms: arms.len(),
            });
        }
        let Some(object_from_master_grasp) = object_from_grasp.get(master) else {
            return Err(GraspError::UnknownMaster {
                master,
                count: arms.len(),
            });
        };
        let grasp_from_object = object_from_master_grasp.inverse();
        let mut k: Vec<Isometry3<f64>> = object_from_grasp
            .iter()
            .map(|g| grasp_from_object * g)
            .collect();
        k[master] = Isometry3::identity();
        Self::new(arms, master, k)
    }

    /// The same system with arm `master` as the master (the grasps re-expressed relative to it).
    pub fn with_master(&self, master: usize) -> Result<Self, GraspError> {
        let Some(old_from_new) = self.master_grasp_from_grasp.get(master) else {
            return Err(GraspError::UnknownMaster {
                master,
                count: self.arms.len(),
            });
        };
        let new_from_old = old_from_new.inverse();
        let mut k: Vec<Isometry3<f64>> = self
            .master_grasp_from_grasp
            .iter()
            .map(|g| new_from_old * g)
            .collect();
        k[master] = Isometry3::identity();
        Self::new(self.arms.clone(), master, k)
    }

    /// The arms.
    pub fn arms(&self) -> &[CooperativeArm] {
        &self.arms
    }

    /// Number of arms m.
    pub fn len(&self) -> usize {
        self.arms.len()
    }

    /// Always `false`: a system has at least two arms.
    pub fn is_empty(&self) -> bool {
        self.arms.is_empty()
    }

    /// Index of the master arm.
    pub fn master(&self) -> usize {
        self.master
    }

    /// `K_i*`: arm i's grasp frame in the master's grasp frame.
    #[track_caller]
    pub fn master_grasp_from_grasp(&self, i: usize) -> &Isometry3<f64> {
        &self.master_grasp_from_grasp[i]
    }

    /// `X_i^-1 = (K_i* Theta^-1)^-1`: the master's grasp frame in arm i's tool frame.
    #[track_caller]
    pub fn tool_from_master_grasp(&self, i: usize) -> &Isometry3<f64> {
        &self.tool_from_master_grasp[i]
    }

    /// Eq. (13)-(14): arm i's desired tool pose in its own base when the master grasp frame is at
    /// `world_from_master_grasp`:
    /// `base_from_tool_i = S_i^-1 G^A K_i* Theta^-1`.
    #[track_caller]
    pub fn desired_base_from_tool(
        &self,
        i: usize,
        world_from_master_grasp: &Isometry3<f64>,
    ) -> Isometry3<f64> {
        self.arms[i].world_from_base.inverse()
            * self.desired_world_from_tool(i, world_from_master_grasp)
    }

    /// Arm i's desired tool pose in the world: `G^A K_i* Theta^-1`.
    #[track_caller]
    pub fn desired_world_from_tool(
        &self,
        i: usize,
        world_from_master_grasp: &Isometry3<f64>,
    ) -> Isometry3<f64> {
        world_from_master_grasp * self.tool_from_master_grasp[i].inverse()
    }

    /// Eq. (18a, b): arm i's body (tool-frame) differential for the body differential `xi` of the
    /// master grasp frame: `Ad(tool_from_master_grasp_i) xi`.
    #[track_caller]
    pub fn tool_twist(&self, i: usize, xi_master_grasp: &Twist) -> Twist {
        Twist::from_vector6(&(self.tool_twist_adjoint[i] * xi_master_grasp.to_vector6()))
    }

    /// The master grasp frame in the world implied by arm i's actual tool pose
    /// `world_from_tool_i`: `world_from_tool_i X_i^-1`.
    #[track_caller]
    pub fn implied_world_from_master_grasp(
        &self,
        i: usize,
        world_from_tool: &Isometry3<f64>,
    ) -> Isometry3<f64> {
        world_from_tool * self.tool_from_master_grasp[i]
    }

    /// The rigid relation between two tools: `tool_i_from_tool_j = X_i^-1 X_j`, constant along
    /// every plan.
    #[track_caller]
    pub fn desired_tool_from_tool(&self, i: usize, j: usize) -> Isometry3<f64> {
        self.tool_from_master_grasp[i] * self.tool_from_master_grasp[j].inverse()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use coop_kinematics::robots;
    use coop_se3::Vector3;

    fn arm(name: &str, world_from_base: Isometry3<f64>) -> CooperativeArm {
        CooperativeArm::new(
            name,
            robots::rx90l(),
            world_from_base,
            paper_tool_from_grasp(),
        )
    }

    #[test]
    fn theta_is_eq_3b() {
        let m = paper_tool_from_grasp().to_homogeneous();
        #[rustfmt::skip]
        let expected = coop_se3::Matrix4::new(
            -1.0, 0.0, 0.0, 0.0,
            0.0, 0.0, 1.0, 0.0,
            0.0, 1.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
        );
        approx::assert_relative_eq!(m, expected, epsilon = 1e-15);
    }

    #[test]
    fn too_few_arms_and_bad_master_are_errors() {
        let one = vec![arm("a", Isometry3::identity())];
        assert_eq!(
            CooperativeSystem::new(one, 0, vec![Isometry3::identity()]).unwrap_err(),
            GraspError::TooFewArms { count: 1 }
        );
        let two = vec![
            arm("a", Isometry3::identity()),
            arm("b", Isometry3::identity()),
        ];
        assert!(matches!(
            CooperativeSystem::new(two.clone(), 2, vec![Isometry3::identity(); 2]),
            Err(GraspError::UnknownMaster { .. })
        ));
        let twins = vec![
            arm("a", Isometry3::identity()),
            arm("a", Isometry3::identity()),
        ];
        assert!(matches!(
            CooperativeSystem::new(twins, 0, vec![Isometry3::identity(); 2]),
            Err(GraspError::DuplicateName { .. })
        ));
        let nan = Isometry3::translation(f64::NAN, 0.0, 0.0);
        assert!(matches!(
            CooperativeSystem::new(two, 0, vec![Isometry3::identity(), nan]),
            Err(GraspError::NonFinite { .. })
        ));
    }

    #[test]
    fn object_form_equals_paper_form_and_master_can_change() {
        let arms = vec![
            arm("a", Isometry3::identity()),
            arm(
                "b",
                Isometry3::new(
                    Vector3::new(3.0, 0.2, 0.0),
                    Vector3::z() * std::f64::consts::PI,
                ),
            ),
            arm(
                "c",
                Isometry3::new(
                    Vector3::new(3.0, -0.2, 0.0),
                    Vector3::z() * std::f64::consts::PI,
                ),
            ),
        ];
        let object_from_grasp = [
            Isometry3::new(Vector3::new(-0.9, 0.0, 0.0), Vector3::new(0.0, 0.0, 0.3)),
            Isometry3::new(Vector3::new(0.9, 0.2, 0.0), Vector3::new(0.1, 0.0, 2.0)),
            Isometry3::new(Vector3::new(0.9, -0.2, 0.0), Vector3::new(0.0, 0.2, -2.5)),
        ];
        let by_object =
            CooperativeSystem::from_object(arms.clone(), 0, &object_from_grasp).unwrap();
        let k: Vec<_> = object_from_grasp
            .iter()
            .map(|g| object_from_grasp[0].inverse() * g)
            .collect();
        let by_paper = CooperativeSystem::new(arms.clone(), 0, k).unwrap();
        let other_master = CooperativeSystem::from_object(arms, 2, &object_from_grasp).unwrap();
        let switched = by_paper.with_master(2).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let expected = by_object.desired_tool_from_tool(i, j);
                approx::assert_relative_eq!(
                    by_paper.desired_tool_from_tool(i, j),
                    expected,
                    epsilon = 1e-14
                );
                approx::assert_relative_eq!(
                    other_master.desired_tool_from_tool(i, j),
                    expected,
                    epsilon = 1e-14
                );
                approx::assert_relative_eq!(
                    switched.desired_tool_from_tool(i, j),
                    expected,
                    epsilon = 1e-14
                );
            }
        }
        assert_eq!(switched.master(), 2);
    }
}

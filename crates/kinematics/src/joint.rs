//! The joints of a chain: how each moves, its limits and its fixed placement.

use coop_se3::Isometry3;

/// How a joint moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum JointKind {
    /// Rotation about the joint axis; the joint variable is an angle in radians.
    Revolute,
    /// Translation along the joint axis; the joint variable is a length in metres.
    Prismatic,
}

impl JointKind {
    /// `"revolute"` or `"prismatic"`.
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }
}

/// Limits of one joint, in the joint's own unit (rad or m, per second, per second squared).
///
/// Position limits may be infinite (a continuous joint); velocity and acceleration limits are
/// `None` when the source gives none.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct JointLimits {
    /// Lowest position (may be `-inf`).
    pub lower: f64,
    /// Highest position (may be `+inf`).
    pub upper: f64,
    /// Largest speed, if known.
    pub velocity: Option<f64>,
    /// Largest acceleration, if known.
    pub acceleration: Option<f64>,
}

impl JointLimits {
    /// No limits at all.
    pub const UNBOUNDED: JointLimits = JointLimits {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        velocity: None,
        acceleration: None,
    };

    /// Position limits only.
    pub fn position(lower: f64, upper: f64) -> Self {
        Self {
            lower,
            upper,
            ..Self::UNBOUNDED
        }
    }

    /// `true` when `lower <= q <= upper`.
    pub fn contains(&self, q: f64) -> bool {
        self.lower <= q && q <= self.upper
    }

    /// `q` clamped into `[lower, upper]`.
    pub fn clamp(&self, q: f64) -> f64 {
        q.max(self.lower).min(self.upper)
    }
}

/// One joint of the chain.
///
/// Every joint moves about (revolute) or along (prismatic) the **z axis of its joint frame**. The
/// joint frame at `q = 0` sits at `previous_from_joint` in the frame of the previous joint after
/// its motion (the robot base for the first joint). URDF joints whose axis is not z are rotated
/// into this form when loaded (the joint frame's z is the URDF axis), and DH offsets are folded into
/// `previous_from_joint`, so the joint variable is exactly the one of the source file.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Name from the source file.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Pose of this joint's frame at `q = 0` in the previous joint's (moved) frame.
    pub previous_from_joint: Isometry3<f64>,
    /// Position, velocity and acceleration limits.
    pub limits: JointLimits,
}

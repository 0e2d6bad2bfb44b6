//! Time scaling `tau(t)` of a plan (issue "Beyond the paper", point 2), and the joint-limit check
//! of a time-parameterised plan (point 1: the paper's eq. 4a, 6a, 8a).
//!
//! A plan is computed in `tau`: its joint path does not depend on `t_f`. The planner samples
//! `N + 1` instants evenly in time, `t_k = k t_f / N`, at `tau_k = s(k / N)` for the profile `s`.
//! Joint speeds then scale as `1 / t_f` and accelerations as `1 / t_f^2`, so one plan at any
//! `t_f` gives the smallest `t_f` that keeps every joint inside its limits
//! ([`LimitCheck::fastest_duration`]).

use std::fmt;
use std::str::FromStr;

use coop_grasp::CooperativeSystem;
use coop_kinematics::JointLimits;

use crate::joints::{Joints, MAX_JOINTS};
use crate::visit::{StepView, StepVisitor};

/// The profile `tau = s(u)`, `u = t / t_f`, of a plan: `s(0) = 0`, `s(1) = 1`, increasing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TimeScaling {
    /// `s = u`: the paper's constant rate (joint speeds jump at both ends).
    #[default]
    Linear,
    /// `s = 3u^2 - 2u^3`: zero velocity at both ends.
    Cubic,
    /// `s = 10u^3 - 15u^4 + 6u^5`: zero velocity and acceleration at both ends.
    Quintic,
    /// Trapezoidal velocity: constant acceleration over the first quarter of `t_f`, constant
    /// speed, constant deceleration over the last quarter.
    Trapezoidal,
}

/// The fraction of `t_f` the trapezoidal profile spends accelerating (and decelerating).
pub const TRAPEZOIDAL_BLEND: f64 = 0.25;

impl TimeScaling {
    /// Every profile.
    pub const ALL: [TimeScaling; 4] = [
        TimeScaling::Linear,
        TimeScaling::Cubic,
        TimeScaling::Quintic,
        TimeScaling::Trapezoidal,
    ];

    /// `linear`, `cubic`, `quintic` or `trapezoidal`.
    pub fn as_str(self) -> &'static str {
        match self {
            TimeScaling::Linear => "linear",
            TimeScaling::Cubic => "cubic",
            TimeScaling::Quintic => "quintic",
            TimeScaling::Trapezoidal => "trapezoidal",
        }
    }

    /// `tau = s(u)` for `u` in `[0, 1]`.
    pub fn tau(self, u: f64) -> f64 {
        match self {
            TimeScaling::Linear => u,
            TimeScaling::Cubic => u * u * (3.0 - 2.0 * u),
            TimeScaling::Quintic => u * u * u * (10.0 + u * (-15.0 + 6.0 * u)),
            TimeScaling::Trapezoidal => {
                let b = TRAPEZOIDAL_BLEND;
                let speed = 1.0 / (1.0 - b);
                if u < b {
                    speed * u * u / (2.0 * b)
                } else if u <= 1.0 - b {
                    speed * (u - b / 2.0)
                } else {
                    1.0 - speed * (1.0 - u) * (1.0 - u) / (2.0 * b)
                }
            }
        }
    }
}

impl fmt::Display for TimeScaling {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for TimeScaling {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        TimeScaling::ALL
            .into_iter()
            .find(|p| p.as_str() == s)
            .ok_or_else(|| {
                format!(
                    "unknown time profile `{s}` (expected linear, cubic, quintic or trapezoidal)"
                )
            })
    }
}

/// Which limit a joint crossed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitKind {
    /// Position range.
    Position,
    /// Speed.
    Velocity,
    /// Acceleration.
    Acceleration,
}

impl LimitKind {
    /// `position`, `velocity` or `acceleration`.
    pub fn as_str(self) -> &'static str {
        match self {
            LimitKind::Position => "position",
            LimitKind::Velocity => "velocity",
            LimitKind::Acceleration => "acceleration",
        }
    }
}

/// The first instant a joint went beyond a limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Violation {
    /// Arm (position in the system).
    pub arm: usize,
    /// Joint, from 1.
    pub joint: usize,
    /// Time (s).
    pub t: f64,
    /// Which limit.
    pub kind: LimitKind,
    /// The joint's value (rad or m, per s, per s^2).
    pub value: f64,
    /// The limit it crossed (the bound nearest the value for positions).
    pub limit: f64,
}

/// What one joint did along a plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointUse {
    /// Its limits (from the robot file).
    pub limits: JointLimits,
    /// Lowest and highest position reached.
    pub min: f64,
    /// Highest position reached.
    pub max: f64,
    /// Largest `|dq/dt|` (finite differences between instants).
    pub peak_speed: f64,
    /// Largest `|d^2q/dt^2|` (second differences).
    pub peak_acceleration: f64,
}

impl JointUse {
    /// The smallest distance from a position reached to a position limit (negative when
    /// crossed; infinite for an unbounded joint).
    pub fn position_margin(&self) -> f64 {
        (self.min - self.limits.lower).min(self.limits.upper - self.max)
    }

    /// Peak speed over its limit, if the limit is known.
    pub fn speed_ratio(&self) -> Option<f64> {
        self.limits.velocity.map(|v| self.peak_speed / v)
    }

    /// Peak acceleration over its limit, if the limit is known.
    pub fn acceleration_ratio(&self) -> Option<f64> {
        self.limits.acceleration.map(|a| self.peak_acceleration / a)
    }
}

/// A [`StepVisitor`] that checks every joint of every arm against its position, velocity and
/// acceleration limits along a plan (velocities and accelerations by first and second
/// differences of the instants, evenly spaced in time), and keeps the first violation.
///
/// The plan is taken as it is: the jump from rest to the first segment's speed (and back at the
/// end) is not counted as an acceleration. Under the linear profile that jump is the segment
/// speed itself; the cubic, quintic and trapezoidal profiles start and stop at zero speed.
#[derive(Clone, Debug)]
pub struct LimitCheck {
    joints: Vec<Vec<JointUse>>,
    previous: Vec<Joints>,
    before_previous: Vec<Joints>,
    previous_t: f64,
    seen: usize,
    first_violation: Option<Violation>,
}

impl LimitCheck {
    /// A check for the arms of `system`, each joint against the limits of its model.
    pub fn new(system: &CooperativeSystem) -> Self {
        let joints: Vec<Vec<JointUse>> = system
            .arms()
            .iter()
            .map(|arm| {
                arm.model
                    .joints()
                    .iter()
                    .map(|joint| JointUse {
                        limits: joint.limits,
                        min: f64::INFINITY,
                        max: f64::NEG_INFINITY,
                        peak_speed: 0.0,
                        peak_acceleration: 0.0,
                    })
                    .collect()
            })
            .collect();
        // Room for each arm's joints, so that the visits copy without allocating.
        let zeros: Vec<Joints> = joints
            .iter()
            .map(|j| std::iter::repeat_n(0.0, j.len().min(MAX_JOINTS)).collect())
            .collect();
        Self {
            joints,
            previous: zeros.clone(),
            before_previous: zeros,
            previous_t: 0.0,
            seen: 0,
            first_violation: None,
        }
    }

    /// Per arm, what each joint did.
    pub fn joints(&self) -> &[Vec<JointUse>] {
        &self.joints
    }

    /// The first limit crossed, in time order (at one instant: position before velocity
    /// before acceleration, then by arm and joint).
    pub fn first_violation(&self) -> Option<&Violation> {
        self.first_violation.as_ref()
    }

    /// The smallest `t_f` at which the same plan keeps every joint's speed and acceleration
    /// within their known limits, given that this check ran on a plan of duration
    /// `duration`: speeds scale as `1 / t_f`, accelerations as `1 / t_f^2`. `None` when no joint
    /// has a known speed or acceleration limit. The result is rounded up by one part in 10^12
    /// so that rounding never puts a joint above its limit.
    pub fn fastest_duration(&self, duration: f64) -> Option<f64> {
        let mut needed: Option<f64> = None;
        for joint in self.joints.iter().flatten() {
            let from_speed = joint.speed_ratio().map(|r| r * duration);
            let from_acceleration = joint.acceleration_ratio().map(|r| r.sqrt() * duration);
            for t in [from_speed, from_acceleration].into_iter().flatten() {
                needed = Some(needed.map_or(t, |n: f64| n.max(t)));
            }
        }
        needed.map(|t| t * (1.0 + 1e-12))
    }
}

impl StepVisitor for LimitCheck {
    fn visit(&mut self, step: &StepView<'_>) {
        let dt = step.t - self.previous_t;
        let (per_dt, per_dt2) = (1.0 / dt, 1.0 / (dt * dt));
        // Zipped rather than indexed: no bounds checks in the loop that runs on every joint of
        // every instant.
        let arms = step
            .q
            .iter()
            .zip(&mut self.joints)
            .zip(self.previous.iter_mut().zip(&mut self.before_previous));
        for (arm, ((q, joints), (previous, before_previous))) in arms.enumerate() {
            let values = q
                .iter()
                .zip(joints.iter_mut())
                .zip(previous.iter_mut().zip(before_previous.iter_mut()));
            for (j, ((&value, joint), (previous, before_previous))) in values.enumerate() {
                let (speed, acceleration) = match self.seen {
                    0 => (0.0, 0.0),
                    1 => ((value - *previous) * per_dt, 0.0),
                    _ => (
                        (value - *previous) * per_dt,
                        (value - 2.0 * *previous + *before_previous) * per_dt2,
                    ),
                };
                *before_previous = *previous;
                *previous = value;
                joint.min = joint.min.min(value);
                joint.max = joint.max.max(value);
                joint.peak_speed = joint.peak_speed.max(speed.abs());
                joint.peak_acceleration = joint.peak_acceleration.max(acceleration.abs());
                // Unknown speed and acceleration limits are infinite here: one comparison each.
                let limits = joint.limits;
                let (v_max, a_max) = (
                    limits.velocity.unwrap_or(f64::INFINITY),
                    limits.acceleration.unwrap_or(f64::INFINITY),
                );
                let outside = !limits.contains(value);
                if self.first_violation.is_none()
                    && (outside || speed.abs() > v_max || acceleration.abs() > a_max)
                {
                    // In the order of `first_violation`: position, velocity, acceleration.
                    let (kind, value, limit) = if outside {
                        let bound = if value < limits.lower {
                            limits.lower
                        } else {
                            limits.upper
                        };
                        (LimitKind::Position, value, bound)
                    } else if speed.abs() > v_max {
                        (LimitKind::Velocity, speed, v_max)
                    } else {
                        (LimitKind::Acceleration, acceleration, a_max)
                    };
                    self.first_violation = Some(Violation {
                        arm,
                        joint: j + 1,
                        t: step.t,
                        kind,
                        value,
                        limit,
                    });
                }
            }
        }
        self.previous_t = step.t;
        self.seen += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_go_from_0_to_1_increasingly_with_their_end_conditions() {
        let h = 1e-6;
        for profile in TimeScaling::ALL {
            assert_eq!(profile.tau(0.0), 0.0, "{profile}");
            assert!((profile.tau(1.0) - 1.0).abs() < 1e-15, "{profile}");
            let mut last = 0.0;
            for k in 1..=1000 {
                let tau = profile.tau(k as f64 / 1000.0);
                assert!(tau > last, "{profile} at {k}");
                last = tau;
            }
            let start_speed = profile.tau(h) / h;
            let end_speed = (1.0 - profile.tau(1.0 - h)) / h;
            match profile {
                TimeScaling::Linear => assert!((start_speed - 1.0).abs() < 1e-9),
                _ => assert!(start_speed < 1e-4 && end_speed < 1e-4, "{profile}"),
            }
            // Quintic: zero acceleration at the ends too (s(h) = O(h^3)).
            if profile == TimeScaling::Quintic {
                assert!(profile.tau(h) / (h * h) < 1e-4);
            }
        }
        // Trapezoidal: continuous at the blends, constant speed 4/3 in between.
        let p = TimeScaling::Trapezoidal;
        for u in [TRAPEZOIDAL_BLEND, 1.0 - TRAPEZOIDAL_BLEND] {
            assert!((p.tau(u - 1e-12) - p.tau(u + 1e-12)).abs() < 1e-11);
        }
        assert!(((p.tau(0.6) - p.tau(0.4)) / 0.2 - 4.0 / 3.0).abs() < 1e-12);
        assert_eq!("quintic".parse::<TimeScaling>(), Ok(TimeScaling::Quintic));
        assert!(
            "sine"
                .parse::<TimeScaling>()
                .unwrap_err()
                .contains("`sine`")
        );
    }
}

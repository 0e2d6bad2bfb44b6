//! The joint-limit check of a time-parameterised plan (issue "Beyond the paper", point 1: the
//! paper's eq. 4a, 6a, 8a): every joint's position, speed and acceleration at every instant
//! against the limits of its robot file, the first crossing, and the fastest `t_f` under them.

use coop_grasp::CooperativeSystem;
use coop_kinematics::JointLimits;

use crate::joints::MAX_JOINTS;
use crate::visit::{StepView, StepVisitor};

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

/// Two joints' values side by side: the check works on pairs of joints, which the compiler
/// turns into two-lane SIMD operations (baseline x86-64 has two `f64` lanes).
type Pair = [f64; 2];

/// Pairs for the most joints of an arm.
const PAIRS: usize = MAX_JOINTS / 2;

/// `[f(0), f(1)]`.
#[inline(always)]
fn lanes(f: impl Fn(usize) -> f64) -> Pair {
    [f(0), f(1)]
}

/// One arm's joints along the plan, in pairs: the limits in the form the check compares with
/// (infinite where the robot file gives none), the last two positions, the extremes so far and
/// the differences of the instant last taken. The second lane of an arm with an odd number of
/// joints holds 0 and infinite limits, so it never counts as a crossing, and is never reported.
#[derive(Clone, Debug)]
struct ArmTrack {
    limits: Vec<JointLimits>,
    lower: [Pair; PAIRS],
    upper: [Pair; PAIRS],
    speed_limit: [Pair; PAIRS],
    acceleration_limit: [Pair; PAIRS],
    previous: [Pair; PAIRS],
    before_previous: [Pair; PAIRS],
    min: [Pair; PAIRS],
    max: [Pair; PAIRS],
    peak_speed: [Pair; PAIRS],
    peak_acceleration: [Pair; PAIRS],
    speed: [Pair; PAIRS],
    acceleration: [Pair; PAIRS],
}

impl ArmTrack {
    fn new(limits: Vec<JointLimits>) -> Self {
        let paired = |value: fn(&JointLimits) -> f64, padding: f64| {
            let mut pairs = [[padding; 2]; PAIRS];
            for (j, joint) in limits.iter().enumerate() {
                pairs[j / 2][j % 2] = value(joint);
            }
            pairs
        };
        let infinite = f64::INFINITY;
        Self {
            lower: paired(|j| j.lower, -infinite),
            upper: paired(|j| j.upper, infinite),
            speed_limit: paired(|j| j.velocity.unwrap_or(f64::INFINITY), infinite),
            acceleration_limit: paired(|j| j.acceleration.unwrap_or(f64::INFINITY), infinite),
            previous: [[0.0; 2]; PAIRS],
            before_previous: [[0.0; 2]; PAIRS],
            min: [[infinite; 2]; PAIRS],
            max: [[-infinite; 2]; PAIRS],
            peak_speed: [[0.0; 2]; PAIRS],
            peak_acceleration: [[0.0; 2]; PAIRS],
            speed: [[0.0; 2]; PAIRS],
            acceleration: [[0.0; 2]; PAIRS],
            limits,
        }
    }

    /// Takes the instant's positions `q`: the first and second differences times `per_dt` and
    /// `per_dt2` (0 where there is no earlier instant) and the extremes. Returns whether a limit
    /// is crossed there, as flags folded without a branch: which one is looked up only when
    /// they are up ([`ArmTrack::crossing`]).
    #[inline]
    fn take(&mut self, q: &[f64], per_dt: f64, per_dt2: f64) -> bool {
        let mut outside = [false; 2];
        for (i, two) in q.chunks(2).take(PAIRS).enumerate() {
            let v: Pair = match *two {
                [a, b] => [a, b],
                [a] => [a, 0.0],
                _ => [0.0, 0.0],
            };
            let (p, pp) = (self.previous[i], self.before_previous[i]);
            let speed = lanes(|l| (v[l] - p[l]) * per_dt);
            let acceleration = lanes(|l| (v[l] - 2.0 * p[l] + pp[l]) * per_dt2);
            (self.speed[i], self.acceleration[i]) = (speed, acceleration);
            (self.before_previous[i], self.previous[i]) = (p, v);
            let s = lanes(|l| speed[l].abs());
            let a = lanes(|l| acceleration[l].abs());
            // `x < m` and `x > m` keep the running value on a tie, as `f64::min` and `max` do
            // here (no NaN reaches a visitor).
            let (min, max) = (self.min[i], self.max[i]);
            self.min[i] = lanes(|l| if v[l] < min[l] { v[l] } else { min[l] });
            self.max[i] = lanes(|l| if v[l] > max[l] { v[l] } else { max[l] });
            let (ps, pa) = (self.peak_speed[i], self.peak_acceleration[i]);
            self.peak_speed[i] = lanes(|l| if s[l] > ps[l] { s[l] } else { ps[l] });
            self.peak_acceleration[i] = lanes(|l| if a[l] > pa[l] { a[l] } else { pa[l] });
            for (l, outside) in outside.iter_mut().enumerate() {
                // `!within` rather than `v < lower | v > upper`: a NaN counts as outside.
                let within = (self.lower[i][l] <= v[l]) & (v[l] <= self.upper[i][l]);
                *outside |= !within
                    | (s[l] > self.speed_limit[i][l])
                    | (a[l] > self.acceleration_limit[i][l]);
            }
        }
        outside[0] | outside[1]
    }

    /// The first limit crossed at the instant last taken, at positions `q`: joint by joint,
    /// position before velocity before acceleration, as `(joint, kind, value, limit)`.
    fn crossing(&self, q: &[f64]) -> Option<(usize, LimitKind, f64, f64)> {
        q.iter().enumerate().find_map(|(j, &v)| {
            let (i, l) = (j / 2, j % 2);
            let (lower, upper) = (self.lower[i][l], self.upper[i][l]);
            let (speed, acceleration) = (self.speed[i][l], self.acceleration[i][l]);
            let (speed_limit, acceleration_limit) =
                (self.speed_limit[i][l], self.acceleration_limit[i][l]);
            if !(lower <= v && v <= upper) {
                let bound = if v < lower { lower } else { upper };
                Some((j, LimitKind::Position, v, bound))
            } else if speed.abs() > speed_limit {
                Some((j, LimitKind::Velocity, speed, speed_limit))
            } else if acceleration.abs() > acceleration_limit {
                Some((j, LimitKind::Acceleration, acceleration, acceleration_limit))
            } else {
                None
            }
        })
    }

    fn uses(&self) -> Vec<JointUse> {
        let lane = |pairs: &[Pair; PAIRS], j: usize| pairs[j / 2][j % 2];
        self.limits
            .iter()
            .enumerate()
            .map(|(j, &limits)| JointUse {
                limits,
                min: lane(&self.min, j),
                max: lane(&self.max, j),
                peak_speed: lane(&self.peak_speed, j),
                peak_acceleration: lane(&self.peak_acceleration, j),
            })
            .collect()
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
    arms: Vec<ArmTrack>,
    previous_t: f64,
    seen: usize,
    first_violation: Option<Violation>,
}

impl LimitCheck {
    /// A check for the arms of `system`, each joint against the limits of its model.
    pub fn new(system: &CooperativeSystem) -> Self {
        let arms = system
            .arms()
            .iter()
            .map(|arm| {
                let limits = arm.model.joints().iter().map(|joint| joint.limits);
                ArmTrack::new(limits.take(MAX_JOINTS).collect())
            })
            .collect();
        Self {
            arms,
            previous_t: 0.0,
            seen: 0,
            first_violation: None,
        }
    }

    /// Per arm, what each joint did.
    pub fn joints(&self) -> Vec<Vec<JointUse>> {
        self.arms.iter().map(ArmTrack::uses).collect()
    }

    /// The first limit crossed, in time order (at one instant: by arm and joint, and for one
    /// joint position before velocity before acceleration).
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
        for joint in self.joints().iter().flatten() {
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
        // Speeds from the second instant on, accelerations from the third: a factor 0 stands
        // for "no difference yet" (the differences are finite, so the products are 0).
        let per_dt = if self.seen >= 1 { 1.0 / dt } else { 0.0 };
        let per_dt2 = if self.seen >= 2 { 1.0 / (dt * dt) } else { 0.0 };
        for (arm, (track, q)) in self.arms.iter_mut().zip(step.q).enumerate() {
            let outside = track.take(q, per_dt, per_dt2);
            if outside
                && self.first_violation.is_none()
                && let Some((j, kind, value, limit)) = track.crossing(q)
            {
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
        self.previous_t = step.t;
        self.seen += 1;
    }
}

#[cfg(test)]
mod tests;

//! Steps 1 and 2 of Sec. 3.3 along a plan: the motion decomposed by eq. (12) and cut into
//! segments, one instant at a time, with each segment's desired pose and differentials.

use coop_se3::{Isometry3, Twist};

use crate::config::{Damping, PlannerConfig, Run};
use crate::mode::Mode;
use crate::problem::Motion;
use crate::segment::{DesiredPoses, HalfTurn, SegmentTwists};
use crate::timing::TimeScaling;

/// One segment of the path, `[tau_k, tau_k+1]`: what every arm's step needs of it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Segment {
    /// The damping of this step, when the weakest arm is below its onset ([`Damping`]).
    pub(crate) damping: Option<Damping>,
    /// The fraction of a whole segment this step covers (1 unless damped).
    pub(crate) scale: f64,
    /// The progress reached, in segments (`k + 1` for an undamped plan).
    pub(crate) progress: f64,
    /// `tau_k+1`.
    pub(crate) tau_next: f64,
    /// `tau_k+1 - tau_k`.
    pub(crate) h: f64,
    /// The desired master grasp frame at `tau_k+1`.
    pub(crate) next: Isometry3<f64>,
    /// The open loop's body twist of the desired segment (zero in the other modes).
    pub(crate) xi_path: Twist,
    /// The RK modes' master grasp velocity at the segment's start, middle and end (zero in the
    /// other modes).
    pub(crate) velocities: [Twist; 3],
}

impl Segment {
    /// The step was damped and slowed.
    #[inline]
    pub(crate) fn degraded(&self) -> bool {
        self.damping.is_some()
    }
}

/// The instants of a plan, `tau_k = s(k / N)` (slower where [`Damping`] slows the motion).
#[derive(Clone, Debug)]
pub(crate) struct Instants<'a> {
    motion: &'a Motion,
    poses: DesiredPoses,
    segments: SegmentTwists,
    mode: Mode,
    steps: usize,
    time_scaling: TimeScaling,
    damping: Option<Damping>,
    /// Progress along the path, in segments: k after k full steps; a slowed step adds less.
    /// Whole numbers stay exact in f64, so an undamped plan computes the same instants as
    /// `tau_k = s(k / N)`.
    progress: f64,
    tau: f64,
    /// `M(tau_k)`'s half turn, kept from one instant to the next for the segment's twist.
    half_turn: HalfTurn,
    /// The RK modes' master grasp velocity at `tau_k`: the end of one segment is the start of
    /// the next, so two evaluations per instant, not three.
    velocity: Twist,
}

impl<'a> Instants<'a> {
    /// At instant 0; also returns the desired master grasp frame there.
    pub(crate) fn new(
        motion: &'a Motion,
        run: Run,
        config: &PlannerConfig,
    ) -> (Self, Isometry3<f64>) {
        // The desired pose of each instant in closed form (`segment.rs`).
        let poses = DesiredPoses::new(motion);
        let (desired, half_turn) = poses.at(0.0);
        let velocity = if run.mode.is_runge_kutta() {
            motion.master_grasp_body_velocity(0.0)
        } else {
            Twist::zero()
        };
        let instants = Self {
            motion,
            poses,
            segments: SegmentTwists::new(motion),
            mode: run.mode,
            steps: run.steps,
            time_scaling: config.time_scaling,
            damping: config.damping,
            progress: 0.0,
            tau: 0.0,
            half_turn,
            velocity,
        };
        (instants, desired)
    }

    /// Part of the path is still to be covered.
    pub(crate) fn unfinished(&self) -> bool {
        self.progress < self.steps as f64
    }

    /// The next segment, given the smallest `sigma_min` over the arms at its start (which sets
    /// the damping and the slowing, [`Damping`]).
    #[inline]
    pub(crate) fn next(&mut self, weakest: f64) -> Segment {
        let n = self.steps as f64;
        let damping = self.damping.filter(|d| weakest < d.onset);
        let scale = damping.map_or(1.0, |d| (weakest / d.onset).clamp(d.min_scale, 1.0));
        self.progress = if damping.is_some() {
            (self.progress + scale).min(n)
        } else {
            // A full segment; after slowed steps the rest of the path is shared evenly among
            // the whole steps left, so that the plan does not end on a fraction of a segment
            // (a jump in speed). Without damping `remaining` is a whole number and this is
            // exactly `progress + 1`.
            let remaining = n - self.progress;
            let steps_left = remaining.ceil();
            if steps_left <= 1.0 {
                n
            } else {
                self.progress + remaining / steps_left
            }
        };
        let tau_next = if self.progress >= n {
            1.0
        } else {
            self.time_scaling.tau(self.progress / n)
        };
        let (next, half_turn_next) = self.poses.at(tau_next);
        // The exact body twist of the desired segment, eq. (15a): G(tau_k+1) = G(tau_k) exp(xi),
        // in closed form from M(tau_k) (`segment.rs`).
        let xi_path = if self.mode == Mode::OpenLoop {
            self.segments.twist(self.half_turn, tau_next - self.tau)
        } else {
            Twist::zero()
        };
        // The RK modes integrate dq/dtau = J^-1 V_tool(tau) over [tau_k, tau_k+1]: the master
        // grasp frame's velocity at the start, middle and end of the segment.
        let h = tau_next - self.tau;
        let velocities = if self.mode.is_runge_kutta() {
            let start = self.velocity;
            self.velocity = self.motion.master_grasp_body_velocity(tau_next);
            [
                start,
                self.motion.master_grasp_body_velocity(self.tau + 0.5 * h),
                self.velocity,
            ]
        } else {
            [Twist::zero(); 3]
        };
        self.half_turn = half_turn_next;
        self.tau = tau_next;
        Segment {
            damping,
            scale,
            progress: self.progress,
            tau_next,
            h,
            next,
            xi_path,
            velocities,
        }
    }
}

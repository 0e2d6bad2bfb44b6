//! What a run reports at its end ([`RunSummary`]) and the steps it took near a singularity
//! ([`DegradedStep`]).

use coop_metrics::MetricsSummary;
use coop_se3::Isometry3;

use crate::conditioning::ConditioningCounts;
use crate::joints::Joints;

/// What a run reports at its end.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    /// Max, RMS and final value of every metric.
    pub metrics: MetricsSummary,
    /// Each arm's smallest `sigma_min` along the plan: the exact SVD where the per-step figure
    /// was lowest (within `sigma_tolerance` of the exact minimum; exact with
    /// `sigma_tolerance = 0`).
    pub sigma_min: Vec<f64>,
    /// Largest number of Newton iterations at one instant.
    pub max_iterations: usize,
    /// The master grasp frame reached at the end, from the master's actual tool pose.
    pub final_world_from_master_grasp: Isometry3<f64>,
    /// Every arm's initial configuration (Step 0).
    pub initial_q: Vec<Joints>,
    /// How the per-step `sigma_min` values were obtained, over all arms (the summary's exact
    /// SVDs above not counted).
    pub conditioning: ConditioningCounts,
    /// The steps taken near a singularity, in order (empty without [`crate::Damping`]).
    pub degraded: Vec<DegradedStep>,
    /// The largest `eps_p` over the instants not reached by a degraded step (m): the figure
    /// the mode is held to; `metrics.eps_p.max` includes the degraded steps.
    pub eps_p_max_regular: f64,
    /// The number of steps taken (N, or more when [`crate::Damping`] slowed the motion).
    pub steps_taken: usize,
    /// The time of the last instant (s): `t_f`, or later when the motion was slowed.
    pub duration: f64,
}

/// One step taken near a singularity ([`crate::Damping`]): where, how damped and slowed, and the
/// errors it left.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DegradedStep {
    /// The instant the step reached (1..).
    pub step: usize,
    /// Its time (s).
    pub t: f64,
    /// The arm with the smallest `sigma_min` at the step's start (position in the system).
    pub arm: usize,
    /// That `sigma_min` (m).
    pub sigma_min: f64,
    /// That arm's damping `lambda` (m).
    pub lambda: f64,
    /// The fraction of the segment the step covered.
    pub scale: f64,
    /// `eps_p` at the instant reached (m).
    pub eps_p: f64,
    /// Newton mode: the largest pose residual left over the arms (0 in the other modes).
    pub residual: f64,
}

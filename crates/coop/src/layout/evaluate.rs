//! One candidate layout planned and scored, the whole grid on rayon's threads, the ranking and
//! what the search says about its grid (infeasible candidates by reason, a best on the edge).

use coop_grasp::{CooperativeSystem, GraspError};
use coop_planner::{LimitKind, Mode, PlanError, PlannerConfig, Run};
use coop_se3::Isometry3;

use super::{LayoutAxis, bases, candidate, candidate_count};
use crate::task::Task;

/// How one candidate did.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Its coordinates, one per axis.
    pub values: Vec<f64>,
    /// Each arm's smallest `sigma_min` along the path (exact), when the plan ran.
    pub sigma_min: Option<Vec<f64>>,
    /// Why it is not feasible (unreachable, singular, a limit crossed), or `None`.
    pub infeasible: Option<Infeasible>,
}

/// Why a candidate layout is not feasible.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Infeasible {
    /// The moved arms do not make a cooperative system.
    #[error(transparent)]
    System(#[from] GraspError),
    /// The plan failed (an arm cannot reach its grasp, a singularity, a failed step...).
    #[error("{}", crate::error_chain(.0))]
    Plan(PlanError),
    /// The plan ran but two bodies came closer than the collision margin (the first pair).
    #[error("`{a}` and `{b}` collide at t = {t:.3} s ({:.1} mm inside the margin)", depth * 1e3)]
    Collision {
        /// One body.
        a: String,
        /// The other.
        b: String,
        /// When they first do (s).
        t: f64,
        /// How far inside the margin at the deepest (m).
        depth: f64,
    },
    /// The plan ran but a joint crossed a limit.
    #[error("arm `{arm}` joint {joint} {} limit at t = {t:.3} s", kind.as_str())]
    Limit {
        /// The arm's name.
        arm: String,
        /// The joint, from 1.
        joint: usize,
        /// Which limit.
        kind: LimitKind,
        /// When (s).
        t: f64,
    },
}

impl Infeasible {
    /// A short name of the reason, for counting candidates by it: `unreachable`, `initial
    /// configuration outside the limits`, `singular`, `step failed`, `not converged`,
    /// `re-initialisation failed`, `position limit`, `velocity limit`, `acceleration limit`, `collision`,
    /// `other plan error` or `invalid system`.
    pub fn reason(&self) -> &'static str {
        match self {
            Infeasible::System(_) => "invalid system",
            Infeasible::Plan(error) => match error {
                PlanError::Unreachable { .. } => "unreachable",
                PlanError::InitialOutsideLimits { .. } => {
                    "initial configuration outside the limits"
                }
                PlanError::Singular { .. } | PlanError::NonFiniteJacobian { .. } => "singular",
                PlanError::StepFailed { .. } => "step failed",
                PlanError::NotConverged { .. } => "not converged",
                PlanError::ReinitFailed { .. } => "re-initialisation failed",
                _ => "other plan error",
            },
            Infeasible::Collision { .. } => "collision",
            Infeasible::Limit { kind, .. } => match kind {
                LimitKind::Position => "position limit",
                LimitKind::Velocity => "velocity limit",
                LimitKind::Acceleration => "acceleration limit",
            },
        }
    }
}

/// The infeasible candidates counted by [`Infeasible::reason`], most frequent first (ties in
/// the order of the reasons' names).
pub fn infeasible_counts(evaluations: &[Evaluation]) -> Vec<(&'static str, usize)> {
    let mut counts: std::collections::BTreeMap<&'static str, usize> = Default::default();
    for reason in evaluations.iter().filter_map(|e| e.infeasible.as_ref()) {
        *counts.entry(reason.reason()).or_default() += 1;
    }
    let mut counts: Vec<_> = counts.into_iter().collect();
    counts.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
    counts
}

/// The positions of the axes on whose first or last value `values` lies, among axes of 3
/// values or more: there a better layout may lie beyond the grid.
pub fn on_edge(axes: &[LayoutAxis], values: &[f64]) -> Vec<usize> {
    (0..axes.len().min(values.len()))
        .filter(|&k| {
            let (axis, value) = (&axes[k].values, Some(&values[k]));
            axis.len() >= 3 && (axis.first() == value || axis.last() == value)
        })
        .collect()
}

impl Evaluation {
    /// The score: the smallest `sigma_min` of any arm, for a feasible candidate.
    pub fn score(&self) -> Option<f64> {
        match (&self.infeasible, &self.sigma_min) {
            (None, Some(s)) => s.iter().copied().reduce(f64::min),
            _ => None,
        }
    }
}

/// Plans `task` with its arms' bases at `bases` (newton mode, `steps` steps) and checks the
/// joint limits.
pub fn evaluate(
    task: &Task,
    bases: &[Isometry3<f64>],
    steps: usize,
    values: Vec<f64>,
) -> Evaluation {
    let infeasible = |reason: Infeasible| Evaluation {
        values: values.clone(),
        sigma_min: None,
        infeasible: Some(reason),
    };
    let arms = task
        .system
        .arms()
        .iter()
        .zip(bases)
        .map(|(arm, base)| {
            let mut arm = arm.clone();
            arm.world_from_base = *base;
            arm
        })
        .collect();
    let grasps = (0..task.system.len())
        .map(|i| *task.system.master_grasp_from_grasp(i))
        .collect();
    let system = match CooperativeSystem::new(arms, task.system.master(), grasps) {
        Ok(system) => system,
        Err(e) => return infeasible(e.into()),
    };
    let config = PlannerConfig {
        // The check below reports limits crossed with their instant; the planner need not stop.
        check_joint_limits: false,
        ..task.config
    };
    // The task with the bases moved: its collision check moves with them.
    let moved = Task {
        system,
        ..task.clone()
    };
    let run = Run {
        steps,
        mode: Mode::Newton,
    };
    match moved.plan_with(run, &config, &mut ()) {
        Err(e) => infeasible(Infeasible::Plan(e)),
        Ok(run) => {
            let limit = run.limits.first_violation().map(|v| Infeasible::Limit {
                arm: task.arms[v.arm].name.clone(),
                joint: v.joint,
                kind: v.kind,
                t: v.t,
            });
            let collision = || {
                let c = run.collisions.as_ref()?.collisions.first()?;
                Some(Infeasible::Collision {
                    a: c.a.clone(),
                    b: c.b.clone(),
                    t: c.t_first,
                    depth: c.depth_max,
                })
            };
            Evaluation {
                values: values.clone(),
                infeasible: limit.or_else(collision),
                sigma_min: Some(run.summary.sigma_min),
            }
        }
    }
}

/// Every candidate of the grid, evaluated on rayon's threads (`progress` is called once per
/// candidate done), in grid order.
pub fn search(
    task: &Task,
    axes: &[LayoutAxis],
    steps: usize,
    progress: &(dyn Fn() + Sync),
) -> Vec<Evaluation> {
    use rayon::prelude::*;
    (0..candidate_count(axes))
        .into_par_iter()
        .map(|index| {
            let values = candidate(axes, index);
            let evaluation = evaluate(task, &bases(task, axes, &values), steps, values);
            progress();
            evaluation
        })
        .collect()
}

/// The indices of the feasible candidates, best first (a higher score; equal scores in grid
/// order).
pub fn ranking(evaluations: &[Evaluation]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..evaluations.len())
        .filter(|&i| evaluations[i].score().is_some())
        .collect();
    order.sort_by(|&a, &b| {
        let (sa, sb) = (evaluations[a].score(), evaluations[b].score());
        sb.partial_cmp(&sa)
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(a.cmp(&b))
    });
    order
}

//! Layout search (issue "Beyond the paper", point 8): the slaves' base placements that keep the
//! arms best conditioned along the task's motion, subject to feasibility.
//!
//! The paper picks its layout (h, b) by hand and says it "must be carefully selected". Here a
//! grid of placements is searched: each candidate moves the slaves' bases (the object, its
//! grasps and its motion stay), plans the task in newton mode and checks every joint's limits
//! ([`coop_planner::LimitCheck`]); a feasible candidate scores the smallest `sigma_min` of any arm
//! anywhere along the path (exact SVDs at each arm's lowest point). Candidates are independent
//! and run on rayon's threads; results come back in grid order, so the ranking is the same on any
//! number of threads (there is no randomness to seed).

use coop_grasp::CooperativeSystem;
use coop_planner::{LimitCheck, Mode, plan};
use coop_se3::{Isometry3, UnitQuaternion};

use crate::task::Task;

/// One searched coordinate.
#[derive(Clone, Debug, PartialEq)]
pub enum LayoutKey {
    /// The paper's `h`: every slave's base x (m, world).
    H,
    /// The paper's `b`: every slave's base |y| (m, world), each keeping its side.
    B,
    /// One arm's base x (m, world).
    X(usize),
    /// One arm's base y (m, world).
    Y(usize),
    /// One arm's base yaw about the world z axis (deg), roll and pitch kept.
    YawDeg(usize),
}

/// A coordinate and the values it takes.
#[derive(Clone, Debug, PartialEq)]
pub struct LayoutAxis {
    /// Its name as given (`h`, `b`, `R2.x`, `R2.y`, `R2.yaw_deg`).
    pub name: String,
    /// Which coordinate.
    pub key: LayoutKey,
    /// Its values, in order.
    pub values: Vec<f64>,
}

/// The most candidates one search runs.
pub const MAX_CANDIDATES: usize = 100_000;

/// Parses a grid, `KEY=START:STOP:COUNT` items separated by commas (COUNT values evenly from
/// START to STOP; COUNT = 1 takes START), KEY one of `h`, `b`, `ARM.x`, `ARM.y`, `ARM.yaw_deg`.
/// The message of an error names the item at fault.
pub fn parse_grid(task: &Task, text: &str) -> Result<Vec<LayoutAxis>, String> {
    let mut axes: Vec<LayoutAxis> = Vec::new();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (name, range) = item
            .split_once('=')
            .ok_or_else(|| format!("`{item}`: expected KEY=START:STOP:COUNT"))?;
        let name = name.trim();
        let key = match name {
            "h" => LayoutKey::H,
            "b" => LayoutKey::B,
            _ => {
                let (arm, coordinate) = name.rsplit_once('.').ok_or_else(|| {
                    format!("`{name}`: unknown key (expected h, b, ARM.x, ARM.y or ARM.yaw_deg)")
                })?;
                let index = task
                    .arms
                    .iter()
                    .position(|a| a.name == arm)
                    .ok_or_else(|| format!("`{name}`: no arm is called `{arm}`"))?;
                match coordinate {
                    "x" => LayoutKey::X(index),
                    "y" => LayoutKey::Y(index),
                    "yaw_deg" => LayoutKey::YawDeg(index),
                    other => {
                        return Err(format!(
                            "`{name}`: unknown coordinate `{other}` (expected x, y or yaw_deg)"
                        ));
                    }
                }
            }
        };
        let parts: Vec<&str> = range.split(':').map(str::trim).collect();
        let [start, stop, count] = parts.as_slice() else {
            return Err(format!("`{item}`: expected KEY=START:STOP:COUNT"));
        };
        let number = |s: &str| {
            s.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("`{item}`: `{s}` is not a finite number"))
        };
        let (start, stop) = (number(start)?, number(stop)?);
        let count: usize =
            count.parse().ok().filter(|&c| c >= 1).ok_or_else(|| {
                format!("`{item}`: the count `{count}` must be a whole number >= 1")
            })?;
        let values = (0..count)
            .map(|k| {
                if count == 1 {
                    start
                } else {
                    start + (stop - start) * k as f64 / (count - 1) as f64
                }
            })
            .collect();
        if axes.iter().any(|a| a.key == key) {
            return Err(format!("`{name}` is given twice"));
        }
        axes.push(LayoutAxis {
            name: name.to_owned(),
            key,
            values,
        });
    }
    if axes.is_empty() {
        return Err("the grid is empty: give at least one KEY=START:STOP:COUNT".into());
    }
    let candidates = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.values.len()));
    match candidates {
        Some(n) if n <= MAX_CANDIDATES => Ok(axes),
        _ => Err(format!(
            "the grid has more than {MAX_CANDIDATES} candidates; use fewer values"
        )),
    }
}

/// The values of candidate `index` of the grid (the last axis varies fastest).
pub fn candidate(axes: &[LayoutAxis], mut index: usize) -> Vec<f64> {
    let mut values = vec![0.0; axes.len()];
    for (value, axis) in values.iter_mut().zip(axes).rev() {
        *value = axis.values[index % axis.values.len()];
        index /= axis.values.len();
    }
    values
}

/// The number of candidates of the grid.
pub fn candidate_count(axes: &[LayoutAxis]) -> usize {
    axes.iter().map(|a| a.values.len()).product()
}

/// Every arm's base in the world for the candidate `values` of `axes`.
pub fn bases(task: &Task, axes: &[LayoutAxis], values: &[f64]) -> Vec<Isometry3<f64>> {
    let master = task.system.master();
    let mut bases: Vec<Isometry3<f64>> = task
        .system
        .arms()
        .iter()
        .map(|a| a.world_from_base)
        .collect();
    for (axis, &value) in axes.iter().zip(values) {
        let slaves = (0..bases.len()).filter(|&i| i != master);
        match axis.key {
            LayoutKey::H => slaves.for_each(|i| bases[i].translation.x = value),
            LayoutKey::B => slaves.for_each(|i| {
                let y = bases[i].translation.y;
                bases[i].translation.y = if y < 0.0 { -value } else { value };
            }),
            LayoutKey::X(i) => bases[i].translation.x = value,
            LayoutKey::Y(i) => bases[i].translation.y = value,
            LayoutKey::YawDeg(i) => {
                let (roll, pitch, _) = bases[i].rotation.euler_angles();
                bases[i].rotation =
                    UnitQuaternion::from_euler_angles(roll, pitch, value.to_radians());
            }
        }
    }
    bases
}

/// How one candidate did.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Its coordinates, one per axis.
    pub values: Vec<f64>,
    /// Each arm's smallest `sigma_min` along the path (exact), when the plan ran.
    pub sigma_min: Option<Vec<f64>>,
    /// Why it is not feasible (unreachable, singular, a limit crossed), or `None`.
    pub infeasible: Option<String>,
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
    let infeasible = |reason: String| Evaluation {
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
        Err(e) => return infeasible(e.to_string()),
    };
    let mut settings = task.settings(steps, Mode::Newton);
    // The check below reports limits crossed with their instant; the planner need not stop.
    settings.check_joint_limits = false;
    let mut check = LimitCheck::new(&system);
    match plan(&system, &task.motion, &task.initial, &settings, &mut check) {
        Err(e) => infeasible(e.to_string()),
        Ok(summary) => Evaluation {
            values: values.clone(),
            infeasible: check.first_violation().map(|v| {
                format!(
                    "arm `{}` joint {} {} limit at t = {:.3} s",
                    task.arms[v.arm].name,
                    v.joint,
                    v.kind.as_str(),
                    v.t
                )
            }),
            sigma_min: Some(summary.sigma_min),
        },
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

/// `base = { xyz = [..], rpy_deg = [..] }` as a TOML inline table for `pose`.
pub fn pose_table(pose: &Isometry3<f64>) -> toml::Table {
    let t = pose.translation.vector;
    let (roll, pitch, yaw) = pose.rotation.euler_angles();
    // Rounded to a micrometre and a micro-degree: the grid's own values print as given.
    // (`+ 0.0` turns a rounded -0 into 0.)
    let round = |x: f64, scale: f64| (x * scale).round() / scale + 0.0;
    let mut table = toml::Table::new();
    table.insert(
        "xyz".into(),
        toml::Value::Array(
            t.iter()
                .map(|&x| toml::Value::Float(round(x, 1e6)))
                .collect(),
        ),
    );
    table.insert(
        "rpy_deg".into(),
        toml::Value::Array(
            [roll, pitch, yaw]
                .iter()
                .map(|&a| toml::Value::Float(round(a.to_degrees(), 1e6)))
                .collect(),
        ),
    );
    table
}

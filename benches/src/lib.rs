//! Shared fixtures of coop's benches: a small seeded generator and joint configurations drawn
//! from it, so every bench run (and every machine) times the same inputs.
//!
//! ```
//! use coop_bench::fixtures;
//! let model = coop_kinematics::robots::rx90l();
//! let qs = fixtures::configurations(&model, 8, 1);
//! assert_eq!(qs.len(), 8);
//! assert!(qs.iter().all(|q| model.within_limits(q)));
//! assert_eq!(qs, fixtures::configurations(&model, 8, 1));
//! ```

#![deny(missing_docs)]

/// The workspace's one seeded generator (SplitMix64), shared with the tests.
pub use coop_testkit::SplitMix64;

/// Seeded joint configurations.
pub mod fixtures {
    use coop_kinematics::{ArmModel, ArmWorkspace};

    use crate::SplitMix64;

    /// Where an unbounded (continuous) joint is sampled: `[-pi, pi]` for a revolute joint, and
    /// the same number in metres for a prismatic one.
    pub const UNBOUNDED_RANGE: f64 = std::f64::consts::PI;

    /// One configuration of `model` from `rng`: each joint uniform inside its position limits
    /// (an infinite limit is replaced by `-+UNBOUNDED_RANGE`).
    pub fn configuration(model: &ArmModel, rng: &mut SplitMix64) -> Vec<f64> {
        model
            .joints()
            .iter()
            .map(|joint| {
                let lower = joint.limits.lower.max(-UNBOUNDED_RANGE);
                let upper = joint.limits.upper.min(UNBOUNDED_RANGE);
                rng.uniform(lower, upper)
            })
            .collect()
    }

    /// `count` configurations of `model` ([`configuration`]) from generator seed `seed`. The
    /// same seed gives the same configurations.
    pub fn configurations(model: &ArmModel, count: usize, seed: u64) -> Vec<Vec<f64>> {
        let mut rng = SplitMix64::new(seed);
        (0..count).map(|_| configuration(model, &mut rng)).collect()
    }

    /// Like [`configurations`], but keeps only configurations whose body Jacobian has its
    /// smallest singular value at least `sigma_min` (lengths in metres): inputs for the
    /// differential step that stay away from singularities. Draws until `count` are found.
    ///
    /// # Panics
    ///
    /// If fewer than `count` turn up in `1000 * count` draws (`sigma_min` too large for the arm).
    pub fn well_conditioned_configurations(
        model: &ArmModel,
        count: usize,
        seed: u64,
        sigma_min: f64,
    ) -> Vec<Vec<f64>> {
        let mut rng = SplitMix64::new(seed);
        let mut ws = ArmWorkspace::new(model);
        let mut found = Vec::with_capacity(count);
        for _ in 0..1000 * count.max(1) {
            if found.len() == count {
                break;
            }
            let q = configuration(model, &mut rng);
            if model
                .conditioning(&mut ws, &q)
                .is_ok_and(|c| c.sigma_min() >= sigma_min)
            {
                found.push(q);
            }
        }
        assert!(
            found.len() == count,
            "only {} of {count} configurations of `{}` with sigma_min >= {sigma_min}",
            found.len(),
            model.name()
        );
        found
    }
}

/// Arms walking a smooth path, as an arm does in a plan: the fixture of the per-arm step benches
/// (`arm_step`, `arm_split`).
pub mod paths {
    use coop_kinematics::ArmModel;
    use coop_planner::ArmStepper;
    use coop_se3::{Isometry3, Twist, Vector3, adjoint};

    use crate::fixtures;

    /// Segments one way before a path turns back.
    pub const LEG: usize = 200;

    /// Arms (distinct paths) of the per-arm benches, the seed they are drawn with, and the
    /// smallest `sigma_min` along every path.
    pub const CONFIGURATIONS: usize = 64;
    /// See [`CONFIGURATIONS`].
    pub const SEED: u64 = 0x00C0_0FEE;
    /// See [`CONFIGURATIONS`].
    pub const SIGMA_MIN: f64 = 0.05;
    /// The planner's defaults (`PlannerConfig`): the accuracy of `sigma_min` and the
    /// singularity threshold.
    pub const SIGMA_TOLERANCE: f64 = 0.02;
    /// See [`SIGMA_TOLERANCE`].
    pub const MIN_SIGMA: f64 = 1e-4;

    /// A segment's twist of the paper example's size at N = 1000: 0.3 mm and 0.04 deg.
    pub fn segment() -> Twist {
        Twist::new(
            Vector3::new(1.5e-4, -1.5e-4, 2.0e-4),
            Vector3::new(4.0e-4, 3.0e-4, -4.5e-4),
        )
    }

    /// A grasp offset as in the paper example: eq. (18)'s adjoint is not the identity.
    pub fn tool_from_grasp() -> Isometry3<f64> {
        Isometry3::new(Vector3::new(0.0, 0.1, 0.05), Vector3::z() * 0.3)
    }

    /// The open-loop twist of a segment in the tool frame (eq. 18).
    pub fn tool_segment() -> Twist {
        Twist::from_vector6(&(adjoint(&tool_from_grasp()) * segment().to_vector6()))
    }

    /// The first `count` seeded configurations ([`fixtures::well_conditioned_configurations`],
    /// `seed`, `sigma_min`) whose path (`LEG` segments of [`tool_segment`], which every mode of
    /// the benches follows and then retraces) keeps `sigma_min >= sigma_min` at every step (exact
    /// SVD), and how many draws were skipped. Filtering the start alone (as before 2026-12-15)
    /// let a few paths pass near a singularity, where the conditioning check takes exact SVDs:
    /// the benches measured that, not the step along a well-conditioned path they are for (the
    /// PUMA's closed-loop step read 400 ns against the RX-90L's 250).
    ///
    /// # Panics
    ///
    /// If fewer than `count` of `4 count` draws qualify.
    pub fn well_conditioned_paths(
        model: &ArmModel,
        count: usize,
        seed: u64,
        sigma_min: f64,
    ) -> (Vec<Vec<f64>>, usize) {
        let xi = tool_segment();
        let mut skipped = 0;
        let mut stays_conditioned = |q: &Vec<f64>| {
            let Ok((mut arm, _)) = ArmStepper::new(model, q) else {
                return false;
            };
            let stays = (0..LEG).all(|_| {
                arm.step(&xi).is_ok()
                    && ArmStepper::exact_sigma_min(model, arm.q()).is_ok_and(|s| s >= sigma_min)
            });
            skipped += usize::from(!stays);
            stays
        };
        let kept: Vec<Vec<f64>> =
            fixtures::well_conditioned_configurations(model, 4 * count, seed, sigma_min)
                .into_iter()
                .filter(|q| stays_conditioned(q))
                .take(count)
                .collect();
        assert_eq!(
            kept.len(),
            count,
            "too few well-conditioned paths for `{}`",
            model.name()
        );
        (kept, skipped)
    }

    /// Steppers at `configurations`.
    ///
    /// # Panics
    ///
    /// If a configuration is not a valid start (not one of [`well_conditioned_paths`]).
    pub fn steppers<'a>(model: &'a ArmModel, configurations: &[Vec<f64>]) -> Vec<ArmStepper<'a>> {
        configurations
            .iter()
            .map(|q| {
                ArmStepper::new(model, q)
                    .expect("a well-conditioned configuration")
                    .0
            })
            .collect()
    }

    /// Whether step `k` of an arm's walk goes forward (+1) or back (-1): `LEG` of each.
    pub fn direction(k: usize) -> f64 {
        if (k / LEG).is_multiple_of(2) {
            1.0
        } else {
            -1.0
        }
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        #[test]
        fn the_benches_use_the_planners_default_conditioning_settings() {
            let defaults = coop_planner::PlannerConfig::default();
            assert_eq!(SIGMA_TOLERANCE, defaults.sigma_tolerance);
            assert_eq!(MIN_SIGMA, defaults.min_sigma);
        }

        #[test]
        fn a_walk_turns_back_every_leg() {
            assert_eq!(direction(0), 1.0);
            assert_eq!(direction(LEG - 1), 1.0);
            assert_eq!(direction(LEG), -1.0);
            assert_eq!(direction(2 * LEG), 1.0);
        }
    }
}

/// The paper's Sec. 4 example (three RX-90L arms carrying one object) as the planner's inputs,
/// and one whole plan of it: the fixture of the plan benches and of the step-count sweep.
pub mod paper {
    use coop::task::Task;
    use coop_planner::{Mode, PlanError, Run, RunSummary, plan};

    /// The largest N of the plan benches and of the sweep.
    pub const SWEEP_LARGEST: usize = 100_000;

    /// Step counts N the plan benches time (criterion), those of the issue's sweep.
    pub const BENCH_STEPS: [usize; 5] = [40, 400, 1000, 10_000, SWEEP_LARGEST];

    /// The paper task, with its robots embedded in the library.
    ///
    /// # Panics
    ///
    /// If the embedded task does not resolve (a broken build, not an input error).
    pub fn task() -> Task {
        Task::paper_example().expect("the embedded paper task resolves")
    }

    /// One whole plan of `task` with `steps` steps in `mode`, visiting nothing.
    pub fn plan_once(task: &Task, steps: usize, mode: Mode) -> Result<RunSummary, PlanError> {
        plan(&task.problem(), Run { steps, mode }, &task.config, &mut ())
    }
}

/// The ring tasks of `coop generate ring --arms M` (M RX-90L around a round table carrying a
/// disc): the fixture of the arm-count benches and of the sweep's arm-count table.
pub mod ring {
    use std::path::Path;

    use coop::task::Task;
    use coop_planner::{MetricPairs, Mode};

    /// The arm counts M timed.
    pub const ARMS: [usize; 6] = [2, 3, 4, 8, 16, 64];

    /// The step count of every ring plan.
    pub const STEPS: usize = 400;

    /// The modes timed on the rings.
    pub const MODES: [Mode; 2] = [Mode::OpenLoop, Mode::Newton];

    /// The ring task with `arms` arms, as `coop generate ring --arms M` writes it (its robot
    /// file resolved in the repository's `tasks/`), summing the metrics over `pairs`.
    ///
    /// # Errors
    ///
    /// The generator's or the task reader's message (an arm count the generator refuses).
    pub fn task(arms: usize, pairs: MetricPairs) -> Result<Task, String> {
        let text = coop::generate::ring_task(arms, None).map_err(|e| e.to_string())?;
        let tasks = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tasks");
        let mut task = Task::from_toml_str(&text, &tasks).map_err(|e| e.to_string())?;
        task.config.metric_pairs = pairs;
        Ok(task)
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        #[test]
        fn every_ring_plans_in_both_modes() {
            for arms in [ARMS[0], ARMS[ARMS.len() - 1]] {
                let task = task(arms, MetricPairs::Master).expect("a ring task");
                assert_eq!(task.system.len(), arms);
                for mode in MODES {
                    let summary = crate::paper::plan_once(&task, STEPS, mode).expect("a plan");
                    let eps_p = summary.metrics.eps_p.max;
                    println!("{arms} arms, {mode}: eps_p {eps_p:e} m");
                    // Newton at rounding level; the open loop drifts (more on the larger
                    // rings, whose disc is larger), but stays finite.
                    let bound = if mode == Mode::Newton { 1e-9 } else { 0.1 };
                    assert!(eps_p < bound, "{arms} arms, {mode}: {eps_p:e}");
                }
            }
        }
    }
}

/// Reachable targets for the IK benches: tool poses of seeded configurations, each with a seed
/// near its configuration for the numeric IK.
pub mod ik_targets {
    use coop_kinematics::{ArmModel, ArmWorkspace};
    use coop_se3::Isometry3;

    use crate::{SplitMix64, fixtures};

    /// One IK problem: the tool pose of `q`, and `seed`, `q` moved by up to `perturbation` per
    /// joint (clamped into the limits).
    #[derive(Clone, Debug)]
    pub struct Target {
        /// `base_from_tool(q)`.
        pub base_from_tool: Isometry3<f64>,
        /// The configuration that reaches it.
        pub q: [f64; 6],
        /// A nearby start for the numeric IK (and a reference for the nearest solution).
        pub seed: [f64; 6],
    }

    /// `count` targets of the 6-joint `model` from well-conditioned configurations
    /// ([`fixtures::well_conditioned_configurations`], smallest singular value `sigma_min`),
    /// seeds moved by up to `perturbation` rad per joint. The same arguments give the same
    /// targets.
    ///
    /// # Panics
    ///
    /// If the arm does not have 6 joints, or as [`fixtures::well_conditioned_configurations`].
    pub fn targets(
        model: &ArmModel,
        count: usize,
        seed: u64,
        sigma_min: f64,
        perturbation: f64,
    ) -> Vec<Target> {
        let mut ws = ArmWorkspace::new(model);
        let mut rng = SplitMix64::new(seed ^ 0x5EED);
        fixtures::well_conditioned_configurations(model, count, seed, sigma_min)
            .into_iter()
            .map(|q| {
                let q: [f64; 6] = q.try_into().expect("a 6-joint arm");
                let base_from_tool = model.forward_kinematics(&mut ws, &q).expect("valid q");
                let seed = std::array::from_fn(|k| {
                    let limits = &model.joints()[k].limits;
                    limits.clamp(q[k] + rng.uniform(-perturbation, perturbation))
                });
                Target {
                    base_from_tool,
                    q,
                    seed,
                }
            })
            .collect()
    }
}

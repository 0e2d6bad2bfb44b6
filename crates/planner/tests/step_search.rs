//! `smallest_steps_for_eps_p` on the paper's Sec. 4 example: the N it returns meets the eps_p
//! target and the joint-step floor, and N - 1 misses one of them.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use common::paper_system;
use coop_planner::{
    InitialConfiguration, Mode, PlanCollector, PlanError, PlannerConfig, Problem, Run, RunSummary,
    plan, smallest_steps_for_eps_p,
};

/// The plan of the paper example with `steps` steps in `mode` under `config`, and its largest
/// joint increment of one step, read off the collected instants.
fn planned(mode: Mode, steps: usize, config: &PlannerConfig) -> (RunSummary, f64) {
    let (system, motion) = paper_system();
    let initial = vec![InitialConfiguration::Branch("right-up-noflip".parse().unwrap()); 3];
    let problem = Problem {
        system: &system,
        motion: &motion,
        initial: &initial,
    };
    let mut collector = PlanCollector::default();
    let summary = plan(&problem, Run { steps, mode }, config, &mut collector).unwrap();
    let steps = &collector.plan().steps;
    let largest = steps
        .windows(2)
        .flat_map(|w| w[1].q.iter().zip(&w[0].q))
        .flat_map(|(after, before)| after.iter().zip(before).map(|(b, a)| (b - a).abs()))
        .fold(0.0, f64::max);
    (summary, largest)
}

/// The search on the paper example.
fn search(
    mode: Mode,
    config: &PlannerConfig,
    target: f64,
) -> Result<coop_planner::SmallestSteps, PlanError> {
    let (system, motion) = paper_system();
    let initial = vec![InitialConfiguration::Branch("right-up-noflip".parse().unwrap()); 3];
    let problem = Problem {
        system: &system,
        motion: &motion,
        initial: &initial,
    };
    smallest_steps_for_eps_p(&problem, mode, config, target)
}

#[test]
fn the_smallest_n_meets_the_target_and_the_floor_and_one_less_does_not() {
    // Issue 4, point 6; issue 20, item 9. The open and closed loops are held by their eps_p
    // targets here, Newton (at rounding level from N = 1) by the joint-step floor alone.
    let config = PlannerConfig::default();
    for (mode, target) in [
        (Mode::OpenLoop, 1e-3),
        (Mode::OpenLoopRk2, 1e-6),
        (Mode::ClosedLoop, 1e-5),
        (Mode::Newton, 1e-4),
    ] {
        let found = search(mode, &config, target).unwrap();
        let n = found.steps;
        let (summary, largest) = planned(mode, n, &config);
        assert_eq!(
            found.summary, summary,
            "{mode}: the summary is that of the N returned"
        );
        assert_eq!(found.largest_joint_step, largest, "{mode}: N = {n}");
        assert!(summary.metrics.eps_p.max <= target, "{mode}: N = {n}");
        assert!(
            largest <= config.max_joint_step,
            "{mode}: N = {n}, {largest} rad"
        );
        let (fewer, fewer_largest) = planned(mode, n - 1, &config);
        assert!(
            fewer.metrics.eps_p.max > target || fewer_largest > config.max_joint_step,
            "{mode}: N - 1 = {} meets both",
            n - 1
        );
    }
    // Newton's eps_p meets 1e-4 m at two instants: the floor alone sets its N.
    assert!(planned(Mode::Newton, 1, &config).0.metrics.eps_p.max <= 1e-4);
    // A looser floor lets it take fewer steps.
    let loose = PlannerConfig {
        max_joint_step: 4.0 * config.max_joint_step,
        ..config
    };
    let coarse = search(Mode::Newton, &loose, 1e-4).unwrap().steps;
    assert!(coarse < search(Mode::Newton, &config, 1e-4).unwrap().steps);
}

#[test]
fn a_target_or_floor_that_is_not_a_positive_number_is_refused_by_name() {
    let config = PlannerConfig::default();
    for bad in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            search(Mode::OpenLoop, &config, bad),
            Err(PlanError::InvalidEpsPTarget { .. })
        ));
        let floor = PlannerConfig {
            max_joint_step: bad,
            ..config
        };
        assert!(matches!(
            search(Mode::OpenLoop, &floor, 1e-3),
            Err(PlanError::InvalidConfig {
                field: "max_joint_step",
                ..
            })
        ));
    }
}

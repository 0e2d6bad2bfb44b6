//! Two 7-joint arms (Franka Emika Panda, robots/panda.urdf) carrying a tray,
//! tasks/two-pandas-tray.toml (issue "Beyond the paper", point 7): newton mode keeps the grasp
//! exact, no joint leaves its range, and the null-space term keeps the joints nearer the middle
//! of their ranges than the bare least-norm rates.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use common::*;
use coop::planner::{LimitCheck, Mode, PlanCollector, RunSummary};
use coop::task::Task;

fn tray() -> Task {
    repo_task("two-pandas-tray")
}

/// `H(q) = 1/2 sum_j ((q_j - c_j) / r_j)^2` over both arms: 0 with every joint at the middle of
/// its range, 1/2 per joint at a limit.
fn distance_from_the_middle(task: &Task, q: &[coop::planner::Joints]) -> f64 {
    task.system
        .arms()
        .iter()
        .zip(q)
        .flat_map(|(arm, q)| arm.model.joints().iter().zip(q.iter()))
        .map(|(joint, &q)| {
            let (lo, hi) = (joint.limits.lower, joint.limits.upper);
            (2.0 * (q - 0.5 * (lo + hi)) / (hi - lo)).powi(2) / 2.0
        })
        .sum()
}

fn run(task: &Task, mode: Mode, n: usize, gain: f64) -> (RunSummary, PlanCollector, LimitCheck) {
    let mut task = task.clone();
    task.config.null_space_gain = gain;
    plan_and_check(&task, n, mode)
}

#[test]
fn two_pandas_carry_the_tray_exactly_within_their_limits() {
    let task = tray();
    assert!(task.system.arms().iter().all(|a| a.model.dof() == 7));
    for n in [40, 400, 1000] {
        let (summary, collector, limits) = run(&task, Mode::Newton, n, 10.0);
        let steps = &collector.plan().steps;
        assert_eq!(steps.len(), n + 1);
        // The acceptance figure: eps_p <= 1e-9 m at every instant.
        assert!(
            summary.metrics.eps_p.max <= 1e-9,
            "N = {n}: {:e}",
            summary.metrics.eps_p.max
        );
        assert!(summary.metrics.eps_o.max <= 1e-9, "N = {n}");
        assert!(
            limits.first_violation().is_none(),
            "N = {n}: {:?}",
            limits.first_violation()
        );
        assert!(steps.iter().all(|s| s.q.iter().all(|q| q.len() == 7)));
        assert!(
            summary.sigma_min.iter().all(|&s| s > 0.1),
            "{:?}",
            summary.sigma_min
        );
    }
}

#[test]
fn the_null_space_term_keeps_the_joints_nearer_the_middle() {
    let task = tray();
    let n = 400;
    let gain = coop::planner::PlannerConfig::default().null_space_gain;
    let (with, with_plan, _) = run(&task, Mode::Newton, n, gain);
    let (without, without_plan, _) = run(&task, Mode::Newton, n, 0.0);
    // Both track the same tool poses (the null space does not move the tools).
    for summary in [&with, &without] {
        assert!(summary.metrics.eps_p.max <= 1e-9);
        assert!(summary.metrics.master_position_error.max <= 1e-9);
    }
    let end = |c: &PlanCollector| distance_from_the_middle(&task, &c.plan().steps[n].q);
    let start = distance_from_the_middle(&task, &with_plan.plan().steps[0].q);
    let (h_with, h_without) = (end(&with_plan), end(&without_plan));
    eprintln!("H: {start} at t = 0; at t_f {h_with} with the term, {h_without} without");
    assert!(
        h_with < h_without,
        "H with the term {h_with}, without {h_without}"
    );
    // In the open-loop modes too; the term only acts on redundant arms.
    let (_, open, _) = run(&task, Mode::OpenLoop, n, gain);
    let (_, bare, _) = run(&task, Mode::OpenLoop, n, 0.0);
    assert!(end(&open) < end(&bare));
}

#[test]
fn the_cli_plans_checks_and_draws_seven_joint_arms() {
    let json = json(&coop(&[
        "plan",
        "tasks/two-pandas-tray.toml",
        "--steps",
        "400",
        "--mode",
        "newton",
        "--json",
    ]));
    let run = &json["runs"][0];
    assert!(run["eps_p_max_m"].as_f64().unwrap() <= 1e-9, "{run}");
    assert_eq!(run["within_limits"], true);
    stdout(&coop(&[
        "check",
        "tasks/two-pandas-tray.toml",
        "--mode",
        "newton",
    ]));
    // The report: seven joint curves per arm, nine points (base, 7 joints, tool) per arm and
    // frame in the 3D view.
    let dir = scratch("redundant-report");
    stdout(&coop(&[
        "report",
        "tasks/two-pandas-tray.toml",
        "--steps",
        "40",
        "--mode",
        "newton",
        "--out",
        dir.to_str().unwrap(),
    ]));
    let joints = std::fs::read_to_string(dir.join("joints-P2.svg")).unwrap();
    assert_eq!(curves(&joints), 7);
    let labels = texts(&joints);
    for j in 1..=7 {
        assert!(labels.contains(&format!("q{j}")), "q{j}: {labels:?}");
    }
    assert!(!labels.contains(&"q8".to_owned()));
    let scene = scene(&std::fs::read_to_string(dir.join("report.html")).unwrap());
    for frame in scene["frames"].as_array().unwrap() {
        for arm in frame["points"].as_array().unwrap() {
            assert_eq!(arm.as_array().unwrap().len(), 3 * 9);
        }
    }
    // The CSV has seven q columns.
    let out = scratch("redundant-csv");
    stdout(&coop(&[
        "plan",
        "tasks/two-pandas-tray.toml",
        "--steps",
        "40",
        "--mode",
        "newton",
        "--out",
        out.to_str().unwrap(),
    ]));
    let csv = std::fs::read_to_string(out.join("trajectory-newton-N40.csv")).unwrap();
    assert!(
        csv.starts_with("step,t,arm,q1,q2,q3,q4,q5,q6,q7\n"),
        "{}",
        &csv[..80]
    );
}

//! Through a wrist singularity (issue "Beyond the paper", point 3): tasks/wrist-singularity.toml
//! turns a bar about R2's wrist centre so that R2's q5 goes from +0.3 to -0.3 rad. With the
//! paper's planner it stops with the typed singularity error; with `singularity = "damped"`
//! damped least squares and the synchronised slowing carry both arms through, newton mode
//! keeps eps_p <= 1e-9 m outside the reported degraded steps, and joint speeds stay bounded.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use common::*;
use coop::planner::{Mode, PlanError};
use coop::task::Task;

fn wrist() -> Task {
    repo_task("wrist-singularity")
}

#[test]
fn without_damping_the_plan_stops_with_the_singularity_error() {
    let mut task = wrist();
    assert!(task.config.damping.is_some(), "the task asks for damping");
    task.config.damping = None;
    let error = task.plan(400, Mode::Newton).unwrap_err();
    match error {
        // Half way: q5 = 0 at step 200 of 400. Newton's predicted start for that instant is
        // on the singularity to working precision; its solve fails, the restart from q_199
        // converges, and the conditioning check at step 200 stops the plan.
        PlanError::Singular {
            arm,
            step,
            sigma_min,
            ..
        } => {
            assert_eq!((arm.as_str(), step), ("R2", 200));
            assert!(sigma_min < 1e-4);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn damped_least_squares_carry_both_arms_through_q5_0() {
    let task = wrist();
    for n in [400, 1000] {
        let (summary, collector, check) = plan_and_check(&task, n, Mode::Newton);
        let steps = &collector.plan().steps;
        // The acceptance figure: every instant outside the degraded steps within 1e-9 m.
        assert!(
            summary.eps_p_max_regular <= 1e-9,
            "N = {n}: {:e}",
            summary.eps_p_max_regular
        );
        // The degraded steps are reported, in order, all R2's (arm 1), with their eps_p.
        let degraded = &summary.degraded;
        assert!(!degraded.is_empty());
        assert!(degraded.windows(2).all(|w| w[0].step < w[1].step));
        assert!(
            degraded
                .iter()
                .all(|d| d.arm == 1 && d.sigma_min < 0.02 && d.lambda > 0.0)
        );
        assert!(degraded.iter().all(|d| d.scale > 0.0 && d.scale < 1.0));
        let largest = degraded.iter().map(|d| d.eps_p).fold(0.0, f64::max);
        assert!(largest.is_finite() && largest <= summary.metrics.eps_p.max);
        // R2 went through the singularity: its q5 changed sign, passing within 1e-3 rad of 0.
        let q5: Vec<f64> = steps.iter().map(|s| s.q[1][4]).collect();
        assert!(
            q5[0] > 0.29 && *q5.last().unwrap() < -0.29,
            "{} .. {}",
            q5[0],
            q5.last().unwrap()
        );
        assert!(q5.iter().any(|q| q.abs() < 1e-3));
        // Slowed, not broken: more steps than N, the same path to its end, joint speeds
        // within their limits (the largest below 20 % of a limit).
        assert_eq!(summary.steps_taken + 1, steps.len());
        assert!(summary.steps_taken > n);
        assert!(summary.duration > task.config.duration);
        let master_end = summary.final_world_from_master_grasp.translation.vector;
        let desired_end = task.motion.world_from_master_grasp(1.0).translation.vector;
        assert!((master_end - desired_end).norm() < 1e-9);
        assert!(
            check.first_violation().is_none(),
            "{:?}",
            check.first_violation()
        );
        let peak = check
            .joints()
            .iter()
            .flatten()
            .filter_map(|j| j.speed_ratio())
            .fold(0.0, f64::max);
        assert!(peak < 0.2, "peak joint speed {peak} of its limit");
        // The slowing is gradual and the plan ends on a whole segment, so the joint
        // accelerations (by differences) stay small too: below 1.5 rad/s^2 on every joint
        // (about 0.9 rad/s^2 at most here; a last step on a fraction of a segment gave 32).
        let accel = check
            .joints()
            .iter()
            .flatten()
            .map(|j| j.peak_acceleration)
            .fold(0.0, f64::max);
        assert!(accel < 1.5, "peak joint acceleration {accel} rad/s^2");
        // Where sigma_min sets the damping and the slowing (below twice the onset) it is the
        // exact value, not a certified bound whose jumps would reach the joint accelerations.
        // Step k reports each arm's sigma_min where the step began, at step k - 1's q.
        let onset = task.config.damping.unwrap().onset;
        let mut compared = 0;
        for (before, step) in steps.iter().zip(&steps[1..]) {
            for (i, arm) in task.system.arms().iter().enumerate() {
                let reported = step.sigma_min[i];
                if reported < 2.0 * onset {
                    let exact =
                        coop::planner::ArmStepper::exact_sigma_min(&arm.model, &before.q[i])
                            .unwrap();
                    assert!(
                        (reported - exact).abs() <= 1e-12 * exact.max(1e-9),
                        "t = {} s: {reported} vs {exact}",
                        step.t
                    );
                    compared += 1;
                }
            }
        }
        assert!(compared > 50, "{compared} steps below twice the onset");
    }
}

#[test]
fn the_cli_reports_the_degraded_steps() {
    let json = json(&coop(&[
        "plan",
        "tasks/wrist-singularity.toml",
        "--steps",
        "400",
        "--mode",
        "newton",
        "--json",
    ]));
    let run = &json["runs"][0];
    assert!(run["eps_p_max_regular_m"].as_f64().unwrap() <= 1e-9);
    assert!(run["eps_p_max_degraded_m"].as_f64().unwrap() >= 0.0);
    let degraded = run["degraded_steps"].as_array().unwrap();
    assert!(!degraded.is_empty());
    assert_eq!(degraded[0]["arm"], "R2");
    assert!(run["steps_taken"].as_u64().unwrap() > 400);
    assert!(run["duration_s"].as_f64().unwrap() > 3.0);
    let text = stdout(&coop(&[
        "plan",
        "tasks/wrist-singularity.toml",
        "--steps",
        "400",
        "--mode",
        "newton",
    ]));
    assert!(text.contains("degraded steps near a singularity"), "{text}");
    // The report covers the whole slowed plan: its last frame is the plan's last instant.
    let dir = scratch("singularity-report");
    stdout(&coop(&[
        "report",
        "tasks/wrist-singularity.toml",
        "--steps",
        "400",
        "--mode",
        "newton",
        "--out",
        dir.to_str().unwrap(),
    ]));
    let scene = scene(&std::fs::read_to_string(dir.join("report.html")).unwrap());
    let frames = scene["frames"].as_array().unwrap();
    let last = frames.last().unwrap()["t"].as_f64().unwrap();
    // Frames reached by degraded steps say so (the page's readout shows it).
    let marked = frames.iter().filter(|f| f["degraded"] == true).count();
    assert!(
        marked > 0 && marked < frames.len(),
        "{marked} of {}",
        frames.len()
    );
    assert_eq!(last, run["duration_s"].as_f64().unwrap());
    let fig6 = texts(&std::fs::read_to_string(dir.join("fig6-snapshots.svg")).unwrap());
    let times: Vec<&String> = fig6.iter().filter(|t| t.ends_with(" s")).collect();
    assert_eq!(times.len(), 13);
    assert_eq!(times[12], &format!("{last:.2} s"));
}

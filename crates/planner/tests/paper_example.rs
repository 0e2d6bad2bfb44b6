//! The paper's Sec. 4 example, built in code: three RX-90L, the 1.80 x 0.80 m plate, +0.30 m
//! along z and 40 deg about the world x axis through A in t_f = 3 s.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use common::paper_system;
use coop_grasp::CooperativeSystem;
use coop_planner::{
    InitialConfiguration, Mode, Motion, PlannerConfig, Problem, Run, RunSummary, StepVisitor, plan,
};
use coop_se3::log_se3;

fn run(mode: Mode, steps: usize) -> RunSummary {
    let (system, motion) = paper_system();
    let branch = "right-up-noflip".parse().unwrap();
    let initial = vec![InitialConfiguration::Branch(branch); 3];
    let config = PlannerConfig {
        duration: 3.0,
        ..PlannerConfig::default()
    };
    plan_with(
        &system,
        &motion,
        &initial,
        Run { steps, mode },
        &config,
        &mut (),
    )
    .unwrap()
}

/// Plans `motion` for `system` from `initial` with `run` and `config`, feeding `visitor`.
fn plan_with(
    system: &CooperativeSystem,
    motion: &Motion,
    initial: &[InitialConfiguration],
    run: Run,
    config: &PlannerConfig,
    visitor: &mut impl StepVisitor,
) -> Result<RunSummary, coop_planner::PlanError> {
    let problem = Problem {
        system,
        motion,
        initial,
    };
    plan(&problem, run, config, visitor)
}

#[test]
fn open_loop_drift_is_below_1_mm_from_400_steps_and_falls_as_1_over_n() {
    let e: Vec<f64> = [40, 400, 1000]
        .iter()
        .map(|&n| run(Mode::OpenLoop, n).metrics.eps_p.max)
        .collect();
    println!("open-loop eps_p max: {e:?}");
    assert!(e[1] < 1e-3 && e[2] < 1e-3, "{e:?}");
    assert!(e[0] > 5.0 * e[1], "{e:?}");
    assert!(e[1] > 2.0 * e[2], "{e:?}");
}

#[test]
fn closed_loop_error_falls_as_1_over_n_squared() {
    let e: Vec<f64> = [40, 400]
        .iter()
        .map(|&n| run(Mode::ClosedLoop, n).metrics.eps_p.max)
        .collect();
    println!("closed-loop eps_p max: {e:?}");
    let order = (e[0] / e[1]).log10();
    assert!(order > 1.7, "order {order}, {e:?}");
}

/// The measured orders `log2(e(N) / e(2N))` of the largest eps_p, N = 40, 80, 160, 320.
fn orders(mode: Mode) -> Vec<f64> {
    let e: Vec<f64> = [40, 80, 160, 320]
        .iter()
        .map(|&n| run(mode, n).metrics.eps_p.max)
        .collect();
    println!("{mode} eps_p max: {e:?}");
    e.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn the_midpoint_and_rk4_open_loops_converge_at_orders_2_and_4() {
    // Issue 4, point 5: each Runge-Kutta stage solves with the Jacobian at its own
    // configuration, so the joint-space integration has the rule's order; eps_p follows it.
    for (mode, expected) in [(Mode::OpenLoopRk2, 2.0), (Mode::OpenLoopRk4, 4.0)] {
        for order in orders(mode) {
            assert!((order - expected).abs() < 0.1, "{mode}: order {order}");
        }
    }
    // and the paper's own open loop is first order.
    for order in orders(Mode::OpenLoop) {
        assert!((order - 1.0).abs() < 0.05, "open-loop: order {order}");
    }
}

#[test]
fn periodic_reinitialisation_restarts_the_open_loop_drift() {
    // Issue 4, point 4: every K instants each arm is re-solved by closed-form IK on the branch
    // nearest its configuration; the drift then only builds up over K steps.
    let (system, motion) = paper_system();
    let branch = "right-up-noflip".parse().unwrap();
    let initial = vec![InitialConfiguration::Branch(branch); 3];
    let with = |reinit_every| {
        let config = PlannerConfig {
            reinit_every,
            ..PlannerConfig::default()
        };
        let run = Run {
            steps: 400,
            mode: Mode::OpenLoop,
        };
        plan_with(&system, &motion, &initial, run, &config, &mut ())
    };
    let free = with(None).unwrap().metrics.eps_p;
    let every_10 = with(Some(10)).unwrap().metrics.eps_p;
    let every_50 = with(Some(50)).unwrap().metrics.eps_p;
    println!(
        "max eps_p: none {}, K = 50 {}, K = 10 {}",
        free.max, every_50.max, every_10.max
    );
    assert!(
        every_50.max < free.max / 5.0,
        "{} vs {}",
        every_50.max,
        free.max
    );
    assert!(
        every_10.max < every_50.max / 3.0,
        "{} vs {}",
        every_10.max,
        every_50.max
    );
    // N = 400 is a multiple of K: the last instant is a fresh IK solution.
    assert!(
        every_10.last < 1e-12 && every_50.last < 1e-12,
        "{}",
        every_10.last
    );
    assert!(free.last > 1e-4);
    assert!(matches!(
        with(Some(0)),
        Err(coop_planner::PlanError::InvalidConfig {
            field: "reinit_every",
            ..
        })
    ));
}

#[test]
fn speeds_scale_as_one_over_t_f_and_the_fastest_t_f_meets_the_limit() {
    // Issue 4, points 1-2: the joint path is the same for every t_f, so one plan gives the
    // smallest t_f for each profile; a plan there has its binding joint at the limit.
    use coop_planner::{LimitCheck, TimeScaling};
    let (system, motion) = paper_system();
    let branch = "right-up-noflip".parse().unwrap();
    let initial = vec![InitialConfiguration::Branch(branch); 3];
    for profile in TimeScaling::ALL {
        let checked = |duration: f64| {
            let config = PlannerConfig {
                duration,
                time_scaling: profile,
                ..PlannerConfig::default()
            };
            let run = Run {
                steps: 200,
                mode: Mode::Newton,
            };
            let mut check = LimitCheck::new(&system);
            plan_with(&system, &motion, &initial, run, &config, &mut check).unwrap();
            check
        };
        let slow = checked(3.0);
        assert!(slow.first_violation().is_none());
        let fastest = slow.fastest_duration(3.0).unwrap();
        let fast = checked(fastest);
        let peak = |c: &LimitCheck| {
            c.joints()
                .iter()
                .flatten()
                .filter_map(|j| j.speed_ratio())
                .fold(0.0, f64::max)
        };
        // The binding joint: at its speed limit, or at its acceleration limit (the RX-90L file
        // has both; accelerations scale as 1 / t_f^2).
        let binding = |c: &LimitCheck| {
            c.joints()
                .iter()
                .flatten()
                .flat_map(|j| [j.speed_ratio(), j.acceleration_ratio().map(f64::sqrt)])
                .flatten()
                .fold(0.0, f64::max)
        };
        assert!(
            (peak(&slow) * 3.0 / fastest - peak(&fast)).abs() < 1e-9,
            "{profile}"
        );
        assert!(
            binding(&fast) <= 1.0 && binding(&fast) > 0.999,
            "{profile}: {}",
            binding(&fast)
        );
        assert!(fast.first_violation().is_none(), "{profile}");
        // 1 % faster crosses a speed or acceleration limit, and the check says which joint and
        // when.
        let too_fast = checked(fastest * 0.99);
        let v = too_fast.first_violation().unwrap();
        assert_ne!(v.kind, coop_planner::LimitKind::Position, "{profile}");
        assert!(v.value.abs() > v.limit && v.t > 0.0 && v.t <= fastest);
    }
}

#[test]
fn the_conditioning_check_certifies_rarely_and_takes_the_svd_only_at_the_start() {
    // docs/performance.md and conditioning.rs quote these counts:
    // cargo test -p coop-planner --test paper_example -- --nocapture conditioning
    let mut fractions = Vec::new();
    for n in [400, 1000, 100_000] {
        let c = run(Mode::OpenLoop, n).conditioning;
        let fraction = c.certificates as f64 / (3 * n) as f64;
        println!(
            "N = {n}: {} certificates ({:.1} % of the arm-steps), {} SVDs",
            c.certificates,
            100.0 * fraction,
            c.svds
        );
        assert_eq!(c.svds, 3, "one SVD per arm, at the start");
        fractions.push(fraction);
    }
    assert!(fractions[0] > fractions[1] && fractions[1] > 50.0 * fractions[2]);
    assert!(fractions[1] < 0.2, "{fractions:?}");
}

#[test]
fn newton_mode_is_exact_to_1e_9() {
    let (_, motion) = paper_system();
    let target = motion.world_from_master_grasp(1.0);
    for n in [40, 400, 1000] {
        let s = run(Mode::Newton, n);
        println!(
            "newton N={n}: eps_p {:e} eps_o {:e}",
            s.metrics.eps_p.max, s.metrics.eps_o.max
        );
        assert!(
            s.metrics.eps_p.max <= 1e-9 && s.metrics.eps_o.max <= 1e-9,
            "{:?}",
            s.metrics
        );
        let miss = log_se3(&(s.final_world_from_master_grasp.inverse() * target));
        assert!(miss.v.norm() <= 1e-9 && miss.w.norm() <= 1e-9);
    }
}

/// Runs the paper example in Newton mode and compares every per-step `sigma_min` with the exact
/// SVD where its step started; returns (largest relative shortfall, exact minimum per arm,
/// the run's reported minimum per arm, how many figures were exact).
fn sigma_min_along_the_plan(
    steps: usize,
    sigma_tolerance: f64,
) -> (f64, Vec<f64>, Vec<f64>, usize) {
    use coop_kinematics::{ArmWorkspace, Frame};
    let (system, motion) = paper_system();
    let branch = "right-up-noflip".parse().unwrap();
    let initial = vec![InitialConfiguration::Branch(branch); 3];
    let config = PlannerConfig {
        sigma_tolerance,
        ..PlannerConfig::default()
    };
    let run = Run {
        steps,
        mode: Mode::Newton,
    };
    let mut workspaces: Vec<_> = system
        .arms()
        .iter()
        .map(|a| ArmWorkspace::new(&a.model))
        .collect();
    let mut previous_q: Option<Vec<coop_planner::Joints>> = None;
    let mut lowest = vec![f64::INFINITY; 3];
    let (mut shortfall, mut exact_count) = (0.0f64, 0);
    let mut check = |view: &coop_planner::StepView<'_>| {
        // sigma_min of an instant is taken where the step that led there started.
        let at: Vec<coop_planner::Joints> = previous_q.clone().unwrap_or_else(|| view.q.to_vec());
        for (i, arm) in system.arms().iter().enumerate() {
            arm.model
                .jacobian(&mut workspaces[i], &at[i], Frame::Body)
                .unwrap();
            let exact = workspaces[i]
                .jacobian()
                .fixed_columns::<6>(0)
                .into_owned()
                .singular_values()
                .min();
            assert!(
                view.sigma_min[i] <= exact * (1.0 + 1e-12),
                "{} above {exact}",
                view.sigma_min[i]
            );
            shortfall = shortfall.max(1.0 - view.sigma_min[i] / exact);
            exact_count += usize::from((view.sigma_min[i] - exact).abs() <= 1e-12);
            lowest[i] = lowest[i].min(exact);
        }
        previous_q = Some(view.q.to_vec());
    };
    let summary = plan_with(&system, &motion, &initial, run, &config, &mut check).unwrap();
    (shortfall, lowest, summary.sigma_min, exact_count)
}

#[test]
fn per_step_sigma_min_is_exact_with_zero_tolerance() {
    let (shortfall, lowest, reported, exact_count) = sigma_min_along_the_plan(200, 0.0);
    assert!(shortfall <= 1e-12, "{shortfall:e}");
    assert_eq!(exact_count, 3 * 201);
    for (r, e) in reported.iter().zip(&lowest) {
        assert!((r - e).abs() <= 1e-12, "{r} vs {e}");
    }
}

#[test]
fn per_step_sigma_min_is_a_lower_bound_within_its_tolerance() {
    let tolerance = 0.02;
    let (shortfall, lowest, reported, exact_count) = sigma_min_along_the_plan(1000, tolerance);
    // at most 2 tolerance sigma_ref below, sigma_ref itself within tolerance of the exact value.
    assert!(
        shortfall <= 2.0 * tolerance * (1.0 + tolerance),
        "{shortfall:e}"
    );
    // the bound saves SVDs: most per-step figures are bounds, not exact values.
    assert!(exact_count < 3 * 1001 / 2, "{exact_count} exact figures");
    for (r, e) in reported.iter().zip(&lowest) {
        assert!(
            *r >= e * (1.0 - 1e-12) && *r <= e * (1.0 + 4.0 * tolerance),
            "{r} vs {e}"
        );
    }
}

#[test]
fn newtons_predictor_leaves_one_iteration_per_instant_and_lands_on_the_closed_form_ik() {
    // Newton mode starts each instant from the quadratic through the last three (predictor.rs):
    // after the first two instants, one corrector iteration reaches the tolerance from N = 400
    // on. Where it lands is the root the closed-form IK gives on the arms' branch, at every
    // instant: the predictor changes where Newton starts, not where it ends.
    use coop_kinematics::ik::SphericalWristIk;
    let (system, motion) = paper_system();
    let branch = "right-up-noflip".parse().unwrap();
    let initial = vec![InitialConfiguration::Branch(branch); 3];
    let solvers: Vec<_> = system
        .arms()
        .iter()
        .map(|a| SphericalWristIk::new(&a.model).unwrap())
        .collect();
    for n in [400, 1000] {
        let run = Run {
            steps: n,
            mode: Mode::Newton,
        };
        let (mut single, mut farthest) = (0, 0.0f64);
        let mut check = |view: &coop_planner::StepView<'_>| {
            single += usize::from(view.iterations == 1);
            for (i, q) in view.q.iter().enumerate() {
                let target = system.desired_base_from_tool(i, view.desired_world_from_master_grasp);
                let ik = solvers[i].solve_branch(&target, branch).unwrap();
                for (a, b) in q.iter().zip(ik.q) {
                    let d = (a - b).rem_euclid(std::f64::consts::TAU);
                    farthest = farthest.max(d.min(std::f64::consts::TAU - d));
                }
            }
        };
        let config = PlannerConfig::default();
        let summary = plan_with(&system, &motion, &initial, run, &config, &mut check).unwrap();
        println!("N = {n}: {single} instants of one iteration, {farthest:e} rad from the IK");
        // Instant 0 has no iteration, instant 1 starts from q_0 and instant 2 from a line.
        assert!(
            single >= n - 2,
            "N = {n}: {single} instants of one iteration"
        );
        assert!(summary.max_iterations <= 3, "{}", summary.max_iterations);
        // Residual 1e-12 over sigma_min 0.13.
        assert!(farthest < 1e-10, "{farthest:e}");
    }
}

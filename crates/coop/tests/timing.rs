//! The optimal timing on the paper task (docs/timing.md): exact path derivatives, TOPP-RA
//! against the `toppra` package, every sample within its limits with a limit active on every
//! stretch, velocities against differences of positions, rigidity between samples.
#![allow(clippy::unwrap_used)]

use coop::Task;
use coop::timed::{TaskTiming, TimingRequest};
use coop::timing::{Interpolation, JointPath, Limits, grid_constraints, toppra};

fn paper() -> Task {
    Task::paper_example().unwrap()
}

fn timed(task: &Task, interpolation: Interpolation) -> TaskTiming {
    task.timed(&TimingRequest {
        interpolation,
        ..TimingRequest::default()
    })
    .unwrap()
}

/// q' and q'' from `J q' = xi` and `J q'' = xi' - J' q'` are the central differences of the
/// exact positions (Newton at s +- h) and of q', at points between the grid's.
#[test]
fn path_derivatives_are_the_differences_of_exact_positions() {
    let task = paper();
    let path = JointPath::new(&task.problem(), &task.config, 200).unwrap();
    let h = 1e-5;
    for s in [0.0123, 0.25, 0.5003, 0.77, 0.9876] {
        let (lo, mid, hi) = (
            path.at(s - h).unwrap(),
            path.at(s).unwrap(),
            path.at(s + h).unwrap(),
        );
        for j in 0..mid.q.len() {
            let dq = (hi.q[j] - lo.q[j]) / (2.0 * h);
            let ddq = (hi.dq[j] - lo.dq[j]) / (2.0 * h);
            let second = (hi.q[j] - 2.0 * mid.q[j] + lo.q[j]) / (h * h);
            assert!(
                (dq - mid.dq[j]).abs() < 1e-8,
                "s = {s} joint {j}: {dq} vs {}",
                mid.dq[j]
            );
            assert!(
                (ddq - mid.ddq[j]).abs() < 1e-7,
                "s = {s} joint {j}: {ddq} vs {}",
                mid.ddq[j]
            );
            assert!((second - mid.ddq[j]).abs() < 1e-4, "s = {s} joint {j}");
        }
    }
}

/// coop's TOPP-RA against the `toppra` package (PyPI, version 0.6.10, seidel solver, its
/// "interpolation" discretization) on the same stacked joint path and limits: the paper task's
/// 18 joints on a grid of 1000 segments, written by `examples/timing_grid.rs` and read by
/// `examples/toppra_check.py` (toppra 0.6.10, numpy 2.4.6): 0.309823297238 s, where coop gives
/// 0.309823286819 s (3.4e-8 apart, relative). The test asks for 1 %, the bound.
#[test]
fn the_optimal_duration_is_toppras() {
    const TOPPRA_DURATION: f64 = 0.309823297238;
    let task = paper();
    let limits = Limits::of_system(&task.system, task.timing.object).unwrap();
    let path = JointPath::new(&task.problem(), &task.config, 1000).unwrap();
    let s: Vec<f64> = path.grid().iter().map(|p| p.s).collect();
    let law = toppra::time_optimal(&s, &grid_constraints(&path, &limits)).unwrap();
    let ratio = law.duration() / TOPPRA_DURATION;
    assert!(
        (ratio - 1.0).abs() < 0.01,
        "coop {} s, toppra {TOPPRA_DURATION} s",
        law.duration()
    );
}

/// Every sample within every joint's velocity and acceleration limit to 1e-6 relative, and on
/// each of 20 stretches of s some limit active to 1e-3 (time-optimal: bang-bang or on the
/// velocity limit curve everywhere).
#[test]
fn samples_are_within_limits_with_one_active_on_every_stretch() {
    let task = paper();
    let timing = timed(&task, Interpolation::Cubic);
    let limits = &timing.limits.joints;
    let stretches = 20;
    let mut active = vec![0.0f64; stretches];
    for sample in &timing.timed.samples {
        let mut worst = 0.0f64;
        for (j, limit) in limits.iter().enumerate() {
            let v = sample.qd[j].abs() / limit.velocity;
            let a = sample.qdd[j].abs() / limit.acceleration;
            assert!(
                v <= 1.0 + 1e-6 && a <= 1.0 + 1e-6,
                "t = {} joint {j}: {v} {a}",
                sample.t
            );
            worst = worst.max(v).max(a);
        }
        let k = ((sample.point.s * stretches as f64) as usize).min(stretches - 1);
        active[k] = active[k].max(worst);
    }
    for (k, a) in active.iter().enumerate() {
        assert!(*a >= 1.0 - 1e-3, "stretch {k} of s: largest ratio {a}");
    }
    // From rest to rest, every k / rate a sample, and the law's switches as samples too.
    let samples = &timing.timed.samples;
    let (first, last) = (&samples[0], &samples[samples.len() - 1]);
    assert!(first.s_dot == 0.0 && last.s_dot.abs() < 1e-9 && (last.point.s - 1.0).abs() < 1e-12);
    let period = 1.0 / 500.0;
    let on_the_rate = samples
        .iter()
        .filter(|x| ((x.t / period).round() * period - x.t).abs() < 1e-12)
        .count();
    assert_eq!(on_the_rate, (last.t / period).ceil() as usize);
    assert!(
        samples.len() - on_the_rate <= 6,
        "{} switches",
        samples.len() - on_the_rate
    );
    assert!(
        samples
            .windows(2)
            .all(|w| w[1].t > w[0].t && w[1].t - w[0].t <= period + 1e-12)
    );
}

/// The exported velocities agree with central differences of the exported positions (the
/// three-point formula for unequal steps): to 1e-4 of each joint's speed limit, the jump of the
/// acceleration between the neighbours allowed for (where the law switches, a central
/// difference is off by up to `|Delta a| h / 4`).
#[test]
fn velocities_are_the_differences_of_positions() {
    let task = paper();
    let timing = timed(&task, Interpolation::Cubic);
    let samples = &timing.timed.samples;
    for k in 1..samples.len() - 1 {
        let (a, b, c) = (&samples[k - 1], &samples[k], &samples[k + 1]);
        let (h1, h2) = (b.t - a.t, c.t - b.t);
        for (j, limit) in timing.limits.joints.iter().enumerate() {
            let (qa, qb, qc) = (a.point.q[j], b.point.q[j], c.point.q[j]);
            let difference =
                (h1 * h1 * qc - h2 * h2 * qa + (h2 * h2 - h1 * h1) * qb) / (h1 * h2 * (h1 + h2));
            let jump = (c.qdd[j] - a.qdd[j]).abs();
            let allowed = 1e-4 * limit.velocity + jump * h1.max(h2) / 4.0;
            assert!(
                (difference - b.qd[j]).abs() <= allowed,
                "t = {} joint {j}: {} vs {difference}",
                b.t,
                b.qd[j]
            );
        }
    }
}

/// Rigid to rounding at the samples (Newton at each s) and, under cubic interpolation at
/// 500 Hz, below 1e-9 m between them.
#[test]
fn the_grasp_stays_rigid_between_samples() {
    let task = paper();
    let cubic = timed(&task, Interpolation::Cubic);
    assert!(
        cubic.rigidity.eps_p_samples_m < 1e-12,
        "{:?}",
        cubic.rigidity
    );
    assert!(
        cubic.rigidity.eps_p_between_m < 1e-9,
        "{:?}",
        cubic.rigidity
    );
    let linear = timed(&task, Interpolation::Linear);
    // Linear interpolation breaks the grasp by far more (the 35 um at N = 40).
    assert!(linear.rigidity.eps_p_between_m > 10.0 * cubic.rigidity.eps_p_between_m);
}

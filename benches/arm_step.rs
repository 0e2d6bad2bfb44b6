//! Criterion benches of the planner's per-arm step ([`coop_planner::ArmStepper`]), for the
//! Staubli RX-90L, the PUMA 560 and the 7-joint Franka Emika Panda (the redundant path: least-norm
//! rates through a QR of J^T), in each mode as `coop_planner::plan` runs it:
//!
//! - `open-loop`: the conditioning check (`sigma_min`), the tool twist of eq. (18) from the
//!   segment's twist (the adjoint matrix product, as `CooperativeSystem::tool_twist`), the
//!   solve of eq. (20), the update and the forward kinematics and Jacobian at the new `q`;
//! - `closed-loop`: the same with the twist from the actual to the desired tool pose
//!   (`log(T(q)^-1 T_des)`) instead of eq. (18);
//! - `newton-iteration`: one more iteration of the same step within an instant (no conditioning
//!   check: that runs once per instant);
//! - `sigma-min`: the conditioning check alone.
//!
//! ```text
//! cargo bench -p coop-bench --bench arm_step
//! ```
//!
//! Each of 64 seeded configurations walks a smooth path, as an arm in a plan does: 200
//! segments of 0.3 mm and 0.04 deg (the paper example's segments at N = 1000, through eq. (18)'s
//! adjoint) one way, then 200 back, and so on; the iterations take the arms in turn. The
//! configurations are the first of the seeded draws whose whole path keeps `sigma_min >= 0.05`
//! (exact SVD at every step), so the benches time the step away from singularities.

mod common;

use std::hint::black_box;

use coop_bench::fixtures;
use coop_kinematics::{ArmModel, robots};
use coop_planner::ArmStepper;
use coop_se3::{Isometry3, Twist, Vector3, adjoint};
use criterion::{Criterion, criterion_group, criterion_main};

const CONFIGURATIONS: usize = 64;
const SEED: u64 = 0x00C0_0FEE;
const SIGMA_MIN: f64 = 0.05;
/// The planner's defaults (`PlannerSettings`).
const SIGMA_TOLERANCE: f64 = 0.02;
const MIN_SIGMA: f64 = 1e-4;

/// A segment's twist of the paper example's size at N = 1000: 0.3 mm and 0.04 deg.
fn segment() -> Twist {
    Twist::new(
        Vector3::new(1.5e-4, -1.5e-4, 2.0e-4),
        Vector3::new(4.0e-4, 3.0e-4, -4.5e-4),
    )
}

/// Segments one way before the path turns back.
const LEG: usize = 200;

/// The arm iteration `k` moves, and whether it goes forward (+) or back (-) on its path.
fn arm_and_sign(k: usize) -> (usize, f64) {
    let sign = if (k / CONFIGURATIONS / LEG).is_multiple_of(2) {
        1.0
    } else {
        -1.0
    };
    (k % CONFIGURATIONS, sign)
}

/// A grasp offset as in the paper example: eq. (18)'s adjoint is not the identity.
fn tool_from_grasp() -> Isometry3<f64> {
    Isometry3::new(Vector3::new(0.0, 0.1, 0.05), Vector3::z() * 0.3)
}

/// The open-loop twist of a segment in the tool frame (eq. 18).
fn tool_segment() -> Twist {
    Twist::from_vector6(&(adjoint(&tool_from_grasp()) * segment().to_vector6()))
}

/// The first `CONFIGURATIONS` seeded configurations with `sigma_min >= SIGMA_MIN` whose path
/// (`LEG` segments of [`tool_segment`], which every mode follows and then retraces) keeps
/// `sigma_min >= SIGMA_MIN` at every step (exact SVD); prints how many it skipped. Filtering
/// the start alone (as before 2026-12-15) let a few paths come within 1e-3 of a singularity,
/// where the conditioning check takes exact SVDs: the benches measured that, not the step
/// along a well-conditioned path they are for (the PUMA's closed-loop step read 400 ns against
/// the RX-90L's 250).
fn configurations(name: &str, model: &ArmModel) -> Vec<Vec<f64>> {
    let xi = tool_segment();
    let mut skipped = 0;
    let mut stays_conditioned = |q: &Vec<f64>| {
        let Ok((mut arm, _)) = ArmStepper::new(model, q) else {
            return false;
        };
        let stays = (0..LEG).all(|_| {
            arm.step(&xi).is_ok()
                && ArmStepper::exact_sigma_min(model, arm.q()).is_ok_and(|s| s >= SIGMA_MIN)
        });
        skipped += usize::from(!stays);
        stays
    };
    let kept: Vec<Vec<f64>> =
        fixtures::well_conditioned_configurations(model, 4 * CONFIGURATIONS, SEED, SIGMA_MIN)
            .into_iter()
            .filter(|q| stays_conditioned(q))
            .take(CONFIGURATIONS)
            .collect();
    assert_eq!(
        kept.len(),
        CONFIGURATIONS,
        "too few well-conditioned paths for {name}"
    );
    eprintln!(
        "arm-step/{name}: the first {CONFIGURATIONS} paths that stay at sigma_min >= \
         {SIGMA_MIN}; {skipped} skipped"
    );
    kept
}

fn steppers<'a>(model: &'a ArmModel, configurations: &[Vec<f64>]) -> Vec<ArmStepper<'a>> {
    configurations
        .iter()
        .map(|q| {
            ArmStepper::new(model, q)
                .expect("a well-conditioned configuration")
                .0
        })
        .collect()
}

fn arm_step(c: &mut Criterion) {
    // The Panda (7 joints) takes the redundant path: a QR of J^T per step instead of the 6 x 6
    // elimination.
    let arms = [
        ("rx90l", robots::rx90l()),
        ("puma560", robots::puma560()),
        ("panda", robots::panda()),
    ];
    for (name, model) in arms {
        let qs = configurations(name, &model);
        let mut group = c.benchmark_group(format!("arm-step/{name}"));
        let eq18 = adjoint(&tool_from_grasp());
        let xi = segment();

        let mut arms = steppers(&model, &qs);
        let mut k = 0usize;
        group.bench_function("open-loop", |b| {
            b.iter(|| {
                let (i, sign) = arm_and_sign(k);
                k += 1;
                let arm = &mut arms[i];
                let sigma = arm.sigma_min(SIGMA_TOLERANCE, MIN_SIGMA);
                let xi_tool = Twist::from_vector6(&(eq18 * (xi * sign).to_vector6()));
                arm.step(black_box(&xi_tool))
                    .expect("a step along a well-conditioned path");
                sigma
            })
        });

        // Closed loop and Newton: each arm's desired pose moves along the same path (one pose
        // product per step, as eq. 14 in the plan), and the arm follows it.
        let forward = coop_se3::exp_se3(&tool_segment());
        let steps = [forward, forward.inverse()];
        for (name, check) in [("closed-loop", true), ("newton-iteration", false)] {
            let mut arms = steppers(&model, &qs);
            let mut targets: Vec<Isometry3<f64>> =
                arms.iter().map(|a| *a.base_from_tool()).collect();
            let mut k = 0usize;
            group.bench_function(name, |b| {
                b.iter(|| {
                    let (i, sign) = arm_and_sign(k);
                    k += 1;
                    let arm = &mut arms[i];
                    targets[i] *= steps[usize::from(sign < 0.0)];
                    // Newton's later iterations at an instant skip the conditioning check.
                    let sigma = if check {
                        arm.sigma_min(SIGMA_TOLERANCE, MIN_SIGMA)
                    } else {
                        0.0
                    };
                    arm.step(&arm.residual(black_box(&targets[i])))
                        .expect("a step along a well-conditioned path");
                    sigma
                })
            });
        }

        let mut arms = steppers(&model, &qs);
        let mut k = 0usize;
        group.bench_function("sigma-min", |b| {
            b.iter(|| {
                let arm = &mut arms[k % CONFIGURATIONS];
                k += 1;
                arm.sigma_min(SIGMA_TOLERANCE, MIN_SIGMA)
            })
        });
        group.finish();
    }
}

criterion_group! {
    name = benches;
    config = common::config(3);
    targets = arm_step
}
criterion_main!(benches);

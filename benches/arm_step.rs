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

use coop_bench::paths::{self, CONFIGURATIONS, MIN_SIGMA, SEED, SIGMA_MIN, SIGMA_TOLERANCE};
use coop_kinematics::robots;
use coop_se3::{Isometry3, Twist, adjoint};
use criterion::{Criterion, criterion_group, criterion_main};

/// The arm iteration `k` moves, and whether it goes forward (+) or back (-) on its path.
fn arm_and_sign(k: usize) -> (usize, f64) {
    (k % CONFIGURATIONS, paths::direction(k / CONFIGURATIONS))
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
        let (qs, skipped) = paths::well_conditioned_paths(&model, CONFIGURATIONS, SEED, SIGMA_MIN);
        eprintln!(
            "arm-step/{name}: the first {CONFIGURATIONS} paths that stay at sigma_min >= \
             {SIGMA_MIN}; {skipped} skipped"
        );
        let mut group = c.benchmark_group(format!("arm-step/{name}"));
        let eq18 = adjoint(&paths::tool_from_grasp());
        let xi = paths::segment();

        let mut arms = paths::steppers(&model, &qs);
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
        let forward = coop_se3::exp_se3(&paths::tool_segment());
        let steps = [forward, forward.inverse()];
        for (name, check) in [("closed-loop", true), ("newton-iteration", false)] {
            let mut arms = paths::steppers(&model, &qs);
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

        let mut arms = paths::steppers(&model, &qs);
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

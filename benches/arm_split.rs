//! Does one step's per-arm work pay to spread over threads? Criterion benches of one instant of
//! an open-loop plan for m RX-90L arms (each arm: the conditioning check, eq. (18)'s twist, the
//! solve, the update, FK and Jacobian, as in `arm_step`), run serially and on a pinned 2-thread
//! rayon pool (`par_iter_mut` over the arms, at most two chunks), for m in {4, 16, 64, 256}:
//!
//! ```text
//! cargo bench -p coop-bench --bench arm_split
//! ```
//!
//! The arms walk the paths of `coop_bench::paths` (64 seeded well-conditioned ones, repeated
//! for m > 64). The planner steps its arms serially; docs/performance.md gives the ratios.

mod common;

use coop_bench::paths::{self, CONFIGURATIONS, MIN_SIGMA, SEED, SIGMA_MIN, SIGMA_TOLERANCE};
use coop_kinematics::robots;
use coop_planner::ArmStepper;
use coop_se3::{Twist, adjoint};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rayon::prelude::*;

const ARM_COUNTS: [usize; 4] = [4, 16, 64, 256];
const THREADS: usize = 2;

/// One arm's open-loop step along its path.
fn step(arm: &mut ArmStepper<'_>, xi_tool: &Twist) -> f64 {
    let sigma = arm.sigma_min(SIGMA_TOLERANCE, MIN_SIGMA);
    arm.step(xi_tool)
        .expect("a step along a well-conditioned path");
    sigma
}

fn arm_split(c: &mut Criterion) {
    let model = robots::rx90l();
    let (qs, _) = paths::well_conditioned_paths(&model, CONFIGURATIONS, SEED, SIGMA_MIN);
    let eq18 = adjoint(&paths::tool_from_grasp());
    let xi = paths::segment();
    // Pinned, as the batch pools are (`coop::batch::thread_pool`): unpinned, Linux can keep both
    // workers on one CPU for milliseconds.
    let pool = coop::batch::thread_pool(Some(THREADS), true).expect("a thread pool");
    let mut group = c.benchmark_group("arm-split");
    for m in ARM_COUNTS {
        let configurations: Vec<Vec<f64>> = qs.iter().cycle().take(m).cloned().collect();
        let mut arms = paths::steppers(&model, &configurations);
        let mut k = 0usize;
        group.bench_function(BenchmarkId::new("serial", m), |b| {
            b.iter(|| {
                let xi_tool =
                    Twist::from_vector6(&(eq18 * (xi * paths::direction(k)).to_vector6()));
                k += 1;
                arms.iter_mut().map(|arm| step(arm, &xi_tool)).sum::<f64>()
            })
        });
        let mut arms = paths::steppers(&model, &configurations);
        let mut k = 0usize;
        // The whole timing loop runs on the pool, as a plan's loop would, so that each instant
        // only forks and joins (installing every instant from outside wakes a worker each time).
        group.bench_function(BenchmarkId::new("2-threads", m), |b| {
            pool.install(|| {
                b.iter(|| {
                    let xi_tool =
                        Twist::from_vector6(&(eq18 * (xi * paths::direction(k)).to_vector6()));
                    k += 1;
                    arms.par_iter_mut()
                        .with_min_len(m.div_ceil(THREADS))
                        .map(|arm| step(arm, &xi_tool))
                        .sum::<f64>()
                })
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = common::config(3);
    targets = arm_split
}
criterion_main!(benches);

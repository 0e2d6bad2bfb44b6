//! Criterion benches of whole plans of the paper's Sec. 4 example (three RX-90L arms), for
//! N in {40, 400, 1000, 10^4, 10^5} and each mode. Each iteration is one `coop_planner::plan`
//! call, Step 0 (the initial IK) included, with a visitor that does nothing. At N = 10^5 (60 to
//! 250 ms a plan) criterion takes 10 samples of one plan each (flat sampling), so that the
//! group stays within a minute.
//! `plan/N=1/open-loop` is the part of a plan's cost that does not grow with N: Step 0 (each
//! arm's closed-form IK, forward kinematics and starting SVD), one instant, and the summary's
//! SVD of each arm. `ring/M=<m>/<mode>` plans the ring tasks of `coop generate ring --arms M`
//! (N = 400, metrics over the master's pairs, `coop_bench::ring`) for the cost against the arm
//! count; time per arm-step is the time over 400 M.
//!
//! ```text
//! cargo bench -p coop-bench --bench plans
//! ```

mod common;

use std::hint::black_box;
use std::time::Duration;

use coop_bench::{paper, ring};
use coop_planner::{MetricPairs, Mode};
use criterion::{BenchmarkId, Criterion, SamplingMode, criterion_group, criterion_main};

fn plans(c: &mut Criterion) {
    let task = paper::task();
    for steps in paper::BENCH_STEPS {
        let mut group = c.benchmark_group(format!("plan/N={steps}"));
        if steps >= 100_000 {
            group
                .sample_size(10)
                .sampling_mode(SamplingMode::Flat)
                .warm_up_time(Duration::from_millis(500))
                .measurement_time(Duration::from_secs(3));
        } else if steps >= 10_000 {
            group
                .sample_size(10)
                .warm_up_time(Duration::from_millis(500))
                .measurement_time(Duration::from_secs(2));
        } else if steps >= 1000 {
            group
                .sample_size(20)
                .measurement_time(Duration::from_secs(2));
        }
        for mode in Mode::ALL {
            // A plan that fails would time an error path: check once before timing.
            paper::plan_once(&task, steps, mode).expect("the paper example plans");
            group.bench_function(BenchmarkId::from_parameter(mode), |b| {
                b.iter(|| paper::plan_once(&task, black_box(steps), black_box(mode)))
            });
        }
        group.finish();
    }
    let mut group = c.benchmark_group("plan/N=1");
    paper::plan_once(&task, 1, Mode::OpenLoop).expect("the paper example plans");
    group.bench_function(BenchmarkId::from_parameter(Mode::OpenLoop), |b| {
        b.iter(|| paper::plan_once(&task, black_box(1), Mode::OpenLoop))
    });
    group.finish();
}

fn rings(c: &mut Criterion) {
    for arms in ring::ARMS {
        let task = ring::task(arms, MetricPairs::Master).expect("the ring task resolves");
        let mut group = c.benchmark_group(format!("ring/M={arms}"));
        if arms >= 16 {
            group.sample_size(10);
        }
        for mode in ring::MODES {
            paper::plan_once(&task, ring::STEPS, mode).expect("the ring task plans");
            group.bench_function(BenchmarkId::from_parameter(mode), |b| {
                b.iter(|| paper::plan_once(&task, black_box(ring::STEPS), black_box(mode)))
            });
        }
        group.finish();
    }
}

criterion_group! {
    name = benches;
    config = common::config(2);
    targets = plans, rings
}
criterion_main!(benches);

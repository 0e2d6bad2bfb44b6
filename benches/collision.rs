//! Criterion bench of the collision check's cost along a plan: the paper's Sec. 4 task (three
//! RX-90L carry the plate; the robot file's link capsules and the plate are checked), planned in
//! newton mode with the check (`on`) and without it (`off`, `[collision] check = false`), at
//! N = 1000 and 10^5.
//! Both sides are whole `Task::plan` calls (the joint-limit check included), so `on / off` is
//! what the check adds to a user's plan (issue 21: at most 2x at N = 1000, 1.3x at N = 10^5).
//!
//! ```text
//! cargo bench -p coop-bench --bench collision
//! ```

mod common;

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use coop::Task;
use coop_planner::Mode;
use criterion::{BenchmarkId, Criterion, SamplingMode, criterion_group, criterion_main};

const STEPS: [usize; 2] = [1000, 100_000];

/// The paper task, with `extra` appended.
fn paper_with(extra: &str) -> Task {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("tasks/paper-rx90l.toml"))
        .expect("tasks/paper-rx90l.toml reads");
    Task::from_toml_str(&format!("{text}\n{extra}\n"), &root.join("tasks"))
        .expect("the paper task resolves")
}

fn check(c: &mut Criterion) {
    // The RX-90L file's link radii make the paper task checked without asking.
    let on = paper_with("");
    let off = paper_with("[collision]\ncheck = false");
    assert!(on.scene().is_some() && off.scene().is_none());
    for steps in STEPS {
        let mut group = c.benchmark_group(format!("check/N={steps}"));
        if steps >= 100_000 {
            group
                .sample_size(10)
                .sampling_mode(SamplingMode::Flat)
                .warm_up_time(Duration::from_millis(500))
                .measurement_time(Duration::from_secs(4));
        }
        for (name, task) in [("off", &off), ("on", &on)] {
            let run = task
                .plan(steps, Mode::Newton)
                .expect("the paper task plans");
            if let Some(report) = &run.collisions {
                assert!(report.collisions.is_empty(), "{:?}", report.collisions);
            }
            group.bench_function(BenchmarkId::from_parameter(name), |b| {
                b.iter(|| task.plan(black_box(steps), Mode::Newton))
            });
        }
        group.finish();
    }
}

criterion_group! {
    name = benches;
    config = common::config(3);
    targets = check
}
criterion_main!(benches);

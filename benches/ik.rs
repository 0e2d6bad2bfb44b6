//! Criterion benches of inverse kinematics on the Staubli RX-90L and the PUMA 560:
//!
//! - closed form: `SphericalWristIk::solve` (every branch) and `solve_nearest` (the solution
//!   within the limits nearest to a reference);
//! - numeric: `ArmModel::solve_ik` (Levenberg-Marquardt, default `IkSettings`, tolerance 1e-12)
//!   from a seed within 0.1 rad per joint of a solution.
//!
//! ```text
//! cargo bench -p coop-bench --bench ik
//! ```
//!
//! Every iteration takes the next of 64 seeded reachable targets (`coop_bench::ik_targets`):
//! tool poses of well-conditioned configurations drawn inside the joint limits.

mod common;

use std::hint::black_box;

use coop_bench::ik_targets::{self, Target};
use coop_kinematics::ik::{IkSettings, SphericalWristIk};
use coop_kinematics::{ArmModel, ArmWorkspace, robots};
use criterion::{Criterion, criterion_group, criterion_main};

/// Targets per arm the benches cycle through (a power of two).
const TARGETS: usize = 64;
/// Seed of the targets.
const SEED: u64 = 0x00C0_0FEE;
/// Smallest singular value of the body Jacobian at the targets' configurations.
const SIGMA_MIN: f64 = 0.05;
/// Largest distance per joint of the numeric IK's seed from the solution (rad).
const PERTURBATION: f64 = 0.1;

struct Arm<'m> {
    label: &'static str,
    model: &'m ArmModel,
    ik: SphericalWristIk<'m>,
    targets: Vec<Target>,
}

impl<'m> Arm<'m> {
    fn new(label: &'static str, model: &'m ArmModel) -> Self {
        let ik = SphericalWristIk::new(model).expect("a spherical-wrist arm");
        let targets = ik_targets::targets(model, TARGETS, SEED, SIGMA_MIN, PERTURBATION);
        let arm = Self {
            label,
            model,
            ik,
            targets,
        };
        arm.check_solvers_converge();
        arm
    }

    /// Every target is solved by each solver (else the bench would time error paths).
    fn check_solvers_converge(&self) {
        let mut ws = ArmWorkspace::new(self.model);
        for target in &self.targets {
            let solutions = self.ik.solve(&target.base_from_tool).expect("reachable");
            assert!(!solutions.is_empty());
            self.ik
                .solve_branch(&target.base_from_tool, self.ik.branch_of(&target.q))
                .expect("the branch of the target's configuration");
            self.ik
                .solve_nearest(&target.base_from_tool, &target.seed)
                .expect("a solution within the limits");
            let mut q = target.seed;
            self.model
                .solve_ik(
                    &mut ws,
                    &target.base_from_tool,
                    &mut q,
                    &IkSettings::default(),
                )
                .expect("numeric IK converges from a nearby seed");
        }
    }
}

fn models() -> [(&'static str, ArmModel); 2] {
    [("rx90l", robots::rx90l()), ("puma560", robots::puma560())]
}

fn arms<'m>(models: &'m [(&'static str, ArmModel)]) -> Vec<Arm<'m>> {
    models
        .iter()
        .map(|(label, model)| Arm::new(label, model))
        .collect()
}

/// A closure that returns the next target of `targets` (cyclically) at each call.
fn cycling<'a>(targets: &'a [Target]) -> impl FnMut() -> &'a Target {
    let mut i = 0;
    move || {
        i = (i + 1) & (TARGETS - 1);
        &targets[i]
    }
}

fn closed_form(c: &mut Criterion) {
    let mut group = c.benchmark_group("ik_closed_form");
    let models = models();
    for arm in &arms(&models) {
        let mut next = cycling(&arm.targets);
        group.bench_function(format!("solve/{}", arm.label), |b| {
            b.iter(|| arm.ik.solve(black_box(&next().base_from_tool)))
        });
        // The branch of the target's configuration: what a plan's Step 0 solves per arm.
        let branches: Vec<_> = arm.targets.iter().map(|t| arm.ik.branch_of(&t.q)).collect();
        let mut i = 0;
        group.bench_function(format!("solve_branch/{}", arm.label), |b| {
            b.iter(|| {
                i = (i + 1) & (TARGETS - 1);
                arm.ik
                    .solve_branch(black_box(&arm.targets[i].base_from_tool), branches[i])
            })
        });
        let mut next = cycling(&arm.targets);
        group.bench_function(format!("solve_nearest/{}", arm.label), |b| {
            b.iter(|| {
                let target = next();
                arm.ik
                    .solve_nearest(black_box(&target.base_from_tool), black_box(&target.seed))
            })
        });
    }
    group.finish();
}

fn numeric(c: &mut Criterion) {
    let mut group = c.benchmark_group("ik_numeric");
    let settings = IkSettings::default();
    let models = models();
    for arm in &arms(&models) {
        let mut ws = ArmWorkspace::new(arm.model);
        let mut next = cycling(&arm.targets);
        group.bench_function(format!("solve_ik/{}", arm.label), |b| {
            b.iter(|| {
                let target = next();
                let mut q = target.seed;
                let report = arm.model.solve_ik(
                    &mut ws,
                    black_box(&target.base_from_tool),
                    black_box(&mut q),
                    &settings,
                );
                (q, report)
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = common::config(2);
    targets = closed_form, numeric
}
criterion_main!(benches);

//! Criterion benches of the kinematics hot path, for the Staubli RX-90L and the PUMA 560:
//! forward kinematics, FK + body Jacobian, one differential step of eq. (20) (FK + body
//! Jacobian + 6x6 solve + `q` update) and the 6x6 solve alone. Each runs next to the same
//! computation written plainly with nalgebra (general fixed-size 4x4 products,
//! `Matrix6::lu().solve()`), so the ratio comes from one run on one machine.
//!
//! ```text
//! cargo bench -p coop-bench --bench kinematics
//! ```
//!
//! Results and what they mean: `docs/performance.md`.
//!
//! Every iteration takes the next of 64 seeded configurations (`coop_bench::fixtures`), so the
//! step starts from a fresh, well-conditioned `q` each time and never drifts into a singularity.

mod common;

use std::hint::black_box;

use coop_bench::fixtures;
use coop_kinematics::{ArmModel, ArmWorkspace, Frame, robots};
use coop_se3::{Twist, Vector3};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Matrix4, Matrix6, Vector6};

/// Configurations per arm the benches cycle through (a power of two).
const CONFIGURATIONS: usize = 64;
/// Seed of the configurations.
const SEED: u64 = 0x00C0_0FEE;
/// Smallest singular value of the body Jacobian the step's configurations keep.
const SIGMA_MIN: f64 = 0.05;

/// The same arm as a plain nalgebra program: one general 4x4 product per fixed transform and per
/// joint rotation, Jacobian columns from the 4x4 frames, nalgebra's LU for the solve.
struct PlainArm {
    /// `previous_from_joint` of each joint, as a 4x4 matrix.
    fixed: [Matrix4<f64>; 6],
    /// `last_from_flange * flange_from_tool`, as a 4x4 matrix.
    last_from_tool: Matrix4<f64>,
}

impl PlainArm {
    fn new(model: &ArmModel) -> Self {
        assert_eq!(model.dof(), 6);
        Self {
            fixed: std::array::from_fn(|k| model.joints()[k].previous_from_joint.to_homogeneous()),
            last_from_tool: (model.last_from_flange() * model.flange_from_tool()).to_homogeneous(),
        }
    }

    /// `base_from_tool(q)`; the joint frames go to `frames`.
    fn fk(&self, q: &[f64; 6], frames: &mut [Matrix4<f64>; 6]) -> Matrix4<f64> {
        let mut t = Matrix4::identity();
        for k in 0..6 {
            let (s, c) = q[k].sin_cos();
            #[rustfmt::skip]
            let rz = Matrix4::new(
                c, -s, 0.0, 0.0,
                s, c, 0.0, 0.0,
                0.0, 0.0, 1.0, 0.0,
                0.0, 0.0, 0.0, 1.0,
            );
            t = t * self.fixed[k] * rz;
            frames[k] = t;
        }
        t * self.last_from_tool
    }

    /// FK and the body Jacobian (all joints revolute).
    fn body_jacobian(&self, q: &[f64; 6]) -> (Matrix4<f64>, Matrix6<f64>) {
        let mut frames = [Matrix4::identity(); 6];
        let tool = self.fk(q, &mut frames);
        let rt = tool.fixed_view::<3, 3>(0, 0).transpose();
        let p_tool = tool.fixed_view::<3, 1>(0, 3).into_owned();
        let mut j = Matrix6::zeros();
        for (k, frame) in frames.iter().enumerate() {
            let z = frame.fixed_view::<3, 1>(0, 2).into_owned();
            let p = frame.fixed_view::<3, 1>(0, 3).into_owned();
            j.fixed_view_mut::<3, 1>(0, k)
                .copy_from(&(rt * z.cross(&(p_tool - p))));
            j.fixed_view_mut::<3, 1>(3, k).copy_from(&(rt * z));
        }
        (tool, j)
    }

    /// One differential step; `None` when the LU finds the Jacobian singular.
    fn step(&self, q: &mut [f64; 6], xi: &Vector6<f64>) -> Option<Vector6<f64>> {
        let (_, j) = self.body_jacobian(q);
        let dq = j.lu().solve(xi)?;
        for (qk, d) in q.iter_mut().zip(dq.iter()) {
            *qk += d;
        }
        Some(dq)
    }
}

struct Arm {
    label: &'static str,
    model: ArmModel,
    plain: PlainArm,
    qs: Vec<[f64; 6]>,
}

impl Arm {
    fn new(label: &'static str, model: ArmModel) -> Self {
        let qs = fixtures::well_conditioned_configurations(&model, CONFIGURATIONS, SEED, SIGMA_MIN)
            .into_iter()
            .map(|q| <[f64; 6]>::try_from(q).expect("a 6-joint arm"))
            .collect();
        let plain = PlainArm::new(&model);
        let arm = Self {
            label,
            model,
            plain,
            qs,
        };
        arm.check_baseline_agrees();
        arm
    }

    /// The baseline computes the same numbers as coop (else the comparison means nothing).
    fn check_baseline_agrees(&self) {
        let mut ws = ArmWorkspace::new(&self.model);
        let xi = twist();
        for q in &self.qs {
            let tool = self
                .model
                .jacobian(&mut ws, q, Frame::Body)
                .expect("valid q");
            let (plain_tool, plain_j) = self.plain.body_jacobian(q);
            assert!((tool.to_homogeneous() - plain_tool).amax() < 1e-12);
            assert!((ws.jacobian().fixed_columns::<6>(0) - plain_j).amax() < 1e-12);
            let (mut a, mut b) = (*q, *q);
            let dq = self
                .model
                .differential_step(&mut ws, &mut a, &xi)
                .expect("regular");
            let plain_dq = self.plain.step(&mut b, &xi.to_vector6()).expect("regular");
            assert!((dq - plain_dq).amax() < 1e-10 * (1.0 + dq.amax()));
        }
    }
}

/// A small body twist: 1-2 mm and 1-2 mrad.
fn twist() -> Twist {
    Twist::new(
        Vector3::new(1.0e-3, -2.0e-3, 1.5e-3),
        Vector3::new(2.0e-3, -1.0e-3, 1.0e-3),
    )
}

fn arms() -> [Arm; 2] {
    [
        Arm::new("rx90l", robots::rx90l()),
        Arm::new("puma560", robots::puma560()),
    ]
}

/// A closure that returns the next configuration of `qs` (cyclically) at each call.
fn cycling<'a>(qs: &'a [[f64; 6]]) -> impl FnMut() -> &'a [f64; 6] {
    let mut i = 0;
    move || {
        i = (i + 1) & (CONFIGURATIONS - 1);
        &qs[i]
    }
}

fn forward_kinematics(c: &mut Criterion) {
    let mut group = c.benchmark_group("fk");
    for arm in &arms() {
        let mut ws = ArmWorkspace::new(&arm.model);
        let mut next = cycling(&arm.qs);
        group.bench_function(format!("coop/{}", arm.label), |b| {
            b.iter(|| arm.model.forward_kinematics(&mut ws, black_box(next())))
        });
        let mut frames = [Matrix4::identity(); 6];
        let mut next = cycling(&arm.qs);
        group.bench_function(format!("nalgebra/{}", arm.label), |b| {
            b.iter(|| arm.plain.fk(black_box(next()), &mut frames))
        });
    }
    group.finish();
}

fn fk_jacobian(c: &mut Criterion) {
    let mut group = c.benchmark_group("fk_jacobian");
    for arm in &arms() {
        let mut ws = ArmWorkspace::new(&arm.model);
        let mut next = cycling(&arm.qs);
        group.bench_function(format!("coop/{}", arm.label), |b| {
            b.iter(|| {
                let tool = arm.model.jacobian(&mut ws, black_box(next()), Frame::Body);
                black_box(ws.jacobian());
                tool
            })
        });
        let mut next = cycling(&arm.qs);
        group.bench_function(format!("nalgebra/{}", arm.label), |b| {
            b.iter(|| arm.plain.body_jacobian(black_box(next())))
        });
    }
    group.finish();
}

fn step(c: &mut Criterion) {
    let mut group = c.benchmark_group("step");
    let xi = twist();
    let xi6 = xi.to_vector6();
    for arm in &arms() {
        let mut ws = ArmWorkspace::new(&arm.model);
        let mut next = cycling(&arm.qs);
        group.bench_function(format!("coop/{}", arm.label), |b| {
            b.iter(|| {
                let mut q = *next();
                let dq = arm
                    .model
                    .differential_step(&mut ws, black_box(&mut q), black_box(&xi));
                (q, dq)
            })
        });
        let mut next = cycling(&arm.qs);
        group.bench_function(format!("nalgebra/{}", arm.label), |b| {
            b.iter(|| {
                let mut q = *next();
                let dq = arm.plain.step(black_box(&mut q), black_box(&xi6));
                (q, dq)
            })
        });
    }
    group.finish();
}

/// The 6x6 solve alone, on the body Jacobians of the step's configurations.
fn solve(c: &mut Criterion) {
    let mut group = c.benchmark_group("solve6");
    let xi6 = twist().to_vector6();
    for arm in &arms() {
        let jacobians: Vec<Matrix6<f64>> = arm
            .qs
            .iter()
            .map(|q| arm.plain.body_jacobian(q).1)
            .collect();
        let mut i = 0;
        group.bench_function(format!("coop/{}", arm.label), |b| {
            b.iter(|| {
                i = (i + 1) & (CONFIGURATIONS - 1);
                coop_kinematics::solve6(black_box(&jacobians[i]), black_box(&xi6))
            })
        });
        let mut i = 0;
        group.bench_function(format!("nalgebra/{}", arm.label), |b| {
            b.iter(|| {
                i = (i + 1) & (CONFIGURATIONS - 1);
                black_box(&jacobians[i]).lu().solve(black_box(&xi6))
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = common::config(3);
    targets = forward_kinematics, fk_jacobian, step, solve
}
criterion_main!(benches);

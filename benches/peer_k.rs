//! The `k` crate (openrr's kinematics library) as a peer, in the same harness and run as coop:
//! one differential step on the RX-90L and the PUMA 560 from the same URDF files, `k`'s way
//! (`set_joint_positions_unchecked`, `k::jacobian`, which runs the FK, then nalgebra's
//! `Matrix6` LU and `q += dq`) against `coop`'s `ArmModel::differential_step`, so the ratio is
//! measured in one run (issue: performance, acceptance "at least 2.5x faster than k").
//!
//! ```text
//! cargo bench -p coop-bench --bench peer_k
//! ```
//!
//! `k::jacobian` is the base-aligned Jacobian (tool velocity and angular velocity in base axes);
//! coop's step solves with the body Jacobian. Both are one FK, one 6 x 6 Jacobian and one 6 x 6
//! solve, which is the work compared.

mod common;

use std::hint::black_box;

use coop_bench::fixtures;
use coop_kinematics::{ArmModel, ArmWorkspace, ChainSelection, arm_from_urdf_str, robots};
use coop_se3::{Twist, Vector3};
use criterion::{Criterion, criterion_group, criterion_main};

const CONFIGURATIONS: usize = 64;
const SEED: u64 = 0x00C0_0FEE;
const SIGMA_MIN: f64 = 0.05;

struct Peer {
    label: &'static str,
    model: ArmModel,
    chain: k::SerialChain<f64>,
    qs: Vec<[f64; 6]>,
}

fn peer(label: &'static str, urdf_text: &str, file: &str) -> Peer {
    let model = arm_from_urdf_str(urdf_text, &ChainSelection::default()).expect("the URDF loads");
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/").to_owned() + file;
    let tree = k::Chain::<f64>::from_urdf_file(&path).expect("k reads the URDF");
    let end = tree
        .find("joint_flange")
        .expect("the URDF has joint_flange");
    let chain = k::SerialChain::from_end(end);
    let qs = fixtures::well_conditioned_configurations(&model, CONFIGURATIONS, SEED, SIGMA_MIN)
        .into_iter()
        .map(|q| std::array::from_fn(|j| q[j]))
        .collect();
    Peer {
        label,
        model,
        chain,
        qs,
    }
}

/// `k`'s step: FK and the Jacobian by `k::jacobian`, nalgebra's LU.
fn k_step(
    chain: &k::SerialChain<f64>,
    q: &mut [f64; 6],
    xi: &k::nalgebra::Vector6<f64>,
) -> Option<()> {
    chain.set_joint_positions_unchecked(q);
    let j = k::jacobian(chain);
    let j6 = k::nalgebra::Matrix6::from_column_slice(j.as_slice());
    let dq = j6.lu().solve(xi)?;
    for (qk, d) in q.iter_mut().zip(dq.iter()) {
        *qk += d;
    }
    Some(())
}

fn peer_step(c: &mut Criterion) {
    let xi = Twist::new(
        Vector3::new(1.0e-3, -2.0e-3, 1.5e-3),
        Vector3::new(2.0e-3, -1.0e-3, 1.0e-3),
    );
    let v = xi.to_vector6();
    let xi_k = k::nalgebra::Vector6::new(v[0], v[1], v[2], v[3], v[4], v[5]);
    let peers = [
        peer("rx90l", robots::RX90L_URDF, "rx90l.urdf"),
        peer("puma560", robots::PUMA560_URDF, "puma560.urdf"),
    ];
    let mut group = c.benchmark_group("peer_step");
    for p in &peers {
        // Both sides must do real work: check once that k's FK is our FK.
        let mut ws = ArmWorkspace::new(&p.model);
        let ours = p.model.forward_kinematics(&mut ws, &p.qs[0]).expect("FK");
        p.chain.set_joint_positions_unchecked(&p.qs[0]);
        let theirs = p.chain.end_transform();
        assert!(
            (ours.translation.vector
                - Vector3::new(
                    theirs.translation.x,
                    theirs.translation.y,
                    theirs.translation.z
                ))
            .norm()
                < 1e-9
        );

        let mut i = 0;
        group.bench_function(format!("coop/{}", p.label), |b| {
            b.iter(|| {
                i = (i + 1) % CONFIGURATIONS;
                let mut q = p.qs[i];
                let dq = p
                    .model
                    .differential_step(&mut ws, black_box(&mut q), black_box(&xi));
                (q, dq.is_ok())
            })
        });
        let mut i = 0;
        group.bench_function(format!("k/{}", p.label), |b| {
            b.iter(|| {
                i = (i + 1) % CONFIGURATIONS;
                let mut q = p.qs[i];
                let done = k_step(&p.chain, black_box(&mut q), black_box(&xi_k));
                (q, done.is_some())
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = common::config(3);
    targets = peer_step
}
criterion_main!(benches);

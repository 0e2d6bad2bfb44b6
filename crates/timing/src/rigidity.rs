//! How rigid the grasp stays along the samples, and between them under the controller's
//! interpolation: eps_p and eps_o of the paper (`coop_metrics`), from forward kinematics of the
//! joints the controller would command.

use coop_grasp::CooperativeSystem;
use coop_kinematics::ArmWorkspace;
use coop_metrics::MetricsTable;
use coop_se3::Isometry3;

use crate::interpolate::Interpolation;
use crate::sample::Sample;

/// Points checked inside each interval between two samples (at `k / (INSIDE + 1)` of it).
pub const INSIDE: usize = 7;

/// The worst relative errors at the samples and between them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rigidity {
    /// The largest eps_p at the samples (m).
    pub eps_p_samples_m: f64,
    /// The largest eps_o at the samples (rad).
    pub eps_o_samples_rad: f64,
    /// The largest eps_p between samples under the interpolation (m).
    pub eps_p_between_m: f64,
    /// The largest eps_o between samples under the interpolation (rad).
    pub eps_o_between_rad: f64,
}

/// eps_p and eps_o of the stacked joints `q`.
fn errors(
    system: &CooperativeSystem,
    table: &MetricsTable,
    ws: &mut [ArmWorkspace],
    q: &[f64],
    poses: &mut Vec<Isometry3<f64>>,
) -> (f64, f64) {
    poses.clear();
    for (i, (arm, ws)) in system.arms().iter().zip(ws.iter_mut()).enumerate() {
        let tool = arm
            .model
            .forward_kinematics(ws, &q[6 * i..6 * i + 6])
            .unwrap_or_else(|_| Isometry3::identity());
        poses.push(arm.world_from_base * tool);
    }
    table.relative_errors(poses)
}

/// The worst errors of `samples` of `system`, between samples under `interpolation`.
pub fn rigidity(
    system: &CooperativeSystem,
    samples: &[Sample],
    interpolation: Interpolation,
) -> Rigidity {
    let table = MetricsTable::new(system);
    let mut ws: Vec<ArmWorkspace> = system
        .arms()
        .iter()
        .map(|a| ArmWorkspace::new(&a.model))
        .collect();
    let mut poses = Vec::with_capacity(system.len());
    let mut r = Rigidity::default();
    let mut q = Vec::new();
    for (k, a) in samples.iter().enumerate() {
        let (p, o) = errors(system, &table, &mut ws, &a.point.q, &mut poses);
        r.eps_p_samples_m = r.eps_p_samples_m.max(p);
        r.eps_o_samples_rad = r.eps_o_samples_rad.max(o);
        let Some(b) = samples.get(k + 1) else { break };
        let h = b.t - a.t;
        for inside in 1..=INSIDE {
            let tau = h * inside as f64 / (INSIDE + 1) as f64;
            q.clear();
            for j in 0..a.point.q.len() {
                let start = [a.point.q[j], a.qd[j], a.qdd[j]];
                let end = [b.point.q[j], b.qd[j], b.qdd[j]];
                q.push(interpolation.at(start, end, h, tau));
            }
            let (p, o) = errors(system, &table, &mut ws, &q, &mut poses);
            r.eps_p_between_m = r.eps_p_between_m.max(p);
            r.eps_o_between_rad = r.eps_o_between_rad.max(o);
        }
    }
    r
}

//! The `[planner] clearance_gain` term: each redundant arm's preferred joint velocity is
//! `k d d / d q`, the gradient of its clearance from the nearest obstacle or the floor
//! ([`coop_collision::ClearanceGradient`]), which the planner projects into the null space of
//! the arm's Jacobian ([`coop_planner::NullSpaceTerm`]): the links move away from the obstacle,
//! the tool does not (docs/collisions.md, "The clearance term").

use coop_collision::{ClearanceGradient, Scene};
use coop_planner::NullSpaceTerm;

/// `k grad d` for every redundant arm of a scene.
pub(crate) struct ClearanceTerm<'s> {
    gradient: ClearanceGradient<'s>,
    gain: f64,
}

impl<'s> ClearanceTerm<'s> {
    /// The term of `scene` with the gain `k` (rad/s of joint velocity per m/rad of gradient).
    pub(crate) fn new(scene: &'s Scene, gain: f64) -> Self {
        ClearanceTerm {
            gradient: ClearanceGradient::new(scene),
            gain,
        }
    }
}

impl NullSpaceTerm for ClearanceTerm<'_> {
    fn velocity(&mut self, arm: usize, q: &[f64], velocity: &mut [f64]) {
        // The planner's configurations are the task's arms': they always fit the scene. An
        // arm with no obstacle to keep clear of keeps the zero velocity.
        if let Ok(Some(_)) = self.gradient.gradient(arm, q, velocity) {
            velocity.iter_mut().for_each(|v| *v *= self.gain);
        } else {
            velocity.fill(0.0);
        }
    }
}

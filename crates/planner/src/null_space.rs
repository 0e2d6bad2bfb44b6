//! [`NullSpaceTerm`]: a hook for a redundant arm's self-motion, beside the joint-limit term of
//! `PlannerConfig::null_space_gain`, that the planner projects into the null space of the arm's
//! Jacobian so that the tool, and with it the grasp, does not move.
//!
//! The planner knows nothing of what the preference is for (geometry stays out of this crate):
//! the library `coop` wires the collision check's clearance gradient through it
//! (`[planner] clearance_gain`, docs/collisions.md).

/// A preferred joint velocity for the arms of more than six joints, followed only within the
/// null space of each arm's Jacobian (Liegeois 1977: `dq = J^+ xi + (I - J^+ J) z`).
///
/// The planner adds `dt v` to each step's null-space motion `z` (`dt = t_f / N`, the time one
/// step takes; in the Runge-Kutta modes `v dt / h` per unit of `tau`), where `v` is what
/// [`NullSpaceTerm::velocity`] returns at the configuration the rate is evaluated at. The
/// projection leaves the tool twist of every mode as it is, so the master's grasp path is the
/// same; in Newton mode the term rides on each instant's first iteration, like the joint-limit
/// term, and the later iterations correct the pose to `newton_tolerance`.
///
/// A six-joint arm has no null space (`J^+ = J^-1`): the planner never calls the term for it.
pub trait NullSpaceTerm {
    /// Arm `arm`'s (its position in the system) preferred joint velocity at `q`, written into
    /// `velocity` (rad/s; m/s for a prismatic joint): one entry per joint, zeroed on entry;
    /// leave it zero for no preference. Called for arms of more than six joints only, once per
    /// solve (per step in the Euler-like modes and per Newton instant, per stage in RK2/RK4).
    /// Called in the plan's loop: it should allocate nothing.
    fn velocity(&mut self, arm: usize, q: &[f64], velocity: &mut [f64]);
}

/// One arm's term for one solve: the hook, the arm's position in the system, and the factor
/// that turns the hook's velocity into the solve's null-space motion (`dt` for an increment,
/// `dt / h` for a rate per unit of `tau`).
pub(crate) struct Preference<'t> {
    pub(crate) term: &'t mut dyn NullSpaceTerm,
    pub(crate) arm: usize,
    pub(crate) scale: f64,
}

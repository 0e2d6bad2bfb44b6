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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // tests fail loudly on purpose

    use super::*;
    use crate::ArmStepper;
    use coop_kinematics::{ArmWorkspace, Frame, robots};
    use coop_se3::{Twist, log_se3};
    use proptest::prelude::*;

    /// The same velocity everywhere, counting its calls.
    struct Constant(Vec<f64>, usize);

    impl NullSpaceTerm for Constant {
        fn velocity(&mut self, _arm: usize, _q: &[f64], velocity: &mut [f64]) {
            velocity.copy_from_slice(&self.0);
            self.1 += 1;
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

        /// `dq = s (I - J^+ J) v`: in the null space of J (the tool does not move to first
        /// order), and uphill for the preference (`v . dq = s |(I - J^+ J) v|^2 >= 0`).
        #[test]
        fn the_preference_moves_a_redundant_arm_in_its_null_space_only(
            u in prop::collection::vec(0.05..0.95f64, 7),
            v in prop::collection::vec(-1.0..1.0f64, 7),
        ) {
            let model = robots::panda();
            let q0: Vec<f64> = model
                .joints()
                .iter()
                .zip(&u)
                .map(|(j, u)| j.limits.lower + u * (j.limits.upper - j.limits.lower))
                .collect();
            let (mut arm, sigma) = ArmStepper::new(&model, &q0).unwrap();
            prop_assume!(sigma > 0.05);
            let start = *arm.base_from_tool();
            let mut term = Constant(v.clone(), 0);
            let mut preference = Preference { term: &mut term, arm: 0, scale: 1e-4 };
            arm.step_with(&Twist::zero(), 0.0, Some(&mut preference)).unwrap();
            prop_assert_eq!(term.1, 1);
            let dq: Vec<f64> = arm.q().iter().zip(&q0).map(|(a, b)| a - b).collect();
            let norm = dq.iter().map(|x| x * x).sum::<f64>().sqrt();
            let mut ws = ArmWorkspace::new(&model);
            model.jacobian(&mut ws, &q0, Frame::BaseAligned).unwrap();
            let tool_rate = ws.jacobian() * nalgebra::DVector::from_column_slice(&dq);
            // To rounding: dq is read back as q1 - q0, each entry within 4e-16 rad.
            let rounding = 1e-14;
            prop_assert!(tool_rate.norm() <= 1e-12 * norm + rounding, "{}", tool_rate.norm());
            let uphill: f64 = v.iter().zip(&dq).map(|(v, d)| v * d).sum();
            prop_assert!(uphill >= -rounding, "{uphill}");
            prop_assert!((uphill - 1e4 * norm * norm).abs() <= 1e-9 * uphill + rounding);
            // The tool moves at second order in |dq| only.
            let moved = log_se3(&(start.inverse() * arm.base_from_tool())).norm();
            prop_assert!(moved <= 10.0 * norm * norm, "{moved} for |dq| = {norm}");
        }
    }

    #[test]
    fn a_six_joint_arm_never_calls_the_term_and_moves_as_without_it() {
        let model = robots::rx90l();
        let q0 = [0.1, 0.5, 1.2, 0.2, 0.6, -0.3];
        let xi = Twist::new([1e-3, 0.0, -2e-3].into(), [0.0, 1e-3, 0.0].into());
        let (mut plain, _) = ArmStepper::new(&model, &q0).unwrap();
        let (mut with, _) = ArmStepper::new(&model, &q0).unwrap();
        let mut term = Constant(vec![1.0; 6], 0);
        let mut preference = Preference {
            term: &mut term,
            arm: 0,
            scale: 1.0,
        };
        plain.step(&xi).unwrap();
        with.step_with(&xi, 0.0, Some(&mut preference)).unwrap();
        with.midpoint_with(&xi, &xi, 0.1, 0.0, Some(&mut preference))
            .unwrap();
        plain.midpoint(&xi, &xi, 0.1, 0.0).unwrap();
        assert_eq!(plain.q(), with.q());
        assert_eq!(term.1, 0);
    }
}

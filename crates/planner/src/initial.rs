//! Step 0 of Sec. 3.3: every arm's initial configuration by IK at its grasp, and the IK that a
//! periodic re-initialisation (`PlannerConfig::reinit_every`) solves along the path.

use coop_grasp::CooperativeSystem;
use coop_kinematics::ik::{Branch, IkError, IkSettings, SphericalWristIk};
use coop_kinematics::{ArmModel, ArmWorkspace};
use coop_se3::Isometry3;

use crate::config::PlannerConfig;
use crate::error::{InitialError, PlanError};
use crate::joints::Joints;

/// How an arm's initial configuration is found (Step 0).
#[derive(Clone, Debug, PartialEq)]
pub enum InitialConfiguration {
    /// The closed-form IK solution of this branch.
    Branch(Branch),
    /// The IK solution nearest to this configuration (closed form if the arm has one, numeric
    /// from this seed otherwise).
    Near(Vec<f64>),
    /// This configuration, checked to reach the grasp.
    Given(Vec<f64>),
}

/// Step 0: every arm's initial configuration, at the grasp of `world_from_master_grasp`.
pub(crate) fn initial_configurations(
    system: &CooperativeSystem,
    world_from_master_grasp: &Isometry3<f64>,
    initial: &[InitialConfiguration],
    config: &PlannerConfig,
) -> Result<Vec<Joints>, PlanError> {
    if initial.len() != system.len() {
        return Err(PlanError::InitialCount {
            given: initial.len(),
            arms: system.len(),
        });
    }
    let mut configurations = Vec::with_capacity(system.len());
    for (i, (arm, how)) in system.arms().iter().zip(initial).enumerate() {
        let target = system.desired_base_from_tool(i, world_from_master_grasp);
        let q = initial_configuration(&arm.model, &target, how, config.initial_tolerance).map_err(
            |source| PlanError::Unreachable {
                arm: arm.name.clone(),
                source,
            },
        )?;
        for (j, (joint, &value)) in arm.model.joints().iter().zip(&q).enumerate() {
            if config.check_joint_limits && !joint.limits.contains(value) {
                return Err(PlanError::InitialOutsideLimits {
                    arm: arm.name.clone(),
                    joint: j + 1,
                    value,
                    lower: joint.limits.lower,
                    upper: joint.limits.upper,
                });
            }
        }
        configurations.push(q);
    }
    Ok(configurations)
}

/// One arm's configuration at `target` (its tool pose in its base), found as `how` says and
/// within `tolerance` of the target.
fn initial_configuration(
    model: &ArmModel,
    target: &Isometry3<f64>,
    how: &InitialConfiguration,
    tolerance: f64,
) -> Result<Joints, InitialError> {
    let mut ws = ArmWorkspace::new(model);
    let closed_form = SphericalWristIk::new(model);
    // A Given or Near vector must fit the arm (the Joints below would not hold more).
    if let InitialConfiguration::Near(q) | InitialConfiguration::Given(q) = how {
        model.check_joint_vector(q)?;
    }
    // The residual of the closed form's branch solution is the one measured below (the same
    // function of the same q and target); the other cases measure it there.
    let mut known_residual = None;
    let q: Joints = match (how, closed_form) {
        (InitialConfiguration::Branch(branch), Ok(ik)) => {
            let solution = ik.solve_branch(target, *branch)?;
            known_residual = Some(solution.residual);
            solution.q.into_iter().collect()
        }
        (InitialConfiguration::Branch(branch), Err(source)) => {
            return Err(InitialError::NoClosedForm {
                branch: *branch,
                source,
            });
        }
        (InitialConfiguration::Near(reference), Ok(ik)) => {
            ik.solve_nearest(target, reference)?.q.into_iter().collect()
        }
        (InitialConfiguration::Near(seed), Err(_)) => {
            let mut q = seed.clone();
            model.solve_ik(&mut ws, target, &mut q, &IkSettings::default())?;
            q.iter().copied().collect()
        }
        (InitialConfiguration::Given(q), _) => {
            let residual = model.pose_residual(&mut ws, q, target)?;
            if residual > tolerance {
                return Err(InitialError::GivenMissesGrasp {
                    residual,
                    tolerance,
                });
            }
            q.iter().copied().collect()
        }
    };
    let residual = match known_residual {
        Some(residual) => residual,
        None => model.pose_residual(&mut ws, &q, target)?,
    };
    if residual > tolerance {
        return Err(InitialError::IkResidual {
            residual,
            tolerance,
        });
    }
    Ok(q)
}

/// The IK solution at `target` nearest `q`: the closed form when the arm has one, else numeric
/// IK started from `q`.
pub(crate) fn reinitialised(
    model: &ArmModel,
    closed_form: Option<&SphericalWristIk>,
    target: &Isometry3<f64>,
    q: &[f64],
) -> Result<Joints, IkError> {
    match closed_form {
        Some(ik) => ik
            .solve_nearest(target, q)
            .map(|s| s.q.into_iter().collect()),
        None => {
            let mut ws = ArmWorkspace::new(model);
            let mut q = q.to_vec();
            model.solve_ik(&mut ws, target, &mut q, &IkSettings::default())?;
            Ok(q.iter().copied().collect())
        }
    }
}

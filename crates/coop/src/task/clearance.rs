//! `[planner] clearance_gain`: the null-space term that pushes a redundant arm's links away from
//! their nearest obstacle (`crate::clearance`), checked against what the task has to push from.

use coop_collision::Attachment;
use coop_grasp::CooperativeSystem;

use super::check::finite;
use super::collision::CollisionSetup;
use super::error::{Kind, field_error};

const FIELD: &str = "planner.clearance_gain";

/// The gain (0 when the field is left out), refused unless it is finite and at least 0 and,
/// when above 0, unless the task has a collision check with an obstacle or a floor and an arm
/// of more than six joints with link or tool geometry (without, the term could do nothing: a
/// mistake in the file).
pub(super) fn clearance_gain(
    value: Option<f64>,
    collision: Option<&CollisionSetup>,
    system: &CooperativeSystem,
) -> Result<f64, Kind> {
    let Some(gain) = value else {
        return Ok(0.0);
    };
    let gain = finite(FIELD, None, gain)?;
    if gain < 0.0 {
        return Err(field_error(
            FIELD,
            None,
            format!("must be at least 0 (0: off), got {gain}"),
        ));
    }
    if gain == 0.0 {
        return Ok(0.0);
    }
    let Some(setup) = collision else {
        return Err(field_error(
            FIELD,
            None,
            "`[planner] clearance_gain` pushes the links away from obstacles, but this task has \
             no collision check (no geometry, or `[collision] check = false`): add \
             `[[obstacles]]` or `[collision] floor`, or remove `[planner] clearance_gain`",
        ));
    };
    if setup.obstacles.is_empty() && setup.floor.is_none() {
        return Err(field_error(
            FIELD,
            None,
            "`[planner] clearance_gain` pushes the links away from obstacles and the floor, but \
             this task has neither: add `[[obstacles]]` or `[collision] floor`, or remove \
             `[planner] clearance_gain`",
        ));
    }
    if system.arms().iter().all(|a| a.model.dof() <= 6) {
        return Err(field_error(
            FIELD,
            None,
            "`[planner] clearance_gain` moves redundant arms (more than six joints) in the null \
             space of their Jacobian; every arm of this task has six joints, so it could do \
             nothing: remove it",
        ));
    }
    // A link or tool body on a redundant arm: what the term pushes.
    let pushed = setup.arm_bodies.iter().any(|b| match b.attachment {
        Attachment::Link { arm, .. } | Attachment::Tool { arm } => {
            system.arms()[arm].model.dof() > 6
        }
        _ => false,
    });
    if !pushed {
        return Err(field_error(
            FIELD,
            None,
            "`[planner] clearance_gain` pushes the links of the arms of more than six joints, \
             but none of them has link geometry (`<collision>` in its URDF, `radius` in its DH \
             table) or a `tool_geometry`: add some, or remove `[planner] clearance_gain`",
        ));
    }
    Ok(gain)
}

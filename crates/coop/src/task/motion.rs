//! The `[motion]` table: the frame F the eq. (9) motion is prescribed for, F at t = 0 and at
//! t_f (a final pose, or a relative motion in world or moving axes), and the master grasp frame
//! riding on F.

use coop_planner::Motion;
use coop_se3::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::check::{angle_field, finite3, optional_pose};
use super::error::{Kind, field_error};
use super::file::{MotionSection, PoseSection};
use super::resolved::{AppliedTo, GraspForm};

/// The motion and the frame it is applied to. `object_from_master_grasp` is the master's grasp
/// in the object form.
pub(super) fn resolve_motion(
    motion: &MotionSection,
    grasp_form: GraspForm,
    world_from_object: Option<Isometry3<f64>>,
    object_from_master_grasp: Option<&Isometry3<f64>>,
) -> Result<(Motion, AppliedTo), Kind> {
    let applied_to = applied_to(&motion.applied_to)?;
    let world_from_master_grasp = initial_master_grasp(
        motion,
        grasp_form,
        world_from_object,
        object_from_master_grasp,
    )?;
    // The frame F and the master grasp frame in it.
    let (frame_initial, frame_from_master_grasp, final_name, other_final) = match applied_to {
        AppliedTo::MasterGrasp => (
            world_from_master_grasp,
            Isometry3::identity(),
            "final_master_grasp",
            "final_object",
        ),
        AppliedTo::Object => {
            let Some(o) = world_from_object else {
                return Err(field_error(
                    "motion.applied_to",
                    None,
                    "\"object\" needs the object's pose at t = 0: add `pose` to the [object] table",
                ));
            };
            (
                o,
                o.inverse() * world_from_master_grasp,
                "final_object",
                "final_master_grasp",
            )
        }
    };
    let (final_given, other_given) = match applied_to {
        AppliedTo::MasterGrasp => (&motion.final_master_grasp, &motion.final_object),
        AppliedTo::Object => (&motion.final_object, &motion.final_master_grasp),
    };
    if other_given.is_some() {
        return Err(field_error(
            format!("motion.{other_final}"),
            None,
            format!(
                "the motion is applied to the {} frame (applied_to = \"{}\"): give `{final_name}`",
                applied_to.as_str(),
                applied_to.as_str()
            ),
        ));
    }
    let frame_final = final_frame(motion, final_given, final_name, &frame_initial)?;
    Ok((
        Motion::on_frame(&frame_initial, &frame_final, frame_from_master_grasp),
        applied_to,
    ))
}

fn applied_to(text: &str) -> Result<AppliedTo, Kind> {
    match text {
        "master-grasp" => Ok(AppliedTo::MasterGrasp),
        "object" => Ok(AppliedTo::Object),
        other => Err(field_error(
            "motion.applied_to",
            None,
            format!("unknown frame `{other}` (expected \"master-grasp\" or \"object\")"),
        )),
    }
}

/// The master grasp frame at t = 0: given in the paper form, from the object's pose in the
/// object form.
fn initial_master_grasp(
    motion: &MotionSection,
    grasp_form: GraspForm,
    world_from_object: Option<Isometry3<f64>>,
    object_from_master_grasp: Option<&Isometry3<f64>>,
) -> Result<Isometry3<f64>, Kind> {
    let initial = optional_pose(
        &motion.initial_master_grasp,
        "motion.initial_master_grasp",
        None,
    )?;
    match (grasp_form, initial) {
        (GraspForm::Paper, Some(g)) => Ok(g),
        (GraspForm::Paper, None) => Err(field_error(
            "motion.initial_master_grasp",
            None,
            "missing: with grasps in the paper form (master_grasp_from_grasp) give the master's grasp frame at t = 0",
        )),
        (GraspForm::Object, Some(_)) => Err(field_error(
            "motion.initial_master_grasp",
            None,
            "with grasps in the object form the master's grasp frame at t = 0 follows from object.pose and its object_from_grasp: remove this field",
        )),
        (GraspForm::Object, None) => match (world_from_object, object_from_master_grasp) {
            (Some(o), Some(g)) => Ok(o * g),
            _ => Err(field_error(
                "object.pose",
                None,
                "missing: the object form needs the object's pose at t = 0",
            )),
        },
    }
}

/// F at t_f: the final pose `final_name`, or the relative motion from `frame_initial`.
fn final_frame(
    motion: &MotionSection,
    final_given: &Option<PoseSection>,
    final_name: &str,
    frame_initial: &Isometry3<f64>,
) -> Result<Isometry3<f64>, Kind> {
    let relative_given = motion.translation.is_some()
        || motion.axis.is_some()
        || motion.angle.is_some()
        || motion.angle_deg.is_some()
        || motion.frame.is_some();
    match (final_given, relative_given) {
        (Some(_), true) => Err(field_error(
            "motion",
            None,
            format!(
                "give the final pose either as `{final_name}` or as a relative motion (`translation`, `axis`, `angle`/`angle_deg`, `frame`), not both"
            ),
        )),
        (None, false) => Err(field_error(
            "motion",
            None,
            format!(
                "missing final pose: give `{final_name}` or a relative motion (`translation`, `axis` with `angle`/`angle_deg`, `frame`)"
            ),
        )),
        (Some(pose), false) => pose.resolve(&format!("motion.{final_name}"), None),
        (None, true) => relative_final(motion, frame_initial),
    }
}

fn relative_final(
    motion: &MotionSection,
    frame_initial: &Isometry3<f64>,
) -> Result<Isometry3<f64>, Kind> {
    let translation = match motion.translation.map(|a| a.0) {
        Some(t) => finite3("motion.translation", None, t)?,
        None => Vector3::zeros(),
    };
    let angle = angle_field("motion", "angle", None, motion.angle, motion.angle_deg)?;
    let rotation = match (motion.axis.map(|a| a.0), angle) {
        (Some(axis), Some(angle)) => {
            let axis = finite3("motion.axis", None, axis)?;
            let Some(axis) = Unit::try_new(axis, 1e-12) else {
                return Err(field_error(
                    "motion.axis",
                    None,
                    "the rotation axis has zero length: give a non-zero direction, e.g. [1, 0, 0]",
                ));
            };
            if angle.abs() >= std::f64::consts::PI {
                return Err(field_error(
                    if motion.angle_deg.is_some() {
                        "motion.angle_deg"
                    } else {
                        "motion.angle"
                    },
                    None,
                    format!(
                        "{:.3} deg: the motion's rotation must be below 180 deg in magnitude (eq. 12 takes the shorter way round)",
                        angle.to_degrees()
                    ),
                ));
            }
            UnitQuaternion::from_axis_angle(&axis, angle)
        }
        (Some(_), None) => {
            return Err(field_error(
                "motion.axis",
                None,
                "an axis needs its angle: give `angle` (rad) or `angle_deg`",
            ));
        }
        (None, Some(_)) => {
            return Err(field_error(
                "motion.axis",
                None,
                "missing: an angle needs its rotation axis",
            ));
        }
        (None, None) => UnitQuaternion::identity(),
    };
    match motion.frame.as_deref() {
        // World axes: the origin moves by `translation`, the frame turns about a world-parallel
        // axis through its origin.
        Some("world") => Ok(Isometry3::from_parts(
            Translation3::from(frame_initial.translation.vector + translation),
            rotation * frame_initial.rotation,
        )),
        // The moving frame's own initial axes: F(t_f) = F(0) [R p; 0 1].
        Some("moving") => {
            Ok(frame_initial * Isometry3::from_parts(Translation3::from(translation), rotation))
        }
        Some(other) => Err(field_error(
            "motion.frame",
            None,
            format!("unknown frame `{other}` (expected \"world\" or \"moving\")"),
        )),
        None => Err(field_error(
            "motion.frame",
            None,
            "missing: say in which axes the relative motion is given, \"world\" or \"moving\"",
        )),
    }
}

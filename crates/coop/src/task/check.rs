//! Checks of single values of a task file, and coop's limits on a task's size. The unit and
//! finiteness checks are the robot-file parser's ([`coop_kinematics::fields`]), with the task's
//! wording and the arm added.

use coop_kinematics::ExactArray;
use coop_kinematics::fields::{self, FieldError};
use coop_planner::MAX_STEPS;
use coop_se3::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3, rotation_from_matrix3};

use super::error::{Kind, field_error, from_field_error};
use super::file::PoseSection;

/// The largest task file coop reads: 1 MiB (a task with 64 arms is about 20 kB).
pub const MAX_TASK_FILE_BYTES: usize = 1 << 20;

/// The most arms in one task: 256. The relative errors are summed over all m (m - 1) / 2 pairs
/// at every instant, so cost grows as m^2; the sweeps in docs/performance.md go to 64.
pub const MAX_ARMS: usize = 256;

/// The message for a number of steps outside 1..=[`MAX_STEPS`] (for the task file and for
/// front ends that take a number of steps).
pub fn steps_message(n: i128) -> String {
    if n < 1 {
        format!("the number of steps N must be at least 1, got {n}")
    } else {
        format!(
            "the number of steps N must be at most {MAX_STEPS} (10^7), got {n}: a plan of that \
             many steps would run for hours"
        )
    }
}

/// A shared check's result, its error with the arm.
fn with_arm<T>(result: Result<T, FieldError>, arm: Option<&str>) -> Result<T, Kind> {
    result.map_err(|e| from_field_error(e, arm))
}

pub(super) fn finite(field: &str, arm: Option<&str>, value: f64) -> Result<f64, Kind> {
    with_arm(fields::finite(field, value), arm)
}

pub(super) fn finite3(field: &str, arm: Option<&str>, v: [f64; 3]) -> Result<Vector3<f64>, Kind> {
    let v = with_arm(fields::finite3(field, v), arm)?;
    Ok(Vector3::new(v[0], v[1], v[2]))
}

/// `x` or `x_deg` (never both), in radians.
pub(super) fn angle_field(
    field: &str,
    name: &str,
    arm: Option<&str>,
    radians: Option<f64>,
    degrees: Option<f64>,
) -> Result<Option<f64>, Kind> {
    let Some(read) = with_arm(fields::one_of(field, name, radians, degrees, 1.0), arm)? else {
        return Ok(None);
    };
    finite(&read.field, arm, read.value).map(Some)
}

impl PoseSection {
    /// The pose `{ xyz, rpy | rpy_deg | rotation }` at `field`.
    pub(super) fn resolve(&self, field: &str, arm: Option<&str>) -> Result<Isometry3<f64>, Kind> {
        let xyz = match self.xyz.map(|a| a.0) {
            Some(v) => finite3(&format!("{field}.xyz"), arm, v)?,
            None => Vector3::zeros(),
        };
        let given: Vec<&str> = [
            ("rpy", self.rpy.is_some()),
            ("rpy_deg", self.rpy_deg.is_some()),
            ("rotation", self.rotation.is_some()),
        ]
        .into_iter()
        .filter_map(|(name, set)| set.then_some(name))
        .collect();
        if given.len() > 1 {
            return Err(field_error(
                format!("{field}.{}", given[1]),
                arm,
                format!(
                    "give one of `rpy` (rad), `rpy_deg` or `rotation`, not both `{}` and `{}`",
                    given[0], given[1]
                ),
            ));
        }
        let rotation = if let Some(ExactArray(rows)) = self.rotation {
            rotation_field(field, arm, rows.map(|r| r.0))?
        } else {
            let rpy = self.rpy.map(|a| a.0);
            match with_arm(fields::rpy(field, rpy, self.rpy_deg.map(|a| a.0)), arm)? {
                Some(read) => {
                    if rpy.is_some() {
                        for (i, &angle) in read.value.iter().enumerate() {
                            let at = format!("{}[{i}]", read.field);
                            with_arm(fields::within_a_turn(&at, "rpy", angle), arm)?;
                        }
                    }
                    let [roll, pitch, yaw] = read.value;
                    UnitQuaternion::from_euler_angles(roll, pitch, yaw)
                }
                None => UnitQuaternion::identity(),
            }
        };
        Ok(Isometry3::from_parts(Translation3::from(xyz), rotation))
    }
}

/// The rotation given as the rows of a matrix at `field.rotation`.
fn rotation_field(
    field: &str,
    arm: Option<&str>,
    rows: [[f64; 3]; 3],
) -> Result<UnitQuaternion<f64>, Kind> {
    for (i, row) in rows.iter().enumerate() {
        finite3(&format!("{field}.rotation[{i}]"), arm, *row)?;
    }
    let m = Matrix3::from_fn(|i, j| rows[i][j]);
    let r = rotation_from_matrix3(&m).map_err(|e| {
        field_error(
            format!("{field}.rotation"),
            arm,
            format!("not a rotation matrix (rows, to 1e-9): {e}"),
        )
    })?;
    Ok(UnitQuaternion::from_rotation_matrix(&r))
}

pub(super) fn optional_pose(
    pose: &Option<PoseSection>,
    field: &str,
    arm: Option<&str>,
) -> Result<Option<Isometry3<f64>>, Kind> {
    pose.as_ref().map(|p| p.resolve(field, arm)).transpose()
}

pub(super) fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

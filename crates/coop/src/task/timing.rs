//! `[task] timing` and the object's limits of `[motion]` (`max_speed`, `max_angular_speed`,
//! `max_acceleration`): how a plan is timed (docs/timing.md).

use coop_timing::ObjectLimits;

use super::check::finite;
use super::error::{Kind, field_error};

/// How the task's plans are timed.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TimingSettings {
    /// `timing = "optimal"`: the time-optimal law of every arm's joint limits (TOPP-RA);
    /// `"profile"` (the default) keeps `duration` and `profile`.
    pub optimal: bool,
    /// The limits on the frame F the motion is prescribed for.
    pub object: ObjectLimits,
}

/// The `[task] timing` value and the `[motion]` limits, checked.
pub(super) fn timing_settings(
    timing: Option<&str>,
    max_speed: Option<f64>,
    max_angular_speed: Option<f64>,
    max_acceleration: Option<f64>,
) -> Result<TimingSettings, Kind> {
    let optimal = match timing {
        None | Some("profile") => false,
        Some("optimal") => true,
        Some(other) => {
            return Err(field_error(
                "task.timing",
                None,
                format!("unknown timing `{other}` (expected \"profile\" or \"optimal\")"),
            ));
        }
    };
    let limit = |field: &str, value: Option<f64>| -> Result<Option<f64>, Kind> {
        let Some(v) = value else { return Ok(None) };
        let v = finite(field, None, v)?;
        if v <= 0.0 {
            return Err(field_error(
                field,
                None,
                format!("must be positive, got {v}"),
            ));
        }
        Ok(Some(v))
    };
    Ok(TimingSettings {
        optimal,
        object: ObjectLimits {
            max_speed: limit("motion.max_speed", max_speed)?,
            max_angular_speed: limit("motion.max_angular_speed", max_angular_speed)?,
            max_acceleration: limit("motion.max_acceleration", max_acceleration)?,
        },
    })
}

//! The `[planner]` table: the planner's settings, each checked against its allowed range.

use coop_planner::{Damping, MAX_NEWTON_ITERATIONS, MAX_STEPS, PlannerConfig};

use super::check::finite;
use super::error::{Kind, field_error};
use super::file::PlannerSection;

/// The defaults with the values of `[planner]`, for a motion of `duration` seconds.
pub(super) fn planner_settings(
    planner: &PlannerSection,
    duration: f64,
) -> Result<PlannerConfig, Kind> {
    let mut settings = PlannerConfig {
        duration,
        ..PlannerConfig::default()
    };
    if let Some(v) = positive("planner.newton_tolerance", planner.newton_tolerance, false)? {
        settings.newton_tolerance = v;
    }
    if let Some(v) = positive("planner.min_sigma", planner.min_sigma, true)? {
        settings.min_sigma = v;
    }
    if let Some(v) = positive("planner.null_space_gain", planner.null_space_gain, true)? {
        settings.null_space_gain = v;
    }
    if let Some(damping) = damping(planner)? {
        settings.damping = Some(damping);
    }
    if let Some(v) = positive("planner.sigma_tolerance", planner.sigma_tolerance, true)? {
        if v >= 1.0 {
            return Err(field_error(
                "planner.sigma_tolerance",
                None,
                format!("must be below 1 (a relative accuracy), got {v}"),
            ));
        }
        settings.sigma_tolerance = v;
    }
    if let Some(v) = positive(
        "planner.initial_tolerance",
        planner.initial_tolerance,
        false,
    )? {
        settings.initial_tolerance = v;
    }
    if let Some(n) = planner.newton_max_iterations {
        settings.newton_max_iterations = newton_max_iterations(n)?;
    }
    if let Some(k) = planner.reinit_every {
        settings.reinit_every = Some(reinit_every(k)?);
    }
    if let Some(pairs) = &planner.metric_pairs {
        settings.metric_pairs = pairs
            .parse()
            .map_err(|e: String| field_error("planner.metric_pairs", None, e))?;
    }
    if let Some(check) = planner.check_joint_limits {
        settings.check_joint_limits = check;
    }
    if let Some(v) = positive("planner.max_joint_step", planner.max_joint_step, false)? {
        settings.max_joint_step = v;
    }
    Ok(settings)
}

/// `value`, if it is finite and positive (or zero, when `allow_zero`).
fn positive(field: &str, value: Option<f64>, allow_zero: bool) -> Result<Option<f64>, Kind> {
    let Some(v) = value else {
        return Ok(None);
    };
    let v = finite(field, None, v)?;
    if v < 0.0 || (!allow_zero && v == 0.0) {
        Err(field_error(
            field,
            None,
            format!(
                "must be {}, got {v}",
                if allow_zero { "at least 0" } else { "positive" }
            ),
        ))
    } else {
        Ok(Some(v))
    }
}

/// Singularity robustness: `None` for "stop" (the paper's, the default), the damping of
/// "damped"; the `damping_*` keys apply to "damped" only.
fn damping(planner: &PlannerSection) -> Result<Option<Damping>, Kind> {
    let damped = match planner.singularity.as_deref() {
        None | Some("stop") => false,
        Some("damped") => true,
        Some(other) => {
            return Err(field_error(
                "planner.singularity",
                None,
                format!("unknown value `{other}`: give \"stop\" (the default) or \"damped\""),
            ));
        }
    };
    let damping_fields = [
        ("planner.damping_onset", planner.damping_onset),
        ("planner.damping_max", planner.damping_max),
        ("planner.damping_min_scale", planner.damping_min_scale),
    ];
    if !damped {
        return match damping_fields.iter().find(|(_, v)| v.is_some()) {
            Some((field, _)) => Err(field_error(
                *field,
                None,
                "applies with `singularity = \"damped\"` only; add it or remove this key",
            )),
            None => Ok(None),
        };
    }
    let mut damping = Damping::default();
    if let Some(v) = positive("planner.damping_onset", planner.damping_onset, false)? {
        damping.onset = v;
    }
    if let Some(v) = positive("planner.damping_max", planner.damping_max, false)? {
        damping.max = v;
    }
    if let Some(v) = positive(
        "planner.damping_min_scale",
        planner.damping_min_scale,
        false,
    )? {
        if v > 1.0 {
            return Err(field_error(
                "planner.damping_min_scale",
                None,
                format!("must be at most 1 (a fraction of a step), got {v}"),
            ));
        }
        damping.min_scale = v;
    }
    Ok(Some(damping))
}

fn newton_max_iterations(n: i64) -> Result<usize, Kind> {
    usize::try_from(n)
        .ok()
        .filter(|n| (1..=MAX_NEWTON_ITERATIONS).contains(n))
        .ok_or_else(|| {
            field_error(
                "planner.newton_max_iterations",
                None,
                format!("must be between 1 and {MAX_NEWTON_ITERATIONS}, got {n}"),
            )
        })
}

fn reinit_every(k: i64) -> Result<usize, Kind> {
    usize::try_from(k)
        .ok()
        .filter(|&k| (1..=MAX_STEPS).contains(&k))
        .ok_or_else(|| {
            field_error(
                "planner.reinit_every",
                None,
                format!(
                    "K must be a number of steps from 1 to {MAX_STEPS}, got {k} (leave it out \
                     for no re-initialisation)"
                ),
            )
        })
}

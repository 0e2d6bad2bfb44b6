//! Task generators: real, reachable tasks for scaling studies (`coop generate`).
//!
//! [`ring_task`] places m RX-90L arms evenly around a round table, each base facing the centre,
//! all grasping the rim of one disc (object form), and prescribes a motion of the disc's centre:
//! up 0.2 m and a turn about the vertical. The geometry scales with m so that neighbouring bases
//! stay at least 0.8 m apart along the ring while every grasp stays 0.85 m in front of its base:
//!
//! - base ring radius `R = max(1.5, 0.8 m / (2 pi))` (or the `radius` argument);
//! - disc radius `r = R - 0.85`;
//! - turn angle `min(15 deg, 0.35 m / r)`, so that no grasp point moves more than 0.35 m along the
//!   rim (a large disc turned by 15 deg would carry its rim out of the arms' reach).
//!
//! ```
//! use coop::generate::ring_task;
//! use coop::planner::Mode;
//! use coop::task::Task;
//!
//! let text = ring_task(8, None).unwrap();
//! let tasks = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tasks"); // robots at ../robots
//! let task = Task::from_toml_str(&text, tasks.as_ref()).unwrap();
//! assert_eq!(task.system.len(), 8);
//! let run = task.plan(20, Mode::Newton).unwrap();
//! assert!(run.summary.metrics.eps_p.max <= 1e-9);
//! ```

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Component, Path, PathBuf};

/// The robot path written by [`ring_task`]: the RX-90L, relative to `tasks/`.
pub const RING_ROBOT: &str = "../robots/rx90l.toml";

/// Smallest spacing between neighbouring bases (chord, m) [`check_ring`] accepts.
pub const MIN_BASE_SPACING: f64 = 0.75;

/// Horizontal distance from each base to its grasp point on the rim (m).
pub const GRASP_DISTANCE: f64 = 0.85;

/// Smallest disc radius (m) [`check_ring`] accepts.
pub const MIN_DISC_RADIUS: f64 = 0.2;

/// Height of the disc's centre above the floor at t = 0 (m).
pub const DISC_HEIGHT: f64 = 0.35;

/// Lift of the disc's centre over the motion (m).
pub const LIFT: f64 = 0.2;

/// Largest turn of the disc about the vertical (deg).
pub const MAX_TURN_DEG: f64 = 15.0;

/// Largest distance a grasp point travels along the rim during the turn (m).
pub const MAX_RIM_TRAVEL: f64 = 0.35;

/// The default base ring radius for `arms` arms: `max(1.5, 0.8 arms / (2 pi))` m, bases 0.8 m
/// apart along the ring from 12 arms on.
pub fn default_ring_radius(arms: usize) -> f64 {
    (0.8 * arms as f64 / (2.0 * PI)).max(1.5)
}

/// The geometry [`ring_task`] writes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RingGeometry {
    /// Number of arms m.
    pub arms: usize,
    /// Base ring radius R (m): distance of each base origin from the table's centre.
    pub radius: f64,
    /// Disc radius `R - 0.85` (m).
    pub disc_radius: f64,
    /// Chord between neighbouring bases (m).
    pub base_spacing: f64,
    /// The disc's turn about the vertical (deg).
    pub turn_deg: f64,
}

impl RingGeometry {
    /// The geometry for `arms` arms and base ring radius `radius` (default
    /// [`default_ring_radius`]).
    pub fn new(arms: usize, radius: Option<f64>) -> Self {
        let radius = radius.unwrap_or_else(|| default_ring_radius(arms));
        let disc_radius = radius - GRASP_DISTANCE;
        Self {
            arms,
            radius,
            disc_radius,
            base_spacing: 2.0 * radius * (PI / arms as f64).sin(),
            turn_deg: MAX_TURN_DEG.min((MAX_RIM_TRAVEL / disc_radius).to_degrees()),
        }
    }
}

/// Arguments [`check_ring`] refuses: the message names the parameter and its value
/// (`arms = 1: ...`).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GenerateError {
    /// Fewer than 2 arms.
    #[error("arms = {arms}: a cooperative task needs at least 2 arms")]
    TooFewArms {
        /// The number of arms asked for.
        arms: usize,
    },
    /// More arms than a task may have.
    #[error("arms = {arms}: a task has at most {max} arms")]
    TooManyArms {
        /// The number of arms asked for.
        arms: usize,
        /// The limit, [`MAX_ARMS`](crate::task::MAX_ARMS).
        max: usize,
    },
    /// A base ring radius that is not finite or leaves a disc smaller than [`MIN_DISC_RADIUS`].
    #[error(
        "radius = {radius}: the base ring radius must be at least {min} m (the disc's radius is \
         the ring's minus {GRASP_DISTANCE} m, and must be at least {MIN_DISC_RADIUS} m)"
    )]
    RadiusTooSmall {
        /// The radius asked for (m).
        radius: f64,
        /// The smallest radius accepted (m).
        min: f64,
    },
    /// Neighbouring bases closer than [`MIN_BASE_SPACING`] on the ring.
    #[error(
        "radius = {radius}: {arms} bases on this ring are only {spacing:.3} m apart (at least \
         {min_spacing} m needed; the default radius for {arms} arms is {default_radius:.3} m)"
    )]
    BasesTooClose {
        /// The radius asked for (m).
        radius: f64,
        /// The number of arms.
        arms: usize,
        /// The chord between neighbouring bases on this ring (m).
        spacing: f64,
        /// The smallest spacing accepted (m), [`MIN_BASE_SPACING`].
        min_spacing: f64,
        /// [`default_ring_radius`] for this number of arms (m).
        default_radius: f64,
    },
}

impl GenerateError {
    /// The parameter at fault: `"arms"` or `"radius"`.
    pub fn parameter(&self) -> &'static str {
        match self {
            GenerateError::TooFewArms { .. } | GenerateError::TooManyArms { .. } => "arms",
            GenerateError::RadiusTooSmall { .. } | GenerateError::BasesTooClose { .. } => "radius",
        }
    }
}

/// Checks the arguments of [`ring_task`]: 2 to [`MAX_ARMS`](crate::task::MAX_ARMS) arms, a
/// finite radius leaving a disc of at least 0.2 m, neighbouring bases at least 0.75 m apart.
pub fn check_ring(arms: usize, radius: Option<f64>) -> Result<RingGeometry, GenerateError> {
    if arms < 2 {
        return Err(GenerateError::TooFewArms { arms });
    }
    if arms > crate::task::MAX_ARMS {
        return Err(GenerateError::TooManyArms {
            arms,
            max: crate::task::MAX_ARMS,
        });
    }
    let g = RingGeometry::new(arms, radius);
    if !g.radius.is_finite() || g.disc_radius < MIN_DISC_RADIUS {
        return Err(GenerateError::RadiusTooSmall {
            radius: g.radius,
            min: GRASP_DISTANCE + MIN_DISC_RADIUS,
        });
    }
    if g.base_spacing < MIN_BASE_SPACING {
        return Err(GenerateError::BasesTooClose {
            radius: g.radius,
            arms,
            spacing: g.base_spacing,
            min_spacing: MIN_BASE_SPACING,
            default_radius: default_ring_radius(arms),
        });
    }
    Ok(g)
}

/// The ring task for `arms` RX-90L arms (robot `../robots/rx90l.toml`, for a file in `tasks/`)
/// with base ring radius `radius` (default [`default_ring_radius`]), as TOML text.
///
/// Errors: the [`GenerateError`] of [`check_ring`] when it refuses the arguments.
pub fn ring_task(arms: usize, radius: Option<f64>) -> Result<String, GenerateError> {
    ring_task_with_robot(arms, radius, RING_ROBOT)
}

/// [`ring_task`] with another robot path (written as given; relative to the task file's
/// directory). The geometry is made for the RX-90L's reach.
///
/// Errors: the [`GenerateError`] of [`check_ring`] when it refuses the arguments.
pub fn ring_task_with_robot(
    arms: usize,
    radius: Option<f64>,
    robot: &str,
) -> Result<String, GenerateError> {
    let g = check_ring(arms, radius)?;
    let robot = toml_string(robot);
    let mut s = String::new();
    // Writing to a String cannot fail.
    let _ = write_ring(&mut s, &g, &robot);
    Ok(s)
}

fn write_ring(s: &mut String, g: &RingGeometry, robot: &str) -> std::fmt::Result {
    write_task(s, g)?;
    write_arms(s, g, robot)?;
    write_object_and_motion(s, g)
}

/// The azimuth between neighbouring arms (deg).
fn step_deg(g: &RingGeometry) -> f64 {
    360.0 / g.arms as f64
}

/// The header comment and `[task]`.
fn write_task(s: &mut String, g: &RingGeometry) -> std::fmt::Result {
    let m = g.arms;
    let step_deg = step_deg(g);
    writeln!(
        s,
        "# {m} Staubli RX-90L evenly around a round table carry a disc (m = {m}), generated by\n\
         # `coop generate ring --arms {m}{}`. Bases on a ring of radius {} m ({} m apart),\n\
         # each facing the centre; grasps on the rim of a disc of radius {} m, {GRASP_DISTANCE} m \
         in front\n\
         # of each base (object form). The motion is prescribed for the disc's centre: up {LIFT} m \
         and\n\
         # {} deg about the vertical through it. Units: metres, radians unless a field ends in \
         _deg,\n\
         # seconds (docs/task-format.md).\n\
         #\n\
         # World frame: on the floor below the disc's centre, z up; arm Rk stands at azimuth\n\
         # (k - 1) * {} deg from the x axis.",
        if radius_is_default(g) {
            String::new()
        } else {
            format!(" --radius {}", num(g.radius))
        },
        num(g.radius),
        num(round_to(g.base_spacing, 1e-3)),
        num(g.disc_radius),
        num(g.turn_deg),
        num(step_deg),
    )?;
    writeln!(s)?;
    writeln!(s, "[task]")?;
    writeln!(s, "name = \"ring-{m}\"")?;
    writeln!(
        s,
        "description = \"{m} RX-90L around a disc of radius {} m: its centre up {LIFT} m and {} deg \
         about the vertical\"",
        num(g.disc_radius),
        num(g.turn_deg)
    )?;
    writeln!(s, "duration = 3.0")?;
    writeln!(s, "steps = [40, 400, 1000]")?;
    writeln!(s, "mode = [\"open-loop\", \"closed-loop\", \"newton\"]")?;
    writeln!(s, "master = \"R1\"")
}

/// One `[[arms]]` table per arm, evenly around the ring.
fn write_arms(s: &mut String, g: &RingGeometry, robot: &str) -> std::fmt::Result {
    let step_deg = step_deg(g);
    writeln!(s)?;
    writeln!(
        s,
        "# Arm Rk at azimuth phi: base at R (cos phi, sin phi, 0) turned by phi + 180 deg (base x\n\
         # towards the centre); grasp on the rim at r (cos phi, sin phi, 0) in the disc's frame, \
         turned\n\
         # by phi + 90 deg: its y axis points inwards (the tool's approach, Theta of eq. 3b: \
         z_tool =\n\
         # y_grasp, so the tool points at the disc), z up. All start in the branch \
         \"right-up-noflip\"."
    )?;
    for k in 0..g.arms {
        let phi_deg = step_deg * k as f64;
        let phi = phi_deg.to_radians();
        let (sin, cos) = phi.sin_cos();
        writeln!(s)?;
        writeln!(s, "[[arms]]")?;
        writeln!(s, "name = \"R{}\"", k + 1)?;
        writeln!(s, "robot = {robot}")?;
        writeln!(
            s,
            "base = {{ xyz = [{}, {}, 0.0], rpy_deg = [0.0, 0.0, {}] }}",
            num(g.radius * cos),
            num(g.radius * sin),
            num(wrap_deg(phi_deg + 180.0))
        )?;
        writeln!(
            s,
            "object_from_grasp = {{ xyz = [{}, {}, 0.0], rpy_deg = [0.0, 0.0, {}] }}",
            num(g.disc_radius * cos),
            num(g.disc_radius * sin),
            num(wrap_deg(phi_deg + 90.0))
        )?;
        writeln!(s, "branch = \"right-up-noflip\"")?;
    }
    Ok(())
}

/// `[object]` (the disc) and `[motion]` (its centre up and turned about the vertical).
fn write_object_and_motion(s: &mut String, g: &RingGeometry) -> std::fmt::Result {
    writeln!(s)?;
    writeln!(s, "[object]")?;
    writeln!(
        s,
        "pose = {{ xyz = [0.0, 0.0, {DISC_HEIGHT}] }}                 # world_from_object at t = 0: \
         the disc's centre"
    )?;
    let d = num(2.0 * g.disc_radius);
    writeln!(
        s,
        "size = [{d}, {d}, 0.03]                           # the disc's bounding box"
    )?;
    writeln!(s)?;
    writeln!(s, "[motion]")?;
    writeln!(
        s,
        "applied_to = \"object\"                             # eq. (9) moves the disc's centre \
         frame"
    )?;
    writeln!(s, "translation = [0.0, 0.0, {LIFT}]")?;
    writeln!(s, "axis = [0.0, 0.0, 1.0]")?;
    writeln!(s, "angle_deg = {}", num(g.turn_deg))?;
    writeln!(s, "frame = \"world\"")?;
    writeln!(s)?;
    // The object is a box (docs/collisions.md): the disc's bounding box, whose corners run
    // through the wrists of the arms at its diagonals, which a disc would clear.
    writeln!(
        s,
        "# The disc is drawn and checked as its bounding box, whose corners run through the wrists \
         of the\n# arms at its diagonals: the collision check is off until the object can be a disc."
    )?;
    writeln!(s, "[collision]")?;
    writeln!(s, "check = false")
}

fn radius_is_default(g: &RingGeometry) -> bool {
    g.radius == default_ring_radius(g.arms)
}

/// An angle in (-180, 180] deg.
fn wrap_deg(a: f64) -> f64 {
    let mut a = a % 360.0;
    if a > 180.0 {
        a -= 360.0;
    } else if a <= -180.0 {
        a += 360.0;
    }
    a
}

fn round_to(x: f64, unit: f64) -> f64 {
    (x / unit).round() * unit
}

/// A TOML float, rounded to 1e-9 (nm, or 1e-9 deg) so that `cos(90 deg)` prints as `0.0`.
fn num(x: f64) -> String {
    let r = round_to(x, 1e-9);
    let r = if r == 0.0 { 0.0 } else { r }; // no "-0.0"
    let text = format!("{r}");
    // `{}` may print many digits after rounding (0.1 + 0.2 style); 12 significant digits at
    // most are meaningful at 1e-9 here.
    let text = if text.len() > 16 {
        let t = format!("{r:.9}");
        t.trim_end_matches('0').to_owned()
    } else {
        text
    };
    if text.contains('.') || text.contains('e') {
        if text.ends_with('.') {
            format!("{text}0")
        } else {
            text
        }
    } else {
        format!("{text}.0")
    }
}

/// A TOML basic string.
fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The path that leads from directory `from` to `to`, both absolute (or both relative to the
/// same directory) and free of `..` after their common prefix in `from`: e.g. from `/a/tasks` to
/// `/a/robots/x.toml` it is `../robots/x.toml`.
pub fn relative_path(from: &Path, to: &Path) -> PathBuf {
    let from: Vec<Component<'_>> = from.components().collect();
    let to: Vec<Component<'_>> = to.components().collect();
    let common = from.iter().zip(&to).take_while(|(a, b)| a == b).count();
    let mut path = PathBuf::new();
    for c in &from[common..] {
        if !matches!(c, Component::CurDir) {
            path.push("..");
        }
    }
    for c in &to[common..] {
        path.push(c.as_os_str());
    }
    path
}

#[cfg(test)]
#[allow(clippy::unwrap_used)] // tests fail loudly on purpose
mod tests {
    use super::*;

    #[test]
    fn numbers_are_toml_floats() {
        assert_eq!(num(1.5), "1.5");
        assert_eq!(num(2.0), "2.0");
        assert_eq!(num(-0.0), "0.0");
        assert_eq!(num(1.5 * (PI / 2.0).cos()), "0.0");
        assert_eq!(num(0.1 + 0.2), "0.3");
        assert_eq!(num(-1.299038105676658), "-1.299038106");
    }

    #[test]
    fn angles_wrap() {
        assert_eq!(wrap_deg(180.0), 180.0);
        assert_eq!(wrap_deg(270.0), -90.0);
        assert_eq!(wrap_deg(-180.0), 180.0);
        assert_eq!(wrap_deg(450.0), 90.0);
    }

    #[test]
    fn relative_paths() {
        assert_eq!(
            relative_path(Path::new("/a/tasks"), Path::new("/a/robots/x.toml")),
            Path::new("../robots/x.toml")
        );
        assert_eq!(
            relative_path(Path::new("/a"), Path::new("/a/robots/x.toml")),
            Path::new("robots/x.toml")
        );
    }

    #[test]
    fn geometry_scales_with_m() {
        for m in [2, 3, 4, 8, 16, 64] {
            let g = check_ring(m, None).unwrap();
            assert!(g.base_spacing >= MIN_BASE_SPACING, "{g:?}");
            assert!(g.disc_radius >= 0.6, "{g:?}");
            assert!(g.disc_radius * g.turn_deg.to_radians() <= MAX_RIM_TRAVEL + 1e-12);
        }
        assert_eq!(
            check_ring(1, None),
            Err(GenerateError::TooFewArms { arms: 1 })
        );
        assert!(matches!(
            check_ring(8, Some(1.0)),
            Err(GenerateError::RadiusTooSmall { .. })
        ));
        assert!(matches!(
            check_ring(64, Some(3.0)),
            Err(GenerateError::BasesTooClose { .. })
        ));
        assert!(matches!(
            check_ring(4, Some(f64::NAN)),
            Err(GenerateError::RadiusTooSmall { .. })
        ));
    }

    #[test]
    fn messages_name_the_parameter_not_a_flag() {
        let e = check_ring(257, None).unwrap_err();
        assert_eq!(e.to_string(), "arms = 257: a task has at most 256 arms");
        assert_eq!(e.parameter(), "arms");
        let e = check_ring(4, Some(0.9)).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("radius = 0.9: the base ring radius must be at least 1.05 m"),
            "{e}"
        );
        assert_eq!(e.parameter(), "radius");
        let e = check_ring(64, Some(3.0)).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("radius = 3: 64 bases on this ring are only 0.294 m apart"),
            "{e}"
        );
    }
}

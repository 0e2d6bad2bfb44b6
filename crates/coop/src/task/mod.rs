//! Task files: a cooperative motion in TOML (`tasks/*.toml`), resolved into the planner's inputs.
//!
//! A task names the arms (robot file, base placement, grasp), the master, the object, the motion
//! and the runs (t_f, numbers of steps, modes). [`load_task`] reads a file and resolves it into a
//! [`Task`]: the [`CooperativeSystem`], the [`Motion`], one [`InitialConfiguration`] per arm and
//! the run list, ready for [`coop_planner::plan`]. The schema, with an example per field, is in
//! `docs/task-format.md`; in short:
//!
//! - lengths in metres, angles in radians unless the field name ends in `_deg` (give exactly
//!   one of `x` and `x_deg`), times in seconds;
//! - a pose is `{ xyz = [..], rpy = [..] }` (or `rpy_deg`, or `rotation` = rows of a rotation
//!   matrix), `R = Rz(yaw) Ry(pitch) Rx(roll)` as in URDF, named `a_from_b` as everywhere in coop;
//! - robot paths are relative to the task file's directory.
//!
//! Every mistake is a [`TaskError`] naming the file and the field (`arms[2].base.rpy_deg`), the
//! arm, or the problem; nothing panics.
//!
//! ```
//! use coop::task::Task;
//! use coop::planner::{Mode, plan};
//!
//! // The paper's Sec. 4 example, embedded in the library (robots included).
//! let task = Task::paper_example().unwrap();
//! assert_eq!(task.system.len(), 3);
//! assert_eq!(task.steps, [40, 400, 1000]);
//! let settings = task.settings(40, Mode::Newton);
//! let summary = plan(&task.system, &task.motion, &task.initial, &settings, &mut ()).unwrap();
//! assert!(summary.metrics.eps_p.max <= 1e-9);
//! ```

use std::fmt;
use std::marker::PhantomData;
use std::path::{Path, PathBuf};

use coop_grasp::{CooperativeArm, CooperativeSystem, GraspError, paper_tool_from_grasp};
use coop_kinematics::ik::Branch;
use coop_kinematics::{
    ArmModel, ChainSelection, ExactArray, JointKind, RobotFileError, RobotFileErrorKind,
    arm_from_dh_toml_str, arm_from_urdf_str, clip_long_lines, load_robot, robots,
};
use coop_planner::{
    Damping, InitialConfiguration, MAX_NEWTON_ITERATIONS, MAX_STEPS, Mode, Motion, PlannerSettings,
};
use coop_se3::{
    Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3, rotation_from_matrix3,
};
use serde::Deserialize;
use serde::de::{self, Deserializer, IntoDeserializer, SeqAccess, Visitor};

/// Text of `tasks/paper-rx90l.toml`, the paper's Sec. 4 example, embedded at compile time.
pub const PAPER_TASK_TOML: &str = include_str!("../../../tasks/paper-rx90l.toml");

/// The repository path of [`PAPER_TASK_TOML`], used in messages.
pub const PAPER_TASK_PATH: &str = "tasks/paper-rx90l.toml";

/// A task file that cannot be used: the file, and what is wrong where.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}: {kind}", path.display())]
pub struct TaskError {
    /// The task file (`<string>` for text given in memory).
    pub path: PathBuf,
    /// What is wrong.
    pub kind: TaskErrorKind,
}

/// What is wrong with a task file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TaskErrorKind {
    /// The file cannot be read.
    #[error("cannot read the file: {0}")]
    Io(String),
    /// TOML syntax, a value of the wrong type, a missing or an unknown field.
    #[error("{0}")]
    Syntax(String),
    /// A field has a value that is not allowed, or fields that do not go together.
    #[error("{field}{}: {message}", arm_suffix(.arm))]
    Field {
        /// Where, e.g. `arms[2].base.rpy_deg` or `motion`.
        field: String,
        /// The arm's name, when the field belongs to an arm.
        arm: Option<String>,
        /// What is wrong, and what to do.
        message: String,
    },
    /// An arm's robot file cannot be loaded.
    #[error("arms[{index}].robot (arm `{arm}`): {error}")]
    Robot {
        /// Position of the arm in `[[arms]]` (from 0).
        index: usize,
        /// Arm name.
        arm: String,
        /// The robot file's own error (it names the robot file and its field).
        error: Box<RobotFileError>,
    },
    /// The arms and grasps do not make a cooperative system (e.g. fewer than 2 arms).
    #[error(transparent)]
    Grasp(#[from] GraspError),
    /// The file, or what it asks for, is above one of coop's limits ([`MAX_TASK_FILE_BYTES`],
    /// [`MAX_ARMS`]).
    #[error("{0}")]
    TooLarge(String),
}

fn arm_suffix(arm: &Option<String>) -> String {
    arm.as_ref()
        .map(|a| format!(" (arm `{a}`)"))
        .unwrap_or_default()
}

type Kind = TaskErrorKind;

fn field_error(field: impl Into<String>, arm: Option<&str>, message: impl Into<String>) -> Kind {
    Kind::Field {
        field: field.into(),
        arm: arm.map(str::to_owned),
        message: message.into(),
    }
}

// ---------------------------------------------------------------------------------------------
// The resolved task.

/// Which frame F the eq. (9) motion is prescribed for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AppliedTo {
    /// The master's grasp frame, as in the paper.
    MasterGrasp,
    /// The object frame (`[object] pose`, e.g. at the centre of gravity).
    Object,
}

impl AppliedTo {
    /// `"master-grasp"` or `"object"`, as in the file.
    pub fn as_str(self) -> &'static str {
        match self {
            AppliedTo::MasterGrasp => "master-grasp",
            AppliedTo::Object => "object",
        }
    }
}

/// How the grasps are given.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GraspForm {
    /// `master_grasp_from_grasp` per arm: the paper's `K_i*` (eq. 13, 21).
    Paper,
    /// `object_from_grasp` per arm, with the object's pose in `[object]`.
    Object,
}

impl GraspForm {
    /// `"paper"` or `"object"`.
    pub fn as_str(self) -> &'static str {
        match self {
            GraspForm::Paper => "paper",
            GraspForm::Object => "object",
        }
    }
}

/// Where robot files are read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RobotFiles {
    /// From disk, relative to the task file's directory.
    Disk,
    /// From the robot files embedded in the binary (`rx90l.toml`, `rx90l.urdf`, `puma560.toml`,
    /// `puma560.urdf`, `panda.urdf` of the repository's `robots/`), matched by file name: for the
    /// embedded paper example, so that it runs from any directory.
    Embedded,
}

/// What the task keeps of each arm besides its model (for outputs such as `task.json`).
#[derive(Clone, Debug, PartialEq)]
pub struct TaskArm {
    /// Arm name.
    pub name: String,
    /// The robot file: the task's `robot` joined to the task file's directory (for an embedded
    /// robot, its repository path).
    pub robot_file: PathBuf,
    /// The robot came from the texts embedded in the binary.
    pub embedded: bool,
    /// URDF base and tip links.
    pub chain: ChainSelection,
    /// The tool (TCP) on the flange actually used: the task's `tool`, or the robot file's.
    pub flange_from_tool: Isometry3<f64>,
}

/// The object, as far as the task describes it.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskObject {
    /// `world_from_object` at t = 0.
    pub world_from_object: Option<Isometry3<f64>>,
    /// Box size `[x, y, z]` (m), for plots.
    pub size: Option<[f64; 3]>,
}

/// A resolved task: everything [`coop_planner::plan`] needs, and the run list.
#[derive(Clone, Debug)]
pub struct Task {
    /// `task.name`.
    pub name: String,
    /// `task.description` (may be empty).
    pub description: String,
    /// The file it came from (`<string>` for text in memory).
    pub source: PathBuf,
    /// The arms, their bases and grasps, and the master.
    pub system: CooperativeSystem,
    /// The prescribed motion (eq. 9-12) and how the master grasp frame rides on it.
    pub motion: Motion,
    /// The frame F the motion is prescribed for.
    pub applied_to: AppliedTo,
    /// How the grasps were given.
    pub grasp_form: GraspForm,
    /// Step 0: one initial configuration per arm.
    pub initial: Vec<InitialConfiguration>,
    /// Numbers of steps N to run.
    pub steps: Vec<usize>,
    /// Modes to run.
    pub modes: Vec<Mode>,
    /// `t_f` (s).
    pub duration: f64,
    /// Planner settings: the defaults with the task's `[planner]` values (steps and mode are
    /// set per run by [`Task::settings`]).
    pub settings: PlannerSettings,
    /// Per arm: robot file and tool.
    pub arms: Vec<TaskArm>,
    /// The object, if the task has an `[object]` table.
    pub object: Option<TaskObject>,
}

/// The largest task file coop reads: 1 MiB (a task with 64 arms is about 20 kB).
pub const MAX_TASK_FILE_BYTES: usize = 1 << 20;

/// The most arms in one task: 256. The relative errors are summed over all m (m - 1) / 2 pairs
/// at every instant, so cost grows as m^2; the sweeps in docs/performance.md go to 64.
pub const MAX_ARMS: usize = 256;

/// The message for a number of steps outside 1..=[`MAX_STEPS`] (for the task file and `--steps`).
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

/// Reads and resolves a task file; robot paths are relative to its directory.
pub fn load_task(path: &Path) -> Result<Task, TaskError> {
    let text = read_task_text(path).map_err(|kind| TaskError {
        path: path.to_owned(),
        kind,
    })?;
    let base_dir = path.parent().unwrap_or(Path::new(""));
    Task::from_toml_str_with(&text, path, base_dir, RobotFiles::Disk)
}

/// Reads at most [`MAX_TASK_FILE_BYTES`] of UTF-8 text; a larger (or endless) file is refused
/// without being read whole.
fn read_task_text(path: &Path) -> Result<String, Kind> {
    use std::io::Read;
    let io = |e: std::io::Error| Kind::Io(e.to_string());
    let file = std::fs::File::open(path).map_err(io)?;
    let mut text = String::new();
    file.take(MAX_TASK_FILE_BYTES as u64 + 1)
        .read_to_string(&mut text)
        .map_err(io)?;
    if text.len() > MAX_TASK_FILE_BYTES {
        return Err(too_large_task());
    }
    Ok(text)
}

fn too_large_task() -> Kind {
    Kind::TooLarge(format!(
        "the file is larger than coop's limit of {MAX_TASK_FILE_BYTES} bytes (1 MiB) for a task"
    ))
}

impl Task {
    /// Resolves a task from its TOML text; robot paths are relative to `base_dir`. Errors name
    /// the file `<string>`.
    pub fn from_toml_str(text: &str, base_dir: &Path) -> Result<Task, TaskError> {
        Self::from_toml_str_with(text, Path::new("<string>"), base_dir, RobotFiles::Disk)
    }

    /// Resolves a task from its TOML text: `source` names it in errors, robot paths are relative
    /// to `base_dir`, and robots come from `robots`.
    pub fn from_toml_str_with(
        text: &str,
        source: &Path,
        base_dir: &Path,
        robots: RobotFiles,
    ) -> Result<Task, TaskError> {
        let error = |kind| TaskError {
            path: source.to_owned(),
            kind,
        };
        if text.len() > MAX_TASK_FILE_BYTES {
            return Err(error(too_large_task()));
        }
        let file: TaskFile = toml::from_str(text)
            .map_err(|e| error(Kind::Syntax(clip_long_lines(e.to_string().trim_end(), 160))))?;
        resolve(file, source, base_dir, robots).map_err(error)
    }

    /// The paper's Sec. 4 example (`tasks/paper-rx90l.toml`), from the texts embedded in the
    /// binary: it needs no file on disk.
    pub fn paper_example() -> Result<Task, TaskError> {
        Self::from_toml_str_with(
            PAPER_TASK_TOML,
            Path::new(PAPER_TASK_PATH),
            Path::new("tasks"),
            RobotFiles::Embedded,
        )
    }

    /// The planner settings of one run: the task's settings with `steps` and `mode`.
    pub fn settings(&self, steps: usize, mode: Mode) -> PlannerSettings {
        PlannerSettings {
            steps,
            mode,
            duration: self.duration,
            ..self.settings
        }
    }

    /// The arm called `name`, or at position `name` in `[[arms]]` (from 0).
    pub fn arm_index(&self, name: &str) -> Option<usize> {
        self.arms
            .iter()
            .position(|a| a.name == name)
            .or_else(|| name.parse().ok().filter(|&i| i < self.arms.len()))
    }

    /// The same task with arm `master` as the master: the system re-based
    /// ([`CooperativeSystem::with_master`]) and the motion re-expressed for it
    /// ([`Motion::for_master`]). The prescribed frame F keeps its motion, so the object follows
    /// the same rigid path; the new master's grasp frame rides on F.
    pub fn with_master(&self, master: usize) -> Result<Task, TaskError> {
        let error = |kind| TaskError {
            path: self.source.clone(),
            kind,
        };
        let system = self
            .system
            .with_master(master)
            .map_err(|e| error(e.into()))?;
        let motion = self.motion.for_master(&self.system, master);
        Ok(Task {
            system,
            motion,
            ..self.clone()
        })
    }
}

// ---------------------------------------------------------------------------------------------
// The file, as serde reads it.

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskFile {
    task: TaskSection,
    #[serde(default)]
    planner: PlannerSection,
    #[serde(default)]
    arms: Vec<ArmSection>,
    object: Option<ObjectSection>,
    motion: MotionSection,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskSection {
    name: String,
    #[serde(default)]
    description: String,
    duration: f64,
    steps: OneOrMany<i64>,
    mode: OneOrMany<String>,
    master: String,
    profile: Option<String>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct PlannerSection {
    newton_tolerance: Option<f64>,
    newton_max_iterations: Option<i64>,
    min_sigma: Option<f64>,
    check_joint_limits: Option<bool>,
    initial_tolerance: Option<f64>,
    sigma_tolerance: Option<f64>,
    metric_pairs: Option<String>,
    reinit_every: Option<i64>,
    null_space_gain: Option<f64>,
    singularity: Option<String>,
    damping_onset: Option<f64>,
    damping_max: Option<f64>,
    damping_min_scale: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ArmSection {
    name: String,
    robot: String,
    base_link: Option<String>,
    tip_link: Option<String>,
    base: PoseSection,
    tool: Option<PoseSection>,
    tool_from_grasp: Option<PoseSection>,
    master_grasp_from_grasp: Option<PoseSection>,
    object_from_grasp: Option<PoseSection>,
    branch: Option<String>,
    near: Option<Vec<f64>>,
    near_deg: Option<Vec<f64>>,
    q: Option<Vec<f64>>,
    q_deg: Option<Vec<f64>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct PoseSection {
    xyz: Option<Three>,
    rpy: Option<Three>,
    rpy_deg: Option<Three>,
    rotation: Option<ExactArray<Three, 3>>,
}

/// Three numbers, no more and no fewer ([`ExactArray`] says why).
type Three = ExactArray<f64, 3>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectSection {
    pose: Option<PoseSection>,
    size: Option<Three>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MotionSection {
    applied_to: String,
    initial_master_grasp: Option<PoseSection>,
    final_master_grasp: Option<PoseSection>,
    final_object: Option<PoseSection>,
    translation: Option<Three>,
    axis: Option<Three>,
    angle: Option<f64>,
    angle_deg: Option<f64>,
    frame: Option<String>,
}

/// A value or a list of values (`steps = 400` or `steps = [40, 400]`).
enum OneOrMany<T> {
    One(T),
    Many(Vec<T>),
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for OneOrMany<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct OneOrManyVisitor<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for OneOrManyVisitor<T> {
            type Value = OneOrMany<T>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a value or a list of values")
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
                T::deserialize(v.into_deserializer()).map(OneOrMany::One)
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
                T::deserialize(v.into_deserializer()).map(OneOrMany::One)
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
                T::deserialize(v.into_deserializer()).map(OneOrMany::One)
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                T::deserialize(v.into_deserializer()).map(OneOrMany::One)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut values = Vec::new();
                while let Some(v) = seq.next_element()? {
                    values.push(v);
                }
                Ok(OneOrMany::Many(values))
            }
        }
        deserializer.deserialize_any(OneOrManyVisitor(PhantomData))
    }
}

impl<T> OneOrMany<T> {
    /// The values, each with its field name (`task.steps` or `task.steps[1]`).
    fn items(self, field: &str) -> Vec<(String, T)> {
        match self {
            OneOrMany::One(v) => vec![(field.to_owned(), v)],
            OneOrMany::Many(values) => values
                .into_iter()
                .enumerate()
                .map(|(i, v)| (format!("{field}[{i}]"), v))
                .collect(),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Checks of single values.

fn finite(field: &str, arm: Option<&str>, value: f64) -> Result<f64, Kind> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(field_error(
            field,
            arm,
            format!("{value} is not a finite number"),
        ))
    }
}

fn finite3(field: &str, arm: Option<&str>, v: [f64; 3]) -> Result<Vector3<f64>, Kind> {
    for (i, x) in v.iter().enumerate() {
        finite(&format!("{field}[{i}]"), arm, *x)?;
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}

/// `x` or `x_deg` (never both), in radians.
fn angle_field(
    field: &str,
    name: &str,
    arm: Option<&str>,
    radians: Option<f64>,
    degrees: Option<f64>,
) -> Result<Option<f64>, Kind> {
    match (radians, degrees) {
        (Some(_), Some(_)) => Err(field_error(
            format!("{field}.{name}_deg"),
            arm,
            format!("give either `{name}` (rad) or `{name}_deg`, not both"),
        )),
        (Some(v), None) => finite(&format!("{field}.{name}"), arm, v).map(Some),
        (None, Some(v)) => {
            finite(&format!("{field}.{name}_deg"), arm, v).map(|d| Some(d.to_radians()))
        }
        (None, None) => Ok(None),
    }
}

impl PoseSection {
    fn resolve(&self, field: &str, arm: Option<&str>) -> Result<Isometry3<f64>, Kind> {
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
        let rotation = if let Some(ExactArray(rpy)) = self.rpy {
            let r = finite3(&format!("{field}.rpy"), arm, rpy)?;
            // An angle of more than a full turn in the radian field is, in practice, degrees
            // typed into `rpy`: 90 "rad" is a valid rotation and would silently give a wrong pose.
            if let Some(i) = (0..3).find(|&i| r[i].abs() > std::f64::consts::TAU) {
                return Err(field_error(
                    format!("{field}.rpy[{i}]"),
                    arm,
                    format!(
                        "{} rad is more than a full turn: were degrees meant? Write `rpy_deg` for \
                         degrees; `rpy` is in radians",
                        r[i]
                    ),
                ));
            }
            UnitQuaternion::from_euler_angles(r.x, r.y, r.z)
        } else if let Some(ExactArray(rpy)) = self.rpy_deg {
            let r = finite3(&format!("{field}.rpy_deg"), arm, rpy)?;
            UnitQuaternion::from_euler_angles(r.x.to_radians(), r.y.to_radians(), r.z.to_radians())
        } else if let Some(ExactArray(rows)) = self.rotation {
            let rows = rows.map(|r| r.0);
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
            UnitQuaternion::from_rotation_matrix(&r)
        } else {
            UnitQuaternion::identity()
        };
        Ok(Isometry3::from_parts(Translation3::from(xyz), rotation))
    }
}

fn optional_pose(
    pose: &Option<PoseSection>,
    field: &str,
    arm: Option<&str>,
) -> Result<Option<Isometry3<f64>>, Kind> {
    pose.as_ref().map(|p| p.resolve(field, arm)).transpose()
}

fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

// ---------------------------------------------------------------------------------------------
// Resolution.

fn resolve(
    file: TaskFile,
    source: &Path,
    base_dir: &Path,
    robot_files: RobotFiles,
) -> Result<Task, Kind> {
    let TaskFile {
        task,
        planner,
        arms,
        object,
        motion,
    } = file;

    // [task]
    if task.name.trim().is_empty() {
        return Err(field_error("task.name", None, "give the task a name"));
    }
    let duration = finite("task.duration", None, task.duration)?;
    if duration <= 0.0 {
        return Err(field_error(
            "task.duration",
            None,
            format!("t_f must be a positive number of seconds, got {duration}"),
        ));
    }
    let mut steps = Vec::new();
    for (field, n) in task.steps.items("task.steps") {
        match usize::try_from(n) {
            Ok(n) if (1..=MAX_STEPS).contains(&n) => steps.push(n),
            _ => return Err(field_error(field, None, steps_message(n.into()))),
        }
    }
    if steps.is_empty() {
        return Err(field_error(
            "task.steps",
            None,
            "give at least one number of steps",
        ));
    }
    let mut modes = Vec::new();
    for (field, text) in task.mode.items("task.mode") {
        modes.push(
            text.parse::<Mode>()
                .map_err(|e| field_error(field, None, e))?,
        );
    }
    if modes.is_empty() {
        return Err(field_error("task.mode", None, "give at least one mode"));
    }
    let mut settings = planner_settings(&planner, duration)?;
    if let Some(profile) = &task.profile {
        settings.time_scaling = profile
            .parse()
            .map_err(|e: String| field_error("task.profile", None, e))?;
    }

    // [[arms]]
    if arms.len() > MAX_ARMS {
        return Err(Kind::TooLarge(format!(
            "arms: the task has {} arms, above coop's limit of {MAX_ARMS}",
            arms.len()
        )));
    }
    let mut cooperative_arms = Vec::with_capacity(arms.len());
    let mut task_arms: Vec<TaskArm> = Vec::with_capacity(arms.len());
    let mut initial = Vec::with_capacity(arms.len());
    let mut paper_grasps: Vec<Option<Isometry3<f64>>> = Vec::with_capacity(arms.len());
    let mut object_grasps: Vec<Isometry3<f64>> = Vec::with_capacity(arms.len());
    let mut form: Option<(GraspForm, usize)> = None;
    for (index, arm) in arms.iter().enumerate() {
        let at = format!("arms[{index}]");
        let name = arm.name.as_str();
        if !valid_name(name) {
            return Err(field_error(
                format!("{at}.name"),
                None,
                format!(
                    "`{name}` is not a usable arm name: use letters, digits, `_`, `-` or `.` (it names CSV columns)"
                ),
            ));
        }
        if let Some(first) = task_arms.iter().position(|a| a.name == name) {
            return Err(field_error(
                format!("{at}.name"),
                Some(name),
                format!("duplicated arm name: arms[{first}] is already called `{name}`"),
            ));
        }
        let arm_name = Some(name);
        // The grasp form, the same for every arm.
        let this_form = match (&arm.master_grasp_from_grasp, &arm.object_from_grasp) {
            (Some(_), Some(_)) => {
                return Err(field_error(
                    at.clone(),
                    arm_name,
                    "give either `master_grasp_from_grasp` (paper form) or `object_from_grasp` (object form), not both",
                ));
            }
            (Some(_), None) => Some(GraspForm::Paper),
            (None, Some(_)) => Some(GraspForm::Object),
            (None, None) => None,
        };
        if let Some(this) = this_form {
            match form {
                Some((other, first)) if other != this => {
                    return Err(field_error(
                        at.clone(),
                        arm_name,
                        format!(
                            "mixed grasp forms: this arm gives its grasp in the {} form ({}) but arms[{first}] in the {} form ({}); all arms must use the same form",
                            this.as_str(),
                            grasp_field(this),
                            other.as_str(),
                            grasp_field(other)
                        ),
                    ));
                }
                Some(_) => {}
                None => form = Some((this, index)),
            }
        }

        let (model, task_arm) = load_arm(arm, index, base_dir, robot_files)?;
        let world_from_base = arm.base.resolve(&format!("{at}.base"), arm_name)?;
        let tool_from_grasp = optional_pose(
            &arm.tool_from_grasp,
            &format!("{at}.tool_from_grasp"),
            arm_name,
        )?
        .unwrap_or_else(paper_tool_from_grasp);
        paper_grasps.push(optional_pose(
            &arm.master_grasp_from_grasp,
            &format!("{at}.master_grasp_from_grasp"),
            arm_name,
        )?);
        if let Some(g) = optional_pose(
            &arm.object_from_grasp,
            &format!("{at}.object_from_grasp"),
            arm_name,
        )? {
            object_grasps.push(g);
        }
        initial.push(initial_configuration(arm, &at, &model)?);
        cooperative_arms.push(CooperativeArm::new(
            name,
            model,
            world_from_base,
            tool_from_grasp,
        ));
        task_arms.push(task_arm);
    }
    let grasp_form = form.map_or(GraspForm::Paper, |(f, _)| f);

    // The master.
    let master = match task_arms.iter().position(|a| a.name == task.master) {
        Some(i) => i,
        None if task_arms.len() < 2 => {
            return Err(GraspError::TooFewArms {
                count: task_arms.len(),
            }
            .into());
        }
        None => {
            let names: Vec<&str> = task_arms.iter().map(|a| a.name.as_str()).collect();
            return Err(field_error(
                "task.master",
                None,
                format!(
                    "unknown master `{}`: no arm has this name (the arms are {})",
                    task.master,
                    names.join(", ")
                ),
            ));
        }
    };

    // [object]
    let object = match &object {
        Some(o) => {
            let size = match o.size.map(|a| a.0) {
                Some(size) => {
                    let v = finite3("object.size", None, size)?;
                    if let Some(i) = v.iter().position(|x| *x <= 0.0) {
                        return Err(field_error(
                            format!("object.size[{i}]"),
                            None,
                            format!("a size must be positive (m), got {}", v[i]),
                        ));
                    }
                    Some(size)
                }
                None => None,
            };
            Some(TaskObject {
                world_from_object: optional_pose(&o.pose, "object.pose", None)?,
                size,
            })
        }
        None => None,
    };
    let world_from_object = object.as_ref().and_then(|o| o.world_from_object);

    // The system.
    let system = match grasp_form {
        GraspForm::Paper => {
            let mut k = Vec::with_capacity(paper_grasps.len());
            for (i, g) in paper_grasps.iter().enumerate() {
                match g {
                    Some(g) => k.push(*g),
                    None if i == master => k.push(Isometry3::identity()),
                    None => {
                        return Err(field_error(
                            format!("arms[{i}]"),
                            Some(&task_arms[i].name),
                            "missing grasp: give `master_grasp_from_grasp` (the paper's K_i*, paper form) or `object_from_grasp` (object form) for every arm",
                        ));
                    }
                }
            }
            CooperativeSystem::new(cooperative_arms, master, k)?
        }
        GraspForm::Object => {
            if object_grasps.len() != task_arms.len() {
                let i = arms
                    .iter()
                    .position(|a| a.object_from_grasp.is_none())
                    .unwrap_or(0);
                return Err(field_error(
                    format!("arms[{i}].object_from_grasp"),
                    task_arms.get(i).map(|a| a.name.as_str()),
                    "missing: in the object form every arm, the master too, gives `object_from_grasp`",
                ));
            }
            if world_from_object.is_none() {
                return Err(field_error(
                    "object.pose",
                    None,
                    "missing: the object form (arms[].object_from_grasp) places the grasps on the object, so the object's pose at t = 0 is needed",
                ));
            }
            CooperativeSystem::from_object(cooperative_arms, master, &object_grasps)?
        }
    };

    // [motion]
    let (motion, applied_to) = resolve_motion(
        &motion,
        grasp_form,
        world_from_object,
        object_grasps.get(master),
    )?;

    Ok(Task {
        name: task.name,
        description: task.description,
        source: source.to_owned(),
        system,
        motion,
        applied_to,
        grasp_form,
        initial,
        steps,
        modes,
        duration,
        settings,
        arms: task_arms,
        object,
    })
}

fn grasp_field(form: GraspForm) -> &'static str {
    match form {
        GraspForm::Paper => "master_grasp_from_grasp",
        GraspForm::Object => "object_from_grasp",
    }
}

fn planner_settings(planner: &PlannerSection, duration: f64) -> Result<PlannerSettings, Kind> {
    let mut settings = PlannerSettings {
        duration,
        ..PlannerSettings::default()
    };
    let positive =
        |field: &str, value: Option<f64>, allow_zero: bool| -> Result<Option<f64>, Kind> {
            match value {
                None => Ok(None),
                Some(v) => {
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
            }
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
    // Singularity robustness: "stop" (the paper's, the default) or "damped".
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
    if !damped && let Some((field, _)) = damping_fields.iter().find(|(_, v)| v.is_some()) {
        return Err(field_error(
            *field,
            None,
            "applies with `singularity = \"damped\"` only; add it or remove this key",
        ));
    }
    if damped {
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
        settings.newton_max_iterations = usize::try_from(n)
            .ok()
            .filter(|n| (1..=MAX_NEWTON_ITERATIONS).contains(n))
            .ok_or_else(|| {
                field_error(
                    "planner.newton_max_iterations",
                    None,
                    format!("must be between 1 and {MAX_NEWTON_ITERATIONS}, got {n}"),
                )
            })?;
    }
    if let Some(k) = planner.reinit_every {
        settings.reinit_every = Some(
            usize::try_from(k)
                .ok()
                .filter(|&k| (1..=MAX_STEPS).contains(&k))
                .ok_or_else(|| {
                    field_error(
                        "planner.reinit_every",
                        None,
                        format!(
                            "K must be a number of steps from 1 to {MAX_STEPS}, got {k} (leave it \
                             out for no re-initialisation)"
                        ),
                    )
                })?,
        );
    }
    if let Some(pairs) = &planner.metric_pairs {
        settings.metric_pairs = pairs
            .parse()
            .map_err(|e: String| field_error("planner.metric_pairs", None, e))?;
    }
    if let Some(check) = planner.check_joint_limits {
        settings.check_joint_limits = check;
    }
    Ok(settings)
}

/// The embedded robot text for a robot path, matched by file name.
fn embedded_robot(path: &Path) -> Option<&'static str> {
    match path.file_name()?.to_str()? {
        "rx90l.toml" => Some(robots::RX90L_TOML),
        "rx90l.urdf" => Some(robots::RX90L_URDF),
        "puma560.toml" => Some(robots::PUMA560_TOML),
        "puma560.urdf" => Some(robots::PUMA560_URDF),
        "panda.urdf" => Some(robots::PANDA_URDF),
        _ => None,
    }
}

fn load_arm(
    arm: &ArmSection,
    index: usize,
    base_dir: &Path,
    robot_files: RobotFiles,
) -> Result<(ArmModel, TaskArm), Kind> {
    let at = format!("arms[{index}]");
    let name = Some(arm.name.as_str());
    if arm.robot.trim().is_empty() {
        return Err(field_error(
            format!("{at}.robot"),
            name,
            "give the robot file (a DH table .toml or a .urdf), relative to the task file",
        ));
    }
    let chain = ChainSelection {
        base_link: arm.base_link.clone(),
        tip_link: arm.tip_link.clone(),
    };
    let path = base_dir.join(&arm.robot);
    let robot_error = |error: RobotFileError| Kind::Robot {
        index,
        arm: arm.name.clone(),
        error: Box::new(error),
    };
    let (model, robot_file, embedded) = match robot_files {
        RobotFiles::Disk => (load_robot(&path, &chain).map_err(robot_error)?, path, false),
        RobotFiles::Embedded => {
            let shown = Path::new("robots").join(path.file_name().unwrap_or_default());
            let with_path = |mut e: RobotFileError| {
                e.path = shown.clone();
                robot_error(e)
            };
            let Some(text) = embedded_robot(&path) else {
                return Err(with_path(RobotFileError {
                    path: PathBuf::new(),
                    kind: RobotFileErrorKind::Io(
                        "not one of the robot files embedded in coop (rx90l.toml, rx90l.urdf, puma560.toml, puma560.urdf, panda.urdf)"
                            .into(),
                    ),
                }));
            };
            let is_urdf = path.extension().is_some_and(|e| e == "urdf");
            let model = if is_urdf {
                arm_from_urdf_str(text, &chain).map_err(with_path)?
            } else if chain.base_link.is_some() || chain.tip_link.is_some() {
                return Err(with_path(RobotFileError {
                    path: PathBuf::new(),
                    kind: RobotFileErrorKind::ChainSelectionNotApplicable,
                }));
            } else {
                arm_from_dh_toml_str(text).map_err(with_path)?
            };
            (model, shown, true)
        }
    };
    let model = match optional_pose(&arm.tool, &format!("{at}.tool"), name)? {
        Some(flange_from_tool) => model.with_tool(flange_from_tool),
        None => model,
    };
    let task_arm = TaskArm {
        name: arm.name.clone(),
        robot_file,
        embedded,
        chain,
        flange_from_tool: *model.flange_from_tool(),
    };
    Ok((model, task_arm))
}

fn initial_configuration(
    arm: &ArmSection,
    at: &str,
    model: &ArmModel,
) -> Result<InitialConfiguration, Kind> {
    let name = Some(arm.name.as_str());
    let given: Vec<&str> = [
        ("branch", arm.branch.is_some()),
        ("near", arm.near.is_some()),
        ("near_deg", arm.near_deg.is_some()),
        ("q", arm.q.is_some()),
        ("q_deg", arm.q_deg.is_some()),
    ]
    .into_iter()
    .filter_map(|(n, set)| set.then_some(n))
    .collect();
    match given.as_slice() {
        [] => {
            return Err(field_error(
                at,
                name,
                "missing initial configuration: give `branch = \"right-up-noflip\"` (closed-form IK branch), `near`/`near_deg` (the IK solution nearest to it) or `q`/`q_deg` (the configuration itself)",
            ));
        }
        [_] => {}
        [first, second, ..] => {
            return Err(field_error(
                format!("{at}.{second}"),
                name,
                format!(
                    "give one initial configuration: `branch`, `near`, `near_deg`, `q` or `q_deg`, not both `{first}` and `{second}`"
                ),
            ));
        }
    }
    if let Some(text) = &arm.branch {
        let branch: Branch = text.parse().map_err(|e: String| {
            field_error(format!("{at}.branch"), name, format!("unknown branch: {e}"))
        })?;
        return Ok(InitialConfiguration::Branch(branch));
    }
    let choice = [
        ("near", &arm.near, false, true),
        ("near_deg", &arm.near_deg, true, true),
        ("q", &arm.q, false, false),
        ("q_deg", &arm.q_deg, true, false),
    ]
    .into_iter()
    .find_map(|(field, values, degrees, near)| values.as_ref().map(|v| (field, v, degrees, near)));
    let Some((field, values, degrees, near)) = choice else {
        return Err(field_error(at, name, "missing initial configuration"));
    };
    let field = format!("{at}.{field}");
    if values.len() != model.dof() {
        return Err(field_error(
            &field,
            name,
            format!(
                "{} joint values given, the robot has {} joints",
                values.len(),
                model.dof()
            ),
        ));
    }
    let mut q = Vec::with_capacity(values.len());
    for (j, (&v, joint)) in values.iter().zip(model.joints()).enumerate() {
        let v = finite(&format!("{field}[{j}]"), name, v)?;
        // Degrees apply to revolute joints; a prismatic joint stays in metres.
        q.push(if degrees && joint.kind == JointKind::Revolute {
            v.to_radians()
        } else {
            v
        });
    }
    Ok(if near {
        InitialConfiguration::Near(q)
    } else {
        InitialConfiguration::Given(q)
    })
}

fn resolve_motion(
    motion: &MotionSection,
    grasp_form: GraspForm,
    world_from_object: Option<Isometry3<f64>>,
    object_from_master_grasp: Option<&Isometry3<f64>>,
) -> Result<(Motion, AppliedTo), Kind> {
    let applied_to = match motion.applied_to.as_str() {
        "master-grasp" => AppliedTo::MasterGrasp,
        "object" => AppliedTo::Object,
        other => {
            return Err(field_error(
                "motion.applied_to",
                None,
                format!("unknown frame `{other}` (expected \"master-grasp\" or \"object\")"),
            ));
        }
    };
    // The master grasp frame at t = 0.
    let initial = optional_pose(
        &motion.initial_master_grasp,
        "motion.initial_master_grasp",
        None,
    )?;
    let world_from_master_grasp = match (grasp_form, initial) {
        (GraspForm::Paper, Some(g)) => g,
        (GraspForm::Paper, None) => {
            return Err(field_error(
                "motion.initial_master_grasp",
                None,
                "missing: with grasps in the paper form (master_grasp_from_grasp) give the master's grasp frame at t = 0",
            ));
        }
        (GraspForm::Object, Some(_)) => {
            return Err(field_error(
                "motion.initial_master_grasp",
                None,
                "with grasps in the object form the master's grasp frame at t = 0 follows from object.pose and its object_from_grasp: remove this field",
            ));
        }
        (GraspForm::Object, None) => match (world_from_object, object_from_master_grasp) {
            (Some(o), Some(g)) => o * g,
            _ => {
                return Err(field_error(
                    "object.pose",
                    None,
                    "missing: the object form needs the object's pose at t = 0",
                ));
            }
        },
    };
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
    let relative_given = motion.translation.is_some()
        || motion.axis.is_some()
        || motion.angle.is_some()
        || motion.angle_deg.is_some()
        || motion.frame.is_some();
    let frame_final = match (final_given, relative_given) {
        (Some(_), true) => {
            return Err(field_error(
                "motion",
                None,
                format!(
                    "give the final pose either as `{final_name}` or as a relative motion (`translation`, `axis`, `angle`/`angle_deg`, `frame`), not both"
                ),
            ));
        }
        (None, false) => {
            return Err(field_error(
                "motion",
                None,
                format!(
                    "missing final pose: give `{final_name}` or a relative motion (`translation`, `axis` with `angle`/`angle_deg`, `frame`)"
                ),
            ));
        }
        (Some(pose), false) => pose.resolve(&format!("motion.{final_name}"), None)?,
        (None, true) => relative_final(motion, &frame_initial)?,
    };
    Ok((
        Motion::on_frame(&frame_initial, &frame_final, frame_from_master_grasp),
        applied_to,
    ))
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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // tests fail loudly on purpose

    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    /// The paper example as crates/planner/tests/common builds it in code.
    fn paper_in_code() -> (CooperativeSystem, Motion) {
        let (h, b, beta, three_alpha) = (3.6, 0.2, 0.2, 1.8);
        let turned = |x: f64, y: f64| Isometry3::new(Vector3::new(x, y, 0.0), Vector3::z() * PI);
        let arm = |name: &str, world_from_base| {
            CooperativeArm::new(
                name,
                robots::rx90l(),
                world_from_base,
                paper_tool_from_grasp(),
            )
        };
        let arms = vec![
            arm("R1", Isometry3::identity()),
            arm("R2", turned(h, b)),
            arm("R3", turned(h, -b)),
        ];
        let k = vec![
            Isometry3::identity(),
            turned(-beta, three_alpha),
            turned(beta, three_alpha),
        ];
        let system = CooperativeSystem::new(arms, 0, k).unwrap();
        let grasp0 = Isometry3::new(Vector3::new(0.9, 0.0, 0.2), Vector3::z() * (-PI / 2.0));
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 40f64.to_radians());
        let grasp1 = Isometry3::from_parts(
            Translation3::from(grasp0.translation.vector + Vector3::new(0.0, 0.0, 0.3)),
            rotation * grasp0.rotation,
        );
        (system, Motion::on_master_grasp(&grasp0, &grasp1))
    }

    #[test]
    fn the_paper_task_file_is_the_paper_example_in_code() {
        let task = Task::paper_example().unwrap();
        let (system, motion) = paper_in_code();
        assert_eq!(task.system.len(), 3);
        assert_eq!(task.system.master(), 0);
        for i in 0..3 {
            let (a, b) = (&task.system.arms()[i], &system.arms()[i]);
            assert_eq!(a.name, b.name);
            assert_relative_eq!(a.world_from_base, b.world_from_base, epsilon = 1e-15);
            assert_relative_eq!(a.tool_from_grasp, b.tool_from_grasp, epsilon = 1e-15);
            assert_relative_eq!(
                *task.system.master_grasp_from_grasp(i),
                *system.master_grasp_from_grasp(i),
                epsilon = 1e-15
            );
        }
        for tau in [0.0, 0.3, 1.0] {
            assert_relative_eq!(
                task.motion.world_from_master_grasp(tau),
                motion.world_from_master_grasp(tau),
                epsilon = 1e-15
            );
        }
        assert_eq!(task.steps, [40, 400, 1000]);
        assert_eq!(task.duration, 3.0);
        let branch: Branch = "right-up-noflip".parse().unwrap();
        assert!(
            task.initial
                .iter()
                .all(|i| *i == InitialConfiguration::Branch(branch))
        );
        // A is the middle of the plate's near short edge.
        let object = task.object.unwrap();
        assert_eq!(object.size, Some([1.8, 0.8, 0.04]));
        let centre = object.world_from_object.unwrap();
        let a = motion.world_from_master_grasp(0.0);
        assert_relative_eq!(
            centre
                .inverse_transform_point(&nalgebra::Point3::from(a.translation.vector))
                .coords,
            Vector3::new(-0.9, 0.0, 0.0),
            epsilon = 1e-15
        );
        // The task on disk is the embedded one.
        let on_disk = load_task(Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../tasks/paper-rx90l.toml"
        )))
        .unwrap();
        assert!(!on_disk.arms[0].embedded && task.arms[0].embedded);
        assert_relative_eq!(
            on_disk.motion.world_from_master_grasp(1.0),
            motion.world_from_master_grasp(1.0),
            epsilon = 1e-15
        );
    }

    const TWO_ARMS: &str = r#"
        [task]
        name = "t"
        duration = 2
        steps = 10
        mode = "newton"
        master = "a"

        [[arms]]
        name = "a"
        robot = "robots/rx90l.toml"
        base = {}
        object_from_grasp = { xyz = [-0.4, 0, 0], rpy_deg = [0, 0, -90] }
        branch = "run"

        [[arms]]
        name = "b"
        robot = "robots/rx90l.urdf"
        base = { xyz = [2, 0, 0], rpy_deg = [0, 0, 180] }
        object_from_grasp = { xyz = [0.4, 0, 0], rpy_deg = [0, 0, 90] }
        near_deg = [0, 30, 60, 0, 45, 0]

        [object]
        pose = { xyz = [1, 0, 0.6] }

        [motion]
        applied_to = "object"
        translation = [0, 0, 0.1]
        axis = [0, 0, 1]
        angle_deg = 10
        frame = "moving"
    "#;

    fn repo() -> &'static Path {
        Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
    }

    #[test]
    fn object_form_relative_motion_in_the_moving_frame() {
        let task = Task::from_toml_str(TWO_ARMS, repo()).unwrap();
        assert_eq!(task.grasp_form, GraspForm::Object);
        assert_eq!(task.applied_to, AppliedTo::Object);
        assert_eq!(task.steps, [10]);
        assert_eq!(task.modes, [Mode::Newton]);
        let object = Isometry3::translation(1.0, 0.0, 0.6);
        let g0 = object * Isometry3::new(Vector3::new(-0.4, 0.0, 0.0), Vector3::z() * (-PI / 2.0));
        assert_relative_eq!(
            task.motion.world_from_master_grasp(0.0),
            g0,
            epsilon = 1e-15
        );
        let moved = object
            * Isometry3::new(
                Vector3::new(0.0, 0.0, 0.1),
                Vector3::z() * 10f64.to_radians(),
            );
        let g1 = moved * object.inverse() * g0;
        assert_relative_eq!(
            task.motion.world_from_master_grasp(1.0),
            g1,
            epsilon = 1e-14
        );
        assert!(
            matches!(&task.initial[1], InitialConfiguration::Near(q) if (q[1] - 30f64.to_radians()).abs() < 1e-15)
        );
        // K_b* = object_from_grasp[a]^-1 object_from_grasp[b]
        let k = Isometry3::new(Vector3::new(0.0, 0.8, 0.0), Vector3::z() * PI);
        assert_relative_eq!(*task.system.master_grasp_from_grasp(1), k, epsilon = 1e-15);
        let switched = task.with_master(1).unwrap();
        assert_eq!(switched.system.master(), 1);
        assert_relative_eq!(
            switched.motion.world_from_master_grasp(0.7),
            task.motion.world_from_master_grasp(0.7) * k,
            epsilon = 1e-14
        );
    }

    #[test]
    fn final_poses_equal_relative_motions() {
        let paper = PAPER_TASK_TOML;
        let relative = "translation = [0.0, 0.0, 0.30]\naxis = [1.0, 0.0, 0.0]\nangle_deg = 40.0\nframe = \"world\"";
        assert!(paper.contains(relative));
        let absolute = paper.replacen(
            relative,
            "final_master_grasp = { xyz = [0.9, 0.0, 0.5], rpy_deg = [0.0, 40.0, -90.0] }",
            1,
        );
        let tasks = repo().join("tasks");
        let a = Task::from_toml_str(paper, &tasks).unwrap();
        let b = Task::from_toml_str(&absolute, &tasks).unwrap();
        assert_relative_eq!(
            a.motion.world_from_master_grasp(1.0),
            b.motion.world_from_master_grasp(1.0),
            epsilon = 1e-15
        );
        // In the moving frame A: x_A = -y_w, so 0.3 m up is +z_A and world x is +y_A.
        let moving = paper.replacen(
            relative,
            "translation = [0.0, 0.0, 0.30]\naxis = [0.0, 1.0, 0.0]\nangle_deg = 40.0\nframe = \"moving\"",
            1,
        );
        let c = Task::from_toml_str(&moving, &tasks).unwrap();
        assert_relative_eq!(
            a.motion.world_from_master_grasp(1.0),
            c.motion.world_from_master_grasp(1.0),
            epsilon = 1e-15
        );
        // The complete example of docs/task-format.md is tasks/two-arms-bar.toml.
        let doc = std::fs::read_to_string(repo().join("docs/task-format.md")).unwrap();
        let example = doc
            .split("```toml\n")
            .last()
            .unwrap()
            .split("```")
            .next()
            .unwrap();
        let bar = Task::from_toml_str(example, &tasks).unwrap();
        assert_eq!(bar.name, "two-arms-bar");
        let file = load_task(&tasks.join("two-arms-bar.toml")).unwrap();
        assert_relative_eq!(
            bar.motion.world_from_master_grasp(1.0),
            file.motion.world_from_master_grasp(1.0),
            epsilon = 1e-15
        );
    }

    #[test]
    fn the_paper_example_in_the_object_form_is_the_same_system() {
        let mut text = PAPER_TASK_TOML.to_owned();
        for (from, to) in [
            (
                "master_grasp_from_grasp = {}",
                "object_from_grasp = { xyz = [-0.9, 0.0, 0.0], rpy_deg = [0.0, 0.0, -90.0] }",
            ),
            (
                "master_grasp_from_grasp = { xyz = [-0.2, 1.8, 0.0], rpy_deg = [0.0, 0.0, 180.0] }",
                "object_from_grasp = { xyz = [0.9, 0.2, 0.0], rpy_deg = [0.0, 0.0, 90.0] }",
            ),
            (
                "master_grasp_from_grasp = { xyz = [0.2, 1.8, 0.0], rpy_deg = [0.0, 0.0, 180.0] }",
                "object_from_grasp = { xyz = [0.9, -0.2, 0.0], rpy_deg = [0.0, 0.0, 90.0] }",
            ),
        ] {
            assert!(text.contains(from), "{from}");
            text = text.replacen(from, to, 1);
        }
        let start = text.find("initial_master_grasp = ").unwrap();
        let end = start + text[start..].find('\n').unwrap();
        text.replace_range(start..end, "");
        let tasks = repo().join("tasks");
        let object_form = Task::from_toml_str(&text, &tasks).unwrap();
        let paper = Task::paper_example().unwrap();
        assert_eq!(object_form.grasp_form, GraspForm::Object);
        for i in 0..3 {
            assert_relative_eq!(
                *object_form.system.master_grasp_from_grasp(i),
                *paper.system.master_grasp_from_grasp(i),
                epsilon = 1e-15
            );
        }
        for tau in [0.0, 0.5, 1.0] {
            assert_relative_eq!(
                object_form.motion.world_from_master_grasp(tau),
                paper.motion.world_from_master_grasp(tau),
                epsilon = 1e-15
            );
        }
    }

    fn error_of(text: &str) -> String {
        Task::from_toml_str(text, repo()).unwrap_err().to_string()
    }

    #[test]
    fn mistakes_name_the_field() {
        let cases = [
            (
                r#"angle_deg = 10"#,
                r#"angle_deg = 10
angle = 0.1"#,
                "motion.angle_deg: give either `angle` (rad) or `angle_deg`, not both",
            ),
            (
                r#"axis = [0, 0, 1]"#,
                r#"axis = [0, 0, 0]"#,
                "motion.axis: the rotation axis has zero length",
            ),
            (
                r#"frame = "moving""#,
                r#"frame = "body""#,
                "motion.frame: unknown frame `body`",
            ),
            (r#"angle_deg = 10"#, r#"angle_deg = 190"#, "below 180 deg"),
            (
                r#"duration = 2"#,
                r#"duration = -1"#,
                "task.duration: t_f must be a positive",
            ),
            (
                r#"steps = 10"#,
                r#"steps = [10, 0]"#,
                "task.steps[1]: the number of steps N must be at least 1, got 0",
            ),
            (
                r#"mode = "newton""#,
                r#"mode = ["newton", "fast"]"#,
                "task.mode[1]: unknown mode `fast`",
            ),
            (
                r#"master = "a""#,
                r#"master = "c""#,
                "task.master: unknown master `c`",
            ),
            (
                r#"branch = "run""#,
                r#"branch = "run"
q = [0, 0, 0, 0, 0, 0]"#,
                "arms[0].q (arm `a`): give one initial configuration",
            ),
            (
                r#"near_deg = [0, 30, 60, 0, 45, 0]"#,
                r#"near_deg = [0, 30, 60]"#,
                "arms[1].near_deg (arm `b`): 3 joint values given, the robot has 6 joints",
            ),
            (
                r#"pose = { xyz = [1, 0, 0.6] }"#,
                r#"pose = { xyz = [1, nan, 0.6] }"#,
                "object.pose.xyz[1]: NaN is not a finite number",
            ),
            (
                r#"base = {}"#,
                r#"base = { rotation = [[1, 0, 0], [0, 1, 0], [0, 0.1, 1]] }"#,
                "arms[0].base.rotation (arm `a`): not a rotation matrix",
            ),
            (
                r#"base = {}"#,
                r#"base = { rpy = [0, 0, 1], rpy_deg = [0, 0, 1] }"#,
                "arms[0].base.rpy_deg (arm `a`): give one of",
            ),
            (
                r#"name = "b""#,
                r#"name = "a""#,
                "arms[1].name (arm `a`): duplicated arm name",
            ),
            (
                r#"robot = "robots/rx90l.urdf""#,
                r#"robot = "robots/nope.urdf""#,
                "arms[1].robot (arm `b`): ",
            ),
            (
                r#"steps = 10"#,
                r#"steps = 10
colour = "red""#,
                "unknown field `colour`",
            ),
            (
                r#"applied_to = "object""#,
                r#"applied_to = "centre""#,
                "motion.applied_to: unknown frame `centre`",
            ),
        ];
        for (from, to, expected) in cases {
            assert!(TWO_ARMS.contains(from), "{from}");
            let message = error_of(&TWO_ARMS.replacen(from, to, 1));
            assert!(
                message.contains(expected),
                "{message}\n  expected: {expected}"
            );
            assert!(message.starts_with("<string>: "), "{message}");
        }
    }

    #[test]
    fn grasp_form_mistakes() {
        let mixed = TWO_ARMS.replacen(
            "object_from_grasp = { xyz = [0.4",
            "master_grasp_from_grasp = { xyz = [0.4",
            1,
        );
        assert!(
            error_of(&mixed).contains("mixed grasp forms"),
            "{}",
            error_of(&mixed)
        );
        let one_arm = TWO_ARMS
            .split("[[arms]]\n        name = \"b\"")
            .next()
            .unwrap()
            .to_owned()
            + "[object]\npose = {}\n[motion]\napplied_to = \"object\"\ntranslation = [0, 0, 0.1]\nframe = \"world\"\n";
        assert!(
            error_of(&one_arm).contains("at least 2 arms, got 1"),
            "{}",
            error_of(&one_arm)
        );
        let no_object =
            TWO_ARMS.replacen("pose = { xyz = [1, 0, 0.6] }", "size = [1, 0.1, 0.1]", 1);
        assert!(
            error_of(&no_object).contains("object.pose: missing"),
            "{}",
            error_of(&no_object)
        );
    }
}

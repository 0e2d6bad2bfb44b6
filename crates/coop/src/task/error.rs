//! The errors of a task file: [`TaskError`] names the file, [`TaskErrorKind`] what is wrong
//! where.

use std::path::PathBuf;

use coop_grasp::GraspError;
use coop_kinematics::RobotFileError;
use coop_kinematics::fields::FieldError;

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
    /// The path names something other than a regular file, after following symbolic links
    /// (see [`non_regular_file`](coop_kinematics::non_regular_file)): refused before it is
    /// opened, so a FIFO does not block the load.
    #[error("not a regular file but {found}: a task file must be a regular file")]
    NotAFile {
        /// What the path names, e.g. `a FIFO (named pipe)`.
        found: &'static str,
    },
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
    /// The collision check's geometry cannot be built (a robot file's collision data, a mesh).
    // TaskError shows its kind, not a source chain: the cause is written out here.
    #[error("the collision geometry cannot be built: {}", crate::error_chain(.0))]
    Collision(coop_collision::CollisionError),
    /// The file, or what it asks for, is above one of coop's limits
    /// ([`MAX_TASK_FILE_BYTES`](super::MAX_TASK_FILE_BYTES), [`MAX_ARMS`](super::MAX_ARMS)).
    #[error("{0}")]
    TooLarge(String),
}

fn arm_suffix(arm: &Option<String>) -> String {
    arm.as_ref()
        .map(|a| format!(" (arm `{a}`)"))
        .unwrap_or_default()
}

pub(super) type Kind = TaskErrorKind;

/// A [`TaskErrorKind::Field`] error.
pub(super) fn field_error(
    field: impl Into<String>,
    arm: Option<&str>,
    message: impl Into<String>,
) -> Kind {
    Kind::Field {
        field: field.into(),
        arm: arm.map(str::to_owned),
        message: message.into(),
    }
}

/// A shared field check's error as a task file's: the same field and message, with the arm;
/// both `x` and `x_deg` given is reported at `x_deg`, the task files' wording.
pub(super) fn from_field_error(e: FieldError, arm: Option<&str>) -> Kind {
    match e {
        FieldError::BothUnits { at, name } => field_error(
            format!("{at}.{name}_deg"),
            arm,
            format!("give either `{name}` (rad) or `{name}_deg`, not both"),
        ),
        other => field_error(other.field(), arm, other.message()),
    }
}

//! The paper's Sec. 4 example (three RX-90L carrying a plate), embedded in the library with its
//! robot files so that it runs from any directory.

use std::path::Path;

use super::error::TaskError;
use super::resolved::{RobotFiles, Task};

/// Text of `tasks/paper-rx90l.toml`, the paper's Sec. 4 example, embedded at compile time.
pub const PAPER_TASK_TOML: &str = include_str!("../../../../tasks/paper-rx90l.toml");

/// The repository path of [`PAPER_TASK_TOML`], used in messages.
pub const PAPER_TASK_PATH: &str = "tasks/paper-rx90l.toml";

impl Task {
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
}

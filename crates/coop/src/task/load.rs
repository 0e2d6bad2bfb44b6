//! Reading a task: from a file (at most [`MAX_TASK_FILE_BYTES`]) or from text, through serde
//! into resolution.

use std::path::Path;

use coop_kinematics::clip_long_lines;

use super::check::MAX_TASK_FILE_BYTES;
use super::error::{Kind, TaskError};
use super::file::TaskFile;
use super::resolve::resolve;
use super::resolved::{RobotFiles, Task};

/// Reads and resolves a task file; robot paths are relative to its directory.
pub fn load_task(path: &Path) -> Result<Task, TaskError> {
    let text = read_task_text(path).map_err(|kind| TaskError {
        path: path.to_owned(),
        kind,
    })?;
    let base_dir = path.parent().unwrap_or(Path::new(""));
    Task::from_toml_str_with(&text, path, base_dir, RobotFiles::Disk)
}

/// Reads at most [`MAX_TASK_FILE_BYTES`] of UTF-8 text from a regular file: anything else (a
/// FIFO, which would block the open, a device) is refused before it is opened, and a larger file
/// (or one that grows while read) without being read whole.
fn read_task_text(path: &Path) -> Result<String, Kind> {
    let io = |e: std::io::Error| Kind::Io(e.to_string());
    if let Some(found) = coop_kinematics::non_regular_file(path) {
        return Err(Kind::NotAFile { found });
    }
    let file = std::fs::File::open(path).map_err(io)?;
    read_limited(file)
}

/// Reads at most [`MAX_TASK_FILE_BYTES`] of UTF-8 text from `reader`; more is refused without
/// being read whole.
fn read_limited(reader: impl std::io::Read) -> Result<String, Kind> {
    use std::io::Read;
    let mut text = String::new();
    reader
        .take(MAX_TASK_FILE_BYTES as u64 + 1)
        .read_to_string(&mut text)
        .map_err(|e| Kind::Io(e.to_string()))?;
    if text.len() > MAX_TASK_FILE_BYTES {
        return Err(too_large_task());
    }
    Ok(text)
}

/// Reads and resolves a task from `reader` (standard input, for instance), at most
/// [`MAX_TASK_FILE_BYTES`]: `source` names it in errors (`<stdin>`), robot paths are relative to
/// `base_dir`.
pub fn load_task_from_reader(
    reader: impl std::io::Read,
    source: &Path,
    base_dir: &Path,
) -> Result<Task, TaskError> {
    let text = read_limited(reader).map_err(|kind| TaskError {
        path: source.to_owned(),
        kind,
    })?;
    Task::from_toml_str_with(&text, source, base_dir, RobotFiles::Disk)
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
}

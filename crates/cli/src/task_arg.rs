//! The task argument of `plan`, `check` and `report`: a file, or `-` for standard input.

use std::path::Path;

use coop::task::{Task, TaskError, load_task, load_task_from_reader};

/// Loads the task named on the command line: `-` reads it from standard input (robot paths
/// relative to the current directory, the source named `<stdin>`), anything else is a file.
pub fn load(path: &Path) -> Result<Task, TaskError> {
    if path == Path::new("-") {
        load_task_from_reader(std::io::stdin().lock(), Path::new("<stdin>"), Path::new(""))
    } else {
        load_task(path)
    }
}

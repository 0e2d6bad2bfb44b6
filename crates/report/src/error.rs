//! What can go wrong while writing a report.

use std::io;
use std::path::PathBuf;

use coop::files::FileError;
use coop::kinematics::JointVectorError;
use coop::planner::{Mode, PlanError};

/// A report that could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// A run of the task failed.
    #[error("task {task}, {mode}, N = {steps}")]
    Plan {
        /// The task's name.
        task: String,
        /// The run's mode.
        mode: Mode,
        /// The run's N.
        steps: usize,
        /// The planner's error.
        #[source]
        source: PlanError,
    },
    /// No run to draw: the list of steps or of modes is empty.
    #[error("nothing to plot: no steps or no modes")]
    NoRuns,
    /// Figures of an earlier report are in the directory, and `force` was not set.
    #[error("{}: figures are already there ({})", .dir.display(), .names.join(", "))]
    Exists {
        /// The directory.
        dir: PathBuf,
        /// The files already there.
        names: Vec<String>,
    },
    /// The directory cannot be created.
    #[error("{}: cannot create the directory", .dir.display())]
    CreateDir {
        /// The directory.
        dir: PathBuf,
        /// The system's error.
        #[source]
        source: io::Error,
    },
    /// A figure just written cannot be read back.
    #[error("{}: cannot read", .path.display())]
    Read {
        /// The figure.
        path: PathBuf,
        /// The system's error.
        #[source]
        source: io::Error,
    },
    /// plotters could not draw a figure (its error type is generic over the backend, so its
    /// message is kept), or wrote an SVG root this report cannot resize or embed.
    #[error("{}: cannot draw the figure: {message}", .path.display())]
    Draw {
        /// The figure.
        path: PathBuf,
        /// plotters' message.
        message: String,
    },
    /// A figure resvg cannot rasterise.
    #[error("{}: {what}", .path.display())]
    Png {
        /// The SVG or PNG file.
        path: PathBuf,
        /// What failed: not an SVG resvg can read, an empty figure, the PNG encoding.
        what: &'static str,
    },
    /// The report's embedded assets are not as expected (a vendored file was changed).
    #[error("{0}")]
    Assets(&'static str),
    /// Forward kinematics of a recorded configuration failed.
    #[error(transparent)]
    Geometry(#[from] JointVectorError),
    /// The animation's data cannot be serialised.
    #[error("cannot serialise the animation's data")]
    Json(#[from] serde_json::Error),
    /// A result file cannot be written.
    #[error(transparent)]
    File(#[from] FileError),
}

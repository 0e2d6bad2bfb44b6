//! Loading a robot file by its extension, and the same loaders on text in memory.

use std::path::Path;

use crate::load::{
    ChainSelection, MAX_ROBOT_FILE_BYTES, RobotFileError, RobotFileErrorKind, dh_table_from_toml,
    too_large_file,
};
use crate::model::ArmModel;
use crate::urdf;

/// Loads a robot file: a DH table (`.toml`) or a URDF chain (`.urdf`).
///
/// ```
/// let model = coop_kinematics::load_robot(
///     concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/rx90l.urdf").as_ref(),
///     &Default::default(),
/// ).unwrap();
/// assert_eq!(model.dof(), 6);
/// ```
pub fn load_robot(path: &Path, chain: &ChainSelection) -> Result<ArmModel, RobotFileError> {
    let error = |kind| RobotFileError {
        path: path.to_owned(),
        kind,
    };
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let text = read_limited(path, MAX_ROBOT_FILE_BYTES).map_err(error)?;
    match extension.as_deref() {
        Some("toml") => {
            if chain.base_link.is_some() || chain.tip_link.is_some() {
                return Err(error(RobotFileErrorKind::ChainSelectionNotApplicable));
            }
            dh_table_from_toml(&text)
                .and_then(|t| t.to_model().map_err(Into::into))
                .map_err(error)
        }
        Some("urdf") => urdf::arm_from_urdf(&text, chain).map_err(error),
        Some("xacro") => Err(error(RobotFileErrorKind::Xacro {
            found: "the `.xacro` extension".into(),
        })),
        _ => Err(error(RobotFileErrorKind::UnknownFormat)),
    }
}

/// Reads at most `limit` bytes of UTF-8 text from a regular file: anything else (a FIFO, which
/// would block the open, or a device such as `/dev/zero`) is refused before it is opened, and a
/// larger file (or one that grows while read) after `limit + 1` bytes, never read whole.
fn read_limited(path: &Path, limit: usize) -> Result<String, RobotFileErrorKind> {
    use std::io::Read;
    let io = |e: std::io::Error| RobotFileErrorKind::Io(e.to_string());
    if let Some(found) = non_regular_file(path) {
        return Err(RobotFileErrorKind::NotAFile { found });
    }
    let file = std::fs::File::open(path).map_err(io)?;
    if let Ok(meta) = file.metadata()
        && meta.is_file()
        && meta.len() > limit as u64
    {
        return Err(too_large_file(Some(meta.len())));
    }
    let mut text = String::new();
    file.take(limit as u64 + 1)
        .read_to_string(&mut text)
        .map_err(io)?;
    if text.len() > limit {
        return Err(too_large_file(None));
    }
    Ok(text)
}

/// What `path` names when it is there but is not a regular file, after following symbolic links:
/// a directory, a FIFO, a device or a socket (`None` for a regular file, or a path that cannot be
/// examined: opening it then gives the error). The loaders refuse such paths before opening
/// them: opening a FIFO blocks until something writes to it, and `/dev/zero` never ends.
///
/// ```
/// use std::path::Path;
/// use coop_kinematics::non_regular_file;
/// assert_eq!(non_regular_file(Path::new(".")), Some("a directory"));
/// assert_eq!(non_regular_file(Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml").as_ref()), None);
/// ```
pub fn non_regular_file(path: &Path) -> Option<&'static str> {
    let file_type = std::fs::metadata(path).ok()?.file_type();
    if file_type.is_file() {
        return None;
    }
    if file_type.is_dir() {
        return Some("a directory");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if file_type.is_fifo() {
            return Some("a FIFO (named pipe)");
        }
        if file_type.is_char_device() {
            return Some("a character device");
        }
        if file_type.is_block_device() {
            return Some("a block device");
        }
        if file_type.is_socket() {
            return Some("a socket");
        }
    }
    Some("neither a file nor a directory")
}

/// Builds the arm model of a chain of a URDF text (`<string>` in error messages).
pub fn arm_from_urdf_str(text: &str, chain: &ChainSelection) -> Result<ArmModel, RobotFileError> {
    urdf::arm_from_urdf(text, chain).map_err(|kind| RobotFileError {
        path: "<string>".into(),
        kind,
    })
}

/// Builds the arm model of a DH TOML text (`<string>` in error messages).
pub fn arm_from_dh_toml_str(text: &str) -> Result<ArmModel, RobotFileError> {
    dh_table_from_toml(text)
        .and_then(|t| t.to_model().map_err(Into::into))
        .map_err(|kind| RobotFileError {
            path: "<string>".into(),
            kind,
        })
}

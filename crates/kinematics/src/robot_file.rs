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
        _ => Err(error(RobotFileErrorKind::UnknownFormat)),
    }
}

/// Reads at most `limit` bytes of UTF-8 text: a larger file (or an endless one such as
/// `/dev/zero`) is refused after `limit + 1` bytes, never read whole.
fn read_limited(path: &Path, limit: usize) -> Result<String, RobotFileErrorKind> {
    use std::io::Read;
    let io = |e: std::io::Error| RobotFileErrorKind::Io(e.to_string());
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

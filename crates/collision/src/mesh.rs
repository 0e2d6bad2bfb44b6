//! Collision meshes: a URDF's `<mesh filename>` found on disk (`package://NAME/...` through a
//! search path), read as STL or Wavefront OBJ, and reduced to its vertices (the check uses their
//! convex hull).

use std::path::{Path, PathBuf};

use coop_se3::Vector3;

use crate::error::CollisionError;

/// The largest mesh file read (bytes): a collision mesh is small; a larger file is refused
/// rather than read into memory.
pub const MAX_MESH_BYTES: u64 = 64 << 20;

/// Where mesh files are looked for.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MeshPaths {
    /// The directory of the robot file: relative file names start there.
    pub robot_dir: PathBuf,
    /// Directories that hold packages: `package://NAME/rest` is `DIR/NAME/rest` in the first
    /// that has it (the task's `package_paths`, then `ROS_PACKAGE_PATH`'s entries).
    pub package_paths: Vec<PathBuf>,
}

impl MeshPaths {
    /// The file `filename` names, or [`CollisionError::MeshNotFound`] with the places tried.
    pub fn resolve(&self, filename: &str) -> Result<PathBuf, CollisionError> {
        let not_found = |tried: Vec<PathBuf>| CollisionError::MeshNotFound {
            filename: filename.to_owned(),
            tried: tried
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", "),
        };
        if let Some(rest) = filename.strip_prefix("package://") {
            let tried: Vec<PathBuf> = self
                .package_paths
                .iter()
                .map(|dir| dir.join(rest))
                .collect();
            // Without a search path, a package is taken to sit beside the robot file's
            // directory (a robot file in NAME/urdf/ finds NAME/meshes/).
            let fallback = [self.robot_dir.join("..").join(".."), self.robot_dir.clone()]
                .map(|dir| dir.join(rest));
            let candidates: Vec<PathBuf> = tried.into_iter().chain(fallback).collect();
            return candidates
                .iter()
                .find(|p| p.is_file())
                .cloned()
                .ok_or_else(|| not_found(candidates));
        }
        let path = filename.strip_prefix("file://").unwrap_or(filename);
        let path = self.robot_dir.join(path);
        if path.is_file() {
            Ok(path)
        } else {
            Err(not_found(vec![path]))
        }
    }
}

/// The vertices of the mesh file at `path`, scaled: STL (`.stl`, binary or ASCII) or OBJ
/// (`.obj`); any other format is refused with its name.
pub fn mesh_vertices(path: &Path, scale: [f64; 3]) -> Result<Vec<Vector3<f64>>, CollisionError> {
    let error = |message: String| CollisionError::MeshRead {
        path: path.display().to_string(),
        message,
    };
    let size = std::fs::metadata(path)
        .map_err(|e| error(e.to_string()))?
        .len();
    if size > MAX_MESH_BYTES {
        return Err(error(format!(
            "{size} bytes, more than the {MAX_MESH_BYTES} read"
        )));
    }
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let raw: Vec<[f64; 3]> = match extension.as_str() {
        "stl" => {
            let mut file = std::fs::File::open(path).map_err(|e| error(e.to_string()))?;
            let mesh = stl_io::read_stl(&mut file).map_err(|e| error(format!("STL: {e}")))?;
            mesh.vertices.iter().map(|v| v.0.map(f64::from)).collect()
        }
        "obj" => {
            let file = std::fs::File::open(path).map_err(|e| error(e.to_string()))?;
            let mut reader = std::io::BufReader::new(file);
            // Materials are not geometry: a missing .mtl file is no reason to stop.
            let (models, _) =
                tobj::load_obj_buf(&mut reader, &tobj::LoadOptions::default(), |_| {
                    Err(tobj::LoadError::OpenFileFailed)
                })
                .map_err(|e| error(format!("OBJ: {e}")))?;
            models
                .iter()
                .flat_map(|m| m.mesh.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]))
                .collect()
        }
        other => {
            return Err(CollisionError::MeshFormat {
                path: path.display().to_string(),
                format: if other.is_empty() {
                    "(no extension)".into()
                } else {
                    format!(".{other}")
                },
            });
        }
    };
    Ok(raw
        .into_iter()
        .map(|p| Vector3::new(p[0] * scale[0], p[1] * scale[1], p[2] * scale[2]))
        .collect())
}

//! `[collision]`, `[[obstacles]]`, the object's shape and the arms' `tool_geometry`: the bodies
//! of the collision check, resolved when the task loads (meshes are read then), and the scene of
//! a task with its current master ([`Task::scene`]).

use std::path::{Path, PathBuf};

use coop_collision::{Attachment, Body, CollisionError, MeshPaths, Role, Scene, SceneArm, Shape};
use coop_grasp::CooperativeSystem;
use coop_kinematics::GeometryShape;
use coop_se3::Isometry3;

use super::check::{finite, optional_pose, valid_name};
use super::error::{Kind, field_error};
use super::file::{ArmSection, CollisionSection, ObjectSection, ObstacleSection, ShapeSection};
use super::resolved::{Task, TaskArm};

/// What the collision check of a task is made of.
#[derive(Clone, Debug)]
pub struct CollisionSetup {
    /// Every pair that may not touch keeps at least this far apart (m).
    pub margin: f64,
    /// The floor's height (m), if there is one.
    pub floor: Option<f64>,
    /// Pairs allowed to touch, by body name.
    pub allow: Vec<(String, String)>,
    /// The arms' link and tool bodies (their attachments index the task's arms).
    pub(super) arm_bodies: Vec<Body>,
    /// `obstacle:NAME` bodies, fixed in the world.
    pub(super) obstacles: Vec<Body>,
    /// The object's shape and its pose at t = 0.
    pub(super) object: Option<(Isometry3<f64>, Shape)>,
}

/// The parts of the file the collision check reads.
pub(super) struct CollisionInput<'a> {
    pub section: Option<&'a CollisionSection>,
    pub obstacles: &'a [ObstacleSection],
    pub arms: &'a [ArmSection],
    pub object: Option<&'a ObjectSection>,
    pub world_from_object: Option<Isometry3<f64>>,
    pub base_dir: &'a Path,
}

/// The collision setup, or `None` when the task has no check ([`wanted`]).
pub(super) fn resolve_collision(
    input: &CollisionInput<'_>,
    system: &CooperativeSystem,
    task_arms: &[TaskArm],
) -> Result<Option<CollisionSetup>, Kind> {
    if !wanted(input, system) {
        return Ok(None);
    }
    let section = input.section.cloned().unwrap_or_default();
    let margin = match section.margin {
        Some(m) if finite("collision.margin", None, m)? < 0.0 => {
            return Err(field_error(
                "collision.margin",
                None,
                format!("{m} m: the margin cannot be negative"),
            ));
        }
        Some(m) => m,
        None => 0.0,
    };
    let floor = section
        .floor
        .map(|h| finite("collision.floor", None, h))
        .transpose()?;
    let allow = section
        .allow
        .iter()
        .flatten()
        .map(|pair| (pair.0[0].clone(), pair.0[1].clone()))
        .collect();
    let package_paths = package_paths(
        section.package_paths.as_deref().unwrap_or(&[]),
        input.base_dir,
    );
    Ok(Some(CollisionSetup {
        margin,
        floor,
        allow,
        arm_bodies: arm_bodies(input, system, task_arms, &package_paths)?,
        obstacles: obstacles(input)?,
        object: object_shape(input)?,
    }))
}

/// Whether the task has a check: not with `[collision] check = false`; yes with a
/// `[collision]` section, `[[obstacles]]` or a `tool_geometry`; else only when every arm's robot
/// file gives readable collision geometry without meshes (which are read only when asked for)
/// and one gives some.
fn wanted(input: &CollisionInput<'_>, system: &CooperativeSystem) -> bool {
    if input.section.and_then(|s| s.check) == Some(false) {
        return false;
    }
    let asked = input.section.is_some()
        || !input.obstacles.is_empty()
        || input.arms.iter().any(|a| a.tool_geometry.is_some());
    fn geometry(a: &coop_grasp::CooperativeArm) -> Option<&[coop_kinematics::LinkGeometry]> {
        a.model.collision_geometry().ok()
    }
    let primitive = system.arms().iter().all(|a| {
        geometry(a).is_some_and(|g| {
            g.iter()
                .flat_map(|l| &l.parts)
                .all(|(_, s)| !matches!(s, GeometryShape::Mesh { .. }))
        })
    });
    let some = system
        .arms()
        .iter()
        .any(|a| geometry(a).is_some_and(|g| !g.is_empty()));
    asked || (primitive && some)
}

/// Every arm's link bodies (its robot file's geometry, meshes found through `package_paths`)
/// and its `tool_geometry`.
fn arm_bodies(
    input: &CollisionInput<'_>,
    system: &CooperativeSystem,
    task_arms: &[TaskArm],
    package_paths: &[PathBuf],
) -> Result<Vec<Body>, Kind> {
    let mut bodies = Vec::new();
    for (i, (arm, task_arm)) in system.arms().iter().zip(task_arms).enumerate() {
        let meshes = MeshPaths {
            robot_dir: task_arm
                .robot_file
                .parent()
                .map(Path::to_path_buf)
                .unwrap_or_default(),
            package_paths: package_paths.to_vec(),
        };
        bodies.extend(
            coop_collision::arm_bodies(&arm.model, i, &task_arm.name, &meshes)
                .map_err(Kind::Collision)?,
        );
        if let Some(tool) = &input.arms[i].tool_geometry {
            let at = format!("arms[{i}].tool_geometry");
            let (pose, shape) =
                shape_of(tool_parts(tool), &at, Some(&task_arm.name), input.base_dir)?;
            bodies.push(Body {
                name: format!("{}/tool", task_arm.name),
                attachment: Attachment::Tool { arm: i },
                role: Role::Tool,
                parts: vec![(pose, shape)],
            });
        }
    }
    Ok(bodies)
}

/// `[[obstacles]]` as `obstacle:NAME` bodies fixed in the world.
fn obstacles(input: &CollisionInput<'_>) -> Result<Vec<Body>, Kind> {
    let mut obstacles = Vec::with_capacity(input.obstacles.len());
    for (k, o) in input.obstacles.iter().enumerate() {
        let at = format!("obstacles[{k}]");
        if !valid_name(&o.name) {
            return Err(field_error(
                format!("{at}.name"),
                None,
                format!("`{}`: a name of letters, digits, `_`, `-` and `.`", o.name),
            ));
        }
        let parts = (
            o.shape.as_str(),
            o.size.as_deref(),
            o.file.as_deref(),
            &o.pose,
        );
        let (pose, shape) = shape_of(parts, &at, None, input.base_dir)?;
        obstacles.push(Body {
            name: format!("obstacle:{}", o.name),
            attachment: Attachment::World,
            role: Role::Obstacle,
            parts: vec![(pose, shape)],
        });
    }
    Ok(obstacles)
}

/// The object's box (`size`) or mesh (`mesh`, its convex hull), at its pose at t = 0.
fn object_shape(input: &CollisionInput<'_>) -> Result<Option<(Isometry3<f64>, Shape)>, Kind> {
    let (Some(object), Some(world_from_object)) = (input.object, input.world_from_object) else {
        return Ok(None);
    };
    let shape = match (&object.mesh, object.size) {
        (Some(file), _) => mesh("object.mesh", file, input.base_dir)?,
        (None, Some(size)) => Shape::Box { size: size.0 },
        (None, None) => return Ok(None),
    };
    Ok(Some((world_from_object, shape)))
}

fn tool_parts(
    t: &ShapeSection,
) -> (
    &str,
    Option<&[f64]>,
    Option<&str>,
    &Option<super::file::PoseSection>,
) {
    (
        t.shape.as_str(),
        t.size.as_deref(),
        t.file.as_deref(),
        &t.pose,
    )
}

/// A shape of the file: `shape` with its `size` (box: full extents; sphere: radius; cylinder
/// and capsule: radius and length, along z) or `file` (mesh), at `pose`.
fn shape_of(
    (shape, size, file, pose): (
        &str,
        Option<&[f64]>,
        Option<&str>,
        &Option<super::file::PoseSection>,
    ),
    at: &str,
    arm: Option<&str>,
    base_dir: &Path,
) -> Result<(Isometry3<f64>, Shape), Kind> {
    let pose = optional_pose(pose, &format!("{at}.pose"), arm)?.unwrap_or_else(Isometry3::identity);
    let sizes = |count: usize, what: &str| -> Result<Vec<f64>, Kind> {
        let values = size.ok_or_else(|| {
            field_error(
                format!("{at}.size"),
                arm,
                format!("a {shape} needs `size = [{what}]`"),
            )
        })?;
        if values.len() != count {
            return Err(field_error(
                format!("{at}.size"),
                arm,
                format!(
                    "a {shape} has {count} sizes ({what}), {} given",
                    values.len()
                ),
            ));
        }
        for (k, &v) in values.iter().enumerate() {
            if !(v.is_finite() && v > 0.0) {
                return Err(field_error(
                    format!("{at}.size[{k}]"),
                    arm,
                    format!("{v}: a size must be a positive length (m)"),
                ));
            }
        }
        Ok(values.to_vec())
    };
    let shape = match shape {
        "box" => {
            let s = sizes(3, "x, y, z: full extents")?;
            Shape::Box {
                size: [s[0], s[1], s[2]],
            }
        }
        "sphere" => Shape::Sphere {
            radius: sizes(1, "radius")?[0],
        },
        "cylinder" => {
            let s = sizes(2, "radius, length")?;
            Shape::Cylinder {
                radius: s[0],
                length: s[1],
            }
        }
        "capsule" => {
            let s = sizes(2, "radius, length")?;
            let half = s[1] / 2.0;
            Shape::Capsule {
                a: coop_se3::Vector3::new(0.0, 0.0, -half),
                b: coop_se3::Vector3::new(0.0, 0.0, half),
                radius: s[0],
            }
        }
        "mesh" => {
            let file = file.ok_or_else(|| {
                field_error(
                    format!("{at}.file"),
                    arm,
                    "a mesh needs `file = \"...\"` (STL or OBJ)",
                )
            })?;
            mesh(&format!("{at}.file"), file, base_dir)?
        }
        other => {
            return Err(field_error(
                format!("{at}.shape"),
                arm,
                format!("unknown shape `{other}` (box, sphere, cylinder, capsule, mesh)"),
            ));
        }
    };
    Ok((pose, shape))
}

/// A mesh file of the task (relative to the task file's directory), as its convex hull.
fn mesh(field: &str, file: &str, base_dir: &Path) -> Result<Shape, Kind> {
    let paths = MeshPaths {
        robot_dir: base_dir.to_path_buf(),
        package_paths: Vec::new(),
    };
    let points = paths
        .resolve(file)
        .and_then(|p| coop_collision::mesh_vertices(&p, [1.0; 3]))
        .map_err(|e| field_error(field, None, crate::error_chain(&e)))?;
    Ok(Shape::ConvexHull { points })
}

/// The task's `package_paths` (relative to its directory), then `ROS_PACKAGE_PATH`'s entries.
fn package_paths(given: &[String], base_dir: &Path) -> Vec<PathBuf> {
    let ros = std::env::var("ROS_PACKAGE_PATH").unwrap_or_default();
    given
        .iter()
        .map(|p| base_dir.join(p))
        .chain(std::env::split_paths(&ros).filter(|p| !p.as_os_str().is_empty()))
        .collect()
}

impl Task {
    /// The scene of the collision check with the task's current master (the object moves with
    /// the master's tool), or `None` when the task has no check.
    pub fn scene(&self) -> Option<Result<Scene, CollisionError>> {
        let setup = self.collision.as_ref()?;
        let arms: Vec<SceneArm> = self
            .system
            .arms()
            .iter()
            .zip(&self.arms)
            .map(|(a, t)| SceneArm {
                name: t.name.clone(),
                model: a.model.clone(),
                world_from_base: a.world_from_base,
            })
            .collect();
        let bodies = self.collision_bodies()?;
        Some(Scene::new(arms, &bodies, &setup.allow, setup.margin))
    }

    /// The bodies of [`Task::scene`], in its order (the positions [`coop_collision::Checker::
    /// contacts_at`] gives): the arms' links and tools, the object (on the master's tool),
    /// the obstacles, the floor; `None` when the task has no check.
    pub fn collision_bodies(&self) -> Option<Vec<Body>> {
        let setup = self.collision.as_ref()?;
        let master = self.system.master();
        let mut bodies = setup.arm_bodies.clone();
        if let Some((world_from_object, shape)) = &setup.object {
            // Where the master's tool is at t = 0, the object rides on it.
            let world_from_tool = self.motion.world_from_master_grasp(0.0)
                * self.system.arms()[master].tool_from_grasp.inverse();
            bodies.push(Body {
                name: "object".into(),
                attachment: Attachment::Tool { arm: master },
                role: Role::Object,
                parts: vec![(world_from_tool.inverse() * world_from_object, shape.clone())],
            });
        }
        bodies.extend(setup.obstacles.iter().cloned());
        if let Some(height) = setup.floor {
            bodies.push(Body {
                name: "floor".into(),
                attachment: Attachment::World,
                role: Role::Floor,
                parts: vec![(Isometry3::translation(0.0, 0.0, height), Shape::HalfSpace)],
            });
        }
        Some(bodies)
    }
}

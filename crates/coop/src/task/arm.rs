//! One arm of `[[arms]]`: its robot file (from disk or embedded), its tool, and its initial
//! configuration (Step 0: an IK branch, the IK solution nearest a configuration, or the
//! configuration itself).

use std::path::{Path, PathBuf};

use coop_kinematics::ik::{Branch, SphericalWristIk};
use coop_kinematics::{
    ArmModel, ChainSelection, JointKind, RobotFileError, RobotFileErrorKind, arm_from_dh_toml_str,
    arm_from_urdf_str, load_robot, robots,
};
use coop_planner::InitialConfiguration;

use super::check::{finite, optional_pose};
use super::error::{Kind, field_error};
use super::file::ArmSection;
use super::resolved::{RobotFiles, TaskArm};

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

pub(super) fn load_arm(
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

pub(super) fn initial_configuration(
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
        // Said here, once for the task, rather than by every run's Step 0.
        if let Err(e) = SphericalWristIk::new(model) {
            return Err(field_error(
                format!("{at}.branch"),
                name,
                format!(
                    "branch `{branch}` is a branch of the closed-form IK, which does not apply \
                     here ({e}); give `near` or `near_deg` (the numeric IK from that \
                     configuration) or `q`/`q_deg` instead"
                ),
            ));
        }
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

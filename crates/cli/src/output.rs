//! Human tables and JSON for the `coop` command.

use comfy_table::{Table, presets::UTF8_FULL_CONDENSED};
use coop::kinematics::{ArmModel, ArmWorkspace, DhTable, JointKind, JointLimits, ModelSource};
use coop::se3::Isometry3;
use serde::Serialize;

/// Converts user joint values to the model's units: degrees to radians for revolute joints when
/// `deg` is set (prismatic joints stay in metres).
pub fn joint_values_from_user(model: &ArmModel, q: &[f64], deg: bool) -> Vec<f64> {
    let joint_kind = |k: usize| model.joints().get(k).map(|j| j.kind);
    q.iter()
        .enumerate()
        .map(|(k, &v)| {
            if deg && joint_kind(k) == Some(JointKind::Revolute) {
                v.to_radians()
            } else {
                v
            }
        })
        .collect()
}

/// Joint values in the user's units (inverse of [`joint_values_from_user`]).
pub fn joint_values_to_user(model: &ArmModel, q: &[f64], deg: bool) -> Vec<f64> {
    q.iter()
        .zip(model.joints())
        .map(|(&v, j)| {
            if deg && j.kind == JointKind::Revolute {
                v.to_degrees()
            } else {
                v
            }
        })
        .collect()
}

fn angle_deg(radians: f64) -> String {
    // Round first and add +0.0 so that -1e-17 prints as 0.0°, not -0.0°.
    format!("{:.1}°", (radians.to_degrees() * 10.0).round() / 10.0 + 0.0)
}

fn limit(value: f64, kind: JointKind) -> String {
    if value.is_infinite() {
        if value > 0.0 {
            "+inf".into()
        } else {
            "-inf".into()
        }
    } else if kind == JointKind::Revolute {
        angle_deg(value)
    } else {
        format!("{value:.4} m")
    }
}

fn velocity(limits: &JointLimits, kind: JointKind) -> String {
    match (limits.velocity, kind) {
        (None, _) => "-".into(),
        (Some(v), JointKind::Revolute) => format!("{:.0}°/s", v.to_degrees()),
        (Some(v), JointKind::Prismatic) => format!("{v:.3} m/s"),
    }
}

fn number(x: f64) -> String {
    // Drop the sign of negative zero and print short numbers as a person writes them.
    let x = if x == 0.0 { 0.0 } else { x };
    let text = format!("{x:.5}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text.is_empty() || text == "-" {
        "0".into()
    } else {
        text.into()
    }
}

/// The model as a table, as Corke's toolbox prints a `DHRobot` (DH files) or the joint origins
/// (URDF files), followed by the tool pose at q = 0.
pub fn robot_table(model: &ArmModel) -> String {
    let kinds = joint_kinds(model);
    let mut out = String::new();
    let mut table = Table::new();
    table.load_style(UTF8_FULL_CONDENSED);
    match model.source() {
        ModelSource::Dh(dh) => {
            out += &format!(
                "DH robot: {}, {} joints ({kinds}), {} DH parameters\n",
                model.name(),
                model.dof(),
                dh.convention.as_str()
            );
            dh_rows(&mut table, dh);
        }
        ModelSource::Urdf {
            base_link,
            tip_link,
        } => {
            out += &format!(
                "URDF robot: {}, {} joints ({kinds}), chain {base_link} -> {tip_link}\n",
                model.name(),
                model.dof()
            );
            out += "joint frames: z along the joint axis; origin = pose at q = 0 in the previous joint frame\n";
            urdf_rows(&mut table, model);
        }
        _ => {
            out += &format!(
                "robot: {}, {} joints ({kinds})\n",
                model.name(),
                model.dof()
            );
            limit_rows(&mut table, model);
        }
    }
    out += &table.to_string();
    out.push('\n');
    out += &robot_poses(model);
    if !model.source_note().is_empty() {
        out += &format!("source: {}\n", model.source_note());
    }
    out
}

/// The joints' kinds as letters, `R` revolute and `P` prismatic (e.g. `RRRRRR`).
fn joint_kinds(model: &ArmModel) -> String {
    model
        .joints()
        .iter()
        .map(|j| {
            if j.kind == JointKind::Revolute {
                'R'
            } else {
                'P'
            }
        })
        .collect()
}

/// The header and a row per joint of a DH table: the joint variable shown in θ (revolute) or d
/// (prismatic), with its offset when there is one.
fn dh_rows(table: &mut Table, dh: &DhTable) {
    table.set_header(["j", "type", "θ", "d (m)", "a (m)", "α", "q⁻", "q⁺", "q̇ max"]);
    for (k, row) in dh.joints.iter().enumerate() {
        let q = format!("q{}", k + 1);
        let (theta, d) = match row.kind {
            JointKind::Revolute if row.theta == 0.0 => (q, number(row.d)),
            JointKind::Revolute => (
                format!("{q} {:+.1}°", row.theta.to_degrees()),
                number(row.d),
            ),
            JointKind::Prismatic if row.d == 0.0 => (angle_deg(row.theta), q),
            JointKind::Prismatic => (angle_deg(row.theta), format!("{q} {:+.4}", row.d)),
        };
        table.add_row([
            row.name.clone(),
            row.kind.as_str().into(),
            theta,
            d,
            number(row.a),
            angle_deg(row.alpha),
            limit(row.limits.lower, row.kind),
            limit(row.limits.upper, row.kind),
            velocity(&row.limits, row.kind),
        ]);
    }
}

/// The header and a row per joint of a URDF chain: each joint's origin in the previous joint
/// frame.
fn urdf_rows(table: &mut Table, model: &ArmModel) {
    table.set_header(["j", "type", "xyz (m)", "rpy", "q⁻", "q⁺", "q̇ max"]);
    for joint in model.joints() {
        let t = joint.previous_from_joint.translation.vector;
        let (r, p, y) = joint.previous_from_joint.rotation.euler_angles();
        table.add_row([
            joint.name.clone(),
            joint.kind.as_str().into(),
            format!("{} {} {}", number(t.x), number(t.y), number(t.z)),
            format!("{} {} {}", angle_deg(r), angle_deg(p), angle_deg(y)),
            limit(joint.limits.lower, joint.kind),
            limit(joint.limits.upper, joint.kind),
            velocity(&joint.limits, joint.kind),
        ]);
    }
}

/// The header and a row per joint of a model of another source: only the position limits.
fn limit_rows(table: &mut Table, model: &ArmModel) {
    table.set_header(["j", "type", "q⁻", "q⁺"]);
    for joint in model.joints() {
        table.add_row([
            joint.name.clone(),
            joint.kind.as_str().into(),
            limit(joint.limits.lower, joint.kind),
            limit(joint.limits.upper, joint.kind),
        ]);
    }
}

/// The lines after the table: the tool (when it is not the flange) and the tool pose at q = 0.
fn robot_poses(model: &ArmModel) -> String {
    let mut out = String::new();
    let tool = model.flange_from_tool();
    if *tool != Isometry3::identity() {
        out += &format!("tool (flange_from_tool): {}\n", pose_line(tool));
    }
    let mut ws = ArmWorkspace::new(model);
    if let Ok(home) = model.forward_kinematics(&mut ws, &vec![0.0; model.dof()]) {
        out += &format!("tool at q = 0 (base_from_tool): {}\n", pose_line(&home));
    }
    out
}

fn pose_line(pose: &Isometry3<f64>) -> String {
    let t = pose.translation.vector;
    let (r, p, y) = pose.rotation.euler_angles();
    format!(
        "xyz = [{}, {}, {}] m, rpy = [{}, {}, {}]",
        number(t.x),
        number(t.y),
        number(t.z),
        angle_deg(r),
        angle_deg(p),
        angle_deg(y)
    )
}

/// JSON of a pose, the documented `coop fk --json` format: SI units whatever `--deg` says.
#[derive(Serialize)]
pub struct PoseJson {
    position: [f64; 3],
    rotation: [[f64; 3]; 3],
    matrix: [[f64; 4]; 4],
    /// Roll, pitch, yaw in radians, URDF's `R = Rz(yaw) Ry(pitch) Rx(roll)`.
    rpy: [f64; 3],
    quaternion: QuaternionJson,
}

/// The pose as `{"position", "rotation", "matrix", "rpy", "quaternion"}`, rows of matrices
/// first.
pub fn pose_json(pose: &Isometry3<f64>) -> PoseJson {
    let m = pose.to_homogeneous();
    let ToolPoseJson {
        position,
        rpy,
        quaternion,
    } = tool_pose_json(pose);
    PoseJson {
        position,
        rotation: std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])),
        matrix: std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])),
        rpy,
        quaternion,
    }
}

/// The pose for a person: position, rotation matrix, roll-pitch-yaw and quaternion.
pub fn pose_text(pose: &Isometry3<f64>, deg: bool) -> String {
    let m = pose.to_homogeneous();
    let (r, p, y) = pose.rotation.euler_angles();
    let q = pose.rotation;
    let angles = if deg {
        format!(
            "[{:.6}, {:.6}, {:.6}] deg",
            r.to_degrees(),
            p.to_degrees(),
            y.to_degrees()
        )
    } else {
        format!("[{r:.9}, {p:.9}, {y:.9}] rad")
    };
    let mut out = String::new();
    out += &format!(
        "position (m):   [{:.9}, {:.9}, {:.9}]\n",
        m[(0, 3)],
        m[(1, 3)],
        m[(2, 3)]
    );
    out += "rotation:\n";
    for i in 0..3 {
        out += &format!(
            "  [{:12.9}, {:12.9}, {:12.9}]\n",
            m[(i, 0)],
            m[(i, 1)],
            m[(i, 2)]
        );
    }
    out += &format!("rpy:            {angles}\n");
    out += &format!(
        "quaternion:     [w {:.9}, x {:.9}, y {:.9}, z {:.9}]\n",
        q.w, q.i, q.j, q.k
    );
    out
}

/// JSON of a model for `coop robot --json`.
#[derive(Serialize)]
pub struct RobotJson {
    name: String,
    dof: usize,
    /// The chain's base and tip links of a URDF file (null for a DH table), as in the table's
    /// header.
    base_link: Option<String>,
    tip_link: Option<String>,
    joints: Vec<JointJson>,
    /// `base_from_tool` at q = 0, the table's last line (null if forward kinematics fails).
    tool_at_zero: Option<ToolPoseJson>,
    source: String,
}

/// A pose as position (m), roll-pitch-yaw (rad, URDF's `R = Rz(yaw) Ry(pitch) Rx(roll)`) and
/// unit quaternion.
#[derive(Serialize)]
pub struct ToolPoseJson {
    position: [f64; 3],
    rpy: [f64; 3],
    quaternion: QuaternionJson,
}

/// A unit quaternion by named components, so that no reader guesses the order.
#[derive(Serialize)]
pub struct QuaternionJson {
    w: f64,
    x: f64,
    y: f64,
    z: f64,
}

fn tool_pose_json(pose: &Isometry3<f64>) -> ToolPoseJson {
    let t = pose.translation.vector;
    let (roll, pitch, yaw) = pose.rotation.euler_angles();
    let q = pose.rotation;
    ToolPoseJson {
        position: [t.x, t.y, t.z],
        rpy: [roll, pitch, yaw],
        quaternion: QuaternionJson {
            w: q.w,
            x: q.i,
            y: q.j,
            z: q.k,
        },
    }
}

/// One joint in [`RobotJson`].
#[derive(Serialize)]
pub struct JointJson {
    name: String,
    #[serde(rename = "type")]
    kind: &'static str,
    lower: Option<f64>,
    upper: Option<f64>,
    velocity: Option<f64>,
    acceleration: Option<f64>,
}

/// The model's joints and limits as JSON (SI units; infinite limits as null).
pub fn robot_json(model: &ArmModel) -> RobotJson {
    let (base_link, tip_link) = match model.source() {
        ModelSource::Urdf {
            base_link,
            tip_link,
        } => (Some(base_link.clone()), Some(tip_link.clone())),
        _ => (None, None),
    };
    let mut ws = ArmWorkspace::new(model);
    let tool_at_zero = model
        .forward_kinematics(&mut ws, &vec![0.0; model.dof()])
        .ok()
        .map(|home| tool_pose_json(&home));
    RobotJson {
        name: model.name().to_owned(),
        dof: model.dof(),
        base_link,
        tip_link,
        tool_at_zero,
        joints: model
            .joints()
            .iter()
            .map(|j| JointJson {
                name: j.name.clone(),
                kind: j.kind.as_str(),
                lower: j.limits.lower.is_finite().then_some(j.limits.lower),
                upper: j.limits.upper.is_finite().then_some(j.limits.upper),
                velocity: j.limits.velocity,
                acceleration: j.limits.acceleration,
            })
            .collect(),
        source: model.source_note().to_owned(),
    }
}

/// The pose as a 4x4 homogeneous matrix, row by row (for JSON files).
pub fn matrix_rows(pose: &Isometry3<f64>) -> [[f64; 4]; 4] {
    let m = pose.to_homogeneous();
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

//! Tests of task files: the paper example against the same system built in code, both grasp
//! forms and both ways of giving the final pose, and the messages of mistakes.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

use std::f64::consts::PI;
use std::path::Path;

use approx::assert_relative_eq;
use coop_grasp::{CooperativeArm, CooperativeSystem, paper_tool_from_grasp};
use coop_kinematics::ik::Branch;
use coop_kinematics::robots;
use coop_planner::{InitialConfiguration, Mode, Motion};
use coop_se3::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::*;

/// The paper example as crates/planner/tests/common builds it in code.
fn paper_in_code() -> (CooperativeSystem, Motion) {
    let (h, b, beta, three_alpha) = (3.6, 0.2, 0.2, 1.8);
    let turned = |x: f64, y: f64| Isometry3::new(Vector3::new(x, y, 0.0), Vector3::z() * PI);
    let arm = |name: &str, world_from_base| {
        CooperativeArm::new(
            name,
            robots::rx90l(),
            world_from_base,
            paper_tool_from_grasp(),
        )
    };
    let arms = vec![
        arm("R1", Isometry3::identity()),
        arm("R2", turned(h, b)),
        arm("R3", turned(h, -b)),
    ];
    let k = vec![
        Isometry3::identity(),
        turned(-beta, three_alpha),
        turned(beta, three_alpha),
    ];
    let system = CooperativeSystem::new(arms, 0, k).unwrap();
    let grasp0 = Isometry3::new(Vector3::new(0.9, 0.0, 0.2), Vector3::z() * (-PI / 2.0));
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 40f64.to_radians());
    let grasp1 = Isometry3::from_parts(
        Translation3::from(grasp0.translation.vector + Vector3::new(0.0, 0.0, 0.3)),
        rotation * grasp0.rotation,
    );
    (system, Motion::on_master_grasp(&grasp0, &grasp1))
}

#[test]
fn the_paper_task_file_is_the_paper_example_in_code() {
    let task = Task::paper_example().unwrap();
    let (system, motion) = paper_in_code();
    assert_eq!(task.system.len(), 3);
    assert_eq!(task.system.master(), 0);
    for i in 0..3 {
        let (a, b) = (&task.system.arms()[i], &system.arms()[i]);
        assert_eq!(a.name, b.name);
        assert_relative_eq!(a.world_from_base, b.world_from_base, epsilon = 1e-15);
        assert_relative_eq!(a.tool_from_grasp, b.tool_from_grasp, epsilon = 1e-15);
        assert_relative_eq!(
            *task.system.master_grasp_from_grasp(i),
            *system.master_grasp_from_grasp(i),
            epsilon = 1e-15
        );
    }
    for tau in [0.0, 0.3, 1.0] {
        assert_relative_eq!(
            task.motion.world_from_master_grasp(tau),
            motion.world_from_master_grasp(tau),
            epsilon = 1e-15
        );
    }
    assert_eq!(task.steps, [40, 400, 1000]);
    assert_eq!(task.config.duration, 3.0);
    let branch: Branch = "right-up-noflip".parse().unwrap();
    assert!(
        task.initial
            .iter()
            .all(|i| *i == InitialConfiguration::Branch(branch))
    );
    // A is the middle of the plate's near short edge.
    let object = task.object.unwrap();
    assert_eq!(object.size, Some([1.8, 0.8, 0.04]));
    let centre = object.world_from_object.unwrap();
    let a = motion.world_from_master_grasp(0.0);
    assert_relative_eq!(
        centre
            .inverse_transform_point(&nalgebra::Point3::from(a.translation.vector))
            .coords,
        Vector3::new(-0.9, 0.0, 0.0),
        epsilon = 1e-15
    );
    // The task on disk is the embedded one.
    let on_disk = load_task(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tasks/paper-rx90l.toml"
    )))
    .unwrap();
    assert!(!on_disk.arms[0].embedded && task.arms[0].embedded);
    assert_relative_eq!(
        on_disk.motion.world_from_master_grasp(1.0),
        motion.world_from_master_grasp(1.0),
        epsilon = 1e-15
    );
}

const TWO_ARMS: &str = r#"
        [task]
        name = "t"
        duration = 2
        steps = 10
        mode = "newton"
        master = "a"

        [[arms]]
        name = "a"
        robot = "robots/rx90l.toml"
        base = {}
        object_from_grasp = { xyz = [-0.4, 0, 0], rpy_deg = [0, 0, -90] }
        branch = "run"

        [[arms]]
        name = "b"
        robot = "robots/rx90l.urdf"
        base = { xyz = [2, 0, 0], rpy_deg = [0, 0, 180] }
        object_from_grasp = { xyz = [0.4, 0, 0], rpy_deg = [0, 0, 90] }
        near_deg = [0, 30, 60, 0, 45, 0]

        [object]
        pose = { xyz = [1, 0, 0.6] }

        [motion]
        applied_to = "object"
        translation = [0, 0, 0.1]
        axis = [0, 0, 1]
        angle_deg = 10
        frame = "moving"
    "#;

fn repo() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

#[test]
fn object_form_relative_motion_in_the_moving_frame() {
    let task = Task::from_toml_str(TWO_ARMS, repo()).unwrap();
    assert_eq!(task.grasp_form, GraspForm::Object);
    assert_eq!(task.applied_to, AppliedTo::Object);
    assert_eq!(task.steps, [10]);
    assert_eq!(task.modes, [Mode::Newton]);
    let object = Isometry3::translation(1.0, 0.0, 0.6);
    let g0 = object * Isometry3::new(Vector3::new(-0.4, 0.0, 0.0), Vector3::z() * (-PI / 2.0));
    assert_relative_eq!(
        task.motion.world_from_master_grasp(0.0),
        g0,
        epsilon = 1e-15
    );
    let moved = object
        * Isometry3::new(
            Vector3::new(0.0, 0.0, 0.1),
            Vector3::z() * 10f64.to_radians(),
        );
    let g1 = moved * object.inverse() * g0;
    assert_relative_eq!(
        task.motion.world_from_master_grasp(1.0),
        g1,
        epsilon = 1e-14
    );
    assert!(
        matches!(&task.initial[1], InitialConfiguration::Near(q) if (q[1] - 30f64.to_radians()).abs() < 1e-15)
    );
    // K_b* = object_from_grasp[a]^-1 object_from_grasp[b]
    let k = Isometry3::new(Vector3::new(0.0, 0.8, 0.0), Vector3::z() * PI);
    assert_relative_eq!(*task.system.master_grasp_from_grasp(1), k, epsilon = 1e-15);
    let switched = task.with_master(1).unwrap();
    assert_eq!(switched.system.master(), 1);
    assert_relative_eq!(
        switched.motion.world_from_master_grasp(0.7),
        task.motion.world_from_master_grasp(0.7) * k,
        epsilon = 1e-14
    );
}

#[test]
fn final_poses_equal_relative_motions() {
    let paper = PAPER_TASK_TOML;
    let relative = "translation = [0.0, 0.0, 0.30]\naxis = [1.0, 0.0, 0.0]\nangle_deg = 40.0\nframe = \"world\"";
    assert!(paper.contains(relative));
    let absolute = paper.replacen(
        relative,
        "final_master_grasp = { xyz = [0.9, 0.0, 0.5], rpy_deg = [0.0, 40.0, -90.0] }",
        1,
    );
    let tasks = repo().join("tasks");
    let a = Task::from_toml_str(paper, &tasks).unwrap();
    let b = Task::from_toml_str(&absolute, &tasks).unwrap();
    assert_relative_eq!(
        a.motion.world_from_master_grasp(1.0),
        b.motion.world_from_master_grasp(1.0),
        epsilon = 1e-15
    );
    // In the moving frame A: x_A = -y_w, so 0.3 m up is +z_A and world x is +y_A.
    let moving = paper.replacen(
            relative,
            "translation = [0.0, 0.0, 0.30]\naxis = [0.0, 1.0, 0.0]\nangle_deg = 40.0\nframe = \"moving\"",
            1,
        );
    let c = Task::from_toml_str(&moving, &tasks).unwrap();
    assert_relative_eq!(
        a.motion.world_from_master_grasp(1.0),
        c.motion.world_from_master_grasp(1.0),
        epsilon = 1e-15
    );
    // The complete example of docs/task-format.md is tasks/two-arms-bar.toml.
    let doc = std::fs::read_to_string(repo().join("docs/task-format.md")).unwrap();
    let example = doc
        .split("```toml\n")
        .last()
        .unwrap()
        .split("```")
        .next()
        .unwrap();
    let bar = Task::from_toml_str(example, &tasks).unwrap();
    assert_eq!(bar.name, "two-arms-bar");
    let file = load_task(&tasks.join("two-arms-bar.toml")).unwrap();
    assert_relative_eq!(
        bar.motion.world_from_master_grasp(1.0),
        file.motion.world_from_master_grasp(1.0),
        epsilon = 1e-15
    );
}

#[test]
fn the_paper_example_in_the_object_form_is_the_same_system() {
    let mut text = PAPER_TASK_TOML.to_owned();
    for (from, to) in [
        (
            "master_grasp_from_grasp = {}",
            "object_from_grasp = { xyz = [-0.9, 0.0, 0.0], rpy_deg = [0.0, 0.0, -90.0] }",
        ),
        (
            "master_grasp_from_grasp = { xyz = [-0.2, 1.8, 0.0], rpy_deg = [0.0, 0.0, 180.0] }",
            "object_from_grasp = { xyz = [0.9, 0.2, 0.0], rpy_deg = [0.0, 0.0, 90.0] }",
        ),
        (
            "master_grasp_from_grasp = { xyz = [0.2, 1.8, 0.0], rpy_deg = [0.0, 0.0, 180.0] }",
            "object_from_grasp = { xyz = [0.9, -0.2, 0.0], rpy_deg = [0.0, 0.0, 90.0] }",
        ),
    ] {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    let start = text.find("initial_master_grasp = ").unwrap();
    let end = start + text[start..].find('\n').unwrap();
    text.replace_range(start..end, "");
    let tasks = repo().join("tasks");
    let object_form = Task::from_toml_str(&text, &tasks).unwrap();
    let paper = Task::paper_example().unwrap();
    assert_eq!(object_form.grasp_form, GraspForm::Object);
    for i in 0..3 {
        assert_relative_eq!(
            *object_form.system.master_grasp_from_grasp(i),
            *paper.system.master_grasp_from_grasp(i),
            epsilon = 1e-15
        );
    }
    for tau in [0.0, 0.5, 1.0] {
        assert_relative_eq!(
            object_form.motion.world_from_master_grasp(tau),
            paper.motion.world_from_master_grasp(tau),
            epsilon = 1e-15
        );
    }
}

fn error_of(text: &str) -> String {
    Task::from_toml_str(text, repo()).unwrap_err().to_string()
}

#[test]
fn mistakes_name_the_field() {
    let cases = [
        (
            r#"angle_deg = 10"#,
            r#"angle_deg = 10
angle = 0.1"#,
            "motion.angle_deg: give either `angle` (rad) or `angle_deg`, not both",
        ),
        (
            r#"axis = [0, 0, 1]"#,
            r#"axis = [0, 0, 0]"#,
            "motion.axis: the rotation axis has zero length",
        ),
        (
            r#"frame = "moving""#,
            r#"frame = "body""#,
            "motion.frame: unknown frame `body`",
        ),
        (r#"angle_deg = 10"#, r#"angle_deg = 190"#, "below 180 deg"),
        (
            r#"duration = 2"#,
            r#"duration = -1"#,
            "task.duration: t_f must be a positive",
        ),
        (
            r#"steps = 10"#,
            r#"steps = [10, 0]"#,
            "task.steps[1]: the number of steps N must be at least 1, got 0",
        ),
        (
            r#"mode = "newton""#,
            r#"mode = ["newton", "fast"]"#,
            "task.mode[1]: unknown mode `fast`",
        ),
        (
            r#"master = "a""#,
            r#"master = "c""#,
            "task.master: unknown master `c`",
        ),
        (
            r#"branch = "run""#,
            r#"branch = "run"
q = [0, 0, 0, 0, 0, 0]"#,
            "arms[0].q (arm `a`): give one initial configuration",
        ),
        (
            r#"near_deg = [0, 30, 60, 0, 45, 0]"#,
            r#"near_deg = [0, 30, 60]"#,
            "arms[1].near_deg (arm `b`): 3 joint values given, the robot has 6 joints",
        ),
        (
            r#"pose = { xyz = [1, 0, 0.6] }"#,
            r#"pose = { xyz = [1, nan, 0.6] }"#,
            "object.pose.xyz[1]: NaN is not a finite number",
        ),
        (
            r#"base = {}"#,
            r#"base = { rotation = [[1, 0, 0], [0, 1, 0], [0, 0.1, 1]] }"#,
            "arms[0].base.rotation (arm `a`): not a rotation matrix",
        ),
        (
            r#"base = {}"#,
            r#"base = { rpy = [0, 0, 1], rpy_deg = [0, 0, 1] }"#,
            "arms[0].base.rpy_deg (arm `a`): give one of",
        ),
        (
            r#"name = "b""#,
            r#"name = "a""#,
            "arms[1].name (arm `a`): duplicated arm name",
        ),
        (
            r#"robot = "robots/rx90l.urdf""#,
            r#"robot = "robots/nope.urdf""#,
            "arms[1].robot (arm `b`): ",
        ),
        (
            r#"steps = 10"#,
            r#"steps = 10
colour = "red""#,
            "unknown field `colour`",
        ),
        (
            r#"applied_to = "object""#,
            r#"applied_to = "centre""#,
            "motion.applied_to: unknown frame `centre`",
        ),
    ];
    for (from, to, expected) in cases {
        assert!(TWO_ARMS.contains(from), "{from}");
        let message = error_of(&TWO_ARMS.replacen(from, to, 1));
        assert!(
            message.contains(expected),
            "{message}\n  expected: {expected}"
        );
        assert!(message.starts_with("<string>: "), "{message}");
    }
}

#[test]
fn grasp_form_mistakes() {
    let mixed = TWO_ARMS.replacen(
        "object_from_grasp = { xyz = [0.4",
        "master_grasp_from_grasp = { xyz = [0.4",
        1,
    );
    assert!(
        error_of(&mixed).contains("mixed grasp forms"),
        "{}",
        error_of(&mixed)
    );
    let one_arm = TWO_ARMS
        .split("[[arms]]\n        name = \"b\"")
        .next()
        .unwrap()
        .to_owned()
        + "[object]\npose = {}\n[motion]\napplied_to = \"object\"\ntranslation = [0, 0, 0.1]\nframe = \"world\"\n";
    assert!(
        error_of(&one_arm).contains("at least 2 arms, got 1"),
        "{}",
        error_of(&one_arm)
    );
    let no_object = TWO_ARMS.replacen("pose = { xyz = [1, 0, 0.6] }", "size = [1, 0.1, 0.1]", 1);
    assert!(
        error_of(&no_object).contains("object.pose: missing"),
        "{}",
        error_of(&no_object)
    );
}

//! The collision check in the 3D view's data, read back as the page reads it: the obstacles and
//! the floor with their shapes, the arms' link capsules placed on their joint frames, mesh
//! obstacles as their hulls, and the contacts at the frames inside the check's interval.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

use std::path::{Path, PathBuf};

use base64::Engine as _;
use coop::planner::Mode;
use coop::report_data::{Detail, record};
use coop::task::{Task, load_task};
use nalgebra::{Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde_json::Value;

use crate::scene::{scene, write_script_json};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The scene block of the page for `task` at N = `n`, newton, as JSON.
fn page_data(task: &Task, n: usize) -> Value {
    let run = record(task, n, Mode::Newton, Detail::Everything).unwrap();
    let scene = scene(task, &run).unwrap();
    let mut text = Vec::new();
    write_script_json(&mut text, &scene).unwrap();
    serde_json::from_slice(&text).unwrap()
}

/// Little-endian `f32` (or `u32`, `integers`) numbers of a packed field.
fn unpack(value: &Value, integers: bool) -> Vec<f64> {
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(value.as_str().unwrap())
        .unwrap();
    bytes
        .chunks(4)
        .map(|b| {
            let b: [u8; 4] = b.try_into().unwrap();
            if integers {
                f64::from(u32::from_le_bytes(b))
            } else {
                f64::from(f32::from_le_bytes(b))
            }
        })
        .collect()
}

fn f64s(value: &Value) -> Vec<f64> {
    value
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn times(data: &Value) -> Vec<f64> {
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(data["t"].as_str().unwrap())
        .unwrap();
    bytes
        .chunks(8)
        .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
        .collect()
}

fn body<'a>(data: &'a Value, name: &str) -> &'a Value {
    data["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .find(|b| b["name"] == name)
        .unwrap_or_else(|| panic!("no body {name}: {}", data["bodies"]))
}

fn isometry(p: &[f64]) -> nalgebra::Isometry3<f64> {
    nalgebra::Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        UnitQuaternion::from_quaternion(Quaternion::new(p[6], p[3], p[4], p[5])),
    )
}

#[test]
fn the_fixture_hit_page_holds_the_gantry_the_floor_and_the_plate_red_inside_its_contact() {
    let task = load_task(&repo().join("tasks/paper-fixture-hit.toml")).unwrap();
    let data = page_data(&task, 400);
    // The gantry as the task gives it: a box at its pose in the world.
    let gantry = body(&data, "obstacle:gantry");
    assert_eq!(gantry["role"], "obstacle");
    assert_eq!(gantry["attach"]["kind"], "fixed");
    assert_eq!(
        f64s(&gantry["attach"]["pose"]),
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
    );
    let part = &gantry["parts"][0];
    assert_eq!(part["shape"], "box");
    assert_eq!(f64s(&part["size"]), [0.4, 0.2, 0.06]);
    assert_eq!(f64s(&part["pose"]), [2.2, 0.3, 0.79, 0.0, 0.0, 0.0, 1.0]);
    let floor = body(&data, "floor");
    assert_eq!(floor["parts"][0]["shape"], "floor");
    assert_eq!(f64s(&floor["parts"][0]["pose"])[2], 0.0);

    // The plate rides on the master's tool as the check places it: there it coincides with
    // the box on the desired master grasp (newton: exact to rounding; f32 in the page).
    let plate = body(&data, "object");
    assert_eq!(plate["attach"]["kind"], "tool");
    assert_eq!(plate["attach"]["arm"], 0);
    assert_eq!(f64s(&plate["parts"][0]["size"]), [1.8, 0.8, 0.04]);
    let tool_from_object = isometry(&f64s(&plate["parts"][0]["pose"]));
    let (tools, object) = (
        unpack(&data["tools"], false),
        unpack(&data["object"], false),
    );
    let frames = data["frames"].as_u64().unwrap() as usize;
    for k in 0..frames {
        let world_from_tool = isometry(&tools[k * 7 * 3..][..7]);
        let drawn = world_from_tool * tool_from_object;
        let desired = isometry(&object[7 * k..7 * k + 7]);
        for corner in [Point3::new(0.9, 0.4, 0.02), Point3::new(-0.9, -0.4, -0.02)] {
            let gap = (drawn * corner - desired * corner).norm();
            assert!(gap < 1e-5, "frame {k}: {gap} m");
        }
    }

    // One colliding pair, with the check's interval, red at exactly the frames inside it.
    let t = times(&data);
    let contacts = data["contacts"].as_array().unwrap();
    assert_eq!(contacts.len(), 1, "{contacts:?}");
    let c = &contacts[0];
    let names = data["bodies"].as_array().unwrap();
    let pair = [c["a"].as_u64().unwrap(), c["b"].as_u64().unwrap()]
        .map(|k| names[k as usize]["name"].as_str().unwrap().to_owned());
    assert_eq!(pair, ["object", "obstacle:gantry"]);
    let report = task.plan(400, Mode::Newton).unwrap().collisions.unwrap();
    let (t_first, t_last) = (
        c["t_first"].as_f64().unwrap(),
        c["t_last"].as_f64().unwrap(),
    );
    assert_eq!(
        (t_first, t_last),
        (report.collisions[0].t_first, report.collisions[0].t_last)
    );
    assert!(
        2.9 < t_first && t_first < t_last && t_last == 3.0,
        "{t_first} {t_last}"
    );
    let red: Vec<usize> = c["frames"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|r| r[0].as_u64().unwrap() as usize..=r[1].as_u64().unwrap() as usize)
        .collect();
    // The contact is one interval: a frame is red exactly when its instant lies in it.
    let inside: Vec<usize> = (0..frames)
        .filter(|&k| t_first <= t[k] && t[k] <= t_last)
        .collect();
    assert!(inside.len() >= 5, "{inside:?}");
    assert_eq!(red, inside);
}

#[test]
fn the_fixture_page_draws_the_gantry_and_no_contact() {
    let task = load_task(&repo().join("tasks/paper-fixture.toml")).unwrap();
    let data = page_data(&task, 40);
    let gantry = body(&data, "obstacle:gantry");
    assert_eq!(
        f64s(&gantry["parts"][0]["pose"]),
        [2.2, 0.3, 0.805, 0.0, 0.0, 0.0, 1.0]
    );
    assert_eq!(data["contacts"].as_array().unwrap().len(), 0);
    // The RX-90L file's link capsules: their frames are packed.
    assert!(data.get("links").is_some());
}

#[test]
fn a_page_without_a_check_has_no_bodies() {
    // The Panda's URDF has no collision geometry, and the task asks for no check.
    let task = load_task(&repo().join("tasks/two-pandas-tray.toml")).unwrap();
    let data = page_data(&task, 10);
    assert_eq!(data["bodies"].as_array().unwrap().len(), 0);
    assert_eq!(data["contacts"].as_array().unwrap().len(), 0);
}

#[test]
fn link_capsules_sit_on_their_joint_frames_and_end_at_the_next_joint() {
    let task = load_task(&repo().join("crates/coop/tests/collision/bar.toml")).unwrap();
    let data = page_data(&task, 40);
    let frames = data["frames"].as_u64().unwrap() as usize;
    let links: Vec<f64> = base64::engine::general_purpose::STANDARD
        .decode(data["links"].as_str().unwrap())
        .unwrap()
        .chunks(2)
        .map(|b| f64::from(i16::from_le_bytes([b[0], b[1]])) / 32767.0)
        .collect();
    let tools = unpack(&data["tools"], false);
    let points = unpack(&data["points"], false);
    let per_arm: Vec<usize> = data["arms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| 3 * a["points"].as_u64().unwrap() as usize)
        .collect();
    let stride: usize = per_arm.iter().sum();
    let slots = links.len() / (4 * frames);
    assert_eq!(links.len(), 4 * frames * slots);
    let mut checked = 0;
    for b in data["bodies"].as_array().unwrap() {
        if b["attach"]["kind"] != "link" {
            continue;
        }
        let attach = &b["attach"];
        let [arm, joint, slot] =
            ["arm", "joint", "slot"].map(|k| attach[k].as_u64().unwrap() as usize);
        assert!(slot < slots);
        // A DH link's capsules run from its joint's origin to the next joint's (the flange
        // after the last): their far end, placed as the page places it, is the next point.
        let last = b["parts"].as_array().unwrap().last().unwrap();
        assert_eq!(last["shape"], "capsule");
        let end = Point3::from(Vector3::from_vec(f64s(&last["b"])));
        for k in 0..frames {
            let start: usize = k * stride + per_arm[..arm].iter().sum::<usize>();
            let p = |i: usize| {
                Vector3::new(
                    points[start + 3 * i],
                    points[start + 3 * i + 1],
                    points[start + 3 * i + 2],
                )
            };
            let r = &links[4 * (k * slots + slot)..][..4];
            let world_from_joint = nalgebra::Isometry3::from_parts(
                Translation3::from(p(1 + joint)),
                UnitQuaternion::from_quaternion(Quaternion::new(r[3], r[0], r[1], r[2])),
            );
            let model = &task.system.arms()[arm].model;
            let next = if joint + 1 < model.dof() {
                p(2 + joint)
            } else {
                // After the last joint, the flange: the tool point (the last point) less the
                // tool's offset.
                let t = &tools[7 * (k * 2 + arm)..][..7];
                let flange = isometry(t) * model.flange_from_tool().inverse();
                flange.translation.vector
            };
            let gap = ((world_from_joint * end).coords - next).norm();
            // i16 quaternion components (3e-5 each) over links under 0.7 m.
            assert!(gap < 1e-4, "{} at frame {k}: {gap} m", b["name"]);
        }
        checked += 1;
    }
    // rx90l-capsules.toml: radii on joints 1, 2, 4 and 6 of both arms.
    assert_eq!(checked, 8);
    let tool = body(&data, "left/tool");
    assert_eq!(tool["attach"]["kind"], "tool");
    assert_eq!(f64s(&tool["parts"][0]["size"]), [0.08, 0.08, 0.09]);
    assert_eq!(body(&data, "obstacle:beam")["parts"][0]["shape"], "box");
}

#[test]
fn a_mesh_obstacle_is_drawn_as_the_hull_the_check_measures() {
    let dir = std::env::temp_dir().join(format!("coop-report-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A cube of side 0.2 m with a vertex inside it, which the hull leaves out.
    let mut obj = String::new();
    for x in [-0.1, 0.1] {
        for y in [-0.1, 0.1] {
            for z in [-0.1, 0.1] {
                obj += &format!("v {x} {y} {z}\n");
            }
        }
    }
    obj += "v 0 0 0\nf 1 2 4 3\nf 5 6 8 7\nf 1 5 9\n";
    std::fs::write(dir.join("block.obj"), obj).unwrap();
    let fixture = std::fs::read_to_string(repo().join("tasks/paper-fixture.toml")).unwrap();
    let robots = repo().join("robots").canonicalize().unwrap();
    let text = fixture
        .replace("../robots", robots.to_str().unwrap())
        .replace(
            "shape = \"box\"\nsize = [0.4, 0.2, 0.06]",
            "shape = \"mesh\"\nfile = \"block.obj\"",
        );
    assert!(text.contains("block.obj"));
    std::fs::write(dir.join("task.toml"), text).unwrap();
    let task = load_task(&dir.join("task.toml")).unwrap();
    let data = page_data(&task, 10);
    let part = &body(&data, "obstacle:gantry")["parts"][0];
    assert_eq!(part["shape"], "hull");
    let vertices = unpack(&part["vertices"], false);
    let triangles = unpack(&part["triangles"], true);
    assert_eq!(vertices.len() % 3, 0);
    assert!(
        vertices
            .chunks(3)
            .all(|v| v.iter().all(|x| (x.abs() - 0.1).abs() < 1e-7))
    );
    // A cube's hull: its 8 corners, 6 faces of two triangles each, every index a vertex.
    assert_eq!(vertices.len() / 3, 8);
    assert_eq!(triangles.len(), 3 * 12);
    assert!(triangles.iter().all(|&i| (i as usize) < vertices.len() / 3));
    let _ = std::fs::remove_dir_all(&dir);
}

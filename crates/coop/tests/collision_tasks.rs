//! Task files with collision geometry: `[collision]`, `[[obstacles]]`, the object's box and an
//! arm's `tool_geometry` make the check's scene, and mistakes name their field.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

use std::path::Path;

fn dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/collision"))
}

#[test]
fn the_scene_has_the_arms_object_obstacle_and_floor_and_leaves_out_what_may_touch() {
    let task = coop::load_task(dir().join("bar.toml")).unwrap();
    let scene = task.scene().unwrap().unwrap();
    let pairs: Vec<(String, String)> = scene
        .pairs()
        .map(|(a, b)| (a.to_owned(), b.to_owned()))
        .collect();
    let has = |a: &str, b: &str| {
        pairs
            .iter()
            .any(|(x, y)| (x == a && y == b) || (x == b && y == a))
    };
    assert!(has("left/link_2", "obstacle:beam"));
    assert!(has("left/link_4", "right/link_4"));
    assert!(has("object", "obstacle:beam") && has("object", "floor"));
    // Each hand holds the object; the bases stand on the floor.
    for hand in ["left/link_6", "left/tool", "right/link_6"] {
        assert!(!has(hand, "object"), "{hand}");
    }
    assert!(!has("left/link_1", "floor") && has("left/link_2", "floor"));
}

#[test]
fn a_task_without_collision_data_has_no_check() {
    let task = coop::load_task(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tasks/two-arms-bar.toml"
    ))
    .unwrap();
    assert!(task.scene().is_none());
}

#[test]
fn shape_mistakes_name_the_field() {
    let text = std::fs::read_to_string(dir().join("bar.toml")).unwrap();
    for (from, to, expected) in [
        (
            "size = [0.2, 1.5, 0.1]",
            "size = [0.2, 1.5]",
            "obstacles[0].size: a box has 3 sizes",
        ),
        (
            "size = [0.2, 1.5, 0.1]",
            "size = [0.2, -1.5, 0.1]",
            "obstacles[0].size[1]: -1.5: a size must be a positive length",
        ),
        (
            "shape = \"box\"\nsize = [0.2",
            "shape = \"cone\"\nsize = [0.2",
            "obstacles[0].shape: unknown shape `cone`",
        ),
        (
            "margin = 0.01",
            "margin = -0.01",
            "collision.margin: -0.01 m: the margin cannot be negative",
        ),
        (
            "floor = 0.0",
            "floor = 0.0\nallow = [[\"left/link_9\", \"object\"]]",
            "no body is named `left/link_9`",
        ),
    ] {
        assert!(text.contains(from), "{from}");
        let path = std::env::temp_dir().join(format!("coop-collision-{}.toml", expected.len()));
        std::fs::write(
            &path,
            text.replacen(from, to, 1).replace(
                "rx90l-capsules.toml",
                &dir().join("rx90l-capsules.toml").display().to_string(),
            ),
        )
        .unwrap();
        let message = match coop::load_task(&path) {
            Err(e) => coop::error_chain(&e),
            Ok(task) => match task.scene() {
                Some(Err(e)) => coop::error_chain(&e),
                other => panic!("{expected}: {other:?}"),
            },
        };
        assert!(message.contains(expected), "{message}");
    }
}

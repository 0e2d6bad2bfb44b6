//! `docs/errors.md` names every variant of every error enum of the workspace: the enums are
//! read from the source, so a new variant without its line in the catalogue fails this test.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

use std::path::Path;

/// The error enums and the files that define them.
const ENUMS: [(&str, &str); 10] = [
    ("NotRigid", "crates/se3/src/matrix.rs"),
    ("RobotFileErrorKind", "crates/kinematics/src/load.rs"),
    ("ModelError", "crates/kinematics/src/model.rs"),
    ("JointVectorError", "crates/kinematics/src/fk.rs"),
    ("StepError", "crates/kinematics/src/step.rs"),
    ("IkError", "crates/kinematics/src/ik/mod.rs"),
    ("GraspError", "crates/grasp/src/lib.rs"),
    ("PlanError", "crates/planner/src/error.rs"),
    ("InitialError", "crates/planner/src/error.rs"),
    ("TaskErrorKind", "crates/coop/src/task.rs"),
];

/// The variant names of `pub enum name { .. }` in `source`: identifiers that start a line at the
/// enum's own brace depth.
fn variants(source: &str, name: &str) -> Vec<String> {
    let start = format!("pub enum {name} {{");
    let mut lines = source
        .lines()
        .skip_while(|l| !l.trim_start().starts_with(&start));
    assert!(lines.next().is_some(), "no `{start}`");
    let mut depth = 1i32;
    let mut found = Vec::new();
    for line in lines {
        let trimmed = line.trim();
        if depth == 1 && trimmed.starts_with(|c: char| c.is_ascii_uppercase()) {
            let ident: String = trimmed
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            found.push(ident);
        }
        depth += line.matches('{').count() as i32 - line.matches('}').count() as i32;
        if depth <= 0 {
            break;
        }
    }
    found
}

#[test]
fn every_error_variant_is_in_the_catalogue() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let doc = std::fs::read_to_string(repo.join("docs/errors.md")).unwrap();
    let mut count = 0;
    for (name, file) in ENUMS {
        let source = std::fs::read_to_string(repo.join(file)).unwrap();
        let found = variants(&source, name);
        assert!(found.len() >= 2, "{name}: only {found:?}");
        for variant in found {
            let entry = format!("`{name}::{variant}`");
            assert!(
                doc.contains(&entry),
                "docs/errors.md has no line for {entry}"
            );
            count += 1;
        }
    }
    assert!(count >= 50, "{count} variants");
}

#[test]
fn the_catalogue_names_no_variant_that_does_not_exist() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let doc = std::fs::read_to_string(repo.join("docs/errors.md")).unwrap();
    let mut all = Vec::new();
    for (name, file) in ENUMS {
        let source = std::fs::read_to_string(repo.join(file)).unwrap();
        all.extend(
            variants(&source, name)
                .into_iter()
                .map(|v| format!("{name}::{v}")),
        );
    }
    for line in doc.lines().filter(|l| l.starts_with("| `")) {
        let entry = line.trim_start_matches("| `").split('`').next().unwrap();
        assert!(
            all.iter().any(|a| a == entry),
            "docs/errors.md lists `{entry}`, which is not a variant"
        );
    }
}

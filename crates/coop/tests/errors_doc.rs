//! `docs/errors.md` names every variant of every error enum of the workspace: the enums are
//! read from the source, so a new variant without its line in the catalogue fails this test.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

use std::path::Path;

/// Every error enum of the workspace's libraries: each `pub enum` that derives
/// `thiserror::Error` in a `src/` file of `crates/`, with the file's text. Found by reading the
/// tree, so an enum added or moved to another file is checked without editing this test.
fn error_enums(repo: &Path) -> Vec<(String, String)> {
    let mut files = Vec::new();
    let mut dirs: Vec<_> = std::fs::read_dir(repo.join("crates"))
        .unwrap()
        .map(|e| e.unwrap().path().join("src"))
        .collect();
    while let Some(dir) = dirs.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for entry in entries {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                files.push(path);
            }
        }
    }
    let mut enums = Vec::new();
    for file in files {
        let source = std::fs::read_to_string(&file).unwrap();
        let mut derives_error = false;
        for line in source.lines().map(str::trim) {
            if line.starts_with("#[derive(") {
                derives_error = line.contains("thiserror::Error");
            } else if let Some(rest) = line.strip_prefix("pub enum ") {
                if derives_error {
                    let name: String = rest
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    enums.push((name, source.clone()));
                }
                derives_error = false;
            } else if !(line.starts_with("#[") || line.starts_with("///")) {
                derives_error = false;
            }
        }
    }
    assert!(enums.len() >= 9, "only {} error enums found", enums.len());
    enums
}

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
    for (name, source) in error_enums(&repo) {
        let found = variants(&source, &name);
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
    for (name, source) in error_enums(&repo) {
        all.extend(
            variants(&source, &name)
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

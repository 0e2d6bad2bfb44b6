//! The task TOML parser and resolver on arbitrary text. Robots come from the texts embedded in
//! the binary, so the target never touches the disk. Any `Err` is fine; a panic, a hang or a
//! non-finite number in an accepted task is a finding.
#![no_main]

use std::path::Path;

use coop::task::{RobotFiles, Task};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Task::from_toml_str_with(text, Path::new("<fuzz>"), Path::new("tasks"), RobotFiles::Embedded) {
        Ok(task) => {
            assert!(task.config.duration.is_finite() && task.config.duration > 0.0);
            assert!(task.system.len() >= 2);
            assert!(!task.steps.is_empty() && task.steps.iter().all(|&n| n >= 1));
        }
        Err(e) => {
            // Rendering the message must not panic either.
            let _ = e.to_string();
        }
    }
});

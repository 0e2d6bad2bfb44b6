//! The planner fed with whatever task the fuzzer builds: the task is resolved from the text (with
//! the embedded robots), then planned in every mode with at most 8 steps and at most 8 Newton
//! iterations, so that one input stays fast. An accepted plan must report finite figures at every
//! instant.
#![no_main]

use std::path::Path;

use coop::task::{RobotFiles, Task};
use coop_planner::{Mode, PlannerConfig, Run, plan};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(task) =
        Task::from_toml_str_with(text, Path::new("<fuzz>"), Path::new("tasks"), RobotFiles::Embedded)
    else {
        return;
    };
    if task.system.len() > 8 {
        return;
    }
    let steps = task.steps.first().copied().unwrap_or(1).min(8);
    let config = PlannerConfig {
        newton_max_iterations: task.config.newton_max_iterations.min(8),
        ..task.config
    };
    for mode in Mode::ALL {
        let mut visitor = |step: &coop_planner::StepView<'_>| {
            assert!(step.t.is_finite());
            assert!(step.q.iter().flatten().all(|x| x.is_finite()), "non-finite q");
            assert!(step.metrics.eps_p.is_finite() && step.metrics.eps_o.is_finite());
        };
        match plan(&task.problem(), Run { steps, mode }, &config, &mut visitor) {
            Ok(summary) => assert!(summary.metrics.eps_p.max.is_finite()),
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
});

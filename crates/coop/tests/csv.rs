//! `coop::csv::CsvWriter` writes what `{:?}` gives, row by row, over several batches handed to
//! its thread, and leaves nothing behind on discard.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use coop::csv::CsvWriter;
use coop::planner::{Mode, PlanCollector, Run, StepView, StepVisitor};
use coop::task::Task;

/// A directory of this test's own under the system's temporary directory, emptied first.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("coop-csv-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The two files as the writer's `{:?}` formatting defines them, from the collected plan.
fn expected(task: &Task, steps: &[coop::planner::PlanStep]) -> (String, String) {
    let dof = task
        .system
        .arms()
        .iter()
        .map(|a| a.model.dof())
        .max()
        .unwrap();
    let names: Vec<&str> = task.arms.iter().map(|a| a.name.as_str()).collect();
    let mut trajectory = format!(
        "step,t,arm,{}\n",
        (1..=dof)
            .map(|j| format!("q{j}"))
            .collect::<Vec<_>>()
            .join(",")
    );
    let mut errors = format!(
        "step,t,eps_p_m,eps_o_rad,master_position_error_m,master_orientation_error_rad,{}\n",
        names
            .iter()
            .map(|a| format!("sigma_min_{a}"))
            .collect::<Vec<_>>()
            .join(",")
    );
    for (k, s) in steps.iter().enumerate() {
        for (name, q) in names.iter().zip(&s.q) {
            write!(trajectory, "{k},{:?},{name}", s.t).unwrap();
            for v in q {
                write!(trajectory, ",{v:?}").unwrap();
            }
            trajectory += &",".repeat(dof - q.len());
            trajectory += "\n";
        }
        let m = &s.metrics;
        write!(
            errors,
            "{k},{:?},{:?},{:?},{:?},{:?}",
            s.t, m.eps_p, m.eps_o, m.master_position_error, m.master_orientation_error
        )
        .unwrap();
        for sigma in &s.sigma_min {
            write!(errors, ",{sigma:?}").unwrap();
        }
        errors += "\n";
    }
    (trajectory, errors)
}

/// Both visitors at once, so that one plan feeds the writer and the reference.
struct Both<'a>(&'a mut CsvWriter, &'a mut PlanCollector);

impl StepVisitor for Both<'_> {
    fn visit(&mut self, step: &StepView<'_>) {
        self.0.visit(step);
        self.1.visit(step);
    }
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap()
}

#[test]
fn the_files_hold_every_instant_as_debug_formats_it_across_batches() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    // Six-joint arms (the paper's) and seven-joint ones (the Pandas: another column count);
    // 2500 steps span three of the writer's batches.
    for (file, steps) in [("paper-rx90l.toml", 2500), ("two-pandas-tray.toml", 700)] {
        let task = coop::load_task(repo.join("tasks").join(file)).unwrap();
        let dir = scratch(file);
        let mode = Mode::OpenLoop;
        let mut writer = CsvWriter::create(&dir, &task, steps, mode).unwrap();
        let mut collector = PlanCollector::default();
        let run = Run { steps, mode };
        task.plan_with(run, &task.config, &mut Both(&mut writer, &mut collector))
            .unwrap();
        writer.commit().unwrap();
        let (trajectory, errors) = expected(&task, &collector.plan().steps);
        assert_eq!(
            read(&dir, &format!("trajectory-{mode}-N{steps}.csv")),
            trajectory
        );
        assert_eq!(read(&dir, &format!("errors-{mode}-N{steps}.csv")), errors);
        // Nothing else: the temporary files were renamed.
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn a_discarded_writer_leaves_no_file() {
    let task = Task::paper_example().unwrap();
    let dir = scratch("discard");
    let mut writer = CsvWriter::create(&dir, &task, 1500, Mode::OpenLoop).unwrap();
    let run = Run {
        steps: 1500,
        mode: Mode::OpenLoop,
    };
    task.plan_with(run, &task.config, &mut writer).unwrap();
    writer.discard();
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

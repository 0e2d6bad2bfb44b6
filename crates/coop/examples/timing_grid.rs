//! Writes the paper task's stacked joint path on TOPP-RA's grid, its limits and coop's optimal
//! duration, for the cross-check with the `toppra` package (`examples/toppra_check.py`).
//!
//! `cargo run -p coop --example timing_grid -- grid.txt [SEGMENTS]`

use std::fmt::Write as _;

use coop::timed::DEFAULT_GRID;
use coop::timing::{JointPath, Limits, grid_constraints, toppra};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out = args.next().ok_or("usage: timing_grid OUT.txt [SEGMENTS]")?;
    let segments = match args.next() {
        Some(n) => n.parse()?,
        None => DEFAULT_GRID,
    };
    let task = coop::Task::paper_example()?;
    let limits = Limits::of_system(&task.system, task.timing.object)?;
    let path = JointPath::new(&task.problem(), &task.config, segments)?;
    let s: Vec<f64> = path.grid().iter().map(|p| p.s).collect();
    let law = toppra::time_optimal(&s, &grid_constraints(&path, &limits))?;
    let mut text = String::from("velocity");
    for l in &limits.joints {
        write!(text, " {:e}", l.velocity)?;
    }
    text += "\nacceleration";
    for l in &limits.joints {
        write!(text, " {:e}", l.acceleration)?;
    }
    writeln!(text, "\ncoop_duration {:e}", law.duration())?;
    for p in path.grid() {
        write!(text, "{:e}", p.s)?;
        for v in p.q.iter().chain(&p.dq).chain(&p.ddq) {
            write!(text, " {v:e}")?;
        }
        text.push('\n');
    }
    std::fs::write(&out, text)?;
    println!(
        "{out}: {} grid points, coop's optimal duration {:.9} s",
        s.len(),
        law.duration()
    );
    Ok(())
}

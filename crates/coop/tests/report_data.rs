//! What a report records of a run (`coop::report_data::record`): every run's error curves,
//! thinned without losing a peak; one run's joints, snapshots and animation besides.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

use std::path::Path;

use coop::planner::Mode;
use coop::report_data::{ANIMATION_FRAMES, Detail, POINTS_PER_CURVE, SNAPSHOTS, record};
use coop::task::load_task;

#[test]
fn errors_only_keeps_the_same_curves_without_the_joints_and_the_animation() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let task = load_task(&repo.join("tasks/two-arms-bar.toml")).unwrap();
    let n = 3000;
    let full = record(&task, n, Mode::OpenLoop, Detail::Everything).unwrap();
    let errors = record(&task, n, Mode::OpenLoop, Detail::Errors).unwrap();
    assert_eq!(full.t, errors.t);
    assert_eq!(full.eps_p_mm, errors.eps_p_mm);
    assert_eq!(full.eps_o_deg, errors.eps_o_deg);
    assert!(errors.q.is_empty() && errors.sigma.is_empty());
    assert!(errors.snapshots.is_empty() && errors.frames.is_empty());
    assert!(errors.summary.is_some());

    // N = 3000 is thinned to bins, t = 0 to t_f, and the largest bin is the run's maximum.
    assert!(full.t.len() <= POINTS_PER_CURVE + 1, "{}", full.t.len());
    assert!(full.t.len() > POINTS_PER_CURVE / 2);
    assert_eq!((full.t[0], *full.t.last().unwrap()), (0.0, 2.0));
    let top = full.eps_p_mm.iter().copied().fold(0.0, f64::max);
    assert_eq!(top, full.summary.unwrap().metrics.eps_p.max * 1e3);
    assert_eq!(full.q.len(), 2);
    assert!(full.q.iter().all(|q| q.len() == full.t.len()));
    assert!(full.sigma.iter().all(|s| s.len() == full.t.len()));
    assert_eq!(full.snapshots.len(), SNAPSHOTS);
    assert_eq!(full.frames.len(), ANIMATION_FRAMES);
    let frames = &full.frames;
    assert_eq!((frames[0].t, frames[frames.len() - 1].t), (0.0, 2.0));
}

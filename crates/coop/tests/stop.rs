//! A task's plan stops when the caller's visitor asks: `Task::plan_visited` passes the request
//! through to the planner beside its own limit check.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

use std::sync::atomic::AtomicBool;

use coop::planner::{Mode, PlanCollector, PlanError, StopFlag};

#[test]
fn a_task_plan_stops_when_its_visitor_asks() {
    let task = coop::load_task(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tasks/two-arms-bar.toml"
    ))
    .unwrap();
    let set = AtomicBool::new(true);
    let mut visitors = (PlanCollector::default(), StopFlag(&set));
    let error = task
        .plan_visited(400, Mode::OpenLoop, &mut visitors)
        .unwrap_err();
    assert_eq!(error, PlanError::Interrupted { step: 0 });
    assert_eq!(visitors.0.plan().steps.len(), 1);
    let unset = AtomicBool::new(false);
    let mut visitors = (PlanCollector::default(), StopFlag(&unset));
    task.plan_visited(40, Mode::OpenLoop, &mut visitors)
        .unwrap();
    assert_eq!(visitors.0.plan().steps.len(), 41);
}

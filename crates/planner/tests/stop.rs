//! A visitor stops a plan: after the instant at which it asks, with `PlanError::Interrupted`,
//! whether it asks itself or through a `StopFlag` beside it.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use std::sync::atomic::{AtomicBool, Ordering};

use common::paper_system;
use coop_planner::{
    InitialConfiguration, Mode, PlanCollector, PlanError, PlannerConfig, Problem, Run, StepView,
    StepVisitor, StopFlag, plan,
};

/// Counts the instants it sees and asks to stop once it has seen `stop_after`.
struct StopAt {
    seen: Vec<usize>,
    stop_after: usize,
}

impl StepVisitor for StopAt {
    fn visit(&mut self, step: &StepView<'_>) {
        self.seen.push(step.step);
    }

    fn should_stop(&self) -> bool {
        self.seen.last() == Some(&self.stop_after)
    }
}

/// Plans the paper example for `steps` in `mode` with `visitor`.
fn plan_paper<V: StepVisitor>(steps: usize, mode: Mode, visitor: &mut V) -> Result<(), PlanError> {
    let (system, motion) = paper_system();
    let initial = vec![InitialConfiguration::Branch("right-up-noflip".parse().unwrap()); 3];
    let problem = Problem {
        system: &system,
        motion: &motion,
        initial: &initial,
    };
    plan(
        &problem,
        Run { steps, mode },
        &PlannerConfig::default(),
        visitor,
    )
    .map(|_| ())
}

#[test]
fn a_visitor_that_asks_to_stop_ends_the_plan_after_that_instant() {
    for mode in [Mode::OpenLoop, Mode::Newton] {
        let mut visitor = StopAt {
            seen: Vec::new(),
            stop_after: 5,
        };
        let error = plan_paper(400, mode, &mut visitor).unwrap_err();
        assert_eq!(error, PlanError::Interrupted { step: 5 }, "{mode}");
        assert_eq!(visitor.seen, [0, 1, 2, 3, 4, 5], "{mode}");
        assert!(error.to_string().contains("after instant 5"), "{error}");
    }
    // Asked for past the last instant, the plan is over first: it ends as usual.
    let mut visitor = StopAt {
        seen: Vec::new(),
        stop_after: 41,
    };
    plan_paper(40, Mode::OpenLoop, &mut visitor).unwrap();
    assert_eq!(visitor.seen.len(), 41);
}

#[test]
fn a_stop_flag_beside_another_visitor_stops_the_plan_once_set() {
    // Set before the plan: instant 0 is the last one seen.
    let flag = AtomicBool::new(true);
    let mut visitors = (PlanCollector::default(), StopFlag(&flag));
    let error = plan_paper(400, Mode::OpenLoop, &mut visitors).unwrap_err();
    assert_eq!(error, PlanError::Interrupted { step: 0 });
    assert_eq!(visitors.0.plan().steps.len(), 1);
    // Set while it runs (here by the first visitor, at instant 7; a signal handler or another
    // thread in use): the plan stops at the instant it is seen.
    let flag = AtomicBool::new(false);
    let mut visitors = (
        |s: &StepView<'_>| {
            if s.step == 7 {
                flag.store(true, Ordering::Relaxed);
            }
        },
        StopFlag(&flag),
    );
    let error = plan_paper(400, Mode::Newton, &mut visitors).unwrap_err();
    assert_eq!(error, PlanError::Interrupted { step: 7 });
    // Never set: the flag changes nothing.
    let flag = AtomicBool::new(false);
    let mut visitors = (PlanCollector::default(), StopFlag(&flag));
    plan_paper(40, Mode::OpenLoop, &mut visitors).unwrap();
    assert_eq!(visitors.0.plan().steps.len(), 41);
}

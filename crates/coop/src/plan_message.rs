//! A failed plan in words, as `coop plan` prints it: the task, mode and N in front of the error's
//! chain, and a hint where one helps (shared by the command and the Python package).

use coop_planner::{Mode, PlanError};

use crate::task::Task;

impl Task {
    /// `task NAME (SOURCE), MODE, N = STEPS: ERROR: CAUSE...`, with a hint for an unreachable
    /// start whose cause is often a unit mistake.
    ///
    /// ```
    /// use coop::planner::{Mode, PlanError};
    ///
    /// let task = coop::Task::paper_example()?;
    /// let text = task.plan_error_message(Mode::Newton, 40, &PlanError::Interrupted { step: 3 });
    /// assert!(text.starts_with("task paper-rx90l (tasks/paper-rx90l.toml), newton, N = 40: "));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn plan_error_message(&self, mode: Mode, steps: usize, error: &PlanError) -> String {
        format!(
            "task {} ({}), {mode}, N = {steps}: {}{}",
            self.name,
            self.source.display(),
            crate::error_chain(error),
            self.hint(error)
        )
    }

    /// Extra words for errors whose cause is often a unit mistake.
    fn hint(&self, error: &PlanError) -> String {
        let PlanError::Unreachable { arm, .. } = error else {
            return String::new();
        };
        let Some(i) = self.arms.iter().position(|a| &a.name == arm) else {
            return String::new();
        };
        let target = self
            .system
            .desired_base_from_tool(i, &self.motion.world_from_master_grasp(0.0));
        let distance = target.translation.vector.norm();
        let unit = if distance > 50.0 {
            ": were they given in millimetres?"
        } else {
            ""
        };
        format!(
            " (its tool target is {distance:.3} m from its base origin; lengths in task files are \
             metres{unit})"
        )
    }
}

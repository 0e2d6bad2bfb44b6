//! The collision check of a run as `coop plan` shows it: the `--json` fields, the table's
//! `clearance (mm)` cell and the lines under the table (formats in docs/collisions.md).

use coop::collision::CollisionReport;
use serde::Serialize;

/// One pair closer than the margin, as `--json` gives it.
#[derive(Serialize, Clone, Debug)]
pub struct ContactJson {
    pub(crate) a: String,
    pub(crate) b: String,
    pub(crate) t_first: f64,
    pub(crate) t_last: f64,
    pub(crate) depth_max_m: f64,
}

/// The collision fields of a run (all null without a check).
#[derive(Serialize, Clone, Debug, Default)]
pub struct CollisionJson {
    /// The smallest distance measured between two bodies that may not touch (m; negative: the
    /// depth of penetration).
    pub(crate) min_clearance_m: Option<f64>,
    /// The two bodies of `min_clearance_m`.
    pub(crate) closest_pair: Option<[String; 2]>,
    /// Every pair closer than the margin somewhere, by `t_first`.
    pub(crate) collisions: Option<Vec<ContactJson>>,
}

impl CollisionJson {
    /// The fields of a report, or nulls when the task has no check.
    pub fn of(report: Option<&CollisionReport>) -> Self {
        let Some(report) = report else {
            return Self::default();
        };
        CollisionJson {
            min_clearance_m: report
                .min_clearance
                .is_finite()
                .then_some(report.min_clearance),
            closest_pair: report
                .closest
                .as_ref()
                .map(|(a, b, _)| [a.clone(), b.clone()]),
            collisions: Some(
                report
                    .collisions
                    .iter()
                    .map(|c| ContactJson {
                        a: c.a.clone(),
                        b: c.b.clone(),
                        t_first: c.t_first,
                        t_last: c.t_last,
                        depth_max_m: c.depth_max,
                    })
                    .collect(),
            ),
        }
    }

    /// Whether the run was checked.
    pub fn checked(&self) -> bool {
        self.collisions.is_some()
    }

    /// The words for the first collision: the pair, when, and how deep.
    pub fn first_collision(&self) -> Option<String> {
        let c = self.collisions.as_ref()?.first()?;
        Some(format!(
            "`{}` and `{}` closer than the margin from t = {:.3} to {:.3} s, {:.1} mm inside it at \
             the deepest",
            c.a,
            c.b,
            c.t_first,
            c.t_last,
            c.depth_max_m * 1e3
        ))
    }
}

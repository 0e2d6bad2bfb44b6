//! Layout search: the slaves' base placements that keep the arms best conditioned along the
//! task's motion, subject to feasibility.
//!
//! The paper picks its layout (h, b) by hand and says it "must be carefully selected". Here a
//! grid of placements is searched: each candidate moves the slaves' bases (the object, its
//! grasps and its motion stay), plans the task in newton mode and checks every joint's limits
//! ([`coop_planner::LimitCheck`]); a feasible candidate scores the smallest `sigma_min` of any arm
//! anywhere along the path (exact SVDs at each arm's lowest point). Candidates are independent
//! and run on rayon's threads; results come back in grid order, so the ranking is the same on any
//! number of threads (there is no randomness to seed).

mod evaluate;

pub use evaluate::{Evaluation, Infeasible, evaluate, infeasible_counts, on_edge, ranking, search};

use coop_se3::{Isometry3, UnitQuaternion};

use crate::task::Task;

/// One searched coordinate.
#[derive(Clone, Debug, PartialEq)]
pub enum LayoutKey {
    /// The paper's `h`: every slave's base x (m, world).
    H,
    /// The paper's `b`: every slave's base |y| (m, world), each keeping its side.
    B,
    /// One arm's base x (m, world).
    X(usize),
    /// One arm's base y (m, world).
    Y(usize),
    /// One arm's base yaw about the world z axis (deg), roll and pitch kept.
    YawDeg(usize),
}

/// A coordinate and the values it takes.
#[derive(Clone, Debug, PartialEq)]
pub struct LayoutAxis {
    /// Its name as given (`h`, `b`, `R2.x`, `R2.y`, `R2.yaw_deg`).
    pub name: String,
    /// Which coordinate.
    pub key: LayoutKey,
    /// Its values, in order.
    pub values: Vec<f64>,
}

/// The most candidates one search runs.
pub const MAX_CANDIDATES: usize = 100_000;

/// A grid [`parse_grid`] refuses: the message names the item at fault.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum LayoutError {
    /// An item is not of the form `KEY=START:STOP:COUNT`.
    #[error("`{item}`: expected KEY=START:STOP:COUNT")]
    Malformed {
        /// The item as given.
        item: String,
    },
    /// A key is none of `h`, `b`, `ARM.x`, `ARM.y`, `ARM.yaw_deg`.
    #[error("`{key}`: unknown key (expected h, b, ARM.x, ARM.y or ARM.yaw_deg)")]
    UnknownKey {
        /// The key as given.
        key: String,
    },
    /// A key names an arm the task does not have.
    #[error("`{key}`: no arm is called `{arm}`")]
    UnknownArm {
        /// The key as given.
        key: String,
        /// The arm name in it.
        arm: String,
    },
    /// A key names a coordinate other than `x`, `y` and `yaw_deg`.
    #[error("`{key}`: unknown coordinate `{coordinate}` (expected x, y or yaw_deg)")]
    UnknownCoordinate {
        /// The key as given.
        key: String,
        /// The coordinate in it.
        coordinate: String,
    },
    /// START or STOP is not a finite number.
    #[error("`{item}`: `{value}` is not a finite number")]
    NotFinite {
        /// The item as given.
        item: String,
        /// The text that is not a finite number.
        value: String,
    },
    /// COUNT is not a whole number of at least 1.
    #[error("`{item}`: the count `{count}` must be a whole number >= 1")]
    BadCount {
        /// The item as given.
        item: String,
        /// The count as given.
        count: String,
    },
    /// The same key in two items.
    #[error("`{key}` is given twice")]
    Repeated {
        /// The key.
        key: String,
    },
    /// No item at all.
    #[error("the grid is empty: give at least one KEY=START:STOP:COUNT")]
    Empty,
    /// More than [`MAX_CANDIDATES`] candidates.
    #[error("the grid has more than {max} candidates; use fewer values")]
    TooManyCandidates {
        /// The limit, [`MAX_CANDIDATES`].
        max: usize,
    },
}

/// Parses a grid, `KEY=START:STOP:COUNT` items separated by commas (COUNT values evenly from
/// START to STOP; COUNT = 1 takes START), KEY one of `h`, `b`, `ARM.x`, `ARM.y`, `ARM.yaw_deg`.
pub fn parse_grid(task: &Task, text: &str) -> Result<Vec<LayoutAxis>, LayoutError> {
    let mut axes: Vec<LayoutAxis> = Vec::new();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let malformed = || LayoutError::Malformed {
            item: item.to_owned(),
        };
        let (name, range) = item.split_once('=').ok_or_else(malformed)?;
        let name = name.trim();
        let key = layout_key(task, name)?;
        let parts: Vec<&str> = range.split(':').map(str::trim).collect();
        let [start, stop, count] = parts.as_slice() else {
            return Err(malformed());
        };
        let number = |s: &str| {
            s.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| LayoutError::NotFinite {
                    item: item.to_owned(),
                    value: s.to_owned(),
                })
        };
        let (start, stop) = (number(start)?, number(stop)?);
        let count: usize =
            count
                .parse()
                .ok()
                .filter(|&c| c >= 1)
                .ok_or_else(|| LayoutError::BadCount {
                    item: item.to_owned(),
                    count: (*count).to_owned(),
                })?;
        let values = (0..count)
            .map(|k| {
                if count == 1 {
                    start
                } else {
                    start + (stop - start) * k as f64 / (count - 1) as f64
                }
            })
            .collect();
        if axes.iter().any(|a| a.key == key) {
            return Err(LayoutError::Repeated {
                key: name.to_owned(),
            });
        }
        axes.push(LayoutAxis {
            name: name.to_owned(),
            key,
            values,
        });
    }
    if axes.is_empty() {
        return Err(LayoutError::Empty);
    }
    let candidates = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.values.len()));
    match candidates {
        Some(n) if n <= MAX_CANDIDATES => Ok(axes),
        _ => Err(LayoutError::TooManyCandidates {
            max: MAX_CANDIDATES,
        }),
    }
}

/// The coordinate a key names: `h`, `b`, or `ARM.x`, `ARM.y`, `ARM.yaw_deg` of an arm of `task`.
fn layout_key(task: &Task, name: &str) -> Result<LayoutKey, LayoutError> {
    match name {
        "h" => return Ok(LayoutKey::H),
        "b" => return Ok(LayoutKey::B),
        _ => {}
    }
    let (arm, coordinate) = name
        .rsplit_once('.')
        .ok_or_else(|| LayoutError::UnknownKey {
            key: name.to_owned(),
        })?;
    let index = task
        .arms
        .iter()
        .position(|a| a.name == arm)
        .ok_or_else(|| LayoutError::UnknownArm {
            key: name.to_owned(),
            arm: arm.to_owned(),
        })?;
    match coordinate {
        "x" => Ok(LayoutKey::X(index)),
        "y" => Ok(LayoutKey::Y(index)),
        "yaw_deg" => Ok(LayoutKey::YawDeg(index)),
        other => Err(LayoutError::UnknownCoordinate {
            key: name.to_owned(),
            coordinate: other.to_owned(),
        }),
    }
}

/// The values of candidate `index` of the grid (the last axis varies fastest).
pub fn candidate(axes: &[LayoutAxis], mut index: usize) -> Vec<f64> {
    let mut values = vec![0.0; axes.len()];
    for (value, axis) in values.iter_mut().zip(axes).rev() {
        *value = axis.values[index % axis.values.len()];
        index /= axis.values.len();
    }
    values
}

/// The number of candidates of the grid.
pub fn candidate_count(axes: &[LayoutAxis]) -> usize {
    axes.iter().map(|a| a.values.len()).product()
}

/// Every arm's base in the world for the candidate `values` of `axes`.
pub fn bases(task: &Task, axes: &[LayoutAxis], values: &[f64]) -> Vec<Isometry3<f64>> {
    let master = task.system.master();
    let mut bases: Vec<Isometry3<f64>> = task
        .system
        .arms()
        .iter()
        .map(|a| a.world_from_base)
        .collect();
    for (axis, &value) in axes.iter().zip(values) {
        let slaves = (0..bases.len()).filter(|&i| i != master);
        match axis.key {
            LayoutKey::H => slaves.for_each(|i| bases[i].translation.x = value),
            LayoutKey::B => slaves.for_each(|i| {
                let y = bases[i].translation.y;
                bases[i].translation.y = if y < 0.0 { -value } else { value };
            }),
            LayoutKey::X(i) => bases[i].translation.x = value,
            LayoutKey::Y(i) => bases[i].translation.y = value,
            LayoutKey::YawDeg(i) => {
                let (roll, pitch, _) = bases[i].rotation.euler_angles();
                bases[i].rotation =
                    UnitQuaternion::from_euler_angles(roll, pitch, value.to_radians());
            }
        }
    }
    bases
}

/// `base = { xyz = [..], rpy_deg = [..] }` as a TOML inline table for `pose`.
pub fn pose_table(pose: &Isometry3<f64>) -> toml::Table {
    let t = pose.translation.vector;
    let (roll, pitch, yaw) = pose.rotation.euler_angles();
    // Rounded to a micrometre and a micro-degree: the grid's own values print as given.
    // (`+ 0.0` turns a rounded -0 into 0.)
    let round = |x: f64, scale: f64| (x * scale).round() / scale + 0.0;
    let mut table = toml::Table::new();
    table.insert(
        "xyz".into(),
        toml::Value::Array(
            t.iter()
                .map(|&x| toml::Value::Float(round(x, 1e6)))
                .collect(),
        ),
    );
    table.insert(
        "rpy_deg".into(),
        toml::Value::Array(
            [roll, pitch, yaw]
                .iter()
                .map(|&a| toml::Value::Float(round(a.to_degrees(), 1e6)))
                .collect(),
        ),
    );
    table
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // tests fail loudly on purpose

    use super::*;

    #[test]
    fn grid_mistakes_name_the_item_at_fault() {
        let task = Task::paper_example().unwrap();
        let axes = parse_grid(&task, "h=3:4:3, R2.yaw_deg=170:190:2").unwrap();
        assert_eq!(candidate_count(&axes), 6);
        assert_eq!(axes[1].key, LayoutKey::YawDeg(1));
        assert_eq!(candidate(&axes, 5), [4.0, 190.0]);
        for (grid, expected) in [
            ("", LayoutError::Empty),
            (
                "h=3:4",
                LayoutError::Malformed {
                    item: "h=3:4".into(),
                },
            ),
            ("q=1:2:3", LayoutError::UnknownKey { key: "q".into() }),
            (
                "R9.x=1:2:3",
                LayoutError::UnknownArm {
                    key: "R9.x".into(),
                    arm: "R9".into(),
                },
            ),
            (
                "R2.z=1:2:3",
                LayoutError::UnknownCoordinate {
                    key: "R2.z".into(),
                    coordinate: "z".into(),
                },
            ),
            (
                "h=3:nan:2",
                LayoutError::NotFinite {
                    item: "h=3:nan:2".into(),
                    value: "nan".into(),
                },
            ),
            (
                "h=3:4:0",
                LayoutError::BadCount {
                    item: "h=3:4:0".into(),
                    count: "0".into(),
                },
            ),
            ("h=3:4:2,h=1:2:2", LayoutError::Repeated { key: "h".into() }),
            (
                "h=3:4:1000,b=0:1:1000",
                LayoutError::TooManyCandidates {
                    max: MAX_CANDIDATES,
                },
            ),
        ] {
            assert_eq!(parse_grid(&task, grid).unwrap_err(), expected, "{grid}");
        }
        assert_eq!(
            parse_grid(&task, "R2.z=1:2:3").unwrap_err().to_string(),
            "`R2.z`: unknown coordinate `z` (expected x, y or yaw_deg)"
        );
    }
}

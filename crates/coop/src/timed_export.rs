//! The files of a timed plan (`coop plan --timing optimal --export csv,ros2 --out DIR`,
//! docs/timing.md): every sample of every arm as CSV, and each arm's trajectory, and all arms'
//! together, as a ROS 2 `trajectory_msgs/msg/JointTrajectory` in YAML. No ROS installation is
//! needed to write them; each is written whole or not at all ([`crate::files`]).

use std::fmt::Write as _;
use std::path::Path;

use crate::files::{FileError, write_atomically};
use crate::task::Task;
use crate::timed::TaskTiming;

/// The CSV file of every sample.
pub const TIMED_CSV: &str = "timed-trajectory.csv";
/// The YAML file of every arm's joints together.
pub const ALL_ARMS_YAML: &str = "joint_trajectory-all.yaml";

/// An arm's name in a file name: ASCII letters, digits, `-` and `_` kept, others `_`.
fn file_part(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The names of the per-arm YAML files, `joint_trajectory-<arm>.yaml`; arms whose names come
/// out the same (case aside) get their number too, `joint_trajectory-<arm>.<i>.yaml`, and no
/// arm is called `all`.
pub fn arm_yaml_names(task: &Task) -> Vec<String> {
    let parts: Vec<String> = task.arms.iter().map(|a| file_part(&a.name)).collect();
    parts
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let clash = p.eq_ignore_ascii_case("all")
                || parts
                    .iter()
                    .enumerate()
                    .any(|(j, q)| j != i && q.eq_ignore_ascii_case(p));
            if clash {
                format!("joint_trajectory-{p}.{i}.yaml")
            } else {
                format!("joint_trajectory-{p}.yaml")
            }
        })
        .collect()
}

/// `name` is a file of a timed plan: [`TIMED_CSV`], or a `joint_trajectory-*.yaml`.
pub fn is_timed_file(name: &str) -> bool {
    name == TIMED_CSV
        || (name.starts_with("joint_trajectory-") && name.ends_with(".yaml") && name.len() > 22)
}

/// Writes [`TIMED_CSV`]: `t,arm,q1..qn,qd1..qdn,qdd1..qddn`, one row per sample and arm.
///
/// # Errors
///
/// [`FileError`], naming the file.
pub fn write_csv(dir: &Path, task: &Task, timing: &TaskTiming) -> Result<(), FileError> {
    let n = 6;
    let mut text = String::from("t,arm");
    for prefix in ["q", "qd", "qdd"] {
        for j in 1..=n {
            let _ = write!(text, ",{prefix}{j}");
        }
    }
    text.push('\n');
    for sample in &timing.timed.samples {
        for (i, arm) in task.arms.iter().enumerate() {
            let _ = write!(text, "{},{}", sample.t, arm.name);
            for v in [&sample.point.q, &sample.qd, &sample.qdd] {
                for x in &v[n * i..n * i + n] {
                    let _ = write!(text, ",{x}");
                }
            }
            text.push('\n');
        }
    }
    write_atomically(dir, TIMED_CSV, text.as_bytes())
}

/// A float as YAML 1.1 (PyYAML, which ROS 2's tools use) and 1.2 read it: with a decimal point,
/// and a signed exponent when there is one.
fn yaml_float(v: f64) -> String {
    let text = format!("{v:?}");
    match text.split_once('e') {
        None => text,
        Some((mantissa, exponent)) => {
            let dot = if mantissa.contains('.') { "" } else { ".0" };
            let sign = if exponent.starts_with('-') { "" } else { "+" };
            format!("{mantissa}{dot}e{sign}{exponent}")
        }
    }
}

fn yaml_list(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|&v| yaml_float(v)).collect();
    format!("[{}]", items.join(", "))
}

/// A `JointTrajectory` of the joints `joints` (indices into the stacked vectors) named `names`.
fn trajectory_yaml(timing: &TaskTiming, names: &[String], joints: &[usize]) -> String {
    let quoted: Vec<String> = names
        .iter()
        .map(|n| format!("'{}'", n.replace('\'', "''")))
        .collect();
    let mut text = format!("joint_names: [{}]\npoints:\n", quoted.join(", "));
    let pick = |v: &[f64]| -> Vec<f64> { joints.iter().map(|&j| v[j]).collect() };
    for sample in &timing.timed.samples {
        // Whole nanoseconds, as builtin_interfaces/Duration holds them.
        let total = (sample.t * 1e9).round() as u64;
        let _ = write!(
            text,
            "- positions: {}\n  velocities: {}\n  accelerations: {}\n  time_from_start:\n    sec: {}\n    nanosec: {}\n",
            yaml_list(&pick(&sample.point.q)),
            yaml_list(&pick(&sample.qd)),
            yaml_list(&pick(&sample.qdd)),
            total / 1_000_000_000,
            total % 1_000_000_000,
        );
    }
    text
}

/// Writes each arm's `joint_trajectory-<arm>.yaml` ([`arm_yaml_names`]) with its robot file's
/// joint names, and [`ALL_ARMS_YAML`] with every arm's joints, named `<arm>_<joint>`.
///
/// # Errors
///
/// [`FileError`], naming the file.
pub fn write_ros2(dir: &Path, task: &Task, timing: &TaskTiming) -> Result<(), FileError> {
    let mut all_names = Vec::new();
    for (i, (arm, file)) in task
        .system
        .arms()
        .iter()
        .zip(arm_yaml_names(task))
        .enumerate()
    {
        let names: Vec<String> = arm.model.joints().iter().map(|j| j.name.clone()).collect();
        all_names.extend(names.iter().map(|n| format!("{}_{n}", task.arms[i].name)));
        let joints: Vec<usize> = (6 * i..6 * i + 6).collect();
        write_atomically(
            dir,
            &file,
            trajectory_yaml(timing, &names, &joints).as_bytes(),
        )?;
    }
    let joints: Vec<usize> = (0..all_names.len()).collect();
    write_atomically(
        dir,
        ALL_ARMS_YAML,
        trajectory_yaml(timing, &all_names, &joints).as_bytes(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_are_yaml_1_1_floats() {
        assert_eq!(yaml_float(1.0), "1.0");
        assert_eq!(yaml_float(-0.25), "-0.25");
        assert_eq!(yaml_float(1e-7), "1.0e-7");
        assert_eq!(yaml_float(1.5e20), "1.5e+20");
        assert_eq!(yaml_float(0.0), "0.0");
        assert!(is_timed_file("joint_trajectory-R1.yaml") && is_timed_file(TIMED_CSV));
        assert!(!is_timed_file("joint_trajectory-.yaml") && !is_timed_file("notes.yaml"));
    }
}

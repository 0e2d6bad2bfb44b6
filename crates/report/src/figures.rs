//! The line figures of a report, from its runs: Fig. 7 (eps_p), eps_o, sigma_min and each arm's
//! joints against their limits, drawn by [`crate::chart`].

use std::path::Path;

use coop::report_data::Series;
use coop::task::Task;

use crate::chart::{Curve, Level, LineFigure};
use crate::{FIGURES, ReportError};

/// Fig. 7 (eps_p) and the eps_o figure: one curve per run.
pub(crate) fn error_figures(task: &Task, runs: &[Series], dir: &Path) -> Result<(), ReportError> {
    let curves = |values: fn(&Series) -> &Vec<f64>| -> Vec<Curve<'_>> {
        runs.iter()
            .map(|s| Curve {
                label: &s.label,
                points: s.t.iter().copied().zip(values(s).iter().copied()).collect(),
            })
            .collect()
    };
    LineFigure {
        title: format!("{}: relative positioning error eps_p (Fig. 7)", task.name),
        y_label: "eps_p (mm)",
        log_y: true,
        curves: curves(|s| &s.eps_p_mm),
        levels: Vec::new(),
    }
    .write(dir, FIGURES[0])?;
    LineFigure {
        title: format!("{}: relative orientation error eps_o", task.name),
        y_label: "eps_o (deg)",
        log_y: true,
        curves: curves(|s| &s.eps_o_deg),
        levels: Vec::new(),
    }
    .write(dir, FIGURES[1])
}

/// Each arm's smallest singular value along `last`, in the arm's colour of the 3D view.
pub(crate) fn sigma_figure(task: &Task, last: &Series, dir: &Path) -> Result<(), ReportError> {
    let curves = task
        .arms
        .iter()
        .zip(&last.sigma)
        .map(|(arm, sigma)| Curve {
            label: &arm.name,
            points: last.t.iter().copied().zip(sigma.iter().copied()).collect(),
        })
        .collect();
    LineFigure {
        title: format!(
            "{}: smallest singular value of each arm ({})",
            task.name, last.label
        ),
        y_label: "sigma_min (m)",
        log_y: false,
        curves,
        levels: Vec::new(),
    }
    .write(dir, FIGURES[2])
}

/// `joints-arm<i>.svg`: each arm's joints along `last`, with their finite limits dashed in the
/// joint's colour.
pub(crate) fn joint_figures(task: &Task, last: &Series, dir: &Path) -> Result<(), ReportError> {
    for (i, arm) in task.system.arms().iter().enumerate() {
        let joint_names: Vec<String> = (1..=arm.model.dof()).map(|j| format!("q{j}")).collect();
        let curves = joint_names
            .iter()
            .enumerate()
            .map(|(j, name)| Curve {
                label: name,
                points: last
                    .t
                    .iter()
                    .zip(&last.q[i])
                    .map(|(&t, q)| (t, q[j].to_degrees()))
                    .collect(),
            })
            .collect();
        let levels = arm
            .model
            .joints()
            .iter()
            .enumerate()
            .flat_map(|(j, joint)| {
                [joint.limits.lower, joint.limits.upper]
                    .into_iter()
                    .filter(|x| x.is_finite())
                    .map(move |x| Level {
                        label: format!("q{} limit", j + 1),
                        y: x.to_degrees(),
                        curve: j,
                    })
            })
            .collect();
        LineFigure {
            title: format!(
                "{}: joints of arm {} ({}) with their limits",
                task.name, arm.name, last.label
            ),
            y_label: "joint angle (deg)",
            log_y: false,
            curves,
            levels,
        }
        .write(dir, &format!("joints-arm{}.svg", i + 1))?;
    }
    Ok(())
}

//! `coop ik`: closed-form branches where the arm allows, numeric IK otherwise.

use anyhow::{Context, bail};
use clap::Args;
use coop::kinematics::ArmWorkspace;
use coop::kinematics::ik::{
    Branch, BranchSolution, IkError, IkSettings, Singularity, SphericalWristIk,
};
use coop::kinematics::{ArmModel, JointKind};
use coop::se3::{Isometry3, Translation3, UnitQuaternion};
use serde::Serialize;

use crate::RobotArgs;
use crate::output::{joint_values_from_user, joint_values_to_user};
use crate::stdout::print;

/// Arguments of `coop ik`.
#[derive(Args, Debug)]
pub struct IkArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Target tool pose in the base frame: x y z (m) roll pitch yaw (rad; degrees with --deg).
    #[arg(num_args = 6, required = true, allow_negative_numbers = true, value_names = ["X", "Y", "Z", "ROLL", "PITCH", "YAW"])]
    pose: Vec<f64>,
    /// Angles (roll, pitch, yaw, and joint values in and out) are in degrees.
    #[arg(long)]
    deg: bool,
    /// Print every closed-form branch (up to 8), also those outside the joint limits.
    #[arg(long, conflicts_with = "branch")]
    all_branches: bool,
    /// Print one named branch, e.g. `right-up-noflip` (shoulder left/right, elbow up/down,
    /// wrist flip/noflip).
    #[arg(long, value_name = "NAME")]
    branch: Option<String>,
    /// Reference configuration: print the solution nearest to it (default q = 0); the seed of
    /// the numeric IK for arms without a closed form.
    #[arg(long, num_args = 1.., allow_negative_numbers = true, value_name = "Q")]
    near: Option<Vec<f64>>,
    /// Print JSON: {"units": [per joint], "solutions": [{"q": [...], "branch": "...",
    /// "residual": r, "within_limits": b, "singular": ["shoulder" | "elbow" | "wrist", ...]}]}.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct SolutionJson {
    q: Vec<f64>,
    branch: String,
    residual: f64,
    within_limits: bool,
    /// The singularities of a closed-form solution (empty for numeric IK).
    singular: Vec<&'static str>,
}

#[derive(Serialize)]
struct SolutionsJson {
    /// The unit of each entry of `q`: `rad` or `deg` (with --deg) for revolute joints, `m` for
    /// prismatic ones.
    units: Vec<&'static str>,
    solutions: Vec<SolutionJson>,
}

/// The unit of each joint value as printed.
fn units(model: &ArmModel, deg: bool) -> Vec<&'static str> {
    model
        .joints()
        .iter()
        .map(|j| match (j.kind, deg) {
            (JointKind::Prismatic, _) => "m",
            (JointKind::Revolute, true) => "deg",
            (JointKind::Revolute, false) => "rad",
        })
        .collect()
}

/// Words on standard error for what the solutions alone do not say: a singular solution is one
/// of infinitely many, and `--all-branches` lists fewer than 8 when branches coincide or miss.
fn notes(solutions: &[BranchSolution], all_branches: bool) -> Vec<String> {
    let singular = solutions
        .iter()
        .fold(Singularity::default(), |acc, s| acc.union(s.singular));
    let mut notes = Vec::new();
    if all_branches && solutions.len() < Branch::ALL.len() {
        let why = if singular.any() {
            format!("the target is at a {singular}")
        } else {
            "the other branches cannot reach the target (joints 1 and 2 miss the wrist centre \
             with that elbow, or the wrist misses the tool's direction)"
                .to_owned()
        };
        notes.push(format!(
            "{} of {} branches: {why}",
            solutions.len(),
            Branch::ALL.len()
        ));
    } else if !all_branches && (singular.shoulder || singular.wrist) {
        let free = match (singular.shoulder, singular.wrist) {
            (true, true) => "q1 and q4 are",
            (true, false) => "q1 is",
            _ => "q4 is",
        };
        notes.push(format!(
            "the target is at a {singular}; {free} taken from --near (0 without it)"
        ));
    }
    notes
}

/// Runs `coop ik`.
pub fn run(args: &IkArgs) -> anyhow::Result<()> {
    let model = args.robot.load()?;
    let angle = |v: f64| if args.deg { v.to_radians() } else { v };
    let [x, y, z, roll, pitch, yaw] = args.pose[..] else {
        bail!("expected 6 pose values")
    };
    let target = Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(angle(roll), angle(pitch), angle(yaw)),
    );
    let reference = match &args.near {
        Some(q) => joint_values_from_user(&model, q, args.deg),
        None => vec![0.0; model.dof()],
    };
    model.check_joint_vector(&reference).context("--near")?;

    let solutions: Vec<SolutionJson> = match SphericalWristIk::new(&model) {
        Ok(solver) => {
            let chosen: Vec<BranchSolution> = if args.all_branches {
                solver.solve(&target)?
            } else if let Some(name) = &args.branch {
                let branch: Branch = name
                    .parse()
                    .map_err(|e| anyhow::anyhow!("--branch {name}: {e}"))?;
                vec![solver.solve_branch(&target, branch)?]
            } else {
                vec![solver.solve_nearest(&target, &reference)?]
            };
            for note in notes(&chosen, args.all_branches) {
                eprintln!("note: {note}");
            }
            chosen
                .into_iter()
                .map(|s| SolutionJson {
                    q: joint_values_to_user(&model, &s.q, args.deg),
                    branch: s.branch.to_string(),
                    residual: s.residual,
                    within_limits: s.within_limits,
                    singular: s.singular.names(),
                })
                .collect()
        }
        Err(IkError::NotApplicable { reason }) => {
            if args.all_branches || args.branch.is_some() {
                bail!(
                    "{}: no closed form for this arm ({reason}); drop --all-branches/--branch to use numeric IK",
                    args.robot.file.display()
                );
            }
            let mut ws = ArmWorkspace::new(&model);
            let mut q = reference.clone();
            match model.solve_ik(&mut ws, &target, &mut q, &IkSettings::default()) {
                Ok(report) => vec![SolutionJson {
                    within_limits: model.within_limits(&q),
                    q: joint_values_to_user(&model, &q, args.deg),
                    branch: "numeric".into(),
                    residual: report.residual,
                    singular: Vec::new(),
                }],
                Err(IkError::NotConverged {
                    best,
                    residual,
                    iterations,
                }) => {
                    let best = joint_values_to_user(&model, &best, args.deg);
                    bail!(
                        "numeric IK did not converge after {iterations} iterations; best estimate q = {best:?} (residual {residual:.3e})"
                    );
                }
                Err(error) => return Err(error.into()),
            }
        }
        Err(error) => return Err(error.into()),
    };

    let units = units(&model, args.deg);
    if args.json {
        let text = serde_json::to_string_pretty(&SolutionsJson { units, solutions })?;
        print(&format!("{text}\n"))?;
    } else {
        let mut text = String::new();
        let unit = label(&units);
        for s in &solutions {
            let q: Vec<String> = s.q.iter().map(|v| format!("{v:.6}")).collect();
            let limits = if s.within_limits {
                ""
            } else {
                "  (outside joint limits)"
            };
            text.push_str(&format!(
                "{:<18} q ({unit}) = [{}]  residual {:.1e}{limits}\n",
                s.branch,
                q.join(", "),
                s.residual
            ));
        }
        print(&text)?;
    }
    Ok(())
}

/// The unit label of a printed q: `rad`, or each joint's unit where they differ.
fn label(units: &[&str]) -> String {
    match units {
        [first, rest @ ..] if rest.iter().all(|u| u == first) => (*first).to_owned(),
        _ => units.join(", "),
    }
}

//! Rigidity invariants of plans (property tests): in Newton mode every pair's relative tool pose
//! stays what the grasp imposes, and for a motion of the object frame the choice of master does
//! not change the joint trajectories.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use common::{paper_system, turned};
use coop_grasp::{CooperativeArm, CooperativeSystem};
use coop_kinematics::ik::Branch;
use coop_planner::{
    InitialConfiguration, Joints, Mode, Motion, PlanCollector, PlanError, PlannerConfig, Problem,
    Run, StepView, plan,
};
use coop_se3::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3, log_se3};
use proptest::prelude::*;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 24,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn branch() -> Branch {
    "right-up-noflip".parse().unwrap()
}

/// The paper's cell with a perturbed grasp geometry and a random motion of the plate centre.
fn perturbed(
    grasp_shift: [f64; 3],
    grasp_turn: f64,
    lift: [f64; 3],
    axis: [f64; 3],
    angle: f64,
) -> (CooperativeSystem, Motion) {
    let (system, _) = paper_system();
    let arms: Vec<CooperativeArm> = system.arms().to_vec();
    // Object frame at the plate centre, 0.9 m from A along y_A (world +x).
    let world_from_object = Isometry3::translation(1.8, 0.0, 0.2);
    let world_from_a = Isometry3::new(
        Vector3::new(0.9, 0.0, 0.2),
        Vector3::z() * (-std::f64::consts::FRAC_PI_2),
    );
    let object_from_a = world_from_object.inverse() * world_from_a;
    let shift = Isometry3::new(Vector3::from(grasp_shift), Vector3::z() * grasp_turn);
    let object_from_grasp = [
        object_from_a * shift,
        object_from_a * turned(-0.2, 1.8) * shift,
        object_from_a * turned(0.2, 1.8) * shift.inverse(),
    ];
    let system = CooperativeSystem::from_object(arms, 0, &object_from_grasp).unwrap();
    let axis = Vector3::from(axis);
    let rotation = if axis.norm() > 1e-3 {
        UnitQuaternion::from_axis_angle(&Unit::new_normalize(axis), angle)
    } else {
        UnitQuaternion::identity()
    };
    let world_from_object_final = Isometry3::from_parts(
        Translation3::from(world_from_object.translation.vector + Vector3::from(lift)),
        rotation * world_from_object.rotation,
    );
    let motion = Motion::on_frame(
        &world_from_object,
        &world_from_object_final,
        object_from_grasp[0],
    );
    (system, motion)
}

fn trajectories(
    system: &CooperativeSystem,
    motion: &Motion,
    steps: usize,
) -> Result<Vec<Vec<Joints>>, PlanError> {
    let initial = vec![InitialConfiguration::Branch(branch()); system.len()];
    let run = Run {
        steps,
        mode: Mode::Newton,
    };
    let problem = Problem {
        system,
        motion,
        initial: &initial,
    };
    let mut collector = PlanCollector::default();
    plan(&problem, run, &PlannerConfig::default(), &mut collector)?;
    Ok(collector
        .into_plan()
        .steps
        .into_iter()
        .map(|s| s.q)
        .collect())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn newton_keeps_every_relative_tool_pose(
        grasp_shift in prop::array::uniform3(-0.05..0.05f64),
        grasp_turn in -0.2..0.2f64,
        lift in prop::array::uniform3(-0.1..0.1f64),
        axis in prop::array::uniform3(-1.0..1.0f64),
        angle in 0.0..0.35f64,
    ) {
        let (system, motion) = perturbed(grasp_shift, grasp_turn, lift, axis, angle);
        let initial = vec![InitialConfiguration::Branch(branch()); 3];
        let run = Run { steps: 30, mode: Mode::Newton };
        let mut worst = 0.0f64;
        let mut check = |view: &StepView<'_>| {
            for i in 0..3 {
                for j in 0..3 {
                    let actual = view.world_from_tool[i].inverse() * view.world_from_tool[j];
                    let drift = log_se3(&(actual.inverse() * system.desired_tool_from_tool(i, j)));
                    worst = worst.max(drift.v.norm()).max(drift.w.norm());
                }
            }
        };
        let problem = Problem { system: &system, motion: &motion, initial: &initial };
        match plan(&problem, run, &PlannerConfig::default(), &mut check) {
            // A random geometry may leave the workspace (Newton then stops short of the target)
            // or cross a limit: that is a typed error, not a rigidity violation.
            Err(
                PlanError::Unreachable { .. }
                | PlanError::JointLimit { .. }
                | PlanError::InitialOutsideLimits { .. }
                | PlanError::Singular { .. }
                | PlanError::StepFailed { .. }
                | PlanError::NonFiniteJacobian { .. }
                | PlanError::NotConverged { .. },
            ) => {
                prop_assume!(false);
            }
            Err(e) => panic!("{e}"),
            Ok(_) => prop_assert!(worst <= 1e-9, "relative pose drift {worst:e}"),
        }
    }

    #[test]
    fn another_master_gives_the_same_trajectories(
        lift in prop::array::uniform3(-0.1..0.1f64),
        axis in prop::array::uniform3(-1.0..1.0f64),
        angle in 0.0..0.35f64,
        master in 1usize..3,
    ) {
        let (system, motion) = perturbed([0.0; 3], 0.0, lift, axis, angle);
        let reference = trajectories(&system, &motion, 30);
        prop_assume!(reference.is_ok());
        let reference = reference.unwrap();
        let other = system.with_master(master).unwrap();
        let rebased = motion.for_master(&system, master);
        let switched = trajectories(&other, &rebased, 30).unwrap();
        for (a, b) in reference.iter().zip(&switched) {
            for (qa, qb) in a.iter().zip(b) {
                for (x, y) in qa.iter().zip(qb) {
                    prop_assert!((x - y).abs() <= 1e-9, "{x} vs {y}");
                }
            }
        }
    }
}

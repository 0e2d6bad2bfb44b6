//! Bad plans give typed errors naming the arm, the step and the figure, never NaN or a panic.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

mod common;

use common::{paper_system, turned};
use coop_grasp::{CooperativeArm, CooperativeSystem};
use coop_kinematics::ik::IkError;
use coop_planner::{
    InitialConfiguration, InitialError, Mode, Motion, PlanError, PlannerConfig, Problem, Run,
    RunSummary, plan,
};
use coop_se3::{Isometry3, Vector3};

fn initial(m: usize) -> Vec<InitialConfiguration> {
    vec![InitialConfiguration::Branch("right-up-noflip".parse().unwrap()); m]
}

/// Plans `motion` for `system` from `initial` with `run` and `config`, discarding the instants.
fn plan_with(
    system: &CooperativeSystem,
    motion: &Motion,
    initial: &[InitialConfiguration],
    run: Run,
    config: &PlannerConfig,
) -> Result<RunSummary, PlanError> {
    let problem = Problem {
        system,
        motion,
        initial,
    };
    plan(&problem, run, config, &mut ())
}

fn lifted(height: f64) -> (CooperativeSystem, Motion) {
    let (system, motion) = paper_system();
    let start = motion.world_from_master_grasp(0.0);
    (
        system,
        Motion::on_master_grasp(&start, &(Isometry3::translation(0.0, 0.0, height) * start)),
    )
}

#[test]
fn a_grasp_out_of_reach_at_t0_names_the_arm() {
    let (system, motion) = paper_system();
    let mut arms: Vec<CooperativeArm> = system.arms().to_vec();
    // a unit mistake: slave 2's base 3600 m away instead of 3.6 m.
    arms[2].world_from_base = turned(3600.0, -0.2);
    let k: Vec<_> = (0..3).map(|i| *system.master_grasp_from_grasp(i)).collect();
    let far = CooperativeSystem::new(arms, 0, k).unwrap();
    let error = plan_with(
        &far,
        &motion,
        &initial(3),
        Run::default(),
        &PlannerConfig::default(),
    )
    .unwrap_err();
    assert!(
        matches!(&error, PlanError::Unreachable { arm, .. } if arm == "R3"),
        "{error}"
    );
    let cause = std::error::Error::source(&error).map(ToString::to_string);
    assert!(cause.is_some_and(|c| c.contains("out of reach")), "{error}");
    // The IK's error is kept, typed, as the cause.
    assert!(
        matches!(
            &error,
            PlanError::Unreachable {
                source: InitialError::Ik(IkError::Unreachable { .. }),
                ..
            }
        ),
        "{error:?}"
    );
    assert!(std::error::Error::source(&error).is_some());
}

#[test]
fn a_given_configuration_that_misses_the_grasp_reports_its_residual() {
    let (system, motion) = paper_system();
    let mut start = initial(3);
    start[1] = InitialConfiguration::Given(vec![0.0, 0.5, 1.0, 0.0, -0.5, 0.0]);
    let error = plan_with(
        &system,
        &motion,
        &start,
        Run::default(),
        &PlannerConfig::default(),
    )
    .unwrap_err();
    assert!(
        matches!(
            &error,
            PlanError::Unreachable {
                arm,
                source: InitialError::GivenMissesGrasp { residual, tolerance },
            } if arm == "R2" && residual > tolerance
        ),
        "{error}"
    );
    let cause = std::error::Error::source(&error).map(ToString::to_string);
    assert!(cause.is_some_and(|c| c.contains("residual")), "{error}");
}

#[test]
fn stretching_an_arm_straight_is_reported_as_singular_with_step_and_sigma() {
    // Lifting the plate by 1.2 m takes the arms beyond their reach: on the way, they stretch.
    let (system, motion) = lifted(1.2);
    for mode in Mode::ALL {
        let config = PlannerConfig {
            min_sigma: 1e-2,
            ..PlannerConfig::default()
        };
        let run = Run { steps: 2000, mode };
        let error = plan_with(&system, &motion, &initial(3), run, &config).unwrap_err();
        match &error {
            PlanError::Singular {
                arm,
                step,
                sigma_min,
                ..
            } => {
                assert!(
                    *step > 0 && *step < 2000 && *sigma_min < 1e-2 && sigma_min.is_finite(),
                    "{error}"
                );
                assert!(!arm.is_empty());
                let text = error.to_string();
                assert!(
                    text.contains(&format!("step {step}")) && text.contains("sigma_min"),
                    "{text}"
                );
            }
            other => panic!("{mode}: expected a singularity, got {other}"),
        }
    }
}

#[test]
fn a_joint_limit_crossed_names_arm_joint_step_and_value() {
    // Rolling the plate by -170 deg about the world x axis through A winds slave R3's last
    // joint past its -270 / +270 deg range.
    let (system, motion) = paper_system();
    let start = motion.world_from_master_grasp(0.0);
    let turn = Isometry3::rotation(Vector3::new(-170f64.to_radians(), 0.0, 0.0));
    let end = Isometry3::from_parts(start.translation, turn.rotation * start.rotation);
    let motion = Motion::on_master_grasp(&start, &end);
    let config = PlannerConfig {
        min_sigma: 0.0,
        ..PlannerConfig::default()
    };
    let run = Run {
        steps: 300,
        mode: Mode::Newton,
    };
    let error = plan_with(&system, &motion, &initial(3), run, &config).unwrap_err();
    match &error {
        PlanError::JointLimit {
            arm,
            joint,
            step,
            value,
            lower,
            upper,
        } => {
            assert_eq!((arm.as_str(), *joint), ("R3", 6));
            assert!(*step >= 1 && *step <= 300);
            assert!(value < lower || value > upper);
        }
        PlanError::NotConverged { .. }
        | PlanError::Singular { .. }
        | PlanError::StepFailed { .. }
        | PlanError::NonFiniteJacobian { .. } => {
            panic!("expected a joint limit first: {error}");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn bad_settings_and_non_six_joint_arms_are_refused() {
    let (system, motion) = paper_system();
    for steps in [0, coop_planner::MAX_STEPS + 1] {
        let run = Run {
            steps,
            ..Run::default()
        };
        let error = plan_with(
            &system,
            &motion,
            &initial(3),
            run,
            &PlannerConfig::default(),
        );
        assert!(
            matches!(error, Err(PlanError::StepCount { steps: s, .. }) if s == steps),
            "{error:?}"
        );
    }
    for (config, name) in [
        (
            PlannerConfig {
                duration: 0.0,
                ..PlannerConfig::default()
            },
            "duration",
        ),
        (
            PlannerConfig {
                duration: f64::NAN,
                ..PlannerConfig::default()
            },
            "duration",
        ),
        (
            PlannerConfig {
                newton_tolerance: f64::NAN,
                ..PlannerConfig::default()
            },
            "newton_tolerance",
        ),
        (
            PlannerConfig {
                sigma_tolerance: 1.0,
                ..PlannerConfig::default()
            },
            "sigma_tolerance",
        ),
    ] {
        let error = plan_with(&system, &motion, &initial(3), Run::default(), &config).unwrap_err();
        assert!(
            matches!(&error, PlanError::InvalidConfig { field, .. } if *field == name),
            "{error:?}"
        );
        assert!(error.to_string().contains(&format!("`{name}`")), "{error}");
    }
    assert!(matches!(
        plan_with(
            &system,
            &motion,
            &initial(2),
            Run::default(),
            &PlannerConfig::default(),
        ),
        Err(PlanError::InitialCount { given: 2, arms: 3 })
    ));
    let mut arms: Vec<CooperativeArm> = system.arms().to_vec();
    let three = coop_kinematics::arm_from_urdf_str(
        coop_kinematics::robots::RX90L_URDF,
        &coop_kinematics::ChainSelection {
            base_link: None,
            tip_link: Some("link_3".into()),
        },
    )
    .unwrap();
    arms[1].model = three;
    let k: Vec<_> = (0..3).map(|i| *system.master_grasp_from_grasp(i)).collect();
    let short = CooperativeSystem::new(arms, 0, k).unwrap();
    let error = plan_with(
        &short,
        &motion,
        &initial(3),
        Run::default(),
        &PlannerConfig::default(),
    )
    .unwrap_err();
    assert_eq!(
        error,
        PlanError::JointCount {
            arm: "R2".into(),
            dof: 3
        }
    );
}

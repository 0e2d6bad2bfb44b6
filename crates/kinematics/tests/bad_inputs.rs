//! Every file in `tests/bad_inputs/` is wrong in one way; its `.expect` file beside it names the
//! error kind and a text the message must contain (the field, joint or link at fault).

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

use std::path::Path;

use coop_kinematics::{
    ArmWorkspace, ChainSelection, JointVectorError, RobotFileErrorKind, load_robot, robots,
};

fn kind_name(kind: &RobotFileErrorKind) -> &'static str {
    match kind {
        RobotFileErrorKind::Io(_) => "Io",
        RobotFileErrorKind::UnknownFormat => "UnknownFormat",
        RobotFileErrorKind::Syntax(_) => "Syntax",
        RobotFileErrorKind::Field { .. } => "Field",
        RobotFileErrorKind::Model(_) => "Model",
        RobotFileErrorKind::UnknownLink { .. } => "UnknownLink",
        RobotFileErrorKind::NotConnected { .. } => "NotConnected",
        RobotFileErrorKind::SeveralRoots { .. } => "SeveralRoots",
        RobotFileErrorKind::SeveralLeaves { .. } => "SeveralLeaves",
        RobotFileErrorKind::NoLinks => "NoLinks",
        RobotFileErrorKind::JointLoop { .. } => "JointLoop",
        RobotFileErrorKind::UnsupportedJoint { .. } => "UnsupportedJoint",
        RobotFileErrorKind::ChainSelectionNotApplicable => "ChainSelectionNotApplicable",
        RobotFileErrorKind::TooLarge { .. } => "TooLarge",
        RobotFileErrorKind::NotAFile { .. } => "NotAFile",
        RobotFileErrorKind::MimicJoint { .. } => "MimicJoint",
        RobotFileErrorKind::Xacro { .. } => "Xacro",
        _ => "other",
    }
}

#[test]
fn every_bad_robot_file_gives_its_expected_error() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs");
    let mut checked = 0;
    let mut entries: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e != "expect"))
    {
        let expect = std::fs::read_to_string(path.with_extension("expect"))
            .unwrap_or_else(|_| panic!("{} has no .expect file", path.display()));
        let mut lines = expect.lines();
        let kind = lines.next().unwrap().strip_prefix("kind ").unwrap();
        let contains = lines.next().unwrap().strip_prefix("contains ").unwrap();
        let result = std::panic::catch_unwind(|| load_robot(path, &ChainSelection::default()));
        let error = match result {
            Ok(Ok(_)) => panic!("{} loaded without error", path.display()),
            Ok(Err(e)) => e,
            Err(_) => panic!("{} made the loader panic", path.display()),
        };
        let message = error.to_string();
        assert_eq!(
            kind_name(&error.kind),
            kind,
            "{}: {message}",
            path.display()
        );
        assert!(
            message.contains(contains),
            "{}: `{message}` lacks `{contains}`",
            path.display()
        );
        let file_name = path.file_name().unwrap().to_str().unwrap();
        assert!(
            message.contains(file_name),
            "the message names the file: {message}"
        );
        checked += 1;
    }
    assert!(checked >= 28, "only {checked} bad inputs found");
}

#[test]
fn base_and_tip_must_be_connected() {
    let chain = ChainSelection {
        base_link: Some("link_3".into()),
        tip_link: Some("link_1".into()),
    };
    let error = coop_kinematics::arm_from_urdf_str(robots::RX90L_URDF, &chain).unwrap_err();
    assert!(
        matches!(error.kind, RobotFileErrorKind::NotConnected { .. }),
        "{error}"
    );
    assert!(error.to_string().contains("link_3") && error.to_string().contains("link_1"));
}

#[test]
fn unknown_tip_link_is_named() {
    let chain = ChainSelection {
        base_link: None,
        tip_link: Some("gripper".into()),
    };
    let error = coop_kinematics::arm_from_urdf_str(robots::RX90L_URDF, &chain).unwrap_err();
    assert!(
        matches!(&error.kind, RobotFileErrorKind::UnknownLink { link, .. } if link == "gripper"),
        "{error}"
    );
}

#[test]
fn a_sub_chain_can_be_selected() {
    let chain = ChainSelection {
        base_link: Some("link_1".into()),
        tip_link: Some("link_4".into()),
    };
    let model = coop_kinematics::arm_from_urdf_str(robots::RX90L_URDF, &chain).unwrap();
    assert_eq!(model.dof(), 3);
}

#[test]
fn base_and_tip_do_not_apply_to_dh_files() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/rx90l.toml");
    let chain = ChainSelection {
        base_link: None,
        tip_link: Some("flange".into()),
    };
    let error = load_robot(&path, &chain).unwrap_err();
    assert_eq!(error.kind, RobotFileErrorKind::ChainSelectionNotApplicable);
}

#[test]
fn a_missing_file_is_an_io_error_naming_it() {
    let error =
        load_robot(Path::new("no/such/robot.toml"), &ChainSelection::default()).unwrap_err();
    assert!(matches!(error.kind, RobotFileErrorKind::Io(_)));
    assert!(error.to_string().contains("no/such/robot.toml"));
}

#[test]
fn joint_vectors_of_the_wrong_length_or_non_finite_are_errors() {
    let model = robots::rx90l();
    let mut ws = ArmWorkspace::new(&model);
    assert_eq!(
        model.forward_kinematics(&mut ws, &[0.0; 5]).unwrap_err(),
        JointVectorError::WrongLength {
            expected: 6,
            got: 5
        }
    );
    let error = model
        .forward_kinematics(&mut ws, &[0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0])
        .unwrap_err();
    assert!(matches!(
        error,
        JointVectorError::NonFinite { joint: 2, .. }
    ));
}

/// `load_robot(path)` on a thread, failing the test if it has not returned after 10 s (a blocked
/// open of a FIFO; the thread is then left behind and ends with the test process).
fn within_10_s(
    path: std::path::PathBuf,
) -> Result<coop_kinematics::ArmModel, coop_kinematics::RobotFileError> {
    let (send, receive) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        // The receiver is gone only after a timeout, which has already failed the test.
        let _ = send.send(load_robot(&path, &ChainSelection::default()));
    });
    receive
        .recv_timeout(std::time::Duration::from_secs(10))
        .expect("load_robot still blocked after 10 s")
}

/// A FIFO (issue 20, item 4), directly or through a symbolic link, is `NotAFile` before it is
/// opened (opening it would block until a writer came); so is a directory.
#[test]
fn a_fifo_or_a_directory_is_not_a_robot_file() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("robot-fifo");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("arm.urdf");
    let status = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(status.success());
    let link = dir.join("link.toml");
    std::os::unix::fs::symlink(&fifo, &link).unwrap();
    for (path, found) in [
        (&fifo, "a FIFO (named pipe)"),
        (&link, "a FIFO (named pipe)"),
        (&dir, "a directory"),
    ] {
        let e = within_10_s(path.clone()).unwrap_err();
        assert_eq!(e.kind, RobotFileErrorKind::NotAFile { found }, "{e}");
        assert_eq!(&e.path, path);
    }
}

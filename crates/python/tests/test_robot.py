"""Robot kinematics against the CLI (`coop fk --json`, `coop ik --json`) and the Jacobian
frames against each other (Ad(T) maps body twists to spatial ones, docs/conventions.md)."""

import json

import numpy as np

import coop

from conftest import ROBOTS

Q = [0.1, 0.5, 1.2, 0.2, 0.6, -0.3]


def hat(p):
    return np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]])


def test_fk_equals_coop_fk_bit_for_bit(cli):
    for robot_file in ("rx90l.toml", "rx90l.urdf", "puma560.toml"):
        path = str(ROBOTS / robot_file)
        done = cli.run("fk", path, *map(str, Q), "--json")
        assert done.returncode == 0, done.stderr
        expected = np.array(json.loads(done.stdout)["matrix"])
        assert coop.Robot.load(path).fk(Q).tobytes() == expected.tobytes(), robot_file


def test_spatial_jacobian_is_the_adjoint_of_the_body_one():
    robot = coop.Robot.load(ROBOTS / "rx90l.urdf")
    pose = robot.fk(Q)
    r, p = pose[:3, :3], pose[:3, 3]
    adjoint = np.block([[r, hat(p) @ r], [np.zeros((3, 3)), r]])
    body, spatial = robot.jacobian(Q, "body"), robot.jacobian(Q, frame="spatial")
    np.testing.assert_allclose(adjoint @ body, spatial, atol=1e-12)


def test_ik_equals_coop_ik(cli):
    path = str(ROBOTS / "rx90l.toml")
    robot = coop.Robot.load(path)
    pose = robot.fk(Q)
    for branch in (None, "right-up-noflip", "left-down-flip"):
        q = robot.ik(pose, branch=branch, near=Q)
        np.testing.assert_allclose(robot.fk(q), pose, atol=1e-12)
        # The CLI takes the pose as xyz and roll-pitch-yaw: the same target to rounding.
        fk_json = json.loads(cli.run("fk", path, *map(str, Q), "--json").stdout)
        args = [*map(repr, fk_json["position"]), *map(repr, fk_json["rpy"])]
        extra = ["--branch", branch] if branch else ["--near", *map(repr, Q)]
        done = cli.run("ik", path, *args, *extra, "--json")
        assert done.returncode == 0, done.stderr
        (solution,) = json.loads(done.stdout)["solutions"]
        np.testing.assert_allclose(q, solution["q"], atol=1e-9)
    np.testing.assert_allclose(robot.ik(pose, near=Q), Q, atol=1e-9)


def test_numeric_ik_for_a_seven_joint_arm():
    panda = coop.Robot.load(ROBOTS / "panda.urdf")
    seed = [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]
    goal = [0.1, -0.2, 0.1, -1.9, 0.1, 1.7, 0.7]
    q = panda.ik(panda.fk(goal), near=seed)
    np.testing.assert_allclose(panda.fk(q), panda.fk(goal), atol=1e-9)

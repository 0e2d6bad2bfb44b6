"""The documented types, shapes and dtypes of what the package returns."""

import numpy as np

import coop

from conftest import ROBOTS, TASKS


def test_plan_arrays_are_float64_with_one_row_per_instant():
    task = coop.load_task(TASKS / "two-pandas-tray.toml")
    plan = task.plan(steps=30, mode="newton")
    assert isinstance(plan, coop.Plan)
    for array in (plan.t, plan.eps_p, plan.eps_o):
        assert isinstance(array, np.ndarray)
        assert array.dtype == np.float64 and array.shape == (31,)
    assert plan.t[0] == 0.0 and plan.t[-1] == task.duration
    assert list(plan.q) == task.arms
    for arm, q in plan.q.items():
        assert isinstance(q, np.ndarray) and q.dtype == np.float64
        assert q.shape == (31, 7), arm  # 7-joint Pandas
    assert plan.steps == 30 and plan.mode == "newton"
    assert isinstance(plan.summary, dict) and plan.summary["steps"] == 30


def test_defaults_are_400_steps_in_newton_mode():
    plan = coop.Task.paper_example().plan()
    assert plan.summary["steps"] == 400 and plan.summary["mode"] == "newton"
    assert plan.t.shape == (401,) and plan.q["R1"].shape == (401, 6)


def test_a_slowed_plan_has_a_row_per_step_taken():
    plan = coop.load_task(TASKS / "wrist-singularity.toml").plan(steps=60, mode="newton")
    assert plan.t.shape == (plan.summary["steps_taken"] + 1,)
    assert plan.summary["steps_taken"] > 60, "the task is slowed near its singularity"


def test_robot_arrays():
    robot = coop.Robot.load(ROBOTS / "rx90l.toml")
    assert robot.dof == 6 and len(robot.joint_names) == 6
    q = [0.1, 0.5, 1.2, 0.2, 0.6, -0.3]
    pose = robot.fk(q)
    assert pose.shape == (4, 4) and pose.dtype == np.float64
    assert list(pose[3]) == [0.0, 0.0, 0.0, 1.0]
    for frame in ("body", "spatial", "base-aligned"):
        j = robot.jacobian(q, frame=frame)
        assert j.shape == (6, 6) and j.dtype == np.float64
    panda = coop.Robot.load(ROBOTS / "panda.urdf")
    assert panda.jacobian([0.1] * 7).shape == (6, 7)
    solution = robot.ik(pose, near=q)
    assert solution.shape == (6,) and solution.dtype == np.float64
    # numpy arrays are accepted where sequences are
    assert robot.fk(np.array(q)).tobytes() == pose.tobytes()

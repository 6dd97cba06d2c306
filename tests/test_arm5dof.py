"""The 5-DOF arm's task vector (docs/robots.md#five-dof-tilt-coordinates): position + tilt rates Uᵀω of the tool axis.

Each check compares the analytic quantity with an independent finite difference of the forward
kinematics: the 5×5 task Jacobian [J_p; Uᵀ J_ω], J̇q̇ (task acceleration at q̈ = 0), and the tilt error
e = Uᵀ(a_d × a) of the project convention e = x − x_d (it grows like ∫Uᵀω dt away from a = a_d).
Then the HF95 placement: cond(J) ≤ 7.5 all round the circle with the tool down at (0.50, 0, 0.50).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from fsmc_lab.core.controllers.base import TaskSpaceModel
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.tasks.base import Reference
from fsmc_lab.core.tasks.circle import TOOL_DOWN

H = 1e-6


@pytest.fixture(scope="module")
def robot():
    return load_robot("arm5dof")


def configurations(robot, n: int = 6, seed: int = 1) -> list[np.ndarray]:
    """Random poses inside the joint limits (20° margin) plus the circle's start pose."""
    rng = np.random.default_rng(seed)
    margin = np.radians(20.0)
    poses = [rng.uniform(robot.q_lower + margin, robot.q_upper - margin) for _ in range(n)]
    q0, _ = make_task("circle").initial_state(robot)
    return [*poses, q0]


def tilt_velocity_fd(robot, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """Uᵀω with ω from the finite rotation log(R(q + h dq) R(q − h dq)ᵀ)/2h (world axes)."""
    _, r_plus = robot.tool_pose(q + H * dq)
    _, r_minus = robot.tool_pose(q - H * dq)
    _, rotation = robot.tool_pose(q)
    omega = pin.log3(r_plus @ r_minus.T) / (2 * H)
    return rotation[:, :2].T @ omega


def test_task_jacobian_matches_finite_differences_of_position_and_tool_rotation(robot):
    for q in configurations(robot):
        _, _, jac, _, _ = robot.task_kinematics(q, np.zeros(robot.n))
        assert jac.shape == (5, 5)
        for i in range(robot.n):
            dq = np.eye(robot.n)[i]
            p_plus, _ = robot.tool_pose(q + H * dq)
            p_minus, _ = robot.tool_pose(q - H * dq)
            np.testing.assert_allclose(jac[:3, i], (p_plus - p_minus) / (2 * H), atol=1e-7)
            np.testing.assert_allclose(jac[3:, i], tilt_velocity_fd(robot, q, dq), atol=1e-7)


def test_task_bias_jdot_qdot_matches_finite_difference_of_jacobian_times_qdot(robot):
    rng = np.random.default_rng(2)
    for q in configurations(robot):
        qd = rng.uniform(-1.0, 1.0, robot.n)
        _, _, _, bias, xdot = robot.task_kinematics(q, qd)
        # d/dt (J(q) q̇) along q(t) = q + t q̇ (q̈ = 0); U(q) moves too, and its term U̇ᵀω vanishes.
        _, _, j_plus, _, _ = robot.task_kinematics(q + H * qd, qd)
        _, _, j_minus, _, _ = robot.task_kinematics(q - H * qd, qd)
        np.testing.assert_allclose(bias, (j_plus @ qd - j_minus @ qd) / (2 * H), atol=2e-6)
        # the position part is the classical tool-point acceleration: second difference of p
        p_plus, _ = robot.tool_pose(q + 1e-4 * qd)
        p_minus, _ = robot.tool_pose(q - 1e-4 * qd)
        p0, _ = robot.tool_pose(q)
        np.testing.assert_allclose(bias[:3], (p_plus - 2 * p0 + p_minus) / 1e-8, atol=1e-5)
        _, _, jac, _, _ = robot.task_kinematics(q, qd)
        np.testing.assert_allclose(xdot, jac @ qd, atol=1e-12)


def test_tilt_error_is_x_minus_xd_and_its_rate_is_the_tilt_velocity(robot):
    """From a = a_d, e = Uᵀ(a_d × a) grows like +∫Uᵀω dt (project sign convention e = x − x_d)."""
    q0, _ = make_task("circle").initial_state(robot)
    ref = Reference()
    ref.rotation[:] = TOOL_DOWN
    model = TaskSpaceModel(robot)
    rng = np.random.default_rng(3)
    for _ in range(4):
        qd = rng.uniform(-1.0, 1.0, robot.n)
        model.evaluate(q0, qd, ref)
        np.testing.assert_allclose(model.e[3:], 0.0, atol=1e-10)  # the start pose has the tool down
        rate = model.ed[3:].copy()
        model.evaluate(q0 + H * qd, qd, ref)
        np.testing.assert_allclose(model.e[3:] / H, rate, rtol=1e-4, atol=1e-8)
    # a pure tilt δ about the tool x axis gives e = (δ, 0)
    _, rotation = robot.tool_pose(q0)
    axis = rotation[:, 2]
    delta = 1e-3
    tilted = pin.exp3(delta * rotation[:, 0]) @ rotation
    expected = rotation[:, :2].T @ np.cross(axis, tilted[:, 2])
    np.testing.assert_allclose(expected, [delta, 0.0], atol=1e-9)


def test_circle_start_pose_is_on_the_true_surface_with_the_tool_down(robot):
    task = make_task("circle")
    q0, qd0 = task.initial_state(robot)
    p, rotation = robot.tool_pose(q0)
    np.testing.assert_allclose(p, [0.55, 0.0, 0.50], atol=1e-10)
    np.testing.assert_allclose(rotation[:, 2], [0.0, 0.0, -1.0], atol=1e-10)
    assert task.surface.penetration(p)[0] == pytest.approx(0.0, abs=1e-10)
    assert np.all(qd0 == 0.0)
    assert np.all(q0 > robot.q_lower) and np.all(q0 < robot.q_upper)


def test_condition_number_stays_below_7_5_round_the_circle_with_the_tool_down(robot):
    """docs/robots.md#arm5dof: centre (0.50, 0, 0.50), r = 0.05 m, tool down: cond(J) 7.1–7.3, joint margins 15–25°."""
    task = make_task("circle")
    q, _ = task.initial_state(robot)
    conds, margins = [], []
    for theta in np.linspace(0.0, 2 * np.pi, 73):
        target = np.array([0.50 + 0.05 * np.cos(theta), 0.05 * np.sin(theta), 0.50])
        q = robot.inverse_kinematics_position(target, q, target_axis=TOOL_DOWN[:, 2])
        _, _, jac, _, _ = robot.task_kinematics(q, np.zeros(robot.n))
        conds.append(np.linalg.cond(jac))
        margins.append(np.degrees(np.minimum(q - robot.q_lower, robot.q_upper - q)).min())
    print(f"cond(J) {min(conds):.2f}–{max(conds):.2f}, joint margin ≥ {min(margins):.1f}°")
    assert max(conds) <= 7.5
    assert min(margins) >= 15.0

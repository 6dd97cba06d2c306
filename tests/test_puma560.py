"""The 6-DOF PUMA 560 as J's tilted-plane task uses it: task Jacobian, J̇q̇ and the J̇ matrix against finite
differences at the task's poses, the orientation-error sign convention, and the start-pose checks.

The finite differences are central (step 1e-6), so agreement to ~1e-8 is the truncation error, not luck.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from fsmc_lab.core.controllers.base import TaskSpaceModel
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.tasks.tilted_plane import PAPER_Q0

H = 1e-6


@pytest.fixture(scope="module")
def robot():
    return load_robot("puma560")


@pytest.fixture(scope="module")
def task():
    return make_task("tilted_plane")


@pytest.fixture(scope="module")
def circle_poses(robot, task):
    """IK poses at 12 points of the circle, on the surface, tool along n1."""
    ref = task.new_reference()
    q, _ = task.initial_state(robot)
    poses = []
    for phi in np.linspace(0.0, 2 * np.pi, 12, endpoint=False):
        point = task.center_point + task.radius * (np.cos(phi) * task.frame[:, 1] + np.sin(phi) * task.frame[:, 2])
        q = robot.inverse_kinematics_position(point, q, target_axis=ref.rotation)
        poses.append(q.copy())
    return poses


def states(poses, seed=0):
    rng = np.random.default_rng(seed)
    return [(q, rng.normal(scale=0.5, size=6)) for q in poses]


def test_task_jacobian_matches_finite_differences_of_position_and_rotation_vector(robot, circle_poses):
    for q in circle_poses:
        _, _, jac, _, _ = robot.task_kinematics(q, np.zeros(6))
        assert jac.shape == (6, 6)
        for j in range(6):
            dq = np.zeros(6)
            dq[j] = H
            p_plus, r_plus = robot.tool_pose(q + dq)
            p_minus, r_minus = robot.tool_pose(q - dq)
            np.testing.assert_allclose(jac[:3, j], (p_plus - p_minus) / (2 * H), atol=1e-8)
            # world angular velocity: log3(R(q+h) R(q−h)ᵀ) / 2h
            np.testing.assert_allclose(jac[3:, j], pin.log3(r_plus @ r_minus.T) / (2 * H), atol=1e-8)


def test_jdot_qdot_matches_finite_difference_of_task_velocity_along_the_motion(robot, circle_poses):
    for q, qd in states(circle_poses):
        _, _, _, bias, _ = robot.task_kinematics(q, qd)
        jac_plus = robot.task_kinematics(q + H * qd, np.zeros(6))[2]
        jac_minus = robot.task_kinematics(q - H * qd, np.zeros(6))[2]
        np.testing.assert_allclose(bias, (jac_plus - jac_minus) @ qd / (2 * H), atol=1e-7)


def test_jacobian_time_variation_matrix_used_by_fsmhic_matches_finite_differences(robot, circle_poses):
    """fsmhic needs J̇ times a vector other than q̇ (J̇ δq̇ with δq̇ = J⁻¹ s_s): the whole matrix must be right."""
    model, data, frame = robot.model, robot.data, robot.tool_frame
    for q, qd in states(circle_poses, seed=1):
        pin.computeJointJacobiansTimeVariation(model, data, q, qd)
        pin.updateFramePlacement(model, data, frame)
        djac = pin.getFrameJacobianTimeVariation(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
        fd = (robot.frame_jacobian(q + H * qd) - robot.frame_jacobian(q - H * qd)) / (2 * H)
        np.testing.assert_allclose(djac, fd, atol=1e-7)
        np.testing.assert_allclose(djac @ qd, robot.task_kinematics(q, qd)[3], atol=1e-12)


def test_coriolis_matrix_reproduces_nonlinear_effects(robot, circle_poses):
    model, data = robot.model, robot.data
    for q, qd in states(circle_poses, seed=2):
        coriolis = pin.computeCoriolisMatrix(model, data, q, qd).copy()
        np.testing.assert_allclose(coriolis @ qd + robot.gravity(q), robot.nonlinear_effects(q, qd), atol=1e-10)


def test_orientation_error_is_the_rotation_vector_from_desired_to_actual_in_the_task_frame(robot, task):
    """e = x − x_d on orientation: R = exp([δ]) R_d gives e[3:] = R_tᵀ δ (world δ), with the same sign as
    the angular velocity, so ė[3:] = R_tᵀ(ω − ω_d)."""
    q0, _ = task.initial_state(robot)
    ref = task.new_reference()
    task.update_reference(ref, 0.0)
    _, rotation = robot.tool_pose(q0)
    model = TaskSpaceModel(robot)
    delta = np.array([0.02, -0.01, 0.015])
    ref.rotation[:] = pin.exp3(-delta) @ rotation  # so that R = exp(δ) R_d
    model.evaluate(q0, np.zeros(6), ref)
    np.testing.assert_allclose(model.e[3:], task.frame.T @ delta, atol=1e-12)
    # The error rate is the task-frame angular velocity: check against a finite difference in time.
    qd = np.array([0.0, 0.0, 0.0, 0.3, -0.2, 0.5])
    model.evaluate(q0, qd, ref)
    rate = model.ed[3:].copy()
    model.evaluate(q0 + H * qd, np.zeros(6), ref)
    e_plus = model.e[3:].copy()
    model.evaluate(q0 - H * qd, np.zeros(6), ref)
    e_minus = model.e[3:].copy()
    # d/dt log3(R R_dᵀ) = J_l⁻¹(δ) ω: equal to ω to first order in |δ| (0.027 rad here).
    np.testing.assert_allclose((e_plus - e_minus) / (2 * H), rate, atol=0.03 * np.linalg.norm(rate))


def test_task_frame_and_desired_tool_rotation_are_proper_with_n1_into_the_30_degree_plane(task):
    for rotation in (task.frame, task.tool_rotation):
        np.testing.assert_allclose(rotation.T @ rotation, np.eye(3), atol=1e-15)
        assert np.linalg.det(rotation) == pytest.approx(1.0)
    np.testing.assert_allclose(task.frame[:, 0], [-0.5, 0.0, -math.sqrt(3) / 2], atol=1e-15)
    np.testing.assert_allclose(task.tool_rotation[:, 2], task.frame[:, 0])
    # The plane's own penetration agrees: a point 1 mm along n1 from c is 1 mm deep.
    depth, n1 = task.surface.penetration(task.center_point + 1e-3 * task.frame[:, 0])
    assert depth == pytest.approx(1e-3) and np.allclose(n1, task.frame[:, 0])


def test_start_pose_is_19mm_above_the_circle_with_the_tool_along_the_normal(robot, task):
    q0, qd0 = task.initial_state(robot)
    p, rotation = robot.tool_pose(q0)
    first, _, _ = task.path(0.0)
    np.testing.assert_allclose(p, first - 0.019 * task.frame[:, 0], atol=1e-10)
    np.testing.assert_allclose(rotation, task.tool_rotation, atol=1e-9)
    np.testing.assert_allclose(q0, [0.2749, 0.9198, -3.3387, 0.1443, -1.2332, 0.1915], atol=2e-4)  # docs/tasks.md
    assert not qd0.any()


def test_circle_is_well_conditioned_and_far_from_joint_limits(robot, circle_poses):
    """docs/tasks.md#tilted_plane checked placement: cond(J) 6.9–7.0 along the circle, every joint ≥ 18° from its limits
    (measured: 17.9° for q3 at the far side of the circle, φ = 180°; docs/tasks.md#tilted_plane rounds it)."""
    conds = [np.linalg.cond(robot.task_kinematics(q, np.zeros(6))[2]) for q in circle_poses]
    assert 6.8 < min(conds) and max(conds) < 7.2
    margins = [min(np.min(q - robot.q_lower), np.min(robot.q_upper - q)) for q in circle_poses]
    assert math.degrees(min(margins)) >= 17.5


def test_papers_initial_pose_is_refused_with_the_joints_named(robot):
    """J's q(0): q5 = 139.2° is outside ±100° for every whole turn; q3 = 143.2° is −216.8° after one turn, inside
    [−225°, 45°] less the 5° margin, so it is not named."""
    task = make_task("tilted_plane", q_initial=PAPER_Q0)
    with pytest.raises(ValueError, match=r"q5 = 139\.\d° not in \[-100°, 100°\]") as error:
        task.initial_state(robot)
    assert "q3" not in str(error.value)


def test_start_pose_is_checked_modulo_whole_turns_and_started_inside_the_limits(robot):
    task = make_task("tilted_plane")
    np.testing.assert_allclose(np.degrees(task.wrap_pose(robot, np.asarray(PAPER_Q0)))[2], 143.239 - 360.0, atol=1e-3)
    q0, _ = task.initial_state(robot)
    turned = q0 + np.array([2.0, -2.0, 0.0, 2.0, 0.0, -2.0]) * np.pi  # the same pose, joints a turn off
    assert not np.all((robot.q_lower <= turned) & (turned <= robot.q_upper))
    start, _ = make_task("tilted_plane", q_initial=turned.tolist()).initial_state(robot)
    np.testing.assert_allclose(start, q0, atol=1e-12)  # started at the in-limit angles


def test_wrist_singular_start_pose_is_refused(robot):
    q = [0.2749, 0.9198, -3.3387, 0.1443, 0.0, 0.1915]  # q5 = 0: joint 4 and 6 axes aligned
    task = make_task("tilted_plane", q_initial=q)
    with pytest.raises(ValueError, match="near a singularity"):
        task.initial_state(robot)


def test_circle_reference_derivatives_match_finite_differences(task):
    for t in (0.5, 1.2, 1.5, 1.99, 2.4, 7.3):
        p, v, a = task.path(t)
        p_plus, v_plus, _ = task.path(t + H)
        p_minus, v_minus, _ = task.path(t - H)
        np.testing.assert_allclose(v, (p_plus - p_minus) / (2 * H), atol=1e-8)
        np.testing.assert_allclose(a, (v_plus - v_minus) / (2 * H), atol=1e-7)
        # on the plane and on the circle
        assert abs(task.frame[:, 0] @ (p - task.center_point)) < 1e-15
        assert np.linalg.norm(p - task.center_point) == pytest.approx(task.radius)


def test_circle_waits_for_the_impact_then_reaches_full_speed_smoothly(task):
    assert np.linalg.norm(task.path(task.circle_start)[1]) == 0.0
    speeds = [np.linalg.norm(task.path(t)[1]) for t in np.linspace(task.circle_start, 3.0, 400)]
    assert np.all(np.diff(speeds) >= -1e-12)
    assert speeds[-1] == pytest.approx(task.radius * 2 * math.pi / task.circle_period)

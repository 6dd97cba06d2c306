"""The task-space kernels (fsmc_lab/kernels/task_space.py), the sliding-mode law on every robot
(kernels/laws.py) and the baselines' kernels (kernels/baselines.py) against their Python references.

Tolerances, and why: the kernels do the reference's arithmetic in its order except where numpy hands a small
product to BLAS/LAPACK (R_tᵀ(p − x_d), J q̇, UᵀJ_ω, R R_dᵀ, J_pᵀf, J_rᵀF, the solve of J a = b), which fuses
multiply-adds and reorders sums: those agree to a few ulps (≤ 1e-12 relative per sample here). ``log3``
is Pinocchio's arithmetic in its order; Eigen's vectorized norms and products leave ≤ 1e-13 rad. Switching
laws, fuzzy tables, the PI integral's update and its clamp are the reference's scalar arithmetic. Whole runs:
none of the runs below chatters (the loop figure K_d T is below the zero-order-hold limit 2), so those ulps stay
ulps and the force and torque series agree to ≤ 1e-9 of their largest value.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.controllers.base import TaskSpaceModel
from fsmc_lab.core.controllers.baselines import HybridPIController
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty

ks = pytest.importorskip("fsmc_lab.kernels.task_space")
from fsmc_lab.core.controllers.task_space import CompiledTaskSpace  # noqa: E402

#: (robot, task) pairs covering task_dim 3, 5 and 6.
ROBOT_TASKS = [("puma560_3link", "plane"), ("arm5dof", "circle"), ("arm5dof", "ellipse"),
               ("puma560", "tilted_plane")]


@pytest.mark.parametrize("angle", [0.0, 1e-9, 1e-5, 1e-3, 0.5, 2.0, 3.0, math.pi - 1e-3, math.pi - 1e-7, math.pi])
def test_log3_kernel_equals_pinocchio_log3(angle):
    rng = np.random.default_rng(0)
    exact = 0
    for _ in range(100):
        axis = rng.normal(size=3)
        rotation = pin.exp3(axis / np.linalg.norm(axis) * angle) + rng.normal(0.0, 1e-12, (3, 3))
        got = np.empty(3)
        ks.log3(rotation, got)
        expected = pin.log3(rotation)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-13)
        exact += np.array_equal(got, expected)
    assert exact > 50  # mostly the same bits: same branches, same order


def _perturbed_state(rng, q0, n):
    return q0 + rng.normal(0.0, 0.05, n), rng.normal(0.0, 0.3, n)


@pytest.mark.parametrize(("robot_name", "task_name"), ROBOT_TASKS)
def test_task_space_kernel_equals_task_space_model(robot_name, task_name):
    """e, ė, ẍ_d, J, J̇q̇, J q̇ and the torque map of a nominal model with friction (so −τ̂_f is exercised)."""
    rng = np.random.default_rng(1)
    robot = load_robot(robot_name)
    nominal = robot.perturbed(np.full(robot.n, 1.3), friction_modelled=True)
    task = make_task(task_name)
    ref = task.new_reference()
    reference, kernel = TaskSpaceModel(nominal), CompiledTaskSpace(nominal)
    q0, _ = task.initial_state(robot)
    m = robot.task_dim
    for _ in range(60):
        task.update_reference(ref, rng.uniform(0.0, 2.0))
        q, qd = _perturbed_state(rng, q0, robot.n)
        reference.evaluate(q, qd, ref)
        kernel.evaluate(q, qd, ref)
        state = kernel.state
        for got, expected in ((kernel.e, reference.e), (kernel.ed, reference.ed), (kernel.xdd_d, reference.xdd_d),
                              (state[ks.XDOT], reference.velocity), (state[ks.BIAS], reference.bias),
                              (state[ks.JAC:ks.JAC + m], reference.jac)):
            np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-14 * max(1.0, np.abs(expected).max()))
        command, force = rng.normal(0.0, 2.0, m), rng.normal(0.0, 10.0, 3)
        expected = reference.torque(command, force)
        kernel.command[:] = command
        got = kernel.torque(q, qd, force)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12 * np.abs(expected).max())


def test_task_torque_without_friction_model_adds_nothing_for_friction():
    """A nominal model without friction packs zeros: τ̂_f contributes −0.0, i.e. exactly nothing."""
    robot = load_robot("puma560_3link")
    nominal = robot.perturbed(np.ones(3), friction_modelled=False)
    kernel = CompiledTaskSpace(nominal)
    assert not kernel.state[ks.FRICTION:ks.FRICTION + 4].any()
    tau, force = np.array([1.0, -2.0, 3.0]), np.zeros(3)
    kernel.state[ks.QD] = (0.4, -0.2, 0.1)
    kernel.state[ks.JAC:ks.JAC + 3] = np.eye(3)
    out = tau.copy()
    ks.task_torque(out, kernel.state, force)
    assert np.array_equal(out, tau)
    with_friction = CompiledTaskSpace(robot)  # the plant's own model: friction modelled
    with_friction.state[ks.QD] = kernel.state[ks.QD]
    with_friction.state[ks.JAC:ks.JAC + 3] = np.eye(3)
    out = tau.copy()
    ks.task_torque(out, with_friction.state, force)
    np.testing.assert_array_equal(out, tau - robot.friction_torque(kernel.state[ks.QD]))


@pytest.mark.parametrize("n", [3, 5, 6])
def test_solve_kernel_equals_numpy_solve(n):
    rng = np.random.default_rng(2)
    for _ in range(100):
        jac, rhs = rng.normal(size=(n, n)), rng.normal(size=n)
        out = np.empty(n)
        ks.solve_small(jac, rhs, out)
        np.testing.assert_allclose(out, np.linalg.solve(jac, rhs), rtol=1e-9, atol=1e-12)


def test_task_space_kernel_refuses_a_non_square_task():
    robot = load_robot("puma560")
    robot.task_dim = 3  # 6 joints, 3 task rows: no square Jacobian
    with pytest.raises(ValueError, match="no task-space kernel for task_dim=3 with 6 joints"):
        CompiledTaskSpace(robot)


def _random_inputs(rng, task, ref, q0, n):
    t = rng.uniform(0.0, 3.0)
    task.update_reference(ref, t)
    q, qd = q0 + rng.normal(0.0, 1e-3, n), rng.normal(0.0, 0.05, n)
    return t, q, qd, np.array([rng.uniform(0.0, 15.0), *rng.normal(0.0, 0.5, 2)])


@pytest.mark.parametrize(("robot_name", "task_name"), ROBOT_TASKS[1:] + [("puma560", "plane")])
@pytest.mark.parametrize("name", ["smc", "fsmc1", "fsmc2", "fsmc2_literal"])
def test_compiled_sliding_mode_step_equals_controller_step_on_5_and_6_dof(name, robot_name, task_name):
    rng = np.random.default_rng(3)
    robot, task, uncertainty = load_robot(robot_name), make_task(task_name), make_uncertainty("mass30")
    reference = make_controller(name, robot, uncertainty, task=task)
    compiled = make_controller(name, robot, uncertainty, task=task)
    step = compiled.compiled_step()
    assert step is not None
    ref = task.new_reference(uncertainty)
    q0, _ = task.initial_state(robot)
    for _ in range(40):
        t, q, qd, force = _random_inputs(rng, task, ref, q0, robot.n)
        expected = reference.step(t, q, qd, force, ref)
        got = step(t, q, qd, force, ref)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12 * np.abs(expected).max())
        assert compiled.signals.shape == reference.signals.shape == (2 * robot.task_dim,)
        np.testing.assert_allclose(compiled.signals, reference.signals, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(compiled.task.e, reference.task.e, rtol=1e-12, atol=1e-16)


@pytest.mark.parametrize(("robot_name", "task_name"), ROBOT_TASKS)
@pytest.mark.parametrize("name", ["hybrid_pi", "impedance"])
def test_compiled_baseline_step_equals_controller_step(name, robot_name, task_name):
    """Per sample, and for hybrid_pi the integral the kernel steps, over a sequence of samples."""
    rng = np.random.default_rng(4)
    robot, task, uncertainty = load_robot(robot_name), make_task(task_name), make_uncertainty("mass30")
    reference = make_controller(name, robot, uncertainty, task=task)
    compiled = make_controller(name, robot, uncertainty, task=task)
    step = compiled.compiled_step()
    assert step is not None
    ref = task.new_reference(uncertainty)
    q0, _ = task.initial_state(robot)
    for _ in range(60):
        t, q, qd, force = _random_inputs(rng, task, ref, q0, robot.n)
        expected = reference.step(t, q, qd, force, ref)
        got = step(t, q, qd, force, ref)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12 * np.abs(expected).max())
        np.testing.assert_allclose(compiled.signals, reference.signals, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(compiled.task.e, reference.task.e, rtol=1e-12, atol=1e-16)
        if name == "hybrid_pi":
            assert compiled.integral == pytest.approx(reference.integral, rel=1e-12, abs=1e-12)
    if name == "hybrid_pi":
        assert abs(compiled.integral) > 1.0  # the integral moved
        compiled.reset()  # reset() clears the kernel's state: the next sample starts from 0 again
        reference.reset()
        assert compiled.integral == 0.0 and not compiled.signals.any()
        t, q, qd, force = _random_inputs(rng, task, ref, q0, robot.n)
        np.testing.assert_allclose(step(t, q, qd, force, ref), reference.step(t, q, qd, force, ref), rtol=1e-12)
        assert compiled.signals[0] == 0.0 and compiled.integral == pytest.approx(reference.integral, rel=1e-12)


def test_baseline_kernel_is_none_for_a_subclass():
    class Custom(HybridPIController):
        pass

    robot = load_robot("puma560_3link")
    controller = Custom(robot, [0, 1, 1], 1000.0, 10.0, 1.0, 10.0, 100.0, 50.0, 0.5e-3)
    assert controller.compiled_step() is None


def _run(controller: str, task_name: str, backend: str, duration: float):
    task = make_task(task_name, duration=duration)
    robot, uncertainty = load_robot(task.default_robot), make_uncertainty("mass30")
    ctrl = make_controller(controller, robot, uncertainty, task=task)
    return simulate(robot, task, ctrl, uncertainty, SimConfig(backend=backend))


@pytest.mark.slow
@pytest.mark.parametrize(("controller", "task_name", "duration"), [
    *[(c, t, 0.25) for c in ("smc", "fsmc1", "fsmc2") for t in ("plane", "circle", "ellipse", "tilted_plane")],
    ("hybrid_pi", "plane", 0.3),
    # impedance's softer normal spring first touches the plane at t ≈ 1.0 s: run past the impact
    ("impedance", "plane", 1.1)])
def test_fast_run_with_compiled_law_equals_python_run(controller, task_name, duration):
    """Force and torque series within 1e-9 of their largest value, with the compiled law in the loop."""
    python, fast = _run(controller, task_name, "python", duration), _run(controller, task_name, "fast", duration)
    assert python.status == fast.status == "ok"
    assert fast.info["law_backend"] == "compiled" and python.info["law_backend"] == "python"
    table, got = python.timeseries, fast.timeseries
    columns = [c for c in table.columns if c == "f_n" or c.startswith("tau_")]
    assert len(columns) == 1 + 2 * load_robot(make_task(task_name).default_robot).n  # f_n, τ applied and demanded
    assert table["f_n"].max() > 1.0  # in contact
    for column in columns:
        values = table[column].to_numpy()
        assert np.abs(got[column].to_numpy() - values).max() <= 1e-9 * np.abs(values).max(), column


def test_lu_factor_and_lu_solve_give_solve_smalls_floats():
    """fsmhic factors J once for its two solves: each solution is bit for bit solve_small's (the same
    multipliers and U, each row meeting them in the same order; the swaps only relabel rows), pivoting
    included (scaled and permuted matrices make every pivot order occur)."""
    from fsmc_lab.kernels.task_space import lu_factor, lu_solve, solve_small

    rng = np.random.default_rng(3)
    for _ in range(2000):
        n = int(rng.choice([3, 5, 6]))
        jac = rng.normal(size=(n, n)) * rng.choice([1e-3, 1.0, 1e3]) * rng.uniform(0.1, 10.0, n)[:, None]
        lu, pivots = np.empty((n, n)), np.empty(n)
        lu_factor(jac, lu, pivots)
        for rhs in rng.normal(size=(2, n)):
            expected, got = np.empty(n), np.empty(n)
            solve_small(jac, rhs, expected)
            lu_solve(lu, pivots, rhs, got)
            assert np.array_equal(got, expected)

"""The adaptive-law kernels (fsmc_lab/kernels/adaptive.py) against their readable Python references: the
decentralized fuzzy compensator (:class:`DecentralizedFuzzyCompensator`) and the afhc / afcf laws.

Bit for bit where the kernel does the reference's scalar arithmetic in the same order: locate, the four basis
products f_s = Θᵀξ, the dead zone, the update Θ += Tγ s_Δ ξ, the slope projection and ∂f_s/∂s. The laws agree
to rounding only: the reference's 3-vector dot products, frame rotations, J q̇, the tilt rows UᵀJ_ω and Jᵀf go
through BLAS (fused multiply-adds, reordered sums), the kernels' through hand loops — a few ulps per sample.
The 10 ms slope bounds and loop figure use another algorithm than numpy's (Ĥ⁻¹ from a Cholesky factor of M̂,
the eigenvalue of a symmetric similar matrix by Jacobi rotations, against numpy's inv, solve and eig):
equal to ~1e-11 relative or better.
Whole runs: afhc on the circle and afcf on the ellipse do not chatter in their first 0.25 s (loop figure
below 1, under the zero-order-hold limit 2), so those ulps stay ulps through the adaptation (Θ, k̂_e integrate
them): force and torque series and the learned Θ within 1e-9 relative to their largest value. afhc on the
ellipse is compared over its first 0.11 s only: at ≈ 0.115 s k̂_e leaves its floor σ and the estimation loop
(γ1 = 2e7) amplifies differences ~1e8-fold within 40 ms before it settles — the Python law in the fast plant
departs from the python backend there by 3e-7 of the largest torque too, so it is the closed loop's
sensitivity, not the kernel's.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.controllers.adaptive_compiled import load_slope_bounds, pack_compensator
from fsmc_lab.core.controllers.afhc import AFHC_DEFAULTS
from fsmc_lab.core.controllers.fuzzy_compensator import (
    DecentralizedFuzzyCompensator,
    build_compensator,
    merged_params,
    uniform_cores,
)
from fsmc_lab.core.controllers.task_space import CompiledTaskSpace
from fsmc_lab.core.fuzzy import deadzone
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty

ka = pytest.importorskip("fsmc_lab.kernels.adaptive")

PERIOD = 0.5e-3


def _compensator(**params) -> DecentralizedFuzzyCompensator:
    """afhc's default compensator (5 axes: three position tables, two tilt tables, 21 × 21 rules each)."""
    p, rotation = merged_params("afhc", params, AFHC_DEFAULTS)
    return build_compensator(5, p, rotation)


def _draw(rng, cores: np.ndarray) -> float:
    """An input inside or beyond the universe of ``cores``, now and then exactly on a core or an edge."""
    if rng.random() < 0.2:
        return float(rng.choice(cores))
    span = cores[-1] - cores[0]
    return float(rng.uniform(cores[0] - 0.2 * span, cores[-1] + 0.2 * span))


def _inputs(rng, comp) -> tuple[np.ndarray, np.ndarray]:
    x = np.array([_draw(rng, t.partition_x.cores) for t in comp.tables])
    s = np.array([_draw(rng, t.partition_s.cores) for t in comp.tables])
    return x, s


def _kernel_arrays(comp):
    """A copy of the compensator's packed arrays (theta, tables) and the kernel's scratch."""
    theta, tables = pack_compensator(comp)
    return theta.copy(), tables, np.zeros((4, comp.m)), np.zeros(comp.m)


# ------------------------------------------------------------------------------------------- compensator
def test_compensator_tables_share_one_theta_array_that_reset_clears():
    comp = _compensator()
    assert comp.theta.shape == (5, 21, 21)
    for j, table in enumerate(comp.tables):
        assert np.shares_memory(table.theta, comp.theta) and table.theta is not comp.theta
        table.theta[3, 4] = j + 1.0
    assert [comp.theta[j, 3, 4] for j in range(5)] == [1.0, 2.0, 3.0, 4.0, 5.0]
    comp.reset()
    assert not comp.theta.any()
    # tables of different sizes keep their own arrays, and then there is no kernel to learn into them
    mixed = DecentralizedFuzzyCompensator([uniform_cores(-1, 1, 5), uniform_cores(-1, 1, 7)],
                                          [uniform_cores(-1, 1, 5)] * 2, [1.0, 1.0], [0.0, 0.0], [0.0, 0.0])
    assert mixed.theta is None


def test_deadzone_kernel_equals_fuzzy_deadzone_bit_for_bit():
    rng = np.random.default_rng(10)
    for _ in range(500):
        lower, upper = -rng.uniform(0.0, 1e-3), rng.uniform(0.0, 1e-3)
        s = rng.choice([lower, upper, 0.0, rng.normal(0.0, 2e-3)])
        assert ka.deadzone(s, lower, upper) == deadzone(s, lower, upper)


def test_compensator_evaluate_kernel_equals_python_bit_for_bit():
    rng = np.random.default_rng(11)
    comp = _compensator()
    comp.theta[:] = rng.uniform(-50.0, 50.0, comp.theta.shape)
    theta, tables, located, out = _kernel_arrays(comp)
    for _ in range(400):
        x, s = _inputs(rng, comp)
        expected = comp.evaluate(x, s).copy()
        ka.compensator_evaluate(theta, tables, x, s, located, out)
        assert np.array_equal(out, expected)
        for j, table in enumerate(comp.tables):  # the same firing cells and memberships as the table keeps
            assert tuple(located[:, j]) == table._last


@pytest.mark.parametrize("bounded", [False, True], ids=["unbounded", "slope_bound"])
def test_compensator_adapt_kernel_equals_python_bit_for_bit(bounded):
    """Dead zone, the update on the four firing cells and (bounded) the projection onto ∂f/∂s ≤ bound."""
    rng = np.random.default_rng(12)
    comp = _compensator()
    comp.theta[:] = rng.uniform(-50.0, 50.0, comp.theta.shape)
    theta, tables, located, out = _kernel_arrays(comp)
    projected = 0
    for _ in range(400):
        bounds = list(rng.uniform(0.0, 3000.0, comp.m)) if bounded else None
        comp.set_slope_bounds(bounds)
        load_slope_bounds(tables, comp.slope_bounds())
        x, s = _inputs(rng, comp)
        before = comp.theta.copy()
        comp.evaluate(x, s)
        comp.adapt(s, PERIOD)
        ka.compensator_evaluate(theta, tables, x, s, located, out)
        ka.compensator_adapt(theta, tables, located, s, PERIOD)
        assert np.array_equal(theta, comp.theta)
        moved = np.count_nonzero(comp.theta != before, axis=(1, 2))
        projected += int(np.count_nonzero(moved > 4))  # axes where cells beyond the four firing ones moved
    assert (projected > 20) if bounded else (projected == 0)


def test_compensator_s_slopes_kernel_equals_python_bit_for_bit():
    rng = np.random.default_rng(13)
    comp = _compensator()
    comp.theta[:] = rng.uniform(-50.0, 50.0, comp.theta.shape)
    theta, tables, _, out = _kernel_arrays(comp)
    flat = 0
    for _ in range(400):
        x, s = _inputs(rng, comp)
        ka.compensator_s_slopes(theta, tables, x, s, out)
        expected = comp.s_slopes(x, s)
        assert np.array_equal(out, expected)
        flat += int(np.count_nonzero(expected == 0.0))
    assert flat > 100  # inputs beyond the s universe: flat


# ------------------------------------------------------------------------------------------- 10 ms sampling
def _spd(rng, m: int) -> np.ndarray:
    a = rng.normal(size=(m, m)) * rng.uniform(0.1, 10.0, m)
    return a @ a.T + 0.1 * np.eye(m)


def _rotation(rng) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    return q * np.sign(np.diag(r))


def test_largest_mode_equals_numpy_eig_of_the_loop_matrix():
    """λ_max(Ĥ⁻¹D) and its eigenvector's largest component, Ĥ⁻¹ positive definite, D symmetric (negative
    learned slopes included): to ~1e-14, where numpy's eig (LAPACK dgeev) is the reference."""
    rng = np.random.default_rng(15)
    for _ in range(300):
        inverse, damping = _spd(rng, 5), rng.normal(0.0, 1.0, (5, 5))
        damping = damping + damping.T
        values, vectors = np.linalg.eig(inverse @ damping)
        worst = int(np.argmax(values.real))
        vec = np.empty(5)
        got = ka.largest_mode(inverse, damping, vec)
        assert abs(values[worst].imag) <= 1e-9 * abs(values).max()  # real, as the similarity says
        assert got == pytest.approx(values[worst].real, rel=1e-11, abs=1e-12 * abs(values).max())
        assert int(np.argmax(np.abs(vec))) == int(np.argmax(np.abs(vectors[:, worst])))


def test_task_inertia_inverse_equals_inverse_of_the_controllers_task_inertia():
    rng = np.random.default_rng(16)
    robot, task, uncertainty, controller, _ = _pair("afhc", "circle")
    space = CompiledTaskSpace(controller.model)
    ref = task.new_reference(uncertainty)
    q0, _ = task.initial_state(robot)
    for k in range(50):
        q, qd = q0 + rng.normal(0.0, 0.05, 5), rng.normal(0.0, 0.1, 5)
        task.update_reference(ref, 0.01 * k)
        space.evaluate(q, qd, ref)
        mass = pin.crba(space.model, space.data, q)
        got = np.empty((5, 5))
        ka.task_inertia_inverse(space.state, mass, ref.frame, got)
        expected = np.linalg.inv(controller._sampling_inertia(q, qd, ref.frame))
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12 * np.abs(expected).max())


@pytest.mark.parametrize("mode", ["axis", "coupled"])
@pytest.mark.parametrize("world", [False, True], ids=["task_axes", "world_axes"])
def test_slope_bounds_kernel_equals_sampling_slope_bounds(mode, world):
    """The bounds in the compensator's axes P (afcf world: R_t on the position block), against
    sampling_slope_bounds(P Ĥ_t Pᵀ, diag(P diag(base) Pᵀ)) as afcf calls it."""
    from fsmc_lab.core.controllers.fuzzy_compensator import sampling_slope_bounds

    rng = np.random.default_rng(17)
    work = np.zeros((ka.ROWS, 20))
    work[ka.SETTINGS, ka.PERIOD], work[ka.SETTINGS, ka.FRACTION] = PERIOD, 0.7
    work[ka.SETTINGS, ka.SLOPE_BOUND], work[ka.SETTINGS, ka.WORLD] = ka.SLOPE_BOUND_MODES[mode], world
    tables = np.zeros((5, 4, 21))
    for _ in range(100):
        inertia, frame = _spd(rng, 5), _rotation(rng)
        base = rng.uniform(0.0, 3000.0, 5)
        axes = ka.compensator_axes(work, frame, 5)
        assert np.array_equal(axes[:3, :3], frame if world else np.eye(3))
        ka.slope_bounds_at(work, tables, np.linalg.inv(inertia), axes, base)
        expected = sampling_slope_bounds(axes @ inertia @ axes.T, np.diag(axes @ np.diag(base) @ axes.T), PERIOD, 0.7,
                                         coupled=mode == "coupled")
        np.testing.assert_allclose(tables[:, ka.AXIS, ka.SLOPE_MAX], expected, rtol=1e-10,
                                   atol=1e-10 * np.abs(expected).max())
        assert (tables[:, ka.AXIS, ka.BOUNDED] == 1.0).all()


# ------------------------------------------------------------------------------------------- the laws
def _pair(controller: str, task_name: str, **params):
    task = make_task(task_name)
    robot, uncertainty = load_robot(task.default_robot), make_uncertainty("mass30")
    reference = make_controller(controller, robot, uncertainty, task=task, **params)
    compiled = make_controller(controller, robot, uncertainty, task=task, **params)
    return robot, task, uncertainty, reference, compiled


@pytest.mark.parametrize(("controller", "task_name", "params"), [
    ("afhc", "circle", {}), ("afhc", "circle", {"slope_bound": "none"}), ("afhc", "circle", {"fuzzy": False}),
    ("afcf", "ellipse", {}), ("afcf", "ellipse", {"compensator_frame": "task", "slope_bound": "coupled"}),
    ("afcf", "plane", {}), ("afcf", "tilted_plane", {}),
    ("afcf", "tilted_plane", {"compensator_frame": "task", "slope_bound": "coupled"})],
    ids=["afhc", "afhc_unbounded", "afhc_pd_only", "afcf", "afcf_task_frame", "afcf_3dof", "afcf_6dof",
         "afcf_6dof_task_frame"])
def test_compiled_adaptive_step_equals_controller_step(controller, task_name, params):
    """45 samples at random states near the start pose: both 10 ms samples (slope bounds, loop figure) and
    the ones in between; torque, signals, Θ and k̂_e after each."""
    rng = np.random.default_rng(14)
    robot, task, uncertainty, reference, compiled = _pair(controller, task_name, **params)
    step = compiled.compiled_step()
    assert step is not None
    reference.reset()
    compiled.reset()
    ref = task.new_reference(uncertainty)
    q0, _ = task.initial_state(robot)
    n = len(q0)
    for k in range(45):
        t = k * PERIOD
        q, qd = q0 + rng.normal(0.0, 2e-3, n), rng.normal(0.0, 0.05, n)
        force = np.array([rng.uniform(0.0, 30.0), *rng.normal(0.0, 2.0, 2)])
        task.update_reference(ref, t, robot.tool_pose(q)[0], force)
        expected = reference.step(t, q, qd, force, ref)
        got = step(t, q, qd, force, ref)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-11 * np.abs(expected).max())
        np.testing.assert_allclose(compiled.signals, reference.signals, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(compiled.task.e, reference.task.e, rtol=0, atol=1e-14)
        if reference.compensator is not None:
            theta = reference.compensator.theta
            np.testing.assert_allclose(compiled.compensator.theta, theta, rtol=0, atol=1e-11 * np.abs(theta).max())
            bounds = reference.compensator.slope_bounds()  # None: unbounded (approx(None) is an error)
            if bounds is None:
                assert compiled.compensator.slope_bounds() is None
            else:
                assert compiled.compensator.slope_bounds() == pytest.approx(bounds, rel=1e-12)
        if controller == "afhc":
            assert compiled.ke_hat == pytest.approx(reference.ke_hat, rel=1e-12)
            assert compiled.xi_hat == pytest.approx(reference.xi_hat, rel=1e-12, abs=1e-15)
    if reference.compensator is not None:
        assert np.abs(reference.compensator.theta).max() > 0.0  # it learned


def test_afcf_has_a_kernel_on_every_arm():
    uncertainty = make_uncertainty("mass30")  # (afhc builds on the 5-DOF arm only)
    for robot, m in (("puma560", 6), ("puma560_3link", 3), ("arm5dof", 5)):
        afcf = make_controller("afcf", load_robot(robot), uncertainty, task=make_task("plane"))
        assert afcf.m == m and afcf.compiled_step() is not None


def _run(controller: str, task_name: str, backend: str, duration: float = 0.25, **params):
    task = make_task(task_name, duration=duration)
    robot, uncertainty = load_robot(task.default_robot), make_uncertainty("mass30")
    ctrl = make_controller(controller, robot, uncertainty, task=task, **params)
    return simulate(robot, task, ctrl, uncertainty, SimConfig(backend=backend)), ctrl


def _close(got: np.ndarray, expected: np.ndarray, rel: float = 1e-9) -> bool:
    return float(np.abs(got - expected).max()) <= rel * float(np.abs(expected).max())


@pytest.mark.slow
@pytest.mark.parametrize(("controller", "task_name", "duration", "slope_bound"), [
    *((c, t, d, b) for c, t, d in [("afhc", "circle", 0.25), ("afhc", "ellipse", 0.11), ("afcf", "ellipse", 0.25),
                                   ("afcf", "tilted_plane", 0.25)] for b in ("default", "none")),
    ("afcf", "plane", 0.25, "default")])  # unbounded on the 3-link plane it chatters (figure 5.5): ulps grow
def test_fast_adaptive_run_equals_python_run(controller, task_name, duration, slope_bound):
    """Force and torque series, the learned Θ and (afhc) the stiffness estimate within 1e-9 relative (afhc on
    the ellipse: before k̂_e leaves its floor, module docstring)."""
    params = {} if slope_bound == "default" else {"slope_bound": "none"}
    (python, ctrl_py), (fast, ctrl_fast) = (_run(controller, task_name, backend, duration, **params)
                                            for backend in ("python", "fast"))
    assert python.status == fast.status == "ok"
    assert fast.info["law_backend"] == "compiled" and python.info["law_backend"] == "python"
    table_py, table_fast = python.timeseries, fast.timeseries
    assert table_py["f_n"].max() > 1.0  # in contact
    assert python.metrics["zoh_figure_max"] < 2.0  # no chattering: the ulps stay ulps
    for column in ["f_n", *(c for c in table_py.columns if c.startswith(("tau_", "ctrl_fs_")))]:
        assert _close(table_fast[column].to_numpy(), table_py[column].to_numpy()), column
    assert _close(ctrl_fast.compensator.theta, ctrl_py.compensator.theta)
    assert (ctrl_fast.compensator.slope_bounds() is None) == (slope_bound == "none")
    assert fast.metrics["learned_slope_max"] == pytest.approx(python.metrics["learned_slope_max"], rel=1e-9)
    if controller == "afhc":
        assert _close(table_fast["ctrl_ke_hat"].to_numpy(), table_py["ctrl_ke_hat"].to_numpy())
        assert ctrl_fast.ke_hat == pytest.approx(ctrl_py.ke_hat, rel=1e-9)


@pytest.mark.slow
def test_slope_bound_acts_in_the_compiled_afhc_run():
    """On the circle the bound caps a learned slope within 0.25 s (so the bounded run above tests the
    projection inside the loop, not only an unused branch)."""
    bounded, unbounded = _run("afhc", "circle", "fast")[0], _run("afhc", "circle", "fast", slope_bound="none")[0]
    capped = np.less(bounded.metrics["learned_slope_max"], np.subtract(unbounded.metrics["learned_slope_max"], 1.0))
    assert capped.any()


def test_compiled_run_resets_and_reruns_bit_for_bit():
    """reset() after a compiled run: Θ = 0, k̂_e unset, and the same controller reruns to the same series."""
    first, ctrl = _run("afhc", "circle", "fast", duration=0.05)
    assert first.info["law_backend"] == "compiled" and ctrl.compensator.theta.any()
    ctrl.reset()
    assert not ctrl.compensator.theta.any() and ctrl.ke_hat is None and ctrl.xi_hat == 0.0
    task = make_task("circle", duration=0.05)
    robot, uncertainty = load_robot(task.default_robot), make_uncertainty("mass30")
    second = simulate(robot, task, ctrl, uncertainty, SimConfig(backend="fast"))
    assert first.timeseries.equals(second.timeseries)

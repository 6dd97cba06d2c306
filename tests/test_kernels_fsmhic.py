"""The fsmhic law kernel (fsmc_lab/kernels/fsmhic.py) against its readable reference, FsmhicController.step.

The kernel does the reference's elementwise arithmetic in its order (errors, J eqs. 18–20, the compensator
J eq. 19, the ṡ_s filter, the fuzzy Table 1 and sign reaching laws); the gain matrices are diagonal, so
their products are exact in any order. What differs is rounding only: the frame rotations, the solves of
J a = b, J̇q̇ (formed as J̇·q̇ where the reference asks Pinocchio for the classical acceleration) and the
transposed products are hand loops where numpy calls BLAS/LAPACK, and cond(J) is a Jacobi SVD instead of
LAPACK's. So single samples agree to ~1e-14 relative, and whole runs that do not chatter to ≤ 1e-9 relative
to each series' largest value (measured: ≤ 1e-11 over 0.3 s).
"""

from __future__ import annotations

import numpy as np
import pytest

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty

kh = pytest.importorskip("fsmc_lab.kernels.fsmhic")

#: (robot, task, controller parameters): every task dimension, the three reaching laws, the robust term, z(0) = 0
#: and e_f zeroed on the position axes.
STEP_CASES = [
    ("puma560", "tilted_plane", {}),
    ("puma560", "tilted_plane", {"reaching": "sign"}),
    ("puma560", "tilted_plane", {"robust_gain": 1.0, "robust_bound": [0.1] * 6}),
    ("puma560", "tilted_plane", {"z_initial": "zero", "tangential_force_error": False}),
    ("puma560", "tilted_plane", {"reaching": "saturation", "boundary_layer": [0.05] * 6}),
    ("puma560", "tilted_plane", {"reaching": "saturation", "boundary_layer": 0.02, "robust_gain": 1.0,
                                 "robust_bound": [0.1] * 6}),
    ("puma560_3link", "plane", {"reaching": "saturation", "boundary_layer": 0.01}),
    ("puma560_3link", "plane", {}),
    ("puma560_3link", "plane", {"robust_gain": 0.5, "reaching": "sign"}),
    ("arm5dof", "plane", {"robust_gain": 1.0}),
]


def _pair(robot_name, task_name, params, with_task=True):
    robot, task, uncertainty = load_robot(robot_name), make_task(task_name), make_uncertainty("mass30")
    build = dict(task=task if with_task else None, control_period=1e-3, **params)
    return robot, task, uncertainty, make_controller("fsmhic", robot, uncertainty, **build), \
        make_controller("fsmhic", robot, uncertainty, **build)


def _relative(got, expected):
    return np.abs(np.asarray(got) - expected).max() / max(np.abs(expected).max(), 1e-300)


@pytest.mark.parametrize(("robot_name", "task_name", "params"), STEP_CASES,
                         ids=[f"{r}-{t}-{'-'.join(p) or 'default'}" for r, t, p in STEP_CASES])
def test_compiled_fsmhic_step_equals_controller_step_on_random_states(robot_name, task_name, params):
    """A sequence of samples at random states near q0 (the compensator, ṡ_s filter and z(0) carried from
    sample to sample): τ, the signals (s_s, E τ_fs, z, cond J), z, ṡ_s and e agree to rounding."""
    robot, task, uncertainty, reference, compiled_controller = _pair(robot_name, task_name, params)
    step = compiled_controller.compiled_step()
    assert step is not None
    reference.reset()
    compiled_controller.reset()
    rng = np.random.default_rng(3)
    ref = task.new_reference(uncertainty)
    q0, _ = task.initial_state(robot)
    for k in range(30):
        t = k * 1e-3
        task.update_reference(ref, t)
        q, qd = q0 + rng.normal(0.0, 1e-3, robot.n), rng.normal(0.0, 0.05, robot.n)
        force = np.array([rng.uniform(0.0, 15.0), *rng.normal(0.0, 0.5, 2)])
        expected = reference.step(t, q.copy(), qd.copy(), force, ref)
        got = step(t, q, qd, force, ref)
        assert _relative(got, expected) < 1e-12
        assert _relative(compiled_controller.signals, reference.signals) < 1e-12
        assert _relative(compiled_controller.z, reference.z) < 1e-12
        assert _relative(compiled_controller.sdot, reference.sdot) < 1e-11 or k == 0
        assert _relative(compiled_controller.task.e, reference.task.e) < 1e-12
    assert compiled_controller.started and np.abs(compiled_controller.sdot).max() > 0.0


def test_compiled_fsmhic_without_a_task_sets_the_model_scales_at_the_first_sample_and_after_reset():
    """Built without a task, D and σ̇ come from the first sample's pose; reset() clears them and the next
    first sample sets them again (as the Python law does)."""
    robot, task, uncertainty, reference, compiled_controller = _pair("puma560", "tilted_plane", {}, with_task=False)
    step = compiled_controller.compiled_step()
    ref = task.new_reference(uncertainty)
    task.update_reference(ref, 0.0)
    q0, _ = task.initial_state(robot)
    for q in (q0, q0 + 0.01):
        reference.reset()
        compiled_controller.reset()
        assert compiled_controller.sliding_damping is None
        qd, force = np.full(robot.n, 0.02), np.array([3.0, 0.1, -0.2])
        expected = reference.step(0.0, q.copy(), qd.copy(), force, ref)
        got = step(0.0, q, qd, force, ref)
        np.testing.assert_array_equal(compiled_controller.sliding_damping, reference.sliding_damping)
        assert _relative(got, expected) < 1e-12


def test_controller_state_arrays_are_the_kernels_and_reset_clears_them():
    """z, ṡ_s, the previous s_s and the signals the controller exposes are the kernel's arrays (updated in
    place); reset() returns them to zero and the next sample starts again from z(0)."""
    robot, task, uncertainty, _, controller = _pair("puma560", "tilted_plane", {})
    step = controller.compiled_step()
    law = step.__self__.law
    ref = task.new_reference(uncertainty)
    q0, _ = task.initial_state(robot)
    for k in range(3):
        task.update_reference(ref, k * 1e-3)
        step(k * 1e-3, q0, np.full(robot.n, 0.01 * k), np.zeros(3), ref)
    assert np.shares_memory(controller.z, law) and np.shares_memory(controller.signals, law)
    assert np.shares_memory(controller.sdot, law) and np.shares_memory(controller.s_prev, law)
    assert controller.z.any() and controller.sdot.any() and controller.signals[-1] > 1.0  # cond J
    controller.reset()
    assert not controller.z.any() and not controller.sdot.any() and not controller.signals.any()
    task.update_reference(ref, 0.0)
    step(0.0, q0, np.zeros(robot.n), np.zeros(3), ref)
    assert not controller.sdot.any()  # no difference at a first sample


def test_jacobian_condition_kernel_equals_numpy_cond():
    rng = np.random.default_rng(5)
    for _ in range(300):
        n = int(rng.choice([3, 5, 6]))
        u, _, vt = np.linalg.svd(rng.normal(size=(n, n)))
        jac = u @ np.diag(np.logspace(0.0, rng.uniform(0.0, 3.0), n)) @ vt
        assert kh.jacobian_condition(jac) == pytest.approx(np.linalg.cond(jac), rel=1e-12)
    assert kh.jacobian_condition(np.diag([1.0, 0.0, 2.0])) == np.inf


def test_tracked_jacobian_condition_follows_a_moving_jacobian_as_numpy_cond_does():
    """The tracked SVD (sweeps from the last call's right singular vectors) along a smooth path of J, as a run
    samples it: cond equals numpy's to 1e-12 relative at every step, V stays orthogonal, and J moving by a
    large step (V no longer near the answer) still converges. The bound: the Jacobi SVD's singular values are
    relatively accurate to a few ulps per sweep whatever cond(J); LAPACK's σ_min is accurate to ≈ n ε σ_max,
    so ≈ 3e-13 relative at the path's worst cond(J) ≈ 210 (6 × 2.2e-16 × 210), on any CPU (no fused
    multiply-adds in numba's kernels; OpenBLAS's may differ by the same order); measured ≤ 1e-14."""
    rng = np.random.default_rng(11)
    for n in (3, 5, 6):
        u0, _, vt0 = np.linalg.svd(rng.normal(size=(n, n)))
        a, b = rng.normal(size=(n, n)), rng.normal(size=(n, n))
        basis = np.eye(n)
        for k in range(400):
            t = 1e-3 * k
            jac = (u0 @ np.diag(np.logspace(0.0, 1.5, n)) @ vt0) + np.sin(3.0 * t) * a + np.cos(2.0 * t) * b * 0.5
            if k == 200:
                jac = rng.normal(size=(n, n))  # a jump: the tracked start is then no better than I
            got = kh.jacobian_condition_tracked(jac, basis, np.empty((n, n)), np.empty(n))
            assert got == pytest.approx(np.linalg.cond(jac), rel=1e-12)
            assert np.abs(basis.T @ basis - np.eye(n)).max() < 1e-12


def test_compiled_law_is_none_for_a_subclass():
    robot, uncertainty = load_robot("puma560_3link"), make_uncertainty("mass30")
    controller = make_controller("fsmhic", robot, uncertainty, task=make_task("plane"))
    assert controller.compiled_step() is not None

    class Subclass(type(controller)):
        pass

    controller.__class__ = Subclass  # a subclass may change the law: it runs in Python
    assert controller.compiled_step() is None


def _run(task_name: str, backend: str, duration: float, **params):
    task = make_task(task_name, duration=duration)
    robot, uncertainty = load_robot(task.default_robot), make_uncertainty("mass30")
    controller = make_controller("fsmhic", robot, uncertainty, task=task, **params)
    return simulate(robot, task, controller, uncertainty, SimConfig(backend=backend))


RUN_CASES = [("tilted_plane", {}), ("tilted_plane", {"reaching": "sign"}), ("tilted_plane", {"robust_gain": 1.0}),
             ("tilted_plane", {"reaching": "saturation"}),
             ("tilted_plane", {"reaching": "saturation", "robust_gain": 1.0, "robust_bound": [0.5] * 6}),
             ("plane", {}), ("plane", {"reaching": "sign"})]


@pytest.mark.slow
@pytest.mark.parametrize(("task_name", "params"), RUN_CASES,
                         ids=[f"{t}-{'-'.join(f'{k}={v}' for k, v in p.items()) or 'default'}" for t, p in RUN_CASES])
def test_fast_fsmhic_run_equals_python_run(task_name, params):
    """0.3 s runs (tilted_plane: the approach and the impact at ≈ 0.29 s; plane: the 3-link arm pressing
    with the force ramp): force, torque and signal series within 1e-9 of their largest value, the law
    compiled. None of these runs chatters in 0.3 s — the sign law included, which switches at the sample
    rate only once on the sliding surface — so the rounding differences stay at rounding level."""
    python, fast = _run(task_name, "python", 0.3, **params), _run(task_name, "fast", 0.3, **params)
    assert python.status == fast.status == "ok"
    assert fast.info["law_backend"] == "compiled" and python.info["law_backend"] == "python"
    reference, got = python.timeseries, fast.timeseries
    assert len(reference) == len(got) > 100 and reference["f_n"].max() > 1.0  # in contact
    columns = [c for c in reference.columns if c == "f_n" or c.startswith(("tau_", "ctrl_"))]
    assert any(c.startswith("ctrl_s_") for c in columns)
    for column in columns:
        values = reference[column].to_numpy()
        scale = np.abs(values).max()
        assert np.abs(got[column].to_numpy() - values).max() <= 1e-9 * scale, column
    for key in ("jacobian_condition_max", "sliding_variable_rms"):
        assert fast.metrics[key] == pytest.approx(python.metrics[key], rel=1e-9)

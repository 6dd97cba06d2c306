"""The task reference kernels (fsmc_lab/kernels/references.py) against the tasks' Python ``update_reference``.

Bit for bit on this machine: the kernels repeat the reference's scalar arithmetic in its order, numpy's
pairwise sums and CPython's ``x ** 2`` (libm ``pow``); numpy's 3-vector dot products go to OpenBLAS's ``ddot``,
which fuses multiply-adds on some CPUs (Intel's), and :func:`~fsmc_lab.kernels.references.dot3` does the
same. Where ``ddot`` does not fuse (:func:`_blas_dot_fuses` is False, e.g. AMD EPYC) each 3-term dot product
may differ by ≤ 2u‖a‖‖b‖ (u = 2⁻⁵³), and the comparisons allow what that perturbation can become
(:func:`_frame_tolerance`): a few ulps of each signal's scale, and for the frame the condition of normalizing
the tangential velocity. Whole runs: the force and
torque series of the fast backend (kernels for the plant, the law where it has one and the reference) and
of the python backend agree to 1e-9 of their largest value (none of these runs chatters, so ulps stay
ulps); the fast backend with the compiled reference equals, bit for bit, the fast backend running the
Python reference.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.tasks.ellipse import EllipseTask
from fsmc_lab.core.uncertainty import make_uncertainty

kr = pytest.importorskip("fsmc_lab.kernels.references")

ARRAYS = ("frame", "position", "velocity", "acceleration", "surface_point")
SCALARS = ("force", "force_rate", "lap", "phase")


def _blas_dot_fuses() -> bool:
    """Whether numpy's ``a @ b`` of 3-vectors is fma(a₂, b₂, fma(a₁, b₁, a₀b₀)) here: with a₁b₁ = 1 − 2⁻⁶⁰
    (not a double) and a₀b₀ = −1 the fused sum is −2⁻⁶⁰, the plain one 0."""
    a, b = np.array([-1.0, 1.0 + 2.0**-30, 0.0]), np.array([1.0, 1.0 - 2.0**-30, 0.0])
    return float(a @ b) == -(2.0**-60)


EXACT = _blas_dot_fuses()


U = 2.0**-53  # unit roundoff of a double


def _assert_same_reference(expected, got, where: str, frame_tolerance: float | None = None) -> None:
    """Bit for bit where numpy's dot fuses like the kernel's; else within 64 ulps of each signal's scale (a
    reference is a few dozen operations deep from the dot products) and, for the frame, ``frame_tolerance``."""
    for name in ARRAYS + SCALARS:
        want, have = getattr(expected, name), getattr(got, name)
        if EXACT:
            assert np.array_equal(want, have), f"{where}: {name} {want!r} != {have!r}"
        else:
            scale = max(1.0, float(np.max(np.abs(want))))
            atol = frame_tolerance if name == "frame" and frame_tolerance is not None else 64 * U * scale
            assert np.allclose(have, want, rtol=0.0, atol=atol), f"{where}: {name} off by " \
                f"{float(np.max(np.abs(np.asarray(have) - np.asarray(want)))):.3g} > {atol:.3g}"


def _frame_tolerance(task: EllipseTask, ref, t: float, previous_frame: np.ndarray, previous: float) -> float:
    """What a last-bit change of the dot products can do to the ellipse's frame at this sample.

    n2 = v_t/‖v_t‖ with v_t = v̂ − (v̂·n1) n1: a rounding δ ≈ u‖v̂‖ of v̂·n1 moves n2 by δ/‖v_t‖, so the
    entries move by ≤ c u (1 + ‖v̂‖/‖v_t‖), c = 8 for the few roundings of the subtraction, the norm and the
    cross product. When v_t vanishes (‖v_t‖ ≤ 1e-9) n2 is the last n2 made orthogonal to n1, w = n2' −
    (n2'·n1) n1: the last frame's allowance grows by 1/‖w‖, plus c u."""
    v_hat = task.virtual(t, None)[1]
    n1 = ref.frame[:, 0]
    v_t = v_hat - float(v_hat @ n1) * n1
    speed = float(np.linalg.norm(v_t))
    if speed > 1e-9:
        return 8 * U * (1.0 + float(np.linalg.norm(v_hat)) / speed)
    w = previous_frame[:, 1] - float(previous_frame[:, 1] @ n1) * n1
    return (previous + 8 * U) / float(np.linalg.norm(w)) + 8 * U


def _fma(a: float, b: float, c: float) -> float:
    return float(Fraction(a) * Fraction(b) + Fraction(c))  # exact, then rounded once


# ---------------------------------------------------------------------------------------------------- arithmetic


def test_dot3_is_the_fused_multiply_add_chain_rounded_like_exact_arithmetic():
    rng = np.random.default_rng(0)
    for _ in range(2000):
        a, b = rng.normal(size=3) * 10.0 ** rng.uniform(-4, 4, 3), rng.normal(size=3)
        assert kr.dot3(a, b) == _fma(a[2], b[2], _fma(a[1], b[1], a[0] * b[0]))


def test_numpy_sum_kernel_sums_in_numpys_pairwise_order():
    """Lengths below 8, multiples of 8 and with a remainder (the Fourier series have 1–40 terms): terms
    spread over six decades so that any other order rounds differently."""
    rng = np.random.default_rng(1)
    differs_from_sequential = 0
    for n in (1, 2, 5, 7, 8, 9, 15, 16, 17, 23, 40):
        for _ in range(200):
            values = rng.normal(size=n) * 10.0 ** rng.uniform(-3, 3, n)
            assert kr.numpy_sum(values, n) == np.sum(values)
            differs_from_sequential += np.sum(values) != sum(values.tolist())
    assert differs_from_sequential > 0  # the order matters for these terms


def test_python_square_is_cpythons_power():
    rng = np.random.default_rng(2)
    for x in (rng.normal(size=20_000) * 10.0 ** rng.uniform(-6, 6, 20_000)).tolist() + [0.0, -0.0, math.inf]:
        assert kr.python_square(x) == x**2


# ---------------------------------------------------------------------------------------------------- time-only tasks

TIME_TASKS = [("plane", {}), ("plane", {"radius": 0.0, "force_rise": 0.1}), ("circle", {}),
              ("circle", {"speed_profile": "ramp", "ramp_time": 1.5}), ("tilted_plane", {}),
              ("tilted_plane", {"circle_start": 0.0, "circle_ramp": 0.0, "angle_deg": -20.0}),
              ("tilted_plane", {"circle_ramp": 2.5, "ke_nominal": 7000.0})]


TIME_TASK_IDS = [f"{name}-{'-'.join(map(str, options.values())) or 'default'}" for name, options in TIME_TASKS]


@pytest.mark.parametrize(("task_name", "options"), TIME_TASKS, ids=TIME_TASK_IDS)
@pytest.mark.parametrize("uncertainty", ["none", "stiffness", "surface"])
def test_time_reference_kernel_equals_update_reference(task_name, options, uncertainty):
    """Random times (before the start, inside the ramps, across laps and the force release), tool positions
    and forces (ignored by these references); the uncertainty scales k̂_e or moves the nominal surface."""
    python, compiled = make_task(task_name, **options), make_task(task_name, **options)
    told = make_uncertainty(uncertainty)
    expected, got = python.new_reference(told), compiled.new_reference(told)
    update = compiled.compiled_update_reference()
    rng = np.random.default_rng(3)
    times = np.concatenate([[-0.1, 0.0, 5e-4], rng.uniform(-0.5, 14.0, 400), [1.0, 1.5, 2.0, 2.75, 3.0, 4.0, 8.0]])
    for t in times.tolist():
        p, f = rng.normal(size=3), rng.normal(size=3) * 10.0
        python.update_reference(expected, t, p, f)
        update(got, t, p, f)
        _assert_same_reference(expected, got, f"{task_name} t={t}")


def test_reference_arrays_become_views_of_one_array_once_and_a_new_reference_binds_anew():
    task = make_task("circle")
    update = task.compiled_update_reference()
    first, second = task.new_reference(), task.new_reference()
    update(first, 0.5)
    position = first.position
    update(first, 0.6)
    assert first.position is position and position.base is first.frame.base  # one work array, bound once
    kept = {name: getattr(first, name).copy() for name in ARRAYS}
    update(second, 3.0)
    assert second.position.base is not first.position.base
    for name, value in kept.items():  # the first reference is left alone
        assert np.array_equal(getattr(first, name), value)
    python = make_task("circle").new_reference()
    make_task("circle").update_reference(python, 3.0)
    _assert_same_reference(python, second, "second reference")


# ---------------------------------------------------------------------------------------------------- ellipse

ELLIPSE_OPTIONS = [{}, {"contour_storage": "phase"}, {"harmonics": 0}, {"harmonics": 3},
                   {"harmonics": 12, "contour_storage": "phase"}, {"harmonics": 40}, {"min_coverage": 1.0},
                   {"force_threshold": 4.5, "force_step": 4.0, "ke_nominal": 8000.0}]


def _ellipse_samples(task: EllipseTask, n: int, rng) -> list:
    """A measured sequence over ~2.5 laps: the tool near the virtual contour pressing along its inward normal
    (recorded, lap changes fit new contours), with samples below the force threshold (frame kept, nothing
    recorded), forces along the contour's velocity (the tangential velocity vanishes: n2 from the last
    frame) and out-of-surface forces."""
    samples = []
    for k in range(n):
        t = 2.5 * task.period * k / n + rng.uniform(0.0, 1e-4)
        x_hat, v_hat, _ = task.virtual(t, lap=0)
        inward = np.array([-v_hat[1], v_hat[0], 0.0]) / math.hypot(v_hat[0], v_hat[1])
        kind = rng.uniform()
        if kind < 0.08:
            force = rng.normal(size=3) * 0.2  # below the threshold
        elif kind < 0.12:
            force = 7.0 * v_hat / np.linalg.norm(v_hat)  # along the velocity
        else:
            force = rng.uniform(4.0, 12.0) * inward + rng.normal(size=3) * 0.3
        samples.append((t, x_hat + rng.normal(size=3) * 2e-3, force))
    return samples


def _assert_same_ellipse_state(python: EllipseTask, compiled: EllipseTask) -> None:
    assert compiled._lap == python._lap and compiled._n_records == python._n_records
    assert compiled._phi_raw == python._phi_raw
    assert compiled.contour_updates_skipped == python.contour_updates_skipped
    assert np.array_equal(compiled._records[:compiled._n_records], python._records[:python._n_records])
    assert len(compiled.contours()) == len(python.contours())
    for mine, theirs in zip(compiled.contours(), python.contours(), strict=True):
        assert np.array_equal(mine.points(np.linspace(0.0, 6.0, 7)), theirs.points(np.linspace(0.0, 6.0, 7)))


@pytest.mark.parametrize("options", ELLIPSE_OPTIONS,
                         ids=["-".join(f"{k}={v}" for k, v in o.items()) or "default" for o in ELLIPSE_OPTIONS])
def test_ellipse_reference_kernel_equals_update_reference(options):
    """Every sample's reference and, after each, the task's state (lap, recorded points, unwrapped angle, the
    contours fitted at the lap changes); a short period makes 2.5 laps in 600 samples. k̂_e scaled by the
    uncertainty."""
    options = {"period": 0.6, "duration": 1.5, **options}
    python, compiled = EllipseTask(**options), EllipseTask(**options)
    told = make_uncertainty("stiffness")
    expected, got = python.new_reference(told), compiled.new_reference(told)
    update = compiled.compiled_update_reference()
    python.reset(), compiled.reset()
    frame_tolerance, previous_frame = 0.0, expected.frame.copy()
    for t, p, f in _ellipse_samples(python, 600, np.random.default_rng(4)):
        python.update_reference(expected, t, p, f)
        update(got, t, p.copy(), f.copy())
        frame_tolerance = _frame_tolerance(python, expected, t, previous_frame, frame_tolerance)
        previous_frame = expected.frame.copy()
        _assert_same_reference(expected, got, f"t={t}", frame_tolerance)
        _assert_same_ellipse_state(python, compiled)
    assert python._lap == 2 and python._n_records > 400
    if options.get("min_coverage", 0.75) < 1.0:
        assert len(python.contours()) == 3 and python.contour_updates_skipped == 0  # two fitted contours
    assert np.array_equal(compiled.contact_points(), python.contact_points())


def test_ellipse_kernel_after_reset_starts_again_and_without_measurement_runs_the_python():
    task = EllipseTask(period=0.6, duration=1.5)
    ref = task.new_reference()
    update = task.compiled_update_reference()
    samples = _ellipse_samples(task, 300, np.random.default_rng(5))
    for t, p, f in samples:
        update(ref, t, p, f)
    first = (task._n_records, task._records[:task._n_records].copy(), ref.position.copy(), len(task.contours()))
    assert task._lap == 2
    task.reset()
    assert task._lap == 0 and task._n_records == 0 and len(task.contact_points()) == 0
    ref = task.new_reference()
    for t, p, f in samples:
        update(ref, t, p, f)
    assert task._n_records == first[0] and np.array_equal(task._records[:task._n_records], first[1])
    assert np.array_equal(ref.position, first[2]) and len(task.contours()) == first[3]
    # Without a measurement (gain design, the start frame) the Python runs: the virtual contour of lap 1.
    python = EllipseTask(period=0.6, duration=1.5)
    expected = python.new_reference()
    python.update_reference(expected, 0.25)
    update(ref, 0.25)
    assert np.array_equal(ref.position, expected.position) and np.array_equal(ref.frame, expected.frame)


def test_ellipse_records_grow_past_their_first_capacity_with_python_and_kernel_interleaved():
    """The kernel writes the next record row unchecked: every path keeps one free."""
    python, mixed = EllipseTask(period=0.6, duration=1.5), EllipseTask(period=0.6, duration=1.5)
    for task in (python, mixed):
        task.control_period = 0.5  # room for a few points only
        task.reset()
    capacity = len(mixed._records)
    expected, got, update = python.new_reference(), mixed.new_reference(), mixed.compiled_update_reference()
    for k, (t, p, f) in enumerate(_ellipse_samples(python, 8 * capacity, np.random.default_rng(6))):
        python.update_reference(expected, t, p, f)
        (update if k % 3 else mixed.update_reference)(got, t, p, f)
        assert mixed._n_records < len(mixed._records)
    _assert_same_reference(expected, got, "interleaved")
    _assert_same_ellipse_state(python, mixed)
    assert mixed._n_records > 4 * capacity and len(mixed.contact_points()) == mixed._n_records


# ---------------------------------------------------------------------------------------------------- whole runs


def _run(controller: str, task_name: str, backend: str, duration: float, **options):
    task = make_task(task_name, duration=duration, **options)
    robot, uncertainty = load_robot(task.default_robot), make_uncertainty("mass30")
    ctrl = make_controller(controller, robot, uncertainty, task=task)
    return simulate(robot, task, ctrl, uncertainty, SimConfig(backend=backend))


RUNS = [("afcf", "ellipse", 0.3), ("fsmc2", "ellipse", 0.25), ("fsmhic", "tilted_plane", 0.3),
        ("afhc", "circle", 0.3), ("smc", "plane", 0.3)]


@pytest.mark.slow
@pytest.mark.parametrize(("controller", "task_name", "duration"), RUNS)
def test_fast_run_with_the_compiled_reference_equals_python_run(controller, task_name, duration):
    """Force and torque series within 1e-9 of their largest value (the runs do not chatter), the
    reference compiled."""
    python, fast = _run(controller, task_name, "python", duration), _run(controller, task_name, "fast", duration)
    assert python.status == fast.status == "ok"
    assert fast.info["reference_backend"] == "compiled" and python.info["reference_backend"] == "python"
    table, got = python.timeseries, fast.timeseries
    assert table["f_n"].max() > 1.0 and len(table) > 200
    for column in [c for c in table.columns if c == "f_n" or c.startswith("tau_")]:
        values = table[column].to_numpy()
        assert np.abs(got[column].to_numpy() - values).max() <= 1e-9 * np.abs(values).max(), column


@pytest.mark.slow
@pytest.mark.parametrize(("controller", "task_name", "duration"), RUNS[:1] + RUNS[2:4])
def test_compiled_reference_changes_no_bit_of_a_fast_run(controller, task_name, duration, monkeypatch):
    """Same plant and law kernels, the reference compiled or in Python: every logged column equal (the
    reference kernels are bit for bit where numpy's dot products fuse, see the module docstring)."""
    if not EXACT:
        pytest.skip("numpy's 3-vector dot products do not fuse multiply-adds here")
    compiled = _run(controller, task_name, "fast", duration)
    monkeypatch.setattr(type(make_task(task_name)), "compiled_update_reference", lambda self: None)
    python_reference = _run(controller, task_name, "fast", duration)
    assert compiled.info["reference_backend"] == "compiled"
    assert python_reference.info["reference_backend"] == "python"
    assert compiled.timeseries.equals(python_reference.timeseries)

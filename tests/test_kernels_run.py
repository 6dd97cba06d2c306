"""The whole run on the run kernels (fsmc_lab/kernels/run.py, fsmc_lab/core/sim_compiled.py) against the loop in
Python over the same per-sample kernels, and batched runs against single ones.

Both paths call the same kernels with the same arrays in the same order, so every comparison is bit for bit:
the time series, the metrics, where and why a run diverged, the progress calls, the controller's state after
the run."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate, simulate_batch
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty

#: Every law family with a one-call sample on every time-only task (3-, 5- and 6-DOF arms).
CASES = [("smc", "plane"), ("fsmc1", "plane"), ("fsmc2", "plane"), ("hybrid_pi", "plane"), ("impedance", "plane"),
         ("smc", "circle"), ("fsmc2", "circle"), ("hybrid_pi", "circle"), ("fsmc2", "tilted_plane"),
         ("impedance", "tilted_plane")]
#: The adaptive laws' compiled loop: bit for bit where their 10 ms M(q) does not enter (no slope bound, no
#: gravity compensation), as the sliding-mode family's; the other columns to rounding (below).
#: Metrics of the wall clock.
CLOCK = ("wall_time_s", "steps_per_second", "real_time_factor")


def _make(controller, task_name, *, duration=0.04, seed=0, robot_params=None, uncertainty="mass30", task_params=None,
          **unc_params):
    task = make_task(task_name, duration=duration, **(task_params or {}))
    unc = make_uncertainty(uncertainty, seed=seed, **unc_params)
    robot = load_robot(task.default_robot, **(robot_params or {}))
    return robot, task, make_controller(controller, robot, unc, task=task), unc


def _per_sample(monkeypatch, parts, sim=None, **kwargs):
    """simulate() with the loop in Python (each sample on its kernels): ``sim.loop=python``."""
    sim = dataclasses.replace(sim or SimConfig(), loop="python")
    return simulate(*parts, sim, **kwargs)


def _exact(metrics: dict) -> str:
    return json.dumps(metrics, sort_keys=True, default=lambda value: value.tolist() if hasattr(value, "tolist")
                      else repr(value))


def _assert_same_run(a, b):
    ca, cb = a.timeseries_columns, b.timeseries_columns
    assert list(ca) == list(cb)
    for name in ca:
        assert np.array_equal(ca[name], cb[name], equal_nan=True), name
    assert (a.status, a.reason, a.diverged_at) == (b.status, b.reason, b.diverged_at)
    ma = {k: v for k, v in a.metrics.items() if k not in CLOCK}
    mb = {k: v for k, v in b.metrics.items() if k not in CLOCK}
    assert _exact(ma) == _exact(mb)  # repr of every float: bit for bit, NaN equal to NaN
    assert a.warnings == b.warnings


@pytest.mark.parametrize(("controller", "task_name"), CASES)
def test_whole_run_equals_the_per_sample_loop_bit_for_bit(monkeypatch, controller, task_name):
    whole = simulate(*_make(controller, task_name), SimConfig())
    assert whole.info["loop_backend"] == "compiled"
    per_sample = _per_sample(monkeypatch, _make(controller, task_name))
    assert per_sample.info["loop_backend"] == "python" and per_sample.info["law_backend"] == "compiled"
    assert whole.status == "ok" and len(whole.timeseries_columns["t"]) > 10
    _assert_same_run(whole, per_sample)


def test_whole_run_clips_at_the_actuator_limits_as_the_python_clip(monkeypatch):
    # Limits far below what the law demands: every sample clips, the demanded torque is logged beside it.
    limits = {"torque_limits": (20.0, 20.0, 5.0)}
    whole = simulate(*_make("fsmc2", "plane", robot_params=limits), SimConfig())
    per_sample = _per_sample(monkeypatch, _make("fsmc2", "plane", robot_params=limits))
    _assert_same_run(whole, per_sample)
    columns = whole.timeseries_columns
    assert np.abs(columns["tau_2"]).max() == 5.0 and np.abs(columns["tau_demanded_2"]).max() > 5.0
    assert whole.metrics["saturated_fraction"] > 0.0


@pytest.mark.parametrize("limit", [{"max_joint_speed": 0.05}, {"max_penetration": 1e-5}])
def test_whole_run_diverges_where_and_why_the_python_loop_does(monkeypatch, limit):
    # The start pose is at rest on the surface, so both limits are crossed within the first steps.
    sim = SimConfig(duration=0.2, **limit)
    whole = simulate(*_make("smc", "plane", duration=0.2), sim)
    per_sample = _per_sample(monkeypatch, _make("smc", "plane", duration=0.2), sim)
    assert whole.status == "diverged"
    assert ("joint speed" if "max_joint_speed" in limit else "penetration") in whole.reason
    _assert_same_run(whole, per_sample)
    assert whole.metrics["simulated_time"] == per_sample.metrics["simulated_time"] < 0.2


def test_whole_run_stops_on_a_non_finite_torque(monkeypatch):
    parts = _make("smc", "plane")
    parts[2].gains.k[:] = math.inf  # k y: ±inf or nan at the first sample
    whole = simulate(*parts, SimConfig())
    parts = _make("smc", "plane")
    parts[2].gains.k[:] = math.inf
    per_sample = _per_sample(monkeypatch, parts)
    assert whole.status == "diverged" and whole.reason == "non-finite torque or force" and whole.diverged_at == 0.0
    _assert_same_run(whole, per_sample)


def test_whole_run_reports_progress_at_the_same_times(monkeypatch):
    calls, python_calls = [], []
    simulate(*_make("fsmc1", "plane", duration=0.1), SimConfig(), progress=lambda t, d: calls.append((t, d)))
    _per_sample(monkeypatch, _make("fsmc1", "plane", duration=0.1), progress=lambda t, d: python_calls.append((t, d)))
    assert calls == python_calls and len(calls) == 201


def test_the_controller_state_after_a_whole_run_is_the_per_sample_loops(monkeypatch):
    parts = _make("hybrid_pi", "plane", duration=0.1)
    simulate(*parts, SimConfig())
    python_parts = _make("hybrid_pi", "plane", duration=0.1)
    _per_sample(monkeypatch, python_parts)
    assert parts[2].integral != 0.0 and parts[2].integral == python_parts[2].integral
    assert np.array_equal(parts[2].signals, python_parts[2].signals)


@pytest.mark.parametrize("controller", ["smc", "fsmc2", "hybrid_pi"])
def test_whole_run_on_the_ellipse_equals_the_per_sample_loop_across_laps(monkeypatch, controller):
    # Laps of 0.2 s: the loop returns to Python before each lap's first sample for the contour's fit.
    params = {"task_params": {"period": 0.2}, "duration": 0.5}
    whole_parts = _make(controller, "ellipse", **params)
    whole = simulate(*whole_parts, SimConfig())
    python_parts = _make(controller, "ellipse", **params)
    per_sample = _per_sample(monkeypatch, python_parts)
    assert whole.info["loop_backend"] == "compiled"
    _assert_same_run(whole, per_sample)
    a, b = whole_parts[1], python_parts[1]
    assert a._lap == b._lap == 2 and len(a._contours) == len(b._contours) == 3
    assert a._n_records == b._n_records > 0 and a._phi_raw == b._phi_raw
    assert np.array_equal(a._records[:a._n_records], b._records[:b._n_records])
    assert a.contour_updates_skipped == b.contour_updates_skipped


def test_a_batch_on_the_ellipse_fits_each_draws_contours_as_alone():
    params = {"task_params": {"period": 0.2}, "duration": 0.45}
    batch = simulate_batch([_make("fsmc2", "ellipse", seed=seed, **params) for seed in range(3)], SimConfig())
    for seed, result in enumerate(batch):
        _assert_same_run(result, simulate(*_make("fsmc2", "ellipse", seed=seed, **params), SimConfig()))


def _assert_same_to_rounding(whole, python):
    """A compiled run against the loop in Python where the two take some figures from other code (the dynamics
    kernels, Pinocchio; equal to ~1e-14): both ran to the end, and every series agrees within 1e-9 of its
    largest value, five decades above where they start apart and below any modelling difference."""
    assert whole.info["loop_backend"] == "compiled" and python.info["loop_backend"] == "python"
    assert whole.status == python.status == "ok"
    for name, values in whole.timeseries_columns.items():
        other = python.timeseries_columns[name]
        scale = max(float(np.abs(other).max()), 1e-300)
        assert np.abs(values - other).max() <= 1e-9 * scale, name


@pytest.mark.parametrize("sensor", [
    {"uncertainty": "sensor"},                                                      # the preset
    {"sensor_noise": 0.3, "sensor_bias": [0.5, -0.2, 0.1], "sensor_delay": 3, "sensor_filter": 0.002},
    {"sensor_delay": 1},
    {"sensor_filter": 0.01, "sensor_bias": [1.0, 0.0, 0.0]},
])
def test_whole_run_with_a_sensor_model_equals_the_per_sample_loop(monkeypatch, sensor):
    # The noise is drawn before the loop from the sensor's generator: the same numbers, sample by sample.
    whole = simulate(*_make("fsmc2", "plane", duration=0.05, **sensor), SimConfig())
    per_sample = _per_sample(monkeypatch, _make("fsmc2", "plane", duration=0.05, **sensor))
    assert whole.info["loop_backend"] == "compiled"
    _assert_same_run(whole, per_sample)
    ideal = simulate(*_make("fsmc2", "plane", duration=0.05), SimConfig())
    measured, exact = whole.timeseries_columns["f_meas_x"], ideal.timeseries_columns["f_meas_x"]
    assert not np.array_equal(measured, exact)  # the sensor model is on


@pytest.mark.parametrize(("controller", "slope_bound", "task_name"), [
    ("afhc", "none", "circle"), ("afhc", "axis", "circle"), ("afhc", "coupled", "circle"),
    ("afcf", "coupled", "circle"), ("afcf", "axis", "plane"), ("afcf", "axis", "tilted_plane")])  # 5, 3 and 6 DOF
def test_adaptive_whole_run_equals_the_per_sample_loop_to_rounding(controller, slope_bound, task_name):
    # The compiled loop takes the 10 ms M(q) and ĝ(q) from the dynamics kernels, the Python loop from Pinocchio
    # (equal to ~1e-15, tests/test_kernels_dynamics.py): the learned tables and every series agree to rounding.
    def parts():
        task = make_task(task_name, duration=0.2)
        unc = make_uncertainty("mass30")
        robot = load_robot(task.default_robot)
        return robot, task, make_controller(controller, robot, unc, task=task, slope_bound=slope_bound), unc

    whole_parts, python_parts = parts(), parts()
    whole = simulate(*whole_parts, SimConfig())
    python = simulate(*python_parts, SimConfig(loop="python"))
    assert whole.info["loop_backend"] == "compiled" and python.info["law_backend"] == "compiled"
    _assert_same_to_rounding(whole, python)
    assert np.array_equal(whole.timeseries_columns["f_n"] != 0, python.timeseries_columns["f_n"] != 0)
    # what the Python loop leaves on the controller, the compiled one leaves too
    a, b = whole_parts[2], python_parts[2]
    assert a.sample_count == b.sample_count == len(whole.timeseries_columns["t"])
    np.testing.assert_allclose(a.compensator.theta, b.compensator.theta, rtol=0,
                               atol=1e-9 * np.abs(b.compensator.theta).max())
    assert np.abs(a.compensator.theta).max() > 0  # it learned
    if controller == "afhc":
        assert a.ke_hat == pytest.approx(b.ke_hat, rel=1e-12)
        assert a.xi_hat == pytest.approx(b.xi_hat, rel=1e-12, abs=1e-12)
    if slope_bound != "none":
        np.testing.assert_allclose(a.compensator.slope_bounds(), b.compensator.slope_bounds(), rtol=1e-12)


@pytest.mark.parametrize(("task_name", "params"), [
    ("tilted_plane", {}),                          # the fuzzy reaching law, 6 DOF
    ("tilted_plane", {"reaching": "sign"}),        # a relay: what rounding would amplify first
    ("tilted_plane", {"robust_gain": 1.0}),        # the robust term: M̂(q), ĝ(q) every sample
    ("plane", {}),                                 # 3 DOF
    ("ellipse", {"task_params": {"period": 0.2}}),  # the ellipse's laps (5 DOF)
])
def test_fsmhic_whole_run_equals_the_per_sample_loop_to_rounding(task_name, params):
    # The compiled loop takes Ĉ(q̇ − q̇_eq), J̇ and rnea from the dynamics kernels, the per-sample path from
    # Pinocchio (equal to ~1e-14, tests/test_kernels_dynamics.py): every series agrees to rounding.
    params = dict(params)
    task_params = params.pop("task_params", None)

    def parts():
        robot, task, _, unc = _make("fsmhic", task_name, duration=0.3, task_params=task_params)
        return robot, task, make_controller("fsmhic", robot, unc, task=task, **params), unc

    whole, python = simulate(*parts(), SimConfig()), simulate(*parts(), SimConfig(loop="python"))
    _assert_same_to_rounding(whole, python)
    assert whole.metrics["force_sse"] == pytest.approx(python.metrics["force_sse"], rel=1e-9)
    assert np.abs(whole.timeseries_columns["ctrl_s_0"]).max() > 0  # the signals are logged from the kernel


def test_per_stage_control_runs_the_python_loop():
    result = simulate(*_make("smc", "plane"), SimConfig(duration=0.01, control_mode="per_stage"))
    assert result.info["loop_backend"] == "python" and result.status == "ok"


def test_pinocchio_dynamics_runs_the_python_loop():
    result = simulate(*_make("smc", "plane"), SimConfig(dynamics="pinocchio"))
    assert result.info["loop_backend"] == "python"


def test_a_batch_of_draws_equals_each_draw_run_alone():
    draws = [_make("fsmc2", "plane", duration=0.05, seed=seed) for seed in range(5)]
    batch = simulate_batch(draws, SimConfig(), batch_size=2)  # groups of 2, 2 and 1
    for seed, result in enumerate(batch):
        alone = simulate(*_make("fsmc2", "plane", duration=0.05, seed=seed), SimConfig())
        _assert_same_run(result, alone)
    # the draws differ (the model error is drawn per seed), so the comparison above compares five runs
    assert len({result.metrics["force_sse"] for result in batch}) == 5


def test_a_batch_of_mixed_structures_runs_each_as_alone():
    runs = [_make("smc", "plane"), _make("fsmhic", "tilted_plane"), _make("fsmc2", "circle"),
            _make("smc", "plane", duration=0.02), _make("smc", "plane", seed=3)]
    batch = simulate_batch(runs, SimConfig())
    alone = [simulate(*_make("smc", "plane"), SimConfig()), simulate(*_make("fsmhic", "tilted_plane"), SimConfig()),
             simulate(*_make("fsmc2", "circle"), SimConfig()), simulate(*_make("smc", "plane", duration=0.02),
                                                                        SimConfig()),
             simulate(*_make("smc", "plane", seed=3), SimConfig())]
    assert [r.info["loop_backend"] for r in batch] == ["compiled"] * 5
    for result, single in zip(batch, alone, strict=True):
        _assert_same_run(result, single)


def test_a_batch_keeps_a_diverged_draw_and_runs_the_others_to_the_end():
    sim = SimConfig(duration=0.1)
    runs = [_make("smc", "plane", duration=0.1, seed=seed) for seed in range(3)]
    runs[1][2].gains.k[:] = math.inf
    batch = simulate_batch(runs, sim)
    assert [r.status for r in batch] == ["ok", "diverged", "ok"]
    assert batch[1].diverged_at == 0.0 and batch[0].metrics["simulated_time"] == pytest.approx(0.1)

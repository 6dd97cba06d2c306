"""HF96 ellipse task (docs/tasks.md#ellipse, docs/metrics.md#what-the-reports-check): contour following of an unknown
elliptic cylinder with the moving frame and the repetitive contour correction, driven here by the M99 controllers (the
task is controller-independent; ``afcf`` has its own file).

Targets: lap-1 contour error = the analytic circle-to-ellipse distance (5.45 / 10.0 mm for 60 × 45 mm);
sub-millimetre from lap 2 with k̂_e = k_e, on the default ellipse and on others of other shapes, centres and
orientation (the truth is configuration); the floor f_n·|1/k̂_e − 1/k_e| with a stiffness error; contact kept;
the contact point on the undeformed surface with the right sign; the curvature check. Each simulation runs
once per module.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.tasks.ellipse import curvature_check
from fsmc_lab.core.uncertainty import make_uncertainty

KE = 10_000.0
#: Truths of other shapes than the default, with the nominal centre left at (0.50, 0): shifted, and rotated.
SHAPES = {
    "default_60x45": {},
    "round_55x50_shifted": {"semi_axes": [0.055, 0.050], "center": [0.505, -0.004]},
    "thin_65x40_shifted_rotated": {"semi_axes": [0.065, 0.040], "center": [0.502, 0.003], "angle_deg": 10.0},
}


def run(controller="fsmc2", robot="arm5dof", duration=None, task_params=None, uncertainty="mass30", **params):
    plant = load_robot(robot)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the thin ellipse's contact-speed warning is tested below
        task = make_task("ellipse", **(task_params or {}))
    unc = make_uncertainty(uncertainty)
    ctrl = make_controller(controller, plant, unc, task=task, **params)
    result = simulate(plant, task, ctrl, unc, SimConfig(duration=duration))
    return result, task, (plant, ctrl, unc)


@pytest.fixture(scope="module", params=list(SHAPES))
def shape_run(request):
    result, task, _ = run(task_params=SHAPES[request.param])
    assert result.status == "ok", result.reason
    return request.param, result, task


@pytest.fixture(scope="module")
def default_run():
    result, task, objects = run()
    assert result.status == "ok", result.reason
    return result, task, objects


@pytest.fixture(scope="module")
def stiffness_error_run():
    """k̂_e = 5000 N/m against k_e = 10 000 N/m (docs/tasks.md#ellipse: the floor f_n·|1/k̂_e − 1/k_e| ≈ 1 mm)."""
    result, task, _ = run(task_params={"ke_nominal": 5000.0})
    assert result.status == "ok", result.reason
    return result, task


def brute_force_distance(points_xy: np.ndarray, a: float, b: float, center, angle: float = 0.0) -> np.ndarray:
    """Distance of points to the ellipse through a dense polyline of it (independent of contact.py)."""
    t = np.linspace(0.0, 2.0 * math.pi, 200_001)
    c, s = math.cos(angle), math.sin(angle)
    ex = center[0] + c * a * np.cos(t) - s * b * np.sin(t)
    ey = center[1] + s * a * np.cos(t) + c * b * np.sin(t)
    return np.array([np.min(np.hypot(ex - x, ey - y)) for x, y in points_xy])


# ------------------------------------------------------------------------------------------ contour correction
def test_lap1_contour_error_equals_the_analytic_circle_to_ellipse_distance(default_run):
    result, _, _ = default_run
    theta = np.linspace(0.0, 2.0 * math.pi, 720, endpoint=False)
    circle = np.column_stack((0.50 + 0.05 * np.cos(theta), 0.05 * np.sin(theta)))
    d = brute_force_distance(circle, 0.060, 0.045, (0.50, 0.0))
    m = result.metrics
    assert m["contour_rms_per_lap"][0] == pytest.approx(float(np.sqrt(np.mean(d**2))), abs=1e-7)
    assert m["contour_max_per_lap"][0] == pytest.approx(float(d.max()), abs=1e-7)
    assert round(m["contour_rms_per_lap"][0] * 1e3, 2) == 5.45  # docs/tasks.md#ellipse
    assert round(m["contour_max_per_lap"][0] * 1e3, 1) == 10.0


def test_contour_error_falls_to_submillimetre_by_lap_2_on_every_shape(shape_run):
    name, result, task = shape_run
    rms, peak = result.metrics["contour_rms_per_lap"], result.metrics["contour_max_per_lap"]
    print(f"{name}: contour RMS per lap {np.round(np.array(rms) * 1e3, 4)} mm, "
          f"max {np.round(np.array(peak) * 1e3, 4)} mm")
    assert len(rms) == 3
    assert rms[0] > 5e-3  # the initial circle is far from every truth here
    assert rms[1] < 0.1e-3 and peak[1] < 0.1e-3 and peak[2] < 0.1e-3  # k̂_e = k_e: on the truth in one correction
    # The metric uses the configured truth, not a constant: re-measure lap 3 against it independently.
    contour = np.array(result.metrics["virtual_contour_xy_per_lap"][2])
    a, b = task.semi_axes
    d = brute_force_distance(contour, a, b, task.center, math.radians(task.angle_deg))
    assert d.max() < 0.1e-3


def test_contact_is_kept_throughout_on_every_shape(shape_run):
    _, result, _ = shape_run
    assert result.metrics["time_out_of_contact"] == 0.0
    assert result.timeseries["f_n"].min() > 0.0
    assert result.metrics["contour_updates_skipped"] == 0


def test_recorded_contact_points_lie_on_the_true_surface_when_k_e_is_known(shape_run):
    _, result, task = shape_run
    assert max(result.metrics["contact_point_error_rms_per_lap"]) < 1e-6
    points = task.contact_points()
    assert len(points) > 20_000
    assert np.max(task.surface.distance_to_contour(points[::50, :2])) < 1e-6


def test_stiffness_error_leaves_the_floor_f_n_times_the_compliance_error(stiffness_error_run):
    result, task = stiffness_error_run
    ts = result.timeseries
    lap2 = (ts["t"] >= 4.0) & (ts["t"] < 8.0)
    # Lap 3's contour is lap 2's contact points, each off the surface by f_n (1/k̂_e − 1/k_e) along n1.
    floor = float(np.sqrt(np.mean((ts.loc[lap2, "f_n"] * (1 / 5000.0 - 1 / KE)) ** 2)))
    rms = result.metrics["contour_rms_per_lap"]
    print(f"k̂_e = 5000: contour RMS per lap {np.round(np.array(rms) * 1e3, 3)} mm, floor {floor * 1e3:.3f} mm")
    assert floor == pytest.approx(1e-3, rel=0.02)
    assert rms[2] == pytest.approx(floor, rel=0.02)
    assert result.metrics["time_out_of_contact"] == 0.0


def test_polar_storage_keeps_the_timing_that_phase_storage_lets_drift():
    """HF96's "same phase" replays the contact points one lap later: the tool's lag accumulates
    (docs/tasks.md#ellipse)."""
    phase, _, _ = run(task_params={"contour_storage": "phase"})
    assert phase.status == "ok", phase.reason
    lag = np.degrees(phase.metrics["virtual_lag_per_lap"])
    contact = np.degrees(phase.metrics["contact_lag_per_lap"])
    print(f"phase storage: virtual lag per lap {np.round(lag, 2)} deg, contact lag {np.round(contact, 2)} deg")
    assert lag[0] == pytest.approx(0.0, abs=1e-9)
    # Lap k + 1 replays lap k's contact points (their mean lag), which lag the virtual point by the tool's lag:
    # the lag can only grow (fsmc2 tracks closely, so it grows by hundredths of a degree; afcf: test_afcf).
    assert lag[1] == pytest.approx(contact[0], abs=0.02)
    assert lag[2] == pytest.approx(contact[1], abs=0.02)
    assert lag[2] > lag[1] > lag[0]
    # The shape is right either way (every recorded point is on the surface): the error is in the timing.
    assert phase.metrics["contour_rms_per_lap"][1] < 0.1e-3


def test_polar_storage_has_no_virtual_lag(default_run):
    result, _, _ = default_run
    assert np.max(np.abs(result.metrics["virtual_lag_per_lap"])) < 1e-9


# ------------------------------------------------------------------------------------------ frame and contact point
def _fresh_reference(task):
    task.reset()
    ref = task.new_reference()
    task.reset()
    return ref


def test_contact_point_lies_back_along_minus_n1_on_the_undeformed_surface():
    """x_s = x_p − f/k̂_e: the force the tool exerts points into the surface (n1), so the undeformed point lies
    behind the tool. The opposite sign (HF96's x_s = x_p + f_c/k_e read with the exerted force) is 2δ off."""
    task = make_task("ellipse")
    ref = _fresh_reference(task)
    foot = np.array([0.50 + 0.06 * math.cos(0.3), 0.045 * math.sin(0.3), task.z0])
    depth, n1 = task.surface.penetration(foot)
    assert abs(depth) < 1e-12
    delta = 0.8e-3
    tool = foot + delta * n1
    exerted = KE * delta * n1
    task.update_reference(ref, 0.01, tool, exerted)
    x_s = task.contact_points()[-1]
    np.testing.assert_allclose(x_s, foot, atol=1e-12)
    wrong = tool + exerted / KE
    assert np.linalg.norm(wrong - foot) == pytest.approx(2 * delta)
    # n1 = direction of the measured force; R proper; x_pd = x_s + e_t + (f_d/k̂_e) n1.
    frame = ref.frame
    np.testing.assert_allclose(frame[:, 0], n1, atol=1e-12)
    np.testing.assert_allclose(frame.T @ frame, np.eye(3), atol=1e-12)
    assert np.linalg.det(frame) == pytest.approx(1.0)
    x_hat = ref.surface_point
    e_v = x_hat - foot
    e_t = e_v - (e_v @ n1) * n1
    np.testing.assert_allclose(ref.position, foot + e_t + ref.force / KE * n1, atol=1e-12)
    assert ref.force == pytest.approx(10.0 - 5.0 * math.exp(-0.01))


def test_frame_holds_n1_and_records_nothing_below_the_force_threshold():
    task = make_task("ellipse")
    ref = _fresh_reference(task)
    n1_before = ref.frame[:, 0].copy()
    task.update_reference(ref, 0.01, np.array([0.57, 0.0, task.z0]), np.array([0.0, 0.3, 0.0]))
    np.testing.assert_allclose(ref.frame[:, 0], n1_before)
    assert len(task.contact_points()) == 0


def test_n2_follows_the_virtual_contour_velocity_not_the_tiny_tangential_error():
    task = make_task("ellipse")
    ref = _fresh_reference(task)
    x_hat, v_hat, _ = task.virtual(0.5, lap=0)
    foot = task.surface.closest_point(x_hat)
    _, n1 = task.surface.penetration(foot)
    task.update_reference(ref, 0.5, foot + 0.5e-3 * n1, 5.0 * n1)
    v_t = v_hat - (v_hat @ n1) * n1
    np.testing.assert_allclose(ref.frame[:, 1], v_t / np.linalg.norm(v_t), atol=1e-12)
    np.testing.assert_allclose(ref.frame[:, 2], np.cross(n1, ref.frame[:, 1]), atol=1e-12)
    # ẍ_pd is the full acceleration of the virtual contour (the centripetal part kept) plus f̈_d/k̂_e n1.
    _, _, a_hat = task.virtual(0.5, lap=0)
    np.testing.assert_allclose(ref.acceleration, a_hat + (-5.0 * math.exp(-0.5)) / KE * n1, atol=1e-12)


# ------------------------------------------------------------------------------------------ feasibility
def test_curvature_check_refuses_an_ellipse_whose_medial_axis_the_circle_crosses():
    with pytest.raises(ValueError, match="centre of curvature"):
        make_task("ellipse", semi_axes=[0.070, 0.035])  # R = 50 < a − b²/a = 52.5 mm: the contact would jump


def test_curvature_check_margins_and_contact_speed_of_the_documented_shapes():
    task = make_task("ellipse")
    a, b, r = 0.060, 0.045, 0.05
    assert task.curvature_margin == pytest.approx(r - (a - b * b / a), abs=1e-6)  # 23.75 mm
    assert task.contact_speed_ratio == pytest.approx((b * b / a) / (b * b / a - (a - r)), rel=1e-6)
    with pytest.warns(UserWarning, match="faster"):
        thin = make_task("ellipse", semi_axes=[0.068, 0.038])
    assert thin.curvature_margin * 1e3 == pytest.approx(3.24, abs=0.01)
    assert thin.contact_speed_ratio == pytest.approx(6.6, abs=0.05)


def test_curvature_check_is_the_medial_axis_condition_on_a_centred_circle():
    from fsmc_lab.core.contact import EllipticCylinder

    surface = EllipticCylinder((0.0, 0.0), (0.060, 0.030), (0.0, 1.0))  # a − b²/a = 45 mm
    theta = np.linspace(0.0, 2.0 * math.pi, 720, endpoint=False)
    for radius, feasible in ((0.046, True), (0.044, False)):
        margin, _ = curvature_check(surface, np.column_stack((radius * np.cos(theta), radius * np.sin(theta))))
        assert (margin > 0) == feasible
        assert margin == pytest.approx(radius - 0.045, abs=1e-9)


# ------------------------------------------------------------------------------------------ controllers and robots
@pytest.mark.parametrize("controller", ["smc", "fsmc1", "afhc", "hybrid_pi", "impedance"])
def test_every_controller_runs_on_the_ellipse(controller):
    result, _, _ = run(controller, duration=0.5)
    assert result.status == "ok", result.reason
    if controller in ("smc", "fsmc1", "afhc"):
        assert result.metrics["time_out_of_contact"] == 0.0


@pytest.mark.parametrize("robot", ["puma560_3link", "puma560"])
def test_three_link_and_six_dof_robots_follow_the_ellipse(robot):
    result, task, (plant, _, _) = run(robot=robot, duration=6.0)
    assert result.status == "ok", result.reason
    assert result.metrics["time_out_of_contact"] == 0.0
    assert result.metrics["contour_rms_per_lap"][1] < 0.1e-3
    if plant.task_dim > 3:  # tool kept pointing down
        tilt = [c for c in result.timeseries if c in ("e_3", "e_4", "e_5")]
        assert np.abs(result.timeseries[tilt]).max().max() < 0.05


def test_reset_makes_a_second_run_on_the_same_objects_identical(default_run):
    result, task, (plant, ctrl, unc) = default_run
    again = simulate(plant, task, ctrl, unc, SimConfig(duration=4.25))
    n = len(again.timeseries)
    first = result.timeseries.iloc[:n].reset_index(drop=True)
    assert first.equals(again.timeseries)


def test_recording_paths_hold_the_true_ellipse_each_lap_and_the_contact_path():
    result, task, _ = run("smc", duration=4.5)
    assert result.status == "ok", result.reason
    paths = task.recording_paths()
    assert {"contour/true_ellipse", "contour/virtual_lap_1", "contour/virtual_lap_2",
            "contour/contact_path"} <= set(paths)
    for strip in paths.values():
        assert strip.ndim == 2 and strip.shape[1] == 3
    np.testing.assert_allclose(task.surface.distance_to_contour(paths["contour/true_ellipse"][:, :2]), 0.0, atol=1e-9)
    lap1 = paths["contour/virtual_lap_1"]
    np.testing.assert_allclose(np.hypot(lap1[:, 0] - 0.5, lap1[:, 1]), 0.05, atol=1e-12)
    assert np.max(task.surface.distance_to_contour(paths["contour/virtual_lap_2"][:, :2])) < 0.1e-3
    contact = paths["contour/contact_path"]
    assert np.max(task.surface.distance_to_contour(contact[:, :2])) < 1e-6


# ------------------------------------------------------------------------------------------ command line
def test_user_example_command_runs_from_the_cli(tmp_path):
    """``fsmc-lab run controller=fsmc2 task=ellipse`` (shortened), with the contours in the recording."""
    script = Path(sys.executable).parent / "fsmc-lab"
    command = [str(script)] if script.is_file() else [sys.executable, "-m", "fsmc_lab.cli"]
    run_dir = tmp_path / "run"
    env = {**os.environ, "PYTHONIOENCODING": "utf-8"}
    proc = subprocess.run([*command, "run", "controller=fsmc2", "task=ellipse", "sim.duration=0.3",
                           f"hydra.run.dir={run_dir}"], cwd=tmp_path, env=env, capture_output=True, text=True,
                          encoding="utf-8", timeout=300, stdin=subprocess.DEVNULL)
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    metrics = json.loads((run_dir / "metrics.json").read_text())
    assert metrics["status"] == "ok"
    assert metrics["contour_rms_per_lap"][0] == pytest.approx(5.448e-3, abs=1e-6)
    assert metrics["time_out_of_contact"] == 0.0
    from rerun.chunk import RrdReader

    entities = {chunk.entity_path for chunk in RrdReader(run_dir / "recording.rrd").stream().to_chunks()}
    assert {"/world/contour/true_ellipse", "/world/contour/virtual_lap_1", "/world/contour/contact_path"} <= entities
    # The report's HF96 Fig. 7 plot reads the per-lap contours from metrics.json and the truth from the config.
    from fsmc_lab.report import _contour_laps_plot, load_runs

    made = _contour_laps_plot(load_runs([run_dir]), {"panels": [{"controller": ["fsmc2"]}]}, tmp_path)
    assert len(made) == 1 and made[0][1].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

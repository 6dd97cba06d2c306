"""HF96 reproduction with ``afcf`` (docs/controllers.md#afcf, docs/metrics.md#what-the-reports-check): adaptive fuzzy
contour following of an unknown ellipse on the 5-DOF arm.

Published behaviour (HF96 Figs. 5–7): ‖e_p‖ large in the first period, then small; the force error converges;
the virtual desired contour of lap 2 lies on the real contour. Targets: contour error from the analytic lap-1
value to sub-millimetre by lap 2 (default ellipse and others: the truth is configuration), to the floor
f_n·|1/k̂_e − 1/k_e| with a stiffness error; force and position errors falling lap by lap, because of the
fuzzy term; contact kept. Plus the pieces: the compensator is afhc's (shared, not copied), the force
feedforward sign, the world-frame inputs, reset. Each 12 s simulation runs once per module.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.controllers.afcf import AdaptiveFuzzyContourController
from fsmc_lab.core.controllers.afhc import AdaptiveFuzzyHybridController
from fsmc_lab.core.controllers.fuzzy_compensator import DecentralizedFuzzyCompensator
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty

OTHER_SHAPES = {
    "round_55x50_shifted": {"semi_axes": [0.055, 0.050], "center": [0.505, -0.004]},
    "thin_65x40_shifted_rotated": {"semi_axes": [0.065, 0.040], "center": [0.502, 0.003], "angle_deg": 10.0},
}


def run(duration=None, task_params=None, **params):
    plant = load_robot("arm5dof")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        task = make_task("ellipse", **(task_params or {}))
    unc = make_uncertainty("mass30")  # the CLI default (the model error enters only ĝ here)
    ctrl = make_controller("afcf", plant, unc, task=task, **params)
    result = simulate(plant, task, ctrl, unc, SimConfig(duration=duration))
    return result, task, ctrl


@pytest.fixture(scope="module")
def afcf():
    result, task, ctrl = run()
    assert result.status == "ok", result.reason
    return result, task, ctrl


@pytest.fixture(scope="module", params=list(OTHER_SHAPES))
def afcf_other_shape(request):
    result, task, _ = run(task_params=OTHER_SHAPES[request.param])
    assert result.status == "ok", result.reason
    return request.param, result, task


@pytest.fixture(scope="module")
def afcf_without_fuzzy():
    result, _, _ = run(fuzzy=False)
    assert result.status == "ok", result.reason
    return result


# ------------------------------------------------------------------------------------------ published behaviour
def test_virtual_contour_of_lap_2_lies_on_the_real_contour(afcf):
    result, _, _ = afcf
    rms, peak = result.metrics["contour_rms_per_lap"], result.metrics["contour_max_per_lap"]
    print(f"afcf contour RMS per lap {np.round(np.array(rms) * 1e3, 4)} mm, max {np.round(np.array(peak) * 1e3, 4)}")
    assert rms[0] == pytest.approx(5.448e-3, abs=1e-5) and peak[0] == pytest.approx(10.0e-3, abs=1e-5)
    assert peak[1] < 0.1e-3 and peak[2] < 0.1e-3


def test_contour_error_falls_to_submillimetre_on_other_shapes(afcf_other_shape):
    name, result, _ = afcf_other_shape
    rms, peak = result.metrics["contour_rms_per_lap"], result.metrics["contour_max_per_lap"]
    print(f"{name}: contour RMS per lap {np.round(np.array(rms) * 1e3, 4)} mm, max {np.round(np.array(peak) * 1e3, 4)}")
    assert rms[0] > 5e-3
    assert peak[1] < 0.1e-3 and peak[2] < 0.1e-3
    assert result.metrics["time_out_of_contact"] == 0.0
    assert result.timeseries["f_n"].min() > 0.0


def test_contact_is_kept_throughout(afcf):
    result, _, _ = afcf
    assert result.metrics["time_out_of_contact"] == 0.0
    assert result.timeseries["f_n"].min() > 0.0
    assert result.metrics["contour_updates_skipped"] == 0


def test_force_and_position_errors_fall_lap_by_lap(afcf):
    result, _, _ = afcf
    force = result.metrics["force_rms_per_lap"]
    position = result.metrics["position_rms_per_lap"]
    print(f"afcf force RMS per lap {np.round(force, 3)} N, "
          f"‖e_p‖ RMS per lap {np.round(np.array(position) * 1e3, 3)} mm")
    assert force[0] > force[1] > force[2]
    assert position[0] > position[1] > position[2]
    assert force[2] < 0.6 * force[0] and position[2] < 0.5 * position[0]


def test_the_fuzzy_term_is_what_makes_the_errors_fall(afcf, afcf_without_fuzzy):
    with_fuzzy = afcf[0].metrics["force_rms_per_lap"]
    without = afcf_without_fuzzy.metrics["force_rms_per_lap"]
    print(f"force RMS per lap: with fuzzy {np.round(with_fuzzy, 3)} N, without {np.round(without, 3)} N")
    assert without[2] > 0.95 * without[1]  # a PD on s alone: flat after the first lap
    assert with_fuzzy[2] < 0.3 * without[2]
    # The contour correction is the task's: it does not depend on the fuzzy term.
    assert afcf_without_fuzzy.metrics["contour_max_per_lap"][1] < 0.1e-3


def test_stiffness_error_leaves_the_floor_f_n_times_the_compliance_error():
    result, _, _ = run(task_params={"ke_nominal": 5000.0})
    assert result.status == "ok", result.reason
    ts = result.timeseries
    lap2 = (ts["t"] >= 4.0) & (ts["t"] < 8.0)
    floor = float(np.sqrt(np.mean((ts.loc[lap2, "f_n"] * (1 / 5000.0 - 1 / 10_000.0)) ** 2)))
    rms = result.metrics["contour_rms_per_lap"]
    print(f"afcf, k̂_e = 5000: contour RMS per lap {np.round(np.array(rms) * 1e3, 3)} mm, floor {floor * 1e3:.3f} mm")
    assert rms[2] == pytest.approx(floor, rel=0.05)
    assert result.metrics["time_out_of_contact"] == 0.0


def test_without_gravity_compensation_gravity_pulls_the_tool_off_the_wall():
    """HF96's no-model law: 26 N of gravity point out of the object at the start vertex; the PD force loop
    passes 1/(1 + KΛ/k_e) = 1/7 of it statically, the transient more, and contact is lost in 0.2 s."""
    result, task, ctrl = run(duration=0.3, gravity_compensation=False)
    assert result.status == "ok", result.reason
    lost = result.timeseries.loc[result.timeseries["f_n"] <= 0.0, "t"]
    assert len(lost) and lost.iloc[0] < 0.2
    plant = load_robot("arm5dof")
    q0, _ = task.initial_state(plant)
    _, _, jac, _, _ = plant.task_kinematics(q0, np.zeros(plant.n))
    gravity_force = np.linalg.solve(jac.T, plant.gravity(q0))[:3]  # task force that holds the arm up
    ref = task.new_reference()
    outward = -ref.frame[:, 0]
    assert -gravity_force @ outward > 20.0  # gravity's pull out of the object, N
    assert 1.0 + ctrl.k[0] * ctrl.lam[0] / 10_000.0 == pytest.approx(7.0)


# ------------------------------------------------------------------------------------------ the pieces
def test_afcf_uses_the_compensator_class_of_afhc():
    plant = load_robot("arm5dof")
    task = make_task("ellipse")
    ctrl = make_controller("afcf", plant, make_uncertainty("none"), task=task)
    assert isinstance(ctrl, AdaptiveFuzzyContourController)
    assert type(ctrl.compensator) is DecentralizedFuzzyCompensator
    assert ctrl.compensator.n_rules == 5 * 21 * 21  # docs/controllers.md#afcf: one 21 × 21 table per task axis
    afhc = make_controller("afhc", plant, make_uncertainty("none"), task=make_task("circle"))
    assert isinstance(afhc, AdaptiveFuzzyHybridController)
    assert type(afhc.compensator) is type(ctrl.compensator)
    for method in ("evaluate", "adapt"):
        assert method not in AdaptiveFuzzyContourController.__dict__


def test_with_zero_errors_the_law_presses_f_d_along_n1_and_holds_gravity():
    plant = load_robot("arm5dof")
    task = make_task("ellipse")
    unc = make_uncertainty("none")
    ctrl = make_controller("afcf", plant, unc, task=task)
    q0, qd0 = task.initial_state(plant)
    ref = task.new_reference(unc)
    p, rotation, _, _, _ = plant.task_kinematics(q0, qd0)
    ref.position[:], ref.velocity[:], ref.acceleration[:] = p, 0.0, 0.0
    ref.rotation[:] = rotation
    ctrl.reset()
    tau = ctrl.step(0.0, q0, qd0, ref.force * ref.frame[:, 0], ref)
    jac = plant.task_kinematics(q0, qd0)[2]
    expected = jac.T @ np.concatenate([ref.force * ref.frame[:, 0], np.zeros(2)]) + plant.gravity(q0)
    np.testing.assert_allclose(tau, expected, atol=1e-9)


def test_world_frame_inputs_are_measured_from_the_nominal_path_centre(afcf):
    _, task, ctrl = afcf
    np.testing.assert_allclose(ctrl.origin, [0.50, 0.0, task.z0 + task.height_amplitude])
    assert ctrl.compensator_frame == "world"


def test_reset_returns_the_tables_to_zero(afcf):
    _, _, ctrl = afcf
    assert max(ctrl.compensator.theta_norms()) > 0.0  # learnt during the run
    ctrl.reset()
    assert max(ctrl.compensator.theta_norms()) == 0.0


def test_unknown_and_malformed_parameters_are_refused():
    plant = load_robot("arm5dof")
    task = make_task("ellipse")
    with pytest.raises(ValueError, match="unknown parameter"):
        make_controller("afcf", plant, make_uncertainty("none"), task=task, gamma_ke=1.0)
    with pytest.raises(ValueError, match="compensator_frame"):
        make_controller("afcf", plant, make_uncertainty("none"), task=task, compensator_frame="tool")


def test_afcf_runs_on_the_three_link_arm_in_position_only():
    plant = load_robot("puma560_3link")
    task = make_task("ellipse")
    unc = make_uncertainty("mass30")
    ctrl = make_controller("afcf", plant, unc, task=task)
    assert ctrl.compensator.n_rules == 3 * 21 * 21
    result = simulate(plant, task, ctrl, unc, SimConfig(duration=1.0))
    assert result.status == "ok", result.reason
    assert result.metrics["time_out_of_contact"] == 0.0
    assert math.isfinite(result.metrics["force_error_rms"])

"""HF95 reproduction (docs/metrics.md#what-the-reports-check): adaptive fuzzy hybrid force/position control on the 5-DOF
arm, circle task with unknown stiffness and surface position, and the pieces it is built from.

Published behaviour (HF95 Figs. 3–4): the force error is PD-like in the first 4 s period and is then
driven towards zero; e_p converges fast. Targets on defaults: |e_p| < 1 N by 0.5 s, e_p RMS < 0.05 N in
period 3; force error RMS in period 3 ≤ 0.2 N, ≤ 0.25× period 1 and ≤ 0.3× the same run without the
fuzzy term; tangential error falling period by period; k̂_e within 5 % of k_e only when the regressor
[x_c1, −1] is exciting (zero surface offset), not in the paper's case (5 mm offset).
Each 12 s simulation runs once per module.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.controllers.fuzzy_compensator import DecentralizedFuzzyCompensator, uniform_cores
from fsmc_lab.core.fuzzy import AdaptiveFuzzyTable
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty

KE_TRUE = 10_000.0


def run(controller: str = "afhc", duration: float | None = None, task_params: dict | None = None, **params):
    robot = load_robot("arm5dof")
    task = make_task("circle", **(task_params or {}))
    uncertainty = make_uncertainty("mass30")  # the CLI default; afhc uses no model terms on defaults
    ctrl = make_controller(controller, robot, uncertainty, task=task, **params)
    result = simulate(robot, task, ctrl, uncertainty, SimConfig(duration=duration))
    return result, ctrl


@pytest.fixture(scope="module")
def afhc():
    result, _ = run()
    assert result.status == "ok", result.reason
    return result


@pytest.fixture(scope="module")
def afhc_unbounded():
    """HF95's update without the sampling bound on the learned slopes (``slope_bound: none``)."""
    result, _ = run(slope_bound="none")
    assert result.status == "ok", result.reason
    return result


@pytest.fixture(scope="module")
def afhc_without_fuzzy():
    result, _ = run(fuzzy=False)
    assert result.status == "ok", result.reason
    return result


@pytest.fixture(scope="module")
def identifiable():
    """x_c1 measured from the true surface (zero offset): the regressor [x_c1, −1] varies (docs/controllers.md#afhc)."""
    result, _ = run(task_params={"surface_offset": 0.0}, gamma_ke=1e8, gamma_xi=2.0)
    assert result.status == "ok", result.reason
    return result


# ------------------------------------------------------------------------------------- published behaviour
def test_virtual_force_error_ep_is_below_1N_by_half_a_second_and_tiny_in_period_3(afhc):
    ts, m = afhc.timeseries, afhc.metrics
    late = ts["t"] >= 0.5
    assert np.abs(ts.loc[late, "ctrl_e_p"]).max() < 1.0
    assert m["ep_below_1N_after"] <= 0.5
    assert m["ep_rms_per_period"][2] < 0.05


def test_force_error_is_driven_towards_zero_after_the_first_period(afhc):
    first, second, third = afhc.metrics["force_rms_per_period"]
    print(f"force error RMS per period: {first:.3f} / {second:.3f} / {third:.3f} N")
    assert third <= 0.2
    assert third <= 0.25 * first
    assert afhc.metrics["time_out_of_contact"] == 0.0


def test_fuzzy_term_is_what_removes_the_force_error(afhc, afhc_without_fuzzy):
    with_fuzzy = afhc.metrics["force_rms_per_period"]
    without = afhc_without_fuzzy.metrics["force_rms_per_period"]
    print(f"force RMS per period without the fuzzy term: {[round(v, 3) for v in without]} N")
    assert with_fuzzy[2] <= 0.3 * without[2]
    # without it the loop is a PD plus the stiffness adaptation: the error settles and stays (flat)
    assert without[2] > 0.8 * without[1]


def test_tangential_error_falls_period_by_period_only_with_the_fuzzy_term(afhc, afhc_without_fuzzy):
    laps = afhc.metrics["tangential_rms_per_period"]
    print(f"tangential RMS per period: {[round(v * 1e3, 3) for v in laps]} mm")
    assert laps[0] > laps[1] > laps[2]
    flat = afhc_without_fuzzy.metrics["tangential_rms_per_period"]
    assert flat[2] > 0.9 * flat[1]


def test_stiffness_is_identified_only_when_the_regressor_is_exciting(afhc, identifiable):
    """Paper's case: x_c1 ≈ const (5 mm offset) → only k̂_e x_c1 − ξ̂ converges (k̂_e sinks towards σ);
    zero offset: k̂_e → k_e."""
    assert identifiable.metrics["ke_hat_final"] == pytest.approx(KE_TRUE, rel=0.05)
    assert abs(identifiable.metrics["ke_hat_error_final"]) < 0.05
    assert afhc.metrics["ke_hat_final"] < 0.2 * KE_TRUE
    # ... yet the virtual force matches the measured one: the combination is right
    assert afhc.metrics["ep_rms_per_period"][2] < 0.05


def test_logged_normal_error_is_x_minus_virtual_desired_in_the_project_convention(afhc):
    ts = afhc.timeseries
    row = ts.iloc[-1]
    # x_c1 = n1·(p − p_nominal) with n1 = −z and the nominal surface 5 mm below the true one
    x_c1 = -(row["x_z"] - (0.50 - 0.005))
    assert row["e_0"] == pytest.approx(x_c1 - row["ctrl_xd1_hat"], abs=1e-9)


def test_torque_chatters_at_nyquist_only_while_the_learned_slopes_exceed_the_sampling_limit(afhc_unbounded):
    """Mechanism of afhc's chattering (module docstring): zoh_figure > 2 ⇔ period-2 torque oscillation."""
    afhc = afhc_unbounded
    ts = afhc.timeseries
    tau = ts[[f"tau_{j}" for j in range(5)]].to_numpy()
    nyquist = np.abs(tau[2:] - 2 * tau[1:-1] + tau[:-2]).sum(axis=1)
    unstable = ts["ctrl_zoh_figure"].to_numpy()[2:] > 2.0
    assert afhc.timeseries["ctrl_zoh_figure"].iloc[0] < 1.0  # K alone is far inside the limit
    assert unstable.any() and not unstable.all()
    assert np.median(nyquist[unstable]) > 20 * np.median(nyquist[~unstable])


def test_sampling_figure_before_learning_matches_the_plant_task_inertia():
    robot, task = load_robot("arm5dof"), make_task("circle")
    # no fuzzy term: D = K (+ k̂_e/λ1); with it, the first update already gives the tables a slope
    ctrl = make_controller("afhc", robot, make_uncertainty("none"), task=task, fuzzy=False)
    q, qd = task.initial_state(robot)
    ref = task.new_reference()
    task.update_reference(ref, 0.0)
    ctrl.step(0.0, q, qd, np.zeros(3), ref)
    _, _, jac, _, _ = robot.task_kinematics(q, qd)
    jinv = np.linalg.inv(jac)
    rot = np.eye(5)
    rot[:3, :3] = ref.frame
    inertia = rot.T @ jinv.T @ robot.mass_matrix(q) @ jinv @ rot  # H_x = J⁻ᵀ M J⁻¹ in the task frame
    damping = np.diag([2000.0 + ctrl.ke_hat / 30.0, 2000.0, 2000.0, 20.0, 20.0])  # k̂_e after this step's update
    expected = np.max(np.linalg.eigvals(0.5e-3 * np.linalg.solve(inertia, damping)).real)
    assert ctrl.signals[-1] == pytest.approx(expected, rel=1e-9)


# ------------------------------------------------------------------------------------- controller pieces
def test_reset_restores_zero_rules_and_initial_estimates_so_reruns_are_identical():
    first, ctrl = run(duration=0.3)
    assert ctrl.compensator.theta_norms().max() > 0.0
    assert ctrl.ke_hat != 5000.0
    ctrl.reset()
    assert ctrl.compensator.theta_norms().max() == 0.0
    assert ctrl.ke_hat is None and ctrl.xi_hat == 0.0  # k̂_e(0) is read again from the task (5000 N/m)
    robot, task, uncertainty = load_robot("arm5dof"), make_task("circle"), make_uncertainty("mass30")
    second = simulate(robot, task, ctrl, uncertainty, SimConfig(duration=0.3))
    assert second.timeseries.equals(first.timeseries)
    assert first.timeseries["ctrl_ke_hat"].iloc[0] == 5000.0


@settings(max_examples=60, deadline=None)
@given(theta=st.lists(st.floats(-100, 100), min_size=5 * 7, max_size=5 * 7),
       x=st.floats(-0.2, 0.2), s=st.floats(-3.0, 3.0))
def test_four_rule_evaluation_equals_the_full_fuzzy_basis_expansion(theta, x, s):
    """f = Θᵀξ with all 35 basis functions (clamped inputs) equals the 4-rule evaluation (HF95 Prop. 2)."""
    table = AdaptiveFuzzyTable(uniform_cores(-0.02, 0.03, 7), np.linspace(-1.0, 1.0, 5))
    table.theta[:] = np.reshape(theta, (5, 7))
    xi = np.outer(table.partition_s.memberships(s), table.partition_x.memberships(x))
    assert xi.sum() == pytest.approx(1.0)
    assert table(x, s) == pytest.approx(float(np.sum(table.theta * xi)), abs=1e-9)


def test_compensator_update_touches_four_rules_and_respects_the_deadzone():
    cores_x = [uniform_cores(-0.07, 0.07, 21)] * 2
    cores_s = [uniform_cores(-0.1, 0.1, 21)] * 2
    comp = DecentralizedFuzzyCompensator(cores_x, cores_s, [2e4, 2e4], [-5e-4, -5e-4], [5e-4, 5e-4])
    comp.evaluate([0.0123, 0.0], [0.0371, 3e-4])
    comp.adapt([0.0371, 3e-4], 5e-4)
    changed = comp.tables[0].theta != 0.0
    assert changed.sum() == 4
    # Θ̇ = γ s_Δ ξ: total change γ (s − β) T, shared by the normalized firing strengths
    assert comp.tables[0].theta.sum() == pytest.approx(2e4 * (0.0371 - 5e-4) * 5e-4)
    assert not comp.tables[1].theta.any()  # inside the deadzone: no learning
    assert comp.n_rules == 2 * 21 * 21
    comp.reset()
    assert comp.theta_norms().max() == 0.0


def test_afhc_is_built_from_the_default_config_files():
    from hydra import compose, initialize_config_dir

    from fsmc_lab.cli.commands import CONF_DIR
    from fsmc_lab.config.build import build

    with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
        cfg = compose("config", overrides=["task=circle", "controller=afhc"])
    experiment = build(cfg)
    assert experiment.robot.name == "arm5dof"
    assert experiment.controller.name == "afhc" and experiment.controller.compensator.n_rules == 5 * 21 * 21
    assert experiment.task.duration == 12.0 and experiment.sim.control_period == 0.0005


# ------------------------------------------------------------------------------------- other controllers
def test_smc_runs_the_circle_without_diverging_but_cannot_know_the_surface():
    """Implicit force control aims at nominal surface + f_d/k̂_e: 5 mm + 2 mm beyond the true surface."""
    result, _ = run("smc")
    assert result.status == "ok", result.reason
    assert result.metrics["time_out_of_contact"] == 0.0
    assert result.metrics["tangential_error_rms"] < 1e-3
    expected = KE_TRUE * (0.005 + 10.0 / 5000.0) - 10.0  # ≈ 60 N steady force error
    assert result.metrics["force_rms_per_period"][2] == pytest.approx(expected, rel=0.1)


@pytest.mark.parametrize("controller", ["fsmc1", "fsmc2"])
def test_fuzzy_sliding_mode_controllers_run_on_the_circle(controller):
    result, _ = run(controller, duration=1.0)
    assert result.status == "ok", result.reason
    assert result.metrics["time_out_of_contact"] == 0.0


# ------------------------------------------------------------------------------------- report
def test_report_lists_the_hf95_claims_period_metrics_in_mm_and_plots_ep_and_ke_hat(tmp_path):
    import json

    import yaml

    from fsmc_lab.report import format_number, write_report
    from fsmc_lab.store import runs

    result, _ = run(duration=0.3, task_params={"period": 0.1})
    run_dir = tmp_path / "sweep" / "0"
    (run_dir / ".hydra").mkdir(parents=True)
    config = {"controller": {"name": "afhc"}, "task": {"name": "circle"}, "robot": {"name": "arm5dof"},
              "uncertainty": {"name": "mass30"}, "experiment": "hsufu1995"}
    (run_dir / ".hydra" / "config.yaml").write_text(yaml.safe_dump(config))
    (run_dir / ".hydra" / "overrides.yaml").write_text(yaml.safe_dump(["+experiment=hsufu1995"]))
    runs.write_results(run_dir, result)
    out = write_report([tmp_path / "sweep"], tmp_path / "hf.md")
    text = out.read_text()
    assert "## Published vs ours: Hsu & Fu 1995" in text and "Fig. 4: the virtual force error e_p" in text
    assert "tangential_rms_per_period [mm]" in text
    tangential_mm = json.loads((run_dir / "metrics.json").read_text())["tangential_rms_per_period"][0] * 1e3
    assert f"[{format_number(tangential_mm)}, " in text  # shown in mm, metrics.json holds metres
    for name in ("signal_e_p.png", "signal_ke_hat.png", "signal_xi_hat.png", "signal_f_err.png"):
        assert (tmp_path / "hf_plots" / name).is_file()

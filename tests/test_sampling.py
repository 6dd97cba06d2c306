"""The sampled loop: the loop figure K_d T each law reports, the warning, and the period-2 oscillation it
predicts (docs/sampling.md).

Thresholds: a run "chatters at the Nyquist frequency" when more than half of its torque variation comes
from increments that flip sign at both neighbours (``torque_period2_share`` > 0.5); it is smooth when the
share is below 0.3 (the adaptive laws' small per-sample updates give 0.2-0.25 without any oscillation, an
oscillating run gives > 0.8).
"""

from __future__ import annotations

import numpy as np
import pytest

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.controllers.sliding_mode import (
    FSMC2_DEFAULT,
    FSMC2_TABLE,
    FSMC2_TABLE_LITERAL,
    M99_GAINS,
    make_switching_law,
    resolve_table,
)
from fsmc_lab.core.metrics import chattering_index, high_frequency_torque, period2_share, torque_metrics
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, check_sampling, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty

SMOOTH, CHATTERING = 0.3, 0.5


def fsmc2_law(table):
    return make_switching_law("fsmc2", cores_sp=FSMC2_DEFAULT["cores_sp"], cores_d=FSMC2_DEFAULT["cores_d"],
                              table=resolve_table(table, FSMC2_DEFAULT["output_sets"]))


# ------------------------------------------------------------------------------ the figure from the table
def test_fsmc2_slope_is_the_steepest_row_not_the_d0_row():
    literal, default = fsmc2_law(FSMC2_TABLE_LITERAL), fsmc2_law(FSMC2_TABLE)
    # dy/d(s/φ) across s_p = 0 per row Z, S, M, P: (Δy / Δs_p) / √2 with Δs_p = 2√2/7
    np.testing.assert_allclose(literal.row_slopes, [0.5, 1.5, 2.5, 3.5], rtol=1e-12)
    np.testing.assert_allclose(default.row_slopes, [0.5, 1.5, 1.5, 1.5], rtol=1e-12)
    assert literal.slope_at_origin == pytest.approx(0.5) and literal.max_slope == pytest.approx(3.5)
    assert default.max_slope == pytest.approx(1.5)


def test_fsmc2_max_slope_bounds_a_finite_difference_anywhere_in_the_table():
    """Along ė both table inputs move (s_p and d): the ė-direction bound holds the finite differences and is
    reached; the along-s slope alone is exceeded."""
    law = fsmc2_law(FSMC2_TABLE_LITERAL)
    lam, phi, rng = 50.0, 0.005, np.random.default_rng(3)
    # e_N, ė_N over the table's inside: the steepest corners are reached only near them, hence many points
    e_n, ed_n = rng.uniform(-1.2, 1.2, 20000), rng.uniform(-1.2, 1.2, 20000)
    h = 1e-9  # a step in ė at fixed e
    worst = max(abs(law(a * phi / lam, b * phi + h, lam, phi) - law(a * phi / lam, b * phi, lam, phi)) / (h / phi)
                for a, b in zip(e_n, ed_n, strict=True))
    assert law.max_slope < worst <= law.max_ed_slope * (1 + 1e-6)
    assert worst > 0.99 * law.max_ed_slope


@pytest.mark.parametrize("table", [FSMC2_TABLE, FSMC2_TABLE_LITERAL])
@pytest.mark.parametrize("d_gain", [0.5, 1.0, 2.0])
def test_fsmc2_ed_slopes_are_the_directional_derivative_along_the_velocity_error(table, d_gain):
    law = make_switching_law("fsmc2", cores_sp=FSMC2_DEFAULT["cores_sp"], cores_d=FSMC2_DEFAULT["cores_d"],
                             table=resolve_table(table, FSMC2_DEFAULT["output_sets"]), d_gain=d_gain)
    lam, phi, rng = 50.0, 0.005, np.random.default_rng(7)
    e, ed = rng.uniform(-3e-4, 3e-4, 3000), rng.uniform(-0.03, 0.03, 3000)
    h = 1e-9
    numeric = np.array([-(law(a, b + h, lam, phi) - law(a, b - h, lam, phi)) * phi / (2 * h)
                        for a, b in zip(e, ed, strict=True)])
    analytic = law.ed_slopes(e, ed, lam, phi)
    # away from the cores' lines (kinks of the interpolation) the two agree to the finite difference's error
    np.testing.assert_allclose(np.median(np.abs(analytic - numeric)), 0.0, atol=1e-6)
    assert np.mean(np.abs(analytic - numeric) < 1e-5) > 0.99
    assert analytic.max() <= law.max_ed_slope * (1 + 1e-9)


@pytest.mark.parametrize(("name", "period", "above"), [("fsmc2", 0.5e-3, False), ("fsmc2", 1e-3, True),
                                                        ("fsmc2_literal", 0.5e-3, True)])
def test_fsmc2_warning_names_the_axis_and_the_limit(name, period, above):
    robot, task, unc = load_robot("puma560_3link"), make_task("plane"), make_uncertainty("mass30")
    ctrl = make_controller(name, robot, unc, task=task, control_period=period)
    warnings, info = check_sampling(ctrl, period, "zoh")
    figure = max(info["sampling_kd_t"])
    slope = 3.5 if name == "fsmc2_literal" else 1.5
    g, k, lam, phi = (np.array(M99_GAINS[key]) for key in ("g", "k", "lam", "phi"))
    assert figure == pytest.approx(max(g * (lam + slope * k / phi) * period), rel=1e-12)
    assert (figure > 2.0) == above
    assert any(("above the stability limit" in w) == above and "task axis" in w for w in warnings)


# ------------------------------------------------------------------------------ metrics on known signals
def test_hf_rms_of_a_nyquist_oscillation_does_not_depend_on_the_rate_but_the_total_variation_does():
    out = {}
    for rate in (2000.0, 4000.0):
        t = np.arange(0.0, 1.0, 1.0 / rate)
        tau = (np.sin(2 * np.pi * t) + 0.5 * (-1.0) ** np.arange(len(t)))[:, None]
        out[rate] = (float(np.sqrt(np.mean(high_frequency_torque(t, tau) ** 2))), chattering_index(t, tau),
                     period2_share(tau))
    # the ±0.5 zig-zag passes whole (RMS 0.5), the 1 Hz sine hardly at all
    assert out[2000.0][0] == pytest.approx(0.5, rel=1e-3) and out[4000.0][0] == pytest.approx(0.5, rel=1e-3)
    assert out[4000.0][1] == pytest.approx(2 * out[2000.0][1], rel=0.01)
    assert out[2000.0][2] > 0.99 and out[4000.0][2] > 0.99


def test_hf_rms_of_a_smooth_torque_is_the_moving_average_residue():
    rate, f = 2000.0, 3.0
    t = np.arange(0.0, 2.0, 1.0 / rate)
    tau = np.sin(2 * np.pi * f * t)[:, None]
    hf = high_frequency_torque(t, tau, window=0.01)
    # the trapezoidal mean over ±h samples of sin(ωt) is sin(ωt)·[Σ_{|k|≤h} cos kωT − cos hωT]/(2h)
    h, w = 10, 2 * np.pi * f / rate
    gain = (np.sin((2 * h + 1) * w / 2) / np.sin(w / 2) - np.cos(h * w)) / (2 * h)
    assert float(np.sqrt(np.mean(hf**2))) == pytest.approx((1 - gain) / np.sqrt(2), rel=0.01)
    assert period2_share(tau) < 1e-9


def test_saturation_metrics_count_the_demand_above_the_limit():
    t = np.arange(0.0, 1.0, 1e-3)
    demanded = np.column_stack([150.0 * np.sin(2 * np.pi * t), np.zeros_like(t)])
    limits = np.array([100.0, 50.0])
    applied = np.clip(demanded, -limits, limits)
    m = torque_metrics(t, applied, demanded, limits)
    # |sin| > 2/3 for a fraction 1 − (2/π) asin(2/3) of the period
    assert m["saturated_fraction_per_joint"][0] == pytest.approx(1 - 2 / np.pi * np.arcsin(2 / 3), abs=2e-3)
    assert m["saturated_fraction_per_joint"][1] == 0.0
    assert m["peak_torque"] == pytest.approx(100.0) and m["peak_torque_demanded"] == pytest.approx(150.0, rel=1e-4)


# ------------------------------------------------------------------------------ whole runs (slow)
def plane_run(name, uncertainty="none", duration=1.0, sim=None, **params):
    robot, task, unc = load_robot("puma560_3link"), make_task("plane"), make_uncertainty(uncertainty)
    period = (sim or {}).get("control_period", 0.5e-3)
    ctrl = make_controller(name, robot, unc, task=task, control_period=period, **params)
    result = simulate(robot, task, ctrl, unc, SimConfig(duration=duration, **(sim or {})))
    assert result.status == "ok", result.reason
    return result


def phi_for_figure(figure, slope, period=0.5e-3):
    """φ (same on every axis) that puts the largest K_d T = G(λ + slope k/φ)T of M99's gains at ``figure``."""
    g, k, lam = (np.array(M99_GAINS[key]) for key in ("g", "k", "lam"))
    return float(np.max(slope * k / (figure / (g * period) - lam)))


@pytest.mark.slow
def test_smc_period2_onset_is_at_kd_t_2():
    """sat has slope 1 everywhere in the layer: the oscillation starts where K_d T crosses 2 (exact model)."""
    below = plane_run("smc", phi=[phi_for_figure(1.9, 1.0)] * 3)
    above = plane_run("smc", phi=[phi_for_figure(2.1, 1.0)] * 3)
    assert max(below.info["sampling_kd_t"]) == pytest.approx(1.9, rel=1e-9)
    assert below.metrics["torque_period2_share"] < 0.05
    assert above.metrics["torque_period2_share"] > 0.9
    assert above.metrics["torque_hf_rms"] > 100 * below.metrics["torque_hf_rms"]


@pytest.mark.slow
def test_fsmc2_table_figure_predicts_the_period2_onset():
    """Default table: no oscillation at a table figure of 1.9, one by 2.4 (onset within 20 % of 2); the
    d = 0 row alone would put the second run at 0.9 and predict nothing."""
    below = plane_run("fsmc2", phi=[phi_for_figure(1.9, 1.5)] * 3)
    above = plane_run("fsmc2", phi=[phi_for_figure(2.4, 1.5)] * 3)
    assert below.metrics["torque_period2_share"] < 0.1
    assert above.metrics["torque_period2_share"] > CHATTERING
    assert above.metrics["zoh_figure_max"] == pytest.approx(2.4, rel=1e-9)
    assert any("above the stability limit" in w for w in above.warnings)


@pytest.mark.slow
def test_fsmc2_at_1khz_chatters_and_is_warned_about():
    result = plane_run("fsmc2", uncertainty="mass30", duration=1.0, sim={"control_period": 1e-3, "dt": 0.5e-3})
    assert result.metrics["zoh_figure_max"] > 3.0 and result.metrics["zoh_above_limit_from"] == 0.0
    assert any("above the stability limit" in w and "task axis" in w for w in result.warnings)
    assert result.metrics["torque_period2_share"] > CHATTERING


@pytest.mark.slow
def test_fsmc2_default_is_smooth_on_the_plane_where_the_literal_table_chatters():
    default = plane_run("fsmc2", uncertainty="mass30", duration=1.5)
    literal = plane_run("fsmc2_literal", uncertainty="mass30", duration=1.5)
    assert default.metrics["torque_period2_share"] < 0.1
    assert literal.metrics["torque_period2_share"] > CHATTERING
    assert literal.metrics["torque_hf_rms"] > 4 * default.metrics["torque_hf_rms"]
    # same force tracking within 2 %
    assert default.metrics["force_sse"] == pytest.approx(literal.metrics["force_sse"], rel=0.02)


@pytest.mark.slow
def test_hf_rms_of_a_smooth_run_does_not_scale_with_the_sample_rate():
    slow = plane_run("smc", duration=1.0)
    fast = plane_run("smc", duration=1.0, sim={"dt": 0.25e-3, "control_period": 0.25e-3})
    assert slow.metrics["torque_period2_share"] < SMOOTH and fast.metrics["torque_period2_share"] < SMOOTH
    assert fast.metrics["torque_hf_rms"] == pytest.approx(slow.metrics["torque_hf_rms"], rel=0.2)


def afhc_run(duration, **params):
    robot, task, unc = load_robot("arm5dof"), make_task("circle"), make_uncertainty("mass30")
    ctrl = make_controller("afhc", robot, unc, task=task, **params)
    result = simulate(robot, task, ctrl, unc, SimConfig(duration=duration))
    assert result.status == "ok", result.reason
    return result


@pytest.mark.slow
def test_afhc_unbounded_slopes_pass_the_limit_with_a_warning_and_the_bounded_ones_do_not():
    """HF95's update: the learned slopes take the figure past 2 (in lap 2) and the torque oscillates at
    the Nyquist frequency; the sampling bound keeps the figure below 0.8 × 2 at the current pose."""
    unbounded = afhc_run(7.0, slope_bound="none")
    bounded = afhc_run(7.0)
    m = unbounded.metrics
    assert m["zoh_figure_max"] > 2.0 and 4.0 < m["zoh_above_limit_from"] < 7.0
    assert any("above the stability limit" in w and "task axis" in w for w in unbounded.warnings)
    assert m["torque_period2_share"] > CHATTERING
    b = bounded.metrics
    assert b["zoh_figure_max"] < 2.0 and b["zoh_above_limit_from"] is None
    assert b["torque_period2_share"] < SMOOTH
    # the bound caps what the tables learn on the axis of the fastest mode (a tilt axis)
    axis = m["zoh_figure_axis"]
    assert b["learned_slope_max"][axis] < 0.9 * m["learned_slope_max"][axis] and m["slope_bounds"] is None
    # the force tracking does not depend on the bound (within 10 %)
    assert b["force_error_rms"] == pytest.approx(m["force_error_rms"], rel=0.1)


def ellipse_run(name, duration, **params):
    robot, task, unc = load_robot("arm5dof"), make_task("ellipse"), make_uncertainty("mass30")
    ctrl = make_controller(name, robot, unc, task=task, **params)
    result = simulate(robot, task, ctrl, unc, SimConfig(duration=duration))
    assert result.status == "ok", result.reason
    return result


@pytest.mark.slow
def test_afcf_default_is_smooth_on_the_ellipse():
    result = ellipse_run("afcf", 4.0)
    assert result.metrics["zoh_figure_max"] < 2.0
    assert result.metrics["torque_period2_share"] < SMOOTH


@pytest.mark.slow
def test_fsmc2_default_table_cuts_the_nyquist_torque_on_the_ellipse():
    """The literal table's HF torque on the ellipse is > 10× the default table's."""
    default, literal = ellipse_run("fsmc2", 2.0, d_gain=0.5), ellipse_run("fsmc2_literal", 2.0)
    assert literal.metrics["torque_period2_share"] > CHATTERING
    assert literal.metrics["torque_hf_rms"] > 10 * default.metrics["torque_hf_rms"]


@pytest.mark.slow
def test_visited_state_figure_sees_the_ellipse_chattering_of_fsmc2_and_its_default_avoids_it():
    """With G_d = 1 the tangent axis sits in the steep rows: at the visited states K_d T (both inputs moving
    with ė) is above 2 for more than 1 % of the samples, the run is warned about and the torque oscillates
    at the Nyquist frequency (period-2 share > 0.5); with the ellipse default G_d = 0.5 neither."""
    literal_gain, default = ellipse_run("fsmc2", 3.0, d_gain=1.0), ellipse_run("fsmc2", 3.0, d_gain=0.5)
    m, d = literal_gain.metrics, default.metrics
    assert m["zoh_visited_above_limit_share"] > 0.01 and m["torque_period2_share"] > CHATTERING
    assert any("at the visited states" in w for w in literal_gain.warnings)
    assert d["zoh_visited_above_limit_share"] < 0.01 and d["torque_period2_share"] < SMOOTH
    assert not any("at the visited states" in w for w in default.warnings)
    assert d["torque_hf_rms"] < 0.75 * m["torque_hf_rms"]  # 0.71 against 1.13 N m in 3 s (0.77 against 2.22 in 12 s)


@pytest.mark.slow
def test_visited_state_figure_is_quiet_for_the_smooth_plane_run_and_warns_for_the_literal_table():
    default = plane_run("fsmc2", uncertainty="mass30", duration=1.5)
    literal = plane_run("fsmc2_literal", uncertainty="mass30", duration=1.5)
    assert default.metrics["zoh_visited_above_limit_share"] < 0.01
    assert literal.metrics["zoh_visited_above_limit_share"] > 0.03
    assert any("at the visited states" in w for w in literal.warnings)
    assert not any("at the visited states" in w for w in default.warnings)


def test_fsmc2_on_the_ellipse_defaults_to_the_smaller_d_gain_and_the_command_line_wins():

    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    import fsmc_lab
    from fsmc_lab.config.build import register_schemas

    register_schemas()
    GlobalHydra.instance().clear()
    with initialize_config_dir(str(fsmc_lab.locations.CONF_DIR), version_base="1.3"):
        ellipse = compose("config", overrides=["controller=fsmc2", "task=ellipse"])
        plane = compose("config", overrides=["controller=fsmc2", "task=plane"])
        literal = compose("config", overrides=["controller=fsmc2", "task=ellipse", "controller.d_gain=1.0"])
    GlobalHydra.instance().clear()
    assert ellipse.controller.d_gain == 0.5 and plane.controller.d_gain == 1.0 and literal.controller.d_gain == 1.0
    assert "sweep" in ellipse.gains.chosen_after


@pytest.mark.slow
def test_afhc_default_has_no_nyquist_component_on_the_ellipse():
    """afhc on HF96's task: its high-frequency torque is broadband (period-2 share ≈ 0.03 over 12 s), not a
    sampled-loop limit cycle, and its learned-slope figure stays below the limit."""
    result = ellipse_run("afhc", 4.0)
    assert result.metrics["zoh_figure_max"] < 2.0
    assert result.metrics["torque_period2_share"] < SMOOTH

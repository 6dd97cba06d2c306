"""J reproduction (docs/metrics.md#what-the-reports-check): fsmhic on the 6-DOF PUMA 560, tilted plane with friction and
impact.

Published (J §IV): bounded impact at ≈ 0.29 s, then chattering-free tracking of the circle and of F_d.
Targets: impact within 10 % of M_d/C_d + h0 C_d/F_d; peak f_n < 1.5 F_d; no contact loss after the impact;
force error RMS after the impact < 0.1 N; circle RMS < μF_d/K_d + 0.2 mm; chattering fuzzy/sign < 0.05 with
the same E — for the exact model and ±30 % mass/inertia errors. Plus the identities the design rests on.

Each case is simulated once per module on **6 s** instead of the published 20 s (a 20 s run takes ~10 s
of wall time; ten of them would not fit the suite's two-minute budget on the shared machine): 6 s covers
the approach, the impact (0.29 s), the settling, the circle's 1 s speed ramp and one full lap at speed.
The 20 s runs are in ``experiments/jafari.yaml`` and ``reports/jafari.md``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.controllers.fsmhic import (
    FSMHIC_DEFAULTS,
    JAFARI_OUTPUT_SETS,
    JAFARI_TABLE,
    compensator_gains,
    reaching_time,
    reaching_time_bound,
    resolve_jafari_table,
)
from fsmc_lab.core.fuzzy import FuzzySystem2
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty

DURATION = 6.0
PERIOD = 1e-3
SIM = SimConfig(dt=PERIOD, control_period=PERIOD, duration=DURATION)
#: uncertainty cases: the exact model (friction included), and ±30 % on every link's mass and inertia
#: (random draw of mass30, all +30 %, all −30 %; the controller does not model friction in these).
MODELS = {
    "exact": ("exact", {}),
    "mass30_random": ("mass30", {"seed": 0}),
    "mass30_plus": ("mass30", {"pattern": "fixed", "fixed_pattern": [1.0] * 6}),
    "mass30_minus": ("mass30", {"pattern": "fixed", "fixed_pattern": [-1.0] * 6}),
}
MU, F_D = 0.2, 10.0
M_D, C_D, K_D_T = 1.0, 150.0, 4000.0   # normal-axis M_d, C_d and tangential K_d of conf/controller/fsmhic.yaml


def run(model: str = "exact", duration: float = DURATION, task_params: dict | None = None, **params):
    preset, overrides = MODELS[model]
    robot = load_robot("puma560")
    task = make_task("tilted_plane", **(task_params or {}))
    uncertainty = make_uncertainty(preset, **overrides)
    controller = make_controller("fsmhic", robot, uncertainty, task=task, control_period=PERIOD, **params)
    sim = SimConfig(dt=PERIOD, control_period=PERIOD, duration=duration)
    result = simulate(robot, task, controller, uncertainty, sim)
    assert result.status == "ok", result.reason
    return result, controller, task


@pytest.fixture(scope="module")
def runs() -> dict:
    """(law, model) → metrics, each case simulated once."""
    return {(law, model): run(model, reaching=law)[0].metrics for law in ("fuzzy", "sign") for model in MODELS}


CASES = [(law, model) for law in ("fuzzy", "sign") for model in MODELS]


# ---------------------------------------------------------------------------------------------- identities
@given(st.integers(min_value=0, max_value=10_000))
def test_on_the_sliding_surface_the_error_obeys_the_objective_impedance(seed):
    """J eqs. (19)–(23): with z = −F2⁻¹(ė_I + F1 e) (s_s = 0) and ṡ_s = 0, ë_I = −F2ż − F1ė equals
    M_d⁻¹(−C_d ė_I − K_d e − e_f) for any state, any negative semi-definite A (not only diagonal)."""
    rng = np.random.default_rng(seed)
    n = 6
    inertia = np.diag(rng.uniform(0.5, 3.0, n))
    damping = np.diag(rng.uniform(10.0, 200.0, n))
    stiffness = np.diag(rng.uniform(0.0, 5000.0, n))
    root = rng.normal(size=(n, n))
    a = -root @ root.T * rng.uniform(0.0, 2.0)
    f1 = np.diag(rng.uniform(0.0, 30.0, n))
    f2 = np.diag(rng.uniform(0.5, 2.0, n) * rng.choice([-1.0, 1.0], n))
    kvz, kpz, kfz = compensator_gains(inertia, damping, stiffness, a, f1, f2)
    e, ed, ed_i, e_f = (rng.normal(size=n) for _ in range(4))
    z = -np.linalg.solve(f2, ed_i + f1 @ e)
    assert np.allclose(ed_i + f1 @ e + f2 @ z, 0.0)            # s_s = 0
    zdot = a @ z + kpz @ e - np.linalg.solve(f2, f1) @ ed + kvz @ ed_i + kfz @ e_f
    edd_i = -f2 @ zdot - f1 @ ed                                 # ṡ_s = 0
    objective = np.linalg.solve(inertia, -damping @ ed_i - stiffness @ e - e_f)
    np.testing.assert_allclose(edd_i, objective, rtol=1e-10, atol=1e-10 * np.abs(objective).max())


def test_controller_gains_are_the_identity_gains_of_the_config():
    _, controller, _ = run(duration=PERIOD)
    g = controller.gains
    kvz, kpz, kfz = compensator_gains(g.inertia, g.damping, g.stiffness, g.a, g.f1, g.f2)
    np.testing.assert_array_equal(g.kvz, kvz)
    # With the defaults (A = −I, F2 = I, F1 = 20 I, M_d = I): K_vz = C_d − I, K_pz = K_d − 20 I, K_fz = I.
    np.testing.assert_allclose(np.diag(g.kvz), np.array(FSMHIC_DEFAULTS["desired_damping"]) - 1.0)
    np.testing.assert_allclose(np.diag(g.kpz), np.array(FSMHIC_DEFAULTS["desired_stiffness"]) - 20.0)
    np.testing.assert_allclose(kfz, np.eye(6))


@given(st.floats(-1.5, 1.5), st.floats(-1.5, 1.5))
def test_reaching_table_is_antisymmetric_and_opposes_s(s, sdot):
    table = resolve_jafari_table(JAFARI_TABLE, JAFARI_OUTPUT_SETS)
    fuzzy = FuzzySystem2(FSMHIC_DEFAULTS["cores"], FSMHIC_DEFAULTS["cores"], table)
    assert fuzzy(s, sdot) == pytest.approx(-fuzzy(-s, -sdot), abs=1e-12)
    assert fuzzy(s, 0.0) * s <= 0.0            # on ṡ_s = 0 the law pushes s_s back towards 0
    assert fuzzy(0.0, sdot) == 0.0             # J Table 1's ZE column
    assert -1.0 <= fuzzy(s, sdot) <= 1.0


def test_table_is_read_in_the_papers_orientation():
    """J Table 1 row ṡ_s = ZE reads NB NM NS ZE PS PM PB for s_s = PB … NB."""
    table = resolve_jafari_table(JAFARI_TABLE, JAFARI_OUTPUT_SETS)
    fuzzy = FuzzySystem2(FSMHIC_DEFAULTS["cores"], FSMHIC_DEFAULTS["cores"], table)
    assert fuzzy(1.0, 0.0) == -1.0 and fuzzy(-1.0, 0.0) == 1.0
    assert fuzzy(1.0, -1.0) == 0.0             # s_s PB, ṡ_s NB: already returning fast
    assert fuzzy(-1.0 / 3, 2.0 / 3) == pytest.approx(JAFARI_OUTPUT_SETS["ZE"])   # row PM, column NS: ZE
    assert fuzzy(-1.0, 2.0 / 3) == pytest.approx(JAFARI_OUTPUT_SETS["PS"])       # row PM, column NB: PS


def test_reset_restores_z0_and_a_rerun_is_bit_identical():
    first, controller, task = run(duration=0.4)
    robot, uncertainty = load_robot("puma560"), make_uncertainty("exact")
    again = simulate(robot, task, controller, uncertainty, SimConfig(dt=PERIOD, control_period=PERIOD, duration=0.4))
    np.testing.assert_array_equal(first.timeseries.to_numpy(), again.timeseries.to_numpy())
    controller.reset()
    assert not controller.z.any() and not controller.started


def test_sliding_initial_z_starts_on_the_surface_and_zero_z_does_not():
    on, _, _ = run(duration=0.01, task_params={"initial_offset": (0.0, 0.005, 0.0)})
    off, _, _ = run(duration=0.01, task_params={"initial_offset": (0.0, 0.005, 0.0)}, z_initial="zero")
    assert on.timeseries["ctrl_s_1"].iloc[0] == pytest.approx(0.0, abs=1e-12)
    assert off.timeseries["ctrl_s_1"].iloc[0] == pytest.approx(20.0 * 0.005)   # F1 e(0)


def test_1khz_is_inside_the_sampling_limit_without_a_warning():
    """ωT of the coupled sliding loop ≈ 1.2 at 1 kHz: below the simulator's warning level 0.8·2."""
    result, controller, _ = run(duration=PERIOD)
    figure = np.max(controller.sampling_figure(PERIOD))
    assert 0.5 < figure < 1.6 and not result.warnings
    assert np.max(controller.sampling_figure(PERIOD / 2)) == pytest.approx(figure / 2)


# ---------------------------------------------------------------------------------------------- published behaviour
@pytest.mark.parametrize("case", CASES, ids=["-".join(c) for c in CASES])
def test_impact_time_is_set_by_the_impedance_and_the_start_height(runs, case):
    """M_d ë + C_d ė = F_d in free space: speed → F_d/C_d after a lag M_d/C_d (docs/tasks.md#tilted_plane)."""
    predicted = M_D / C_D + 0.019 * C_D / F_D            # 0.292 s; J: ≈ 0.29 s
    assert runs[case]["impact_time"] == pytest.approx(predicted, rel=0.10)


@pytest.mark.parametrize("case", CASES, ids=["-".join(c) for c in CASES])
def test_impact_force_is_bounded_and_contact_is_never_lost(runs, case):
    m = runs[case]
    assert m["impact_peak_force"] < 1.5 * F_D
    assert m["contact_lost_after_impact"] == 0.0 and m["contact_losses_after_impact"] == 0


@pytest.mark.parametrize("case", CASES, ids=["-".join(c) for c in CASES])
def test_force_tracks_fd_after_the_impact(runs, case):
    assert runs[case]["force_error_rms_after_impact"] < 0.1


@pytest.mark.parametrize("case", CASES, ids=["-".join(c) for c in CASES])
def test_circle_error_is_within_the_friction_floor(runs, case):
    """J eq. 17 keeps the friction force μF_d in e_f on the tangential axes: K_d e = −μF_d v̂
    (docs/controllers.md#fsmhic)."""
    floor = MU * F_D / K_D_T                             # 0.5 mm
    assert runs[case]["path_error_rms"] < floor + 0.2e-3


def test_friction_floor_is_the_mechanism_of_the_circle_error():
    """Exact model: the error sits on the floor μF_d/K_d; zeroing e_f on the position axes removes it."""
    with_friction, _, _ = run("exact", duration=3.0)
    without, _, _ = run("exact", duration=3.0, tangential_force_error=False)
    floor = MU * F_D / K_D_T
    assert with_friction.metrics["path_error_max"] == pytest.approx(floor, rel=0.02)
    assert without.metrics["path_error_max"] < 0.01 * floor


@pytest.mark.parametrize("model", list(MODELS))
def test_fuzzy_reaching_law_moves_the_torque_far_less_than_the_sign_law(runs, model):
    fuzzy, sign = runs[("fuzzy", model)], runs[("sign", model)]
    assert fuzzy["chattering_index"] / sign["chattering_index"] < 0.05


# ---------------------------------------------------------------------------------------------- reaching phase
@pytest.fixture(scope="module")
def reaching():
    """5 mm tangential start offset with z(0) = 0: s_s(0) = F1 e(0) = 0.1 m/s on axis n2; exact model."""
    out = {}
    for law in ("sign", "fuzzy"):
        result, controller, _ = run("exact", duration=0.25, task_params={"initial_offset": (0.0, 0.005, 0.0)},
                                    z_initial="zero", reaching=law)
        ts = result.timeseries
        s = np.column_stack([ts[f"ctrl_s_{i}"] for i in range(6)])
        bound = reaching_time_bound(controller.inertia_r0, np.diag(controller.sliding_damping),
                                    controller.gains.reaching_gain, s[0])
        out[law] = (ts["t"].to_numpy(), s, bound, result.metrics)
    return out


def test_sign_law_reaches_the_sliding_surface_within_the_eq40_bound(reaching):
    t, s, bound, _ = reaching["sign"]
    crossed = np.nonzero(np.sign(s[:, 1]) != np.sign(s[0, 1]))[0]
    assert len(crossed) and t[crossed[0]] <= bound
    assert math.isfinite(bound)


def test_fuzzy_law_reaches_only_asymptotically(reaching):
    """The fuzzy law's ZE cells make |τ_fs| → 0 with s_s: V̇ ≤ −c3V − c4√V fails and s_s decays without
    ever crossing zero, so J eq. (40) bounds only the sign law (docs/controllers.md#fsmhic)."""
    t, s, bound, _ = reaching["fuzzy"]
    assert np.all(np.sign(s[1:, 1]) == np.sign(s[0, 1]))
    assert abs(s[-1, 1]) < 1e-3 * abs(s[0, 1])


def test_the_run_metrics_carry_the_reaching_time_and_the_eq40_bound(reaching):
    t, s, bound, metrics = reaching["sign"]
    crossed = np.nonzero(np.sign(s[:, 1]) != np.sign(s[0, 1]))[0]
    assert metrics["reaching_time"] == pytest.approx(t[crossed[0]] - t[0])
    assert metrics["reaching_time_bound"] == pytest.approx(bound)
    assert metrics["reaching_time_over_bound"] == pytest.approx((t[crossed[0]] - t[0]) / bound)
    assert reaching["fuzzy"][3]["reaching_time"] is None  # asymptotic: never crosses in the run
    assert reaching["fuzzy"][3]["reaching_time_bound"] == pytest.approx(bound)


def test_reaching_time_is_the_last_first_crossing_of_the_components_that_started_off():
    t = np.linspace(0.0, 1.0, 11)
    s = np.zeros((11, 3))
    s[:, 0] = 0.45 - t  # changes sign at the 0.5 sample
    s[:, 1] = t - 0.75  # starts negative, positive from the 0.8 sample
    s[:, 2] = 0.001  # within σ: not a reaching component
    sigma = np.array([0.1, 0.1, 0.1])
    assert reaching_time(t, s, sigma) == pytest.approx(0.8)
    assert reaching_time(t, s[:, 2:], sigma[2:]) is None  # nothing started off the surface
    stuck = s.copy()
    stuck[:, 1] = -1.0
    assert reaching_time(t, stuck, sigma) is None  # one component never reaches


def test_robust_term_scales_with_the_model_error_bound_and_keeps_the_behaviour():
    """K τ_df with δ_T = ε_M|M̂_r||r̈_eq| + ε_G|Ĝ_r| + δ_0 (J Theorem 3.1, our reading): on with K = 1 it adds
    to the reaching output and the impact is unchanged (docs/controllers.md#fsmhic: K > 0 changes the torque, not the
    impact)."""
    off, _, _ = run("mass30_plus", duration=0.5)
    on, controller, _ = run("mass30_plus", duration=0.5, robust_gain=1.0, robust_bound=[0.5] * 6)
    assert controller.robust_gain == 1.0
    assert on.metrics["impact_time"] == pytest.approx(off.metrics["impact_time"], abs=2e-3)
    assert on.metrics["impact_peak_force"] < 1.5 * F_D
    assert not np.array_equal(on.timeseries["tau_1"].to_numpy(), off.timeseries["tau_1"].to_numpy())


def test_saturation_reaching_law_is_minus_e_sat_of_s_over_the_boundary_layer():
    """``reaching: saturation`` (J's "traditional SMC with boundary layer" read as the same VSMRC structure):
    the logged reaching output is −E sat(s_s/φ) at every sample, inside the layer (linear, slope E/φ) and beyond
    it (±E); the 20 mm start with z(0) = 0 puts s_s 20σ off the surface, so both occur."""
    result, controller, _ = run(duration=0.4, reaching="saturation", boundary_layer=[0.01] * 6, z_initial="zero",
                                task_params={"initial_offset": [0.0, 0.02, 0.02]})
    np.testing.assert_array_equal(controller.boundary_layer, [0.01] * 6)
    ts = result.timeseries
    s = np.column_stack([ts[f"ctrl_s_{i}"] for i in range(6)])
    reach = np.column_stack([ts[f"ctrl_reach_{i}"] for i in range(6)])
    e = np.asarray(FSMHIC_DEFAULTS["reaching_gain"])
    np.testing.assert_allclose(reach, -e * np.clip(s / 0.01, -1.0, 1.0), rtol=1e-12, atol=1e-12)
    inside = np.abs(s[:, 1]) < 0.01
    assert inside.any() and (~inside).any()
    assert np.all(np.abs(reach[~inside, 1]) == e[1])


def test_saturation_law_sampling_figure_uses_the_boundary_layer_slope():
    """The coupled velocity loop adds E/φ (saturation) as it adds E/σ (fuzzy): equal for φ = σ, larger for a
    thinner layer; the sign law, a relay, adds nothing."""
    robot, task, unc = load_robot("puma560"), make_task("tilted_plane"), make_uncertainty("exact")
    build = lambda **p: make_controller("fsmhic", robot, unc, task=task, control_period=PERIOD, **p)  # noqa: E731
    fuzzy, same = build().sampling_figure(PERIOD), build(reaching="saturation").sampling_figure(PERIOD)
    thin = build(reaching="saturation", boundary_layer=[0.002] * 6).sampling_figure(PERIOD)
    relay = build(reaching="sign").sampling_figure(PERIOD)
    np.testing.assert_allclose(same, fuzzy, rtol=1e-12)
    assert thin.max() > 1.5 * fuzzy.max() and relay.max() < fuzzy.max()


def test_approach_speed_reaches_but_never_exceeds_fd_over_cd():
    """J eq. (16): in free space M_d r̈ + C_d ṙ = F_d, so from rest the speed toward the plane rises to F_d/C_d
    after a lag M_d/C_d (6.7 ms ≪ the 0.29 s approach) and never beyond it; the impedance then holds the
    objective impedance after the impact: its residual (J eq. 18, from the logged motion and force) is a few mN
    on the sliding surface, where the tool stays."""
    result, _, _ = run(duration=1.0)
    bound = F_D / C_D
    assert 0.99 * bound < result.metrics["approach_speed_max"] <= bound * (1 + 1e-3)
    assert result.metrics["impedance_on_surface_share"] == 1.0
    assert result.metrics["impedance_residual_rms_after_impact"] < 0.01 * F_D


def test_approach_speed_is_the_largest_normal_speed_before_the_first_contact():
    from fsmc_lab.core.tasks.tilted_plane import approach_speed_max

    t = np.linspace(0.0, 1.0, 1001)
    normal = np.array([0.0, 0.0, 1.0])
    x = np.column_stack([0 * t, 5 * t, 0.05 * t + 0.02 * t**2])  # tangential motion does not count
    f_n = np.where(t >= 0.5, 1.0, 0.0)  # touches at 0.5 s; the speed 0.05 + 0.04 t there is 0.07
    assert approach_speed_max(t, x, f_n, normal) == pytest.approx(0.05 + 0.04 * 0.499, rel=1e-6)
    assert approach_speed_max(t, x, 0 * f_n, normal) == pytest.approx(0.09, rel=1e-3)  # never touches (one-sided end)

"""The numbers the claim rows and notes take from a model, not from a run, checked against the model.

The paper registry (``reports/papers/*.yaml``) and the notes quote a few figures that no run metric carries:
the sliding damping D of fsmhic at the start pose, the slope E/σ of J Table 1 at s_s = 0 (the mechanism of
what the fuzzy reaching law buys), and the stiffness floor of the HF96 sensor set-up. These tests recompute
them from the configs, so an experiment file or a note cannot silently drift from the model.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra

from fsmc_lab.config.build import build, register_schemas

CONF_DIR = Path(__file__).resolve().parents[1] / "conf"


@pytest.fixture(scope="module", autouse=True)
def hydra_conf():
    register_schemas()
    GlobalHydra.instance().clear()
    with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
        yield
    GlobalHydra.instance().clear()


def _built(*overrides: str):
    return build(compose("config", overrides=list(overrides)))


def test_fuzzy_reaching_law_is_linear_with_slope_one_per_sigma_near_the_surface():
    """J Table 1's ZE row (ṡ_s = 0) is NB … PB over s_s: E τ_fs = −E s_s/σ for |s_s| ≤ σ/3 — the gain E/σ the
    jafari_disturbance rows compare with a larger D."""
    controller = _built("+experiment=jafari_disturbance").controller
    for x in (-0.3, -0.1, 0.05, 0.2):
        assert controller.fuzzy(x, 0.0) == pytest.approx(-x, abs=1e-12)
    assert controller.fuzzy(0.0, 0.0) == 0.0


def test_damping_file_is_the_default_damping_plus_e_over_sigma():
    """jafari_disturbance_damping.yaml gives E = 0 and D + E/σ, with D = 100 diag(M̂_r(q0)) of the same model
    draw as jafari_disturbance (the notes quote D = 711 N s/m on the normal axis)."""
    reference = _built("+experiment=jafari_disturbance").controller
    damped = _built("+experiment=jafari_disturbance_damping").controller
    gains = reference.gains
    expected = reference.sliding_damping + gains.reaching_gain / gains.s_normalization
    np.testing.assert_allclose(damped.sliding_damping, expected, atol=0.01)
    assert np.all(damped.gains.reaching_gain == 0.0)
    assert reference.sliding_damping[0] == pytest.approx(711.0, abs=1.0)


def test_the_no_reaching_ablation_differs_from_the_jafari_set_up_only_by_e():
    """jafari_no_reaching (the by-construction evidence of J's force-tracking row) is the jafari set-up for
    fsmhic with E = 0: the same task, duration, control period, sliding damping and every other gain."""
    reference = _built("+experiment=jafari", "controller=fsmhic", "uncertainty=mass30")
    ablation = _built("+experiment=jafari_no_reaching", "uncertainty=mass30")
    assert np.all(ablation.controller.gains.reaching_gain == 0.0)
    assert np.any(reference.controller.gains.reaching_gain > 0.0)
    np.testing.assert_array_equal(ablation.controller.sliding_damping, reference.controller.sliding_damping)
    for name in ("f1", "f2", "s_normalization"):
        np.testing.assert_array_equal(getattr(ablation.controller.gains, name),
                                      getattr(reference.controller.gains, name))
    assert ablation.task.duration == reference.task.duration and ablation.sim == reference.sim


def test_the_boundary_layer_ablation_matches_fsmc1s_slope_and_fsmc2s_sampling_figure():
    """marques1999_boundary_layer: smc with phi 0.9 × the default (F1's slope 1/0.9 at the origin) and with the
    phi whose loop figure K_d T equals FSMC2's (the M99 rows and notes quote both); everything else is the
    marques1999 smc."""
    period = 0.001
    reference = _built("+experiment=marques1999", "controller=smc")
    fsmc2 = _built("+experiment=marques1999", "controller=fsmc2")
    narrow = _built("+experiment=marques1999_boundary_layer", "controller.phi=[0.0045,0.0045,0.0045]")
    matched = _built("+experiment=marques1999_boundary_layer", "controller.phi=[0.00334,0.00334,0.00334]")
    np.testing.assert_allclose(narrow.controller.gains.phi, 0.9 * reference.controller.gains.phi)
    figure = np.max(matched.controller.sampling_figure(period))
    assert figure == pytest.approx(np.max(fsmc2.controller.sampling_figure(period)), rel=0.01)
    assert figure > 1.4 * np.max(reference.controller.sampling_figure(period))
    assert matched.task.duration == reference.task.duration and matched.sim == reference.sim


def test_reaching_start_sliding_error_is_twenty_normalizations():
    """jafari_reaching starts 20 mm off on both tangential axes with z(0) = 0: s_s(0) = F1 e(0) = 0.4 m/s,
    20 σ (the rows' and notes' figure), and D s_s(0) on those axes is ≈ 440 and 990 N against E = 20 N."""
    controller = _built("+experiment=jafari_reaching").controller
    gains = controller.gains
    s0 = np.diag(gains.f1)[1:3] * 0.02
    np.testing.assert_allclose(s0 / gains.s_normalization[1:3], 20.0)
    force = controller.sliding_damping[1:3] * s0
    assert sorted(np.round(force, -1)) == [440.0, 990.0]
    assert np.all(gains.reaching_gain[1:3] == 20.0)


def test_sensor_set_up_stiffness_floor_is_a_third_of_a_millimetre():
    """hsufu1996_sensor tells k̂_e = 7500 N/m for k_e = 10 000: x_s = x_p − f/k̂_e lies f (1/k̂_e − 1/k_e)
    = 0.333 mm off the surface at 10 N, the centre of that row's target."""
    experiment = _built("+experiment=hsufu1996_sensor")
    task = experiment.task
    ke_hat = task.new_reference(experiment.uncertainty).ke_nominal
    floor = task.force_final * (1.0 / ke_hat - 1.0 / task.ke)
    assert floor == pytest.approx(0.000333, abs=1e-6)


def test_the_robust_gain_control_is_k_zero_with_e_raised_by_the_mean_of_delta_t():
    """jafari_robust_gain_constant (the control of J's robust-term rows) is jafari_robust_gain at K = 0 with E
    raised by δ_T's mean over the K = 1 run: same model draw, disturbance, sliding damping and gains otherwise."""
    robust = _built("+experiment=jafari_robust_gain", "controller.robust_gain=1.0")
    constant = _built("+experiment=jafari_robust_gain_constant")
    assert constant.controller.robust_gain == 0.0 and robust.controller.robust_gain == 1.0
    np.testing.assert_array_equal(constant.controller.sliding_damping, robust.controller.sliding_damping)
    assert constant.uncertainty.record() == robust.uncertainty.record()
    assert constant.task.duration == robust.task.duration and constant.sim == robust.sim
    raised = constant.controller.gains.reaching_gain - robust.controller.gains.reaching_gain
    np.testing.assert_allclose(raised, [10.25, 15.70, 1.31, 0.142, 0.214, 1.632], atol=1e-9)


@pytest.mark.slow
def test_the_raise_is_the_mean_of_delta_t_over_the_k_one_run():
    """The figures of jafari_robust_gain_constant.yaml, remeasured: the mean of δ_T (J eq. 31, our reading) over
    the 5 s of the K = 1 run with the Python law, per task axis, to 1 % (or 0.002 on the small rotation axes)."""
    from fsmc_lab.core.controllers.fsmhic import FsmhicController
    from fsmc_lab.core.sim import simulate

    built = build(compose("config", overrides=["+experiment=jafari_robust_gain", "controller.robust_gain=1.0",
                                               "sim.backend=python"]))
    bounds = []
    original = built.controller._robust_bound

    def record(*args):
        value = original(*args)
        bounds.append(value.copy())
        return value

    built.controller._robust_bound = record
    assert isinstance(built.controller, FsmhicController)
    result = simulate(built.robot, built.task, built.controller, built.uncertainty, built.sim)
    assert result.status == "ok" and len(bounds) == len(result.timeseries)
    constant = _built("+experiment=jafari_robust_gain_constant").controller.gains.reaching_gain
    raised = constant - built.controller.gains.reaching_gain
    np.testing.assert_allclose(np.mean(bounds, axis=0), raised, rtol=0.01, atol=0.002)

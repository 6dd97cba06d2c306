"""The paper examples (``examples/*.py``) run on the core API alone and print physical numbers.

Each example is run through its ``main(duration)`` with a short duration (a few seconds of wall time)
and its returned metrics are checked against the paper's mechanism, not just for having run.
"""

from __future__ import annotations

import importlib.util
import math
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

pytestmark = pytest.mark.slow


def load_example(name: str):
    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def assert_finite(metrics: dict, keys) -> None:
    for key in keys:
        assert math.isfinite(metrics[key]), (key, metrics[key])


def test_examples_use_the_core_api_without_hydra():
    for path in sorted(EXAMPLES.glob("*.py")):
        text = path.read_text()
        for outer in ("hydra", "omegaconf", "typer", "fsmc_lab.config.build", "fsmc_lab.cli.commands"):
            assert f"import {outer}" not in text and f"from {outer}" not in text, (path.name, outer)


def test_marques1999_example_keeps_fsmc1_at_0_81_of_smc(capsys):
    metrics = load_example("marques1999").main(duration=0.5)
    assert set(metrics) == {"smc", "fsmc1", "fsmc2"}
    for m in metrics.values():
        assert m["status"] == "ok"
        assert_finite(m, ("force_sse", "force_error_rms", "chattering_index", "peak_torque", "torque_hf_rms"))
        assert m["saturated_fraction"] == 0.0  # the PUMA's actuator limits are never reached
        assert m["force_error_rms"] < 0.5  # N: held 10 N within the boundary layer
        assert m["time_out_of_contact"] == 0.0
        assert m["force_sse_samples"] == 501  # 1 ms grid over 0.5 s
    # F1's slope 1/0.9 at the origin: SSE ratio 0.9² (docs/controllers.md#fsmc1)
    assert 0.76 < metrics["fsmc1"]["force_sse"] / metrics["smc"]["force_sse"] < 0.86
    assert "143.80" in capsys.readouterr().out  # the published figure is printed beside ours


def test_hsufu1995_example_fuzzy_term_lowers_the_force_error_and_e_p_settles_fast():
    metrics = load_example("hsufu1995").main(duration=1.0)
    with_fuzzy, without = metrics["afhc"], metrics["afhc, no fuzzy term"]
    for m in (with_fuzzy, without):
        assert m["status"] == "ok"
        assert_finite(m, ("force_error_rms", "ke_hat_final", "peak_torque"))
        assert m["peak_torque"] < 500.0  # N·m
        assert m["ep_below_1N_after"] < 0.5  # s
        assert m["ke_hat_final"] >= 1000.0  # the projection bound σ
    assert with_fuzzy["force_rms_per_period"][0] < 0.8 * without["force_rms_per_period"][0]
    assert with_fuzzy["force_rms_per_period"][0] < 2.0  # N


def test_hsufu1996_example_lap_1_contour_error_is_the_analytic_circle_to_ellipse_distance():
    m = load_example("hsufu1996").main(duration=1.0)
    assert m["status"] == "ok"
    # lap 1 follows the told 50 mm circle: 5.45 mm RMS / 10.0 mm max from the 60 × 45 mm ellipse
    assert m["contour_rms_per_lap"][0] == pytest.approx(5.448e-3, abs=2e-5)
    assert m["contour_max_per_lap"][0] == pytest.approx(10.0e-3, abs=2e-5)
    assert m["time_out_of_contact"] == 0.0
    assert_finite(m, ("force_error_rms", "tangential_error_rms"))
    assert m["force_rms_per_lap"][0] < 5.0  # N


def test_jafari_example_impact_is_bounded_and_the_fuzzy_law_does_not_chatter():
    metrics = load_example("jafari").main(duration=1.0)
    for m in metrics.values():
        assert m["status"] == "ok"
        # t_imp ≈ M_d/C_d + h0 C_d/F_d = 1/150 + 0.019·150/10 = 0.292 s
        assert m["impact_time"] == pytest.approx(0.292, rel=0.1)
        assert 10.0 <= m["impact_peak_force"] < 15.0  # N, < 1.5 F_d
        assert m["contact_losses_after_impact"] == 0
        assert m["force_error_rms_after_impact"] < 0.1  # N
    fuzzy, sign = metrics["fuzzy"], metrics["sign"]
    assert fuzzy["chattering_index_after_impact"] < 0.05 * sign["chattering_index_after_impact"]


@pytest.fixture
def custom_controller(monkeypatch):
    """examples/custom_controller.py, registered for the test only (the registry is restored after)."""
    from fsmc_lab.core.controllers import BUILDERS, SCHEMAS

    module = load_example("custom_controller")
    monkeypatch.setitem(BUILDERS, "pd_force", module.build_pd_force)
    monkeypatch.setitem(SCHEMAS, "pd_force", module.PdForceConf)
    return module


def test_custom_controller_presses_exactly_f_d_through_the_registry(custom_controller):
    out = custom_controller.main(duration=1.0)
    m = out["metrics"]
    assert m["status"] == "ok"
    # series springs K_p,1 and k_e with the feedforward f_d: at rest the tool presses f_d (without the
    # feedforward it would be f_d K_p/(K_p + k_e) = 1.7 N)
    assert out["final_force"] == pytest.approx(10.0, abs=0.1)
    assert m["time_out_of_contact"] == 0.0
    assert m["peak_torque"] < 100.0  # N·m


def test_custom_controller_without_the_friction_model_creeps(custom_controller):
    """mass30's model has no joint friction: the smooth Coulomb zone acts as a stiff damper and the
    1 mm approach to f_d is slow (docs/sampling.md#j-at-1-khz has the same mechanism)."""
    from fsmc_lab.core.controllers import make_controller
    from fsmc_lab.core.robots import load_robot
    from fsmc_lab.core.sim import SimConfig, simulate
    from fsmc_lab.core.tasks import make_task
    from fsmc_lab.core.uncertainty import make_uncertainty

    robot, unc = load_robot("puma560_3link"), make_uncertainty("mass30")
    task = make_task("plane", duration=1.0, radius=0.0)
    ctrl = make_controller("pd_force", robot, unc, task=task, control_period=5e-4)
    result = simulate(robot, task, ctrl, unc, SimConfig(dt=5e-4, control_period=5e-4, duration=1.0))
    assert 2.0 < result.timeseries["f_n"].iloc[-1] < 8.0


def test_custom_controller_runs_from_its_yaml_through_the_config_layer(custom_controller):
    from hydra import compose, initialize_config_dir
    from hydra.core.config_store import ConfigStore

    from fsmc_lab.config import build as config
    from fsmc_lab.core.schema import schema_name
    from fsmc_lab.core.sim import simulate

    config.register_schemas()
    ConfigStore.instance().store(name=schema_name(custom_controller.PdForceConf), group="controller",
                                 node=custom_controller.PdForceConf)
    from fsmc_lab.locations import CONF_DIR as conf_dir
    search = f"hydra.searchpath=[file://{EXAMPLES / 'conf'}]"

    def composed(*overrides):
        with initialize_config_dir(str(conf_dir), version_base="1.3"):
            return compose("config", overrides=[search, "controller=pd_force", *overrides])

    cfg = composed("uncertainty=exact", "task.radius=0.0", "sim.duration=0.3")
    assert cfg.controller.damping[0] == 300.0  # from examples/conf/controller/pd_force.yaml
    experiment = config.build(cfg)
    assert type(experiment.controller).__name__ == "PdForceController"
    assert simulate(experiment.robot, experiment.task, experiment.controller, experiment.uncertainty,
                    experiment.sim).status == "ok"
    # the schema's declared range refuses a bad value with one line naming key, value and what is allowed
    with pytest.raises(config.ConfigError, match=r"controller.damping=\[-1, 0, 0\]: every value must be >= 0"):
        config.build(composed("controller.damping=[-1,0,0]"))


def test_example_script_takes_its_duration_from_the_command_line():
    out = subprocess.run([sys.executable, str(EXAMPLES / "marques1999.py"), "--duration", "0.05"],
                         capture_output=True, text=True, check=True).stdout
    assert "0.05 s" in out
    assert out.count("\n") == 5  # title, header, three controllers

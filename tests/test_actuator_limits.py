"""Actuator limits in the plant (docs/robots.md): the PUMA 560's peak joint torques clip what the plant
receives; the metrics report the applied torque, the demand and the time each joint is saturated."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from test_sim_numerics import START, ConstantTorque, FreeMotionTask

from fsmc_lab.config.build import ConfigError, build
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.robots.puma560 import PUMA560_TORQUE_LIMITS
from fsmc_lab.core.sim import SimConfig, saturate, simulate
from fsmc_lab.core.uncertainty import Uncertainty


@pytest.mark.parametrize(("name", "n"), [("puma560_3link", 3), ("arm5dof", 5), ("puma560", 6)])
def test_every_robot_has_the_puma_limits_of_its_joints_by_default(name, n):
    robot = load_robot(name)
    np.testing.assert_array_equal(robot.torque_limits, PUMA560_TORQUE_LIMITS[:n])
    assert load_robot(name, torque_limits=None).torque_limits is None


def test_too_few_or_non_positive_limits_are_refused():
    with pytest.raises(ValueError, match="robot.torque_limits needs 3 positive values"):
        load_robot("puma560_3link", torque_limits=[97.6, 186.4])
    with pytest.raises(ValueError, match="robot.torque_limits"):
        load_robot("puma560_3link", torque_limits=[97.6, 0.0, 89.4])


def test_saturate_clips_each_joint_symmetrically():
    limits = np.array([10.0, 5.0])
    np.testing.assert_array_equal(saturate(np.array([12.0, -7.0]), limits), [10.0, -5.0])
    np.testing.assert_array_equal(saturate(np.array([3.0, -4.0]), limits), [3.0, -4.0])
    demand = np.array([1e9, -1e9])
    assert saturate(demand, None) is demand


def free_run(robot, torque, duration=0.2):
    q0, qd0 = START["puma560_3link"]
    return simulate(robot, FreeMotionTask(q0, qd0, duration), ConstantTorque(torque), Uncertainty(),
                    SimConfig(dt=1e-3, control_period=1e-3, duration=duration))


def test_a_saturated_demand_moves_the_plant_exactly_like_the_limit_torque():
    """Demanding 1000 N m on every joint with the limits on = applying ±limit with the limits off."""
    limits = np.array(PUMA560_TORQUE_LIMITS[:3])
    demand = np.array([1000.0, -1000.0, 1000.0])
    limited = free_run(load_robot("puma560_3link"), demand)
    reference = free_run(load_robot("puma560_3link", torque_limits=None), np.sign(demand) * limits)
    states = [f"{v}_{j}" for v in ("q", "qd") for j in range(3)]
    pd.testing.assert_frame_equal(limited.timeseries[states], reference.timeseries[states], check_exact=True)
    tau = limited.timeseries[[f"tau_{j}" for j in range(3)]].to_numpy()
    assert np.all(np.abs(tau) <= limits)  # never more than the limit
    np.testing.assert_array_equal(limited.timeseries[[f"tau_demanded_{j}" for j in range(3)]].iloc[0], demand)
    m = limited.metrics
    assert m["peak_torque"] == pytest.approx(max(limits)) and m["peak_torque_demanded"] == 1000.0
    assert m["saturated_fraction"] == 1.0 and m["saturated_fraction_per_joint"] == [1.0, 1.0, 1.0]
    assert any(w.startswith("actuator limits: the torque saturates 100 %") for w in limited.warnings)
    assert "tau_demanded_0" not in reference.timeseries.columns and reference.metrics.get("saturated_fraction") is None


def test_a_demand_inside_the_limits_is_applied_unchanged():
    small = np.array([5.0, -20.0, 3.0])
    limited = free_run(load_robot("puma560_3link"), small)
    free = free_run(load_robot("puma560_3link", torque_limits=None), small)
    pd.testing.assert_frame_equal(limited.timeseries[free.timeseries.columns], free.timeseries, check_exact=True)
    assert limited.metrics["saturated_fraction"] == 0.0 and not limited.warnings


@pytest.fixture
def cfg_of():
    """Compose conf/ with overrides (Hydra's compose API)."""
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    import fsmc_lab
    from fsmc_lab.config.build import register_schemas

    register_schemas()
    GlobalHydra.instance().clear()
    with initialize_config_dir(str(fsmc_lab.locations.CONF_DIR), version_base="1.3"):
        yield lambda *overrides: compose("config", overrides=list(overrides))
    GlobalHydra.instance().clear()


def test_config_turns_the_limits_off_with_null(cfg_of):
    on = build(cfg_of("sim.duration=0.01"))
    off = build(cfg_of("sim.duration=0.01", "robot.torque_limits=null"))
    np.testing.assert_array_equal(on.robot.torque_limits, PUMA560_TORQUE_LIMITS[:3])
    assert off.robot.torque_limits is None
    with pytest.raises(ConfigError, match="robot.torque_limits"):
        build(cfg_of("sim.duration=0.01", "robot.torque_limits=[1.0,-2.0,3.0]"))


@pytest.mark.slow
def test_runs_that_saturate_say_so_in_metrics_json(tmp_path):
    """A whole CLI run on the M99 plane task with a limit below what the controller needs."""
    import subprocess
    import sys

    out = tmp_path / "run"
    script = Path(sys.executable).parent / "fsmc-lab"
    command = [str(script)] if script.is_file() else [sys.executable, "-m", "fsmc_lab.cli"]
    proc = subprocess.run([*command, "run", "record=false", "sim.duration=0.3",
                           "robot.torque_limits=[97.6,20.0,89.4]", f"hydra.run.dir={out}"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["peak_torque_per_joint"][1] <= 20.0 < metrics["peak_torque_demanded_per_joint"][1]
    assert metrics["saturated_fraction_per_joint"][1] > 0.5
    assert any(w.startswith("actuator limits") for w in metrics["warnings"])

"""Baselines ``hybrid_pi`` (Raibert–Craig) and ``impedance`` (Hogan), docs/controllers.md#baselines: they run on every
task whose robot fits (3-link plane, 6-DOF tilted plane, 5-DOF circle when registered) without diverging, and their
laws do what their docstrings say (series equilibrium, integral action, reset).

Runs are shortened (1.5–3 s) to keep the file fast; ``experiments/jafari.yaml`` has the 20 s
tilted-plane runs.
"""

from __future__ import annotations

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from fsmc_lab.config.build import build, register_schemas
from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import TASKS, make_task
from fsmc_lab.core.uncertainty import make_uncertainty
from fsmc_lab.locations import CONF_DIR

BASELINES = ("hybrid_pi", "impedance")
#: task → (robot, period, duration): each task's own robot and rate.
SETTINGS = {"plane": ("puma560_3link", 5e-4, 3.0), "tilted_plane": ("puma560", 1e-3, 3.0)}
if "circle" in TASKS:
    SETTINGS["circle"] = ("arm5dof", 5e-4, 1.5)
CASES = [(c, task) for task in SETTINGS for c in BASELINES]


def simulate_baseline(name: str, task_name: str, duration: float | None = None, task_params=None, **params):
    robot_name, period, default_duration = SETTINGS[task_name]
    robot = load_robot(robot_name)
    task = make_task(task_name, **(task_params or {}))
    uncertainty = make_uncertainty("mass30")
    controller = make_controller(name, robot, uncertainty, task=task, control_period=period, **params)
    sim = SimConfig(dt=period, control_period=period, duration=duration or default_duration)
    return simulate(robot, task, controller, uncertainty, sim), controller


@pytest.fixture(scope="module")
def runs() -> dict:
    return {case: simulate_baseline(*case)[0] for case in CASES}


@pytest.mark.parametrize("case", CASES, ids=["-".join(c) for c in CASES])
def test_baseline_runs_without_diverging(runs, case):
    result = runs[case]
    assert result.status == "ok", result.reason
    m = result.metrics
    assert np.isfinite(m["peak_torque"]) and m["peak_torque"] < 300.0
    assert m["force_error_max"] < 100.0
    assert m["tangential_error_max"] < 0.01      # 10 mm: PD/impedance against unmodelled joint friction


@pytest.mark.parametrize("name", BASELINES)
def test_3link_arm_uses_the_position_axes_only(name):
    _, controller = simulate_baseline(name, "plane", duration=1e-3)
    assert controller.m == 3
    gains = controller.kp if name == "hybrid_pi" else controller.k
    assert gains.shape == (3,)


def test_impedance_series_equilibrium_presses_exactly_fd_at_the_implicit_force_target():
    """At x = x_d (f_d/k̂_e inside the surface) the spring pushes f_d with ``series`` and nothing with
    ``literal``; off it, by K_n times the distance (Hogan's law with x_0 = x_d + (f_d/K_n) n1)."""
    robot = load_robot("puma560_3link")
    task = make_task("plane", radius=0.0)        # hold the start point
    uncertainty = make_uncertainty("none")
    q0, qd0 = task.initial_state(robot)          # on the undeformed surface: x − x_d = −f_d/k_e along n1
    ref = task.new_reference(uncertainty)
    task.update_reference(ref, 1.0)              # hold phase, f_d = 10 N
    for equilibrium, preload in (("series", 1.0), ("literal", 0.0)):
        controller = make_controller("impedance", robot, uncertainty, equilibrium=equilibrium)
        tau = controller.step(1.0, q0, qd0, np.zeros(3), ref)
        k_n = controller.k[0]
        expected = k_n * ref.force / ref.ke_nominal + preload * ref.force
        assert controller.signals[0] == pytest.approx(expected)
        wrench = np.linalg.solve(controller.task.jac.T, tau - controller.model.gravity(q0))
        np.testing.assert_allclose(ref.frame.T @ wrench, [expected, 0.0, 0.0], atol=1e-9)


def test_hybrid_pi_integrates_the_force_error_and_clamps_it():
    """K_fi ∫(f_d − f_m) dt by forward Euler, clamped at ±integral_limit (anti-windup); the command is
    f_d + K_fp (f_d − f_m) + integral − K_fv ė_1."""
    robot, uncertainty = load_robot("puma560_3link"), make_uncertainty("none")
    task = make_task("plane", radius=0.0)
    q0, qd0 = task.initial_state(robot)
    ref = task.new_reference(uncertainty)
    task.update_reference(ref, 1.0)
    period = 5e-4
    controller = make_controller("hybrid_pi", robot, uncertainty, task=task, control_period=period)
    measured = 4.0 * ref.frame[:, 0]             # the tool presses 4 N, f_d = 10 N
    per_step = controller.kfi * (ref.force - 4.0) * period
    for k in range(1, 401):
        controller.step(0.0, q0, qd0, measured, ref)
        assert controller.integral == pytest.approx(min(k * per_step, controller.integral_limit))
    integral_used, command = controller.signals
    assert command == pytest.approx(ref.force + controller.kfp * (ref.force - 4.0) + integral_used)


def test_hybrid_pi_reset_clears_the_integral_and_reruns_are_identical():
    first, controller = simulate_baseline("hybrid_pi", "tilted_plane", duration=0.5)
    robot, task, uncertainty = load_robot("puma560"), make_task("tilted_plane"), make_uncertainty("mass30")
    again = simulate(robot, task, controller, uncertainty, SimConfig(dt=1e-3, control_period=1e-3, duration=0.5))
    np.testing.assert_array_equal(first.timeseries.to_numpy(), again.timeseries.to_numpy())
    controller.reset()
    assert controller.integral == 0.0


def test_baselines_refuse_a_force_axis_off_the_normal_and_bad_choices():
    robot, uncertainty = load_robot("puma560"), make_uncertainty("none")
    with pytest.raises(ValueError, match="normal axis only"):
        make_controller("hybrid_pi", robot, uncertainty, selection=[0, 0, 1, 1, 1, 1])
    with pytest.raises(ValueError, match="equilibrium"):
        make_controller("impedance", robot, uncertainty, equilibrium="behind")
    with pytest.raises(ValueError, match="unknown parameter"):
        make_controller("impedance", robot, uncertainty, stifness=[1.0])


@pytest.mark.parametrize("controller", [*BASELINES, "fsmhic"])
@pytest.mark.parametrize("task", sorted(SETTINGS))
def test_configs_compose_and_build_on_every_task(controller, task):
    register_schemas()
    with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
        cfg = compose("config", overrides=[f"task={task}", f"controller={controller}"])
    experiment = build(cfg)
    assert experiment.controller.name == controller
    assert experiment.robot.name == SETTINGS[task][0]

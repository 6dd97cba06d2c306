"""The simulator's numerics (docs/sampling.md): RK4 convergence order, energy conservation, determinism and
divergence handling, all through :func:`fsmc_lab.core.sim.simulate`.

Free motion uses a task defined here whose plane is 10 m away (no contact), a zero-torque controller
and no uncertainty, so the plant integrates M q̈ + C q̇ + g = τ_f (friction switched off where energy
must be conserved).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pinocchio as pin
import pytest

from fsmc_lab.core.contact import ContactModel, Plane
from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.metrics import WALL_CLOCK_FIELDS
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import Plant, SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.tasks.base import Reference
from fsmc_lab.core.uncertainty import Uncertainty, make_uncertainty

#: Free-motion initial states: away from singularities, joints moving at 1–2 rad/s.
START = {
    "puma560_3link": (np.array([0.3, -0.5, 0.4]), np.array([1.0, -1.5, 2.0])),
    "puma560": (np.array([0.3, -0.5, 0.4, 0.2, 0.6, -0.3]), np.array([1.0, -1.5, 2.0, 1.0, -1.0, 2.0])),
}


class ConstantTorque:
    """A stateless controller returning a fixed torque (zero for free motion)."""

    name = "constant"
    stateful = False
    signal_names = ()
    signals = np.zeros(0)

    def __init__(self, torque) -> None:
        self.torque = np.asarray(torque, dtype=float)
        self.calls = 0

    def reset(self) -> None:
        self.calls = 0

    def step(self, t, q, qd, force, ref):
        self.calls += 1
        return self.torque.copy()


class FreeMotionTask:
    """No contact (the plane is 10 m away), no reference, a given initial state."""

    name = "free_motion"
    time_only = True

    def __init__(self, q0, qd0, duration=0.4, dt=1e-3, control_period=1e-3) -> None:
        self.q0, self.qd0 = np.asarray(q0, dtype=float), np.asarray(qd0, dtype=float)
        self.duration, self.dt, self.control_period = duration, dt, control_period

    def contact_model(self):
        return ContactModel(Plane((10.0, 0.0, 0.0), (1.0, 0.0, 0.0)), 10_000.0)

    def new_reference(self, uncertainty=None):
        return Reference()

    def update_reference(self, ref, t, tool_position=None, measured_force=None):
        pass

    def initial_state(self, robot):
        return self.q0.copy(), self.qd0.copy()


def frictionless(name, gravity=True):
    robot = load_robot(name)
    robot.friction_modelled = False
    if not gravity:
        robot.model.gravity.linear[:] = 0.0
    return robot


def free_run(robot, dt, duration, control_period=None, torque=None):
    q0, qd0 = START[robot.name]
    result = simulate(robot, FreeMotionTask(q0, qd0, duration), ConstantTorque(
        np.zeros(robot.n) if torque is None else torque), Uncertainty(),
        SimConfig(dt=dt, control_period=control_period or dt, duration=duration))
    assert result.status == "ok", result.reason
    return result


def states_of(result, n):
    ts = result.timeseries
    q = ts[[f"q_{j}" for j in range(n)]].to_numpy()
    qd = ts[[f"qd_{j}" for j in range(n)]].to_numpy()
    return ts["t"].to_numpy(), q, qd


def kinetic_energy(robot, q, qd):
    return np.array([0.5 * v @ robot.mass_matrix(x) @ v for x, v in zip(q, qd, strict=True)])


# ------------------------------------------------------------------------------------ RK4 order
@pytest.mark.parametrize("name", sorted(START))
def test_rk4_error_shrinks_16x_per_halving_of_dt(name):
    robot = frictionless(name)
    coarse, duration = 8e-3, 0.4
    # Log on the coarsest grid so every run is compared at the same instants.
    reference = np.hstack(states_of(free_run(robot, coarse / 16, duration, coarse), robot.n)[1:])
    errors = []
    for halvings in range(3):
        run = free_run(robot, coarse / 2**halvings, duration, coarse)
        assert len(run.timeseries) == round(duration / coarse) + 1
        errors.append(np.abs(np.hstack(states_of(run, robot.n)[1:]) - reference).max())
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert errors[-1] > 1e-12  # above round-off, so the order is measurable
    assert np.all((orders > 3.5) & (orders < 4.5)), (errors, orders)


def test_free_motion_moves_the_arm_under_gravity():
    """The order test must not pass on a trivial solution: q changes and q̈ = aba(q, q̇, 0)."""
    robot = frictionless("puma560_3link")
    t, q, qd = states_of(free_run(robot, 1e-3, 0.1), robot.n)
    assert np.abs(q[-1] - q[0]).max() > 0.05
    plant = Plant(robot, FreeMotionTask(*START[robot.name]).contact_model(), Uncertainty())
    acc = plant.acceleration(0.0, q[0], qd[0], np.zeros(robot.n))
    np.testing.assert_allclose(acc, robot.forward_dynamics(q[0], qd[0], np.zeros(robot.n)), rtol=1e-14)
    # The first step agrees with q̇ + dt q̈ to O(dt²).
    np.testing.assert_allclose(qd[1], qd[0] + 1e-3 * acc, atol=1e-4)


def test_plant_adds_contact_force_through_jp_transpose():
    robot = load_robot("puma560_3link")
    task = make_task("plane")
    q, qd = task.initial_state(robot)
    p, _ = robot.tool_pose(q)
    q_in = robot.inverse_kinematics_position(p + np.array([0.002, 0.0, 0.0]), q)  # 2 mm into the plane
    qd = np.array([0.1, -0.2, 0.3])
    plant = Plant(robot, task.contact_model(), Uncertainty())
    force, f_n, depth, _ = task.contact_model().force(robot.tool_pose(q_in)[0], robot.point_jacobian(q_in) @ qd)
    assert depth == pytest.approx(0.002, abs=1e-12) and f_n == pytest.approx(20.0, rel=1e-9)
    tau = np.array([1.0, -2.0, 0.5])
    expected = robot.forward_dynamics(q_in, qd, tau + robot.friction_torque(qd) + robot.point_jacobian(q_in).T @ force)
    np.testing.assert_allclose(plant.acceleration(0.0, q_in, qd, tau), expected, rtol=1e-13, atol=1e-13)


# ------------------------------------------------------------------------------------ energy
@pytest.mark.parametrize("name", sorted(START))
def test_kinetic_energy_is_conserved_without_gravity_friction_and_contact(name):
    robot = frictionless(name, gravity=False)
    np.testing.assert_array_equal(robot.gravity(START[name][0]), 0.0)
    drifts = {}
    for dt, duration in ((8e-3, 1.0), (4e-3, 1.0), (0.5e-3, 1.0)):
        _, q, qd = states_of(free_run(robot, dt, duration), robot.n)
        energy = kinetic_energy(robot, q, qd)
        drifts[dt] = np.abs(energy / energy[0] - 1.0).max()
        assert np.abs(qd[-1] - qd[0]).max() > 0.1  # velocities change: energy is exchanged between joints
    assert drifts[0.5e-3] < 1e-8
    assert drifts[4e-3] < drifts[8e-3] / 8  # RK4 energy error ~ dt⁴
    assert drifts[4e-3] > 1e-13  # (the comparison above is not between round-off levels)


@pytest.mark.parametrize("name", sorted(START))
def test_total_energy_is_conserved_with_gravity(name):
    robot = frictionless(name)
    drifts = {}
    for dt in (4e-3, 2e-3, 0.5e-3):
        _, q, qd = states_of(free_run(robot, dt, 1.0), robot.n)
        kinetic = kinetic_energy(robot, q, qd)
        potential = np.array([pin.computePotentialEnergy(robot.model, robot.data, x) for x in q])
        total = kinetic + potential
        assert np.ptp(potential) > 1.0  # the arm swings: energy moves between the two forms
        drifts[dt] = np.abs(total - total[0]).max() / kinetic.max()
    assert drifts[0.5e-3] < 1e-8
    assert drifts[2e-3] < drifts[4e-3] / 8


def test_friction_dissipates_energy():
    robot = load_robot("puma560", coulomb_smoothing=0.01)
    robot.model.gravity.linear[:] = 0.0
    _, q, qd = states_of(free_run(robot, 1e-3, 0.3), robot.n)
    energy = kinetic_energy(robot, q, qd)
    assert np.all(np.diff(energy) <= 1e-12 * energy[0])
    assert energy[-1] < 0.5 * energy[0]


# ------------------------------------------------------------------------------------ determinism
def plane_run():
    robot = load_robot("puma560_3link")
    unc = make_uncertainty("mass30")
    controller = make_controller("smc", robot, unc)
    return simulate(robot, make_task("plane", duration=0.2), controller, unc, SimConfig())


def same_value(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    if isinstance(a, (list, tuple, np.ndarray)) or isinstance(b, (list, tuple, np.ndarray)):
        return np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True)
    return a == b and type(a) is type(b)


def test_two_runs_of_the_plane_task_are_bit_identical():
    first, second = plane_run(), plane_run()
    assert first.status == second.status == "ok"
    assert first.timeseries["f_n"].max() > 1.0  # a real contact run, not an empty one
    pd.testing.assert_frame_equal(first.timeseries, second.timeseries, check_exact=True)
    assert set(first.metrics) == set(second.metrics)
    differing = [key for key in first.metrics if key not in WALL_CLOCK_FIELDS
                 and not same_value(first.metrics[key], second.metrics[key])]
    assert differing == []
    assert set(WALL_CLOCK_FIELDS) <= set(first.metrics)
    assert first.info == second.info


# ------------------------------------------------------------------------------------ divergence
def test_huge_torque_diverges_with_reason_and_time_keeping_partial_data():
    robot = load_robot("puma560_3link", torque_limits=None)  # no actuator limits: 1e5 N m reaches the plant
    duration, dt = 0.5, 1e-3
    q0, qd0 = START[robot.name]
    result = simulate(robot, FreeMotionTask(q0, qd0, duration), ConstantTorque(np.full(robot.n, 1e5)),
                      Uncertainty(), SimConfig(dt=dt, control_period=dt, duration=duration))
    assert result.status == "diverged" and result.metrics["status"] == "diverged"
    assert "speed" in result.reason
    assert 0.0 < result.diverged_at < duration
    assert result.metrics["diverged_at"] == result.diverged_at
    full_rows = round(duration / dt) + 1
    assert 0 < len(result.timeseries) < full_rows
    assert result.timeseries["t"].iloc[-1] <= result.diverged_at
    assert np.isfinite(result.timeseries.to_numpy()).all()  # what was logged before the blow-up is kept
    sim_cfg = SimConfig(dt=dt, control_period=dt, duration=duration)
    assert np.abs(result.timeseries[[f"qd_{j}" for j in range(robot.n)]].to_numpy()).max() <= sim_cfg.max_joint_speed


def test_non_finite_torque_diverges_at_the_first_sample():
    robot = load_robot("puma560_3link")
    result = simulate(robot, FreeMotionTask(*START[robot.name], duration=0.1),
                      ConstantTorque(np.full(robot.n, np.nan)), Uncertainty(),
                      SimConfig(dt=1e-3, control_period=1e-3, duration=0.1))
    assert result.status == "diverged" and "non-finite" in result.reason
    assert result.diverged_at == 0.0
    assert len(result.timeseries) == 1

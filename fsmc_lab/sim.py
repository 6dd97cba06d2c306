"""Fixed-step RK4 simulation of the robot in contact under a sampled controller (SPEC §7).

Plant: M(q)q̈ + C(q, q̇)q̇ + g(q) = τ + τ_f(q̇) + J_pᵀF_env + τ_dist, solved with Pinocchio's aba (rotor
inertia as armature). The contact force is evaluated at every RK4 stage. The controller runs at its
own rate (a multiple of dt) with zero-order hold, or — for stateless controllers on time-only tasks —
at every integrator stage (``control_mode = "per_stage"``, what a continuous Simulink block does).
Deterministic: no wall clock enters the results, every random draw comes from the uncertainty's seed.

Examples
--------
>>> from fsmc_lab.robots import load_robot
>>> from fsmc_lab.tasks import make_task
>>> from fsmc_lab.uncertainty import make_uncertainty
>>> from fsmc_lab.controllers import make_controller
>>> robot, task, unc = load_robot("puma560_3link"), make_task("plane", duration=0.05), make_uncertainty("mass30")
>>> ctrl = make_controller("smc", robot, unc)
>>> result = simulate(robot, task, ctrl, unc, SimConfig())
>>> result.status
'ok'
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
import pinocchio as pin

from fsmc_lab.metrics import compute_metrics


@dataclass
class SimConfig:
    """Integrator and run settings.

    dt : float
        RK4 step, s (> 0). None = the task's default.
    control_period : float
        Controller period, s (a multiple of dt). None = the task's default.
    duration : float
        Simulated time, s. None = the task's duration.
    control_mode : str
        ``zoh`` (sampled, zero-order hold) or ``per_stage`` (law evaluated at every RK4 stage).
    max_joint_speed : float
        Divergence threshold on |q̇|, rad/s.
    max_penetration : float
        Divergence threshold on the penetration δ, m.
    sse_sample_period : float
        Sampling period of the force SSE, s (M99: 1 ms).
    """

    dt: float | None = None
    control_period: float | None = None
    duration: float | None = None
    control_mode: str = "zoh"
    max_joint_speed: float = 30.0
    max_penetration: float = 0.05
    sse_sample_period: float = 1e-3


@dataclass
class Result:
    """Outcome of one run.

    status : ``ok`` or ``diverged``.  diverged_at / reason : time (s) and cause when diverged.
    timeseries : DataFrame, one row per control sample.  metrics : dict (see :mod:`fsmc_lab.metrics`).
    warnings : human-readable warnings (e.g. sampling stability).  info : what was drawn and checked.
    """

    status: str
    timeseries: pd.DataFrame
    metrics: dict
    diverged_at: float | None = None
    reason: str | None = None
    warnings: list = field(default_factory=list)
    info: dict = field(default_factory=dict)


class Plant:
    """The true robot in contact: the state derivative RK4 needs (plant model and data).

    :meth:`contact` evaluates the tool point, its Jacobian and the contact force at (q, q̇) and keeps
    them; :meth:`acceleration_after_contact` then solves aba with them. :meth:`acceleration` does both.
    Splitting them lets a control sample reuse the contact evaluation for the first RK4 stage.
    """

    def __init__(self, robot, contact, uncertainty) -> None:
        self.robot = robot
        self.model, self.data = robot.model, robot.data
        self.frame = robot.tool_frame
        self.contact_model = contact
        self.uncertainty = uncertainty
        self.has_disturbance = uncertainty.disturbance_amplitude != 0.0
        self.n = robot.n
        # Results of the last contact evaluation.
        self.position = np.zeros(3)
        self.jac_p = np.zeros((3, robot.n))
        self.force = None
        self.normal_force, self.depth = 0.0, -1.0
        self.held_torque = np.zeros(robot.n)

    def contact(self, q: np.ndarray, qd: np.ndarray) -> None:
        jac = pin.computeFrameJacobian(self.model, self.data, q, self.frame, pin.LOCAL_WORLD_ALIGNED)
        self.position = self.data.oMf[self.frame].translation
        self.jac_p = jac[:3]
        self.force, self.normal_force, self.depth, _ = self.contact_model.force(self.position, self.jac_p @ qd)

    def acceleration_after_contact(self, t: float, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        total = tau + self.robot.friction_torque(qd)
        if self.force is not None:
            total += self.jac_p.T @ self.force
        if self.has_disturbance:
            total += self.uncertainty.torque_disturbance(t, self.n)
        return pin.aba(self.model, self.data, q, qd, total).copy()

    def acceleration(self, t: float, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        self.contact(q, qd)
        return self.acceleration_after_contact(t, q, qd, tau)

    def acceleration_held(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """:meth:`acceleration` under the zero-order-hold torque ``held_torque``."""
        self.contact(q, qd)
        return self.acceleration_after_contact(t, q, qd, self.held_torque)


def rk4_step(accel, t: float, q: np.ndarray, qd: np.ndarray, a1: np.ndarray, dt: float):
    """One classical RK4 step of q̈ = accel(t, q, q̇) from (q, q̇), given a1 = accel(t, q, q̇).

    Shared by the simulator and the benchmark's bare plant loop, so both pay the same arithmetic.
    """
    half = 0.5 * dt
    q2, qd2 = q + half * qd, qd + half * a1
    a2 = accel(t + half, q2, qd2)
    q3, qd3 = q + half * qd2, qd + half * a2
    a3 = accel(t + half, q3, qd3)
    q4, qd4 = q + dt * qd3, qd + dt * a3
    a4 = accel(t + dt, q4, qd4)
    sixth = dt / 6.0
    return q + sixth * (qd + qd4 + 2.0 * (qd2 + qd3)), qd + sixth * (a1 + a4 + 2.0 * (a2 + a3))


def _check_sampling(controller, period: float, mode: str) -> tuple[list, dict]:
    if not hasattr(controller, "sampling_figure"):
        return [], {}
    figure = controller.sampling_figure(period)
    limit = 2.0 if mode == "zoh" else 2.785
    info = {"sampling_kd_t": figure.tolist(), "sampling_limit": limit}
    warnings = []
    worst = float(np.max(figure))
    if worst >= limit:
        warnings.append(f"sampling: K_d*T = {worst:.2f} is above the stability limit {limit} of {mode} "
                        f"control: expect chattering at the Nyquist frequency; raise the controller rate "
                        f"or widen controller.phi")
    elif worst >= 0.8 * limit:
        warnings.append(f"sampling: K_d*T = {worst:.2f} is near the stability limit {limit} of {mode} control")
    return warnings, info


def simulate(robot, task, controller, uncertainty, sim: SimConfig | None = None,
             progress: Callable[[float, float], None] | None = None) -> Result:
    """Run one closed-loop simulation.

    Parameters
    ----------
    robot : Robot
        The plant (true parameters, friction modelled).
    task : task object (see :mod:`fsmc_lab.tasks`)
        Environment, reference, initial state and defaults.
    controller : Controller
        Built on the controller's nominal model.
    uncertainty : Uncertainty
        Sensor and disturbance (the model mismatch is already in the controller's model).
    sim : SimConfig
        Integrator settings (defaults from the task where None).
    progress : callable, optional
        ``progress(t, duration)`` called about 200 times per run (for progress bars).
    """
    sim = sim or SimConfig()
    dt = sim.dt if sim.dt is not None else getattr(task, "dt", 0.5e-3)
    control_period = sim.control_period if sim.control_period is not None else getattr(
        task, "control_period", dt)
    duration = sim.duration if sim.duration is not None else task.duration
    if not dt > 0 or not control_period > 0 or not duration > 0:
        raise ValueError("sim.dt, sim.control_period and sim.duration must be > 0")
    ratio = int(round(control_period / dt))
    if ratio < 1 or abs(ratio * dt - control_period) > 1e-9 * control_period:
        raise ValueError(f"sim.control_period ({control_period}) must be a multiple of sim.dt ({dt})")
    if sim.control_mode not in ("zoh", "per_stage"):
        raise ValueError(f"sim.control_mode must be 'zoh' or 'per_stage', got {sim.control_mode!r}")
    per_stage = sim.control_mode == "per_stage"
    if per_stage and (controller.stateful or not getattr(task, "time_only", False)):
        raise ValueError("sim.control_mode=per_stage needs a stateless controller and a time-only task")
    warnings, info = _check_sampling(controller, control_period if not per_stage else dt / 2, sim.control_mode)
    info["uncertainty"] = uncertainty.record()

    plant = Plant(robot, task.contact_model(), uncertainty)
    sensor = uncertainty.force_sensor()
    if per_stage and not sensor.ideal:
        # Noise, delay and filter are defined per control sample, not per RK4 stage.
        raise ValueError("sim.control_mode=per_stage needs an ideal force sensor (no noise, bias, delay or filter)")
    ref = task.new_reference(uncertainty)
    q, qd = task.initial_state(robot)
    controller.reset()
    sensor.reset()
    if hasattr(task, "reset"):
        task.reset()

    n, m = robot.n, robot.task_dim
    n_steps = int(round(duration / dt))
    n_samples = n_steps // ratio + 1
    n_signals = len(controller.signal_names)
    # One row per control sample: (t, f_n, f_d, δ) and the vectors, written with one assignment each.
    log_scalars = np.zeros((n_samples, 4))
    blocks = (("q", n), ("qd", n), ("tau", n), ("x", 3), ("x_d", 3), ("f_meas", 3),
              ("e", m if hasattr(controller, "task") else 3), ("ctrl", n_signals))
    offsets, start = {}, 0
    for name, width in blocks:
        offsets[name] = slice(start, start + width)
        start += width
    log_vectors = np.zeros((n_samples, start))
    has_e = hasattr(controller, "task")

    def control(t_now, q_now, qd_now):
        """Per-stage control: the law sees the state of this RK4 stage (plant.contact() was just called)."""
        task.update_reference(ref, t_now)
        exerted = -plant.force if plant.force is not None else np.zeros(3)
        return controller.step(t_now, q_now, qd_now, sensor.measure(exerted, control_period), ref)

    def stage_per_stage(t_now, q_now, qd_now):
        plant.contact(q_now, qd_now)
        return plant.acceleration_after_contact(t_now, q_now, qd_now, control(t_now, q_now, qd_now))

    stage = stage_per_stage if per_stage else plant.acceleration_held
    status, reason, diverged_at = "ok", None, None
    sample = 0
    tau = np.zeros(n)
    progress_stride = max(1, n_steps // 200) if progress is not None else n_steps + 1
    wall_start = time.perf_counter()
    for k in range(n_steps + 1):
        t = k * dt
        if k % progress_stride == 0 and progress is not None:
            progress(t, duration)
        plant.contact(q, qd)
        if k % ratio == 0:
            p, force, f_n, depth = plant.position.copy(), plant.force, plant.normal_force, plant.depth
            measured = sensor.measure(-force if force is not None else np.zeros(3), control_period)
            task.update_reference(ref, t, p, measured)
            tau = controller.step(t, q, qd, measured, ref)
            log_scalars[sample] = (t, f_n, ref.force, depth)
            log_vectors[sample] = np.concatenate((q, qd, tau, p, ref.position, measured,
                                                  controller.task.e if has_e else ref.frame.T @ (p - ref.position),
                                                  controller.signals))
            sample += 1
            if not (np.isfinite(tau).all() and math.isfinite(f_n)):
                status, reason, diverged_at = "diverged", "non-finite torque or force", t
                break
            if depth > sim.max_penetration:
                status, reason, diverged_at = "diverged", f"penetration {depth:.3g} m > {sim.max_penetration}", t
                break
        if k == n_steps:
            break
        # RK4 on (q, q̇); the torque is held (or re-evaluated per stage). Contact at every stage.
        plant.held_torque = tau
        a1 = plant.acceleration_after_contact(t, q, qd, control(t, q, qd) if per_stage else tau)
        q, qd = rk4_step(stage, t, q, qd, a1, dt)
        # A NaN anywhere in the state reaches q̇ within a step, so one reduction checks both limits.
        speed = float(np.abs(qd).max())
        if not math.isfinite(speed):
            status, reason, diverged_at = "diverged", "non-finite state", t + dt
            break
        if speed > sim.max_joint_speed:
            status, reason, diverged_at = "diverged", f"joint speed {speed:.3g} rad/s > {sim.max_joint_speed}", t + dt
            break
    wall = time.perf_counter() - wall_start
    steps_done = k

    rows = slice(0, sample)
    block = {name: log_vectors[rows, cols] for name, cols in offsets.items()}
    log_t, log_fn, log_fd, log_depth = (log_scalars[rows, j] for j in range(4))
    series = {"t": log_t, "f_n": log_fn, "f_d": log_fd, "tau": block["tau"],
              "e_task": block["e"], "depth": log_depth, "x": block["x"], "x_d": block["x_d"],
              "ctrl": {name: block["ctrl"][:, j] for j, name in enumerate(controller.signal_names)}}
    metrics = compute_metrics(series, sim.sse_sample_period)
    # Task- and controller-specific metrics (per-lap contour errors, adaptive estimates, ...).
    for owner in (task, controller):
        if hasattr(owner, "metrics"):
            metrics.update(owner.metrics(series))
    simulated = steps_done * dt
    metrics.update({
        "status": status,
        "diverged_at": diverged_at,
        "simulated_time": simulated,
        "wall_time_s": wall,
        "steps_per_second": steps_done / wall if wall > 0 else float("nan"),
        "real_time_factor": simulated / wall if wall > 0 else float("nan"),
    })
    columns = {"t": log_t}
    labels = {"q": range(n), "qd": range(n), "tau": range(n), "x": "xyz", "x_d": "xyz", "e": range(m),
              "f_meas": "xyz"}
    for name, label_set in labels.items():
        for j, label in enumerate(label_set):
            if j < block[name].shape[1]:
                columns[f"{name}_{label}"] = block[name][:, j]
    columns["f_n"], columns["f_d"] = log_fn, log_fd
    columns["f_err"] = log_fn - log_fd
    columns["depth"] = log_depth
    for j, name in enumerate(controller.signal_names):
        columns[f"ctrl_{name}"] = block["ctrl"][:, j]
    timeseries = pd.DataFrame(columns)
    info.update({"dt": dt, "control_period": control_period, "duration": duration,
                 "control_mode": sim.control_mode})
    return Result(status, timeseries, metrics, diverged_at, reason, warnings, info)

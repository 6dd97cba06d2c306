"""Fixed-step RK4 simulation of the robot in contact under a sampled controller (docs/sampling.md).

Plant: M(q)q̈ + C(q, q̇)q̇ + g(q) = τ + τ_f(q̇) + J_pᵀF_env + τ_dist (rotor inertia as armature), solved
with Pinocchio's aba, or, in the fast backend, with the same ABA compiled on the Pinocchio model's parameters
(``sim.dynamics``). The contact force is evaluated at every RK4 stage. The controller runs at its
own rate (a multiple of dt) with zero-order hold, or — for stateless controllers on time-only tasks —
at every integrator stage (``control_mode = "per_stage"``, what a continuous Simulink block does).
Deterministic: no wall clock enters the results, every random draw comes from the uncertainty's seed.

Examples
--------
>>> from fsmc_lab.core.robots import load_robot
>>> from fsmc_lab.core.tasks import make_task
>>> from fsmc_lab.core.uncertainty import make_uncertainty
>>> from fsmc_lab.core.controllers import make_controller
>>> robot, task, unc = load_robot("puma560_3link"), make_task("plane", duration=0.05), make_uncertainty("mass30")
>>> ctrl = make_controller("smc", robot, unc)
>>> result = simulate(robot, task, ctrl, unc, SimConfig())
>>> result.status
'ok'
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from fsmc_lab.core.metrics import compute_metrics

if TYPE_CHECKING:  # pandas (≈ 0.2 s to import) only when Result.timeseries is read
    import pandas as pd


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
    backend : str
        ``fast``: the plant (contact, friction, torque sum, RK4 stages) and the laws that have one run on
        the compiled kernels of :mod:`fsmc_lab.kernels` (numba), a law without a kernel runs in Python inside
        the fast plant; ``python``: the readable reference everywhere (``per_stage`` control always runs
        here). The two agree to rounding (``tests/test_kernels.py``).
    dynamics : str
        The fast plant's rigid-body dynamics: ``compiled`` (:mod:`fsmc_lab.kernels.dynamics` on the robot's
        Pinocchio model, the whole RK4 step in one compiled call) or ``pinocchio`` (Pinocchio's
        ``computeFrameJacobian`` and ``aba`` called between the kernels, as every fast run did before this
        option existed: :func:`fsmc_lab.store.runs.reproduce_run` reruns those with it, bit for bit). The
        python backend always calls Pinocchio.
    loop : str
        The fast backend's loop: ``compiled`` (:mod:`fsmc_lab.kernels.run`, the whole run in compiled calls when
        every part of it has a kernel, else the Python loop) or ``python`` (the loop in Python over the
        per-sample kernels, as every fast run did before this option existed: ``reproduce`` reruns those with
        it). The two are bit for bit the same but for afhc, afcf and fsmhic, whose compiled loop takes M(q),
        g(q), J̇ and the Coriolis term from the dynamics kernels instead of Pinocchio (equal to rounding).
    law : str
        The fast backend's control law: ``compiled`` (the law's kernel where it has one, ``compiled_step``) or
        ``python`` (the controller's own ``step``; equal to rounding). ``reproduce`` reruns a run saved without
        the key with the law its ``run.json`` records (afcf on the 3- and 6-DOF arms had no kernel then).
    """

    dt: float | None = None
    control_period: float | None = None
    duration: float | None = None
    control_mode: str = "zoh"
    max_joint_speed: float = 30.0
    max_penetration: float = 0.05
    sse_sample_period: float = 1e-3
    backend: str = "fast"
    dynamics: str = "compiled"
    loop: str = "compiled"
    law: str = "compiled"


class Result:
    """Outcome of one run.

    status : ``ok`` or ``diverged``.  diverged_at / reason : time (s) and cause when diverged.
    timeseries : DataFrame, one row per control sample (the columns of :meth:`RunLog.columns`), made on first
        access and kept. :func:`simulate` hands over the columns, not the table: a run that only writes its
        files (:func:`fsmc_lab.store.runs.write_results` writes them with pyarrow) never imports pandas (≈ 0.2 s).
    timeseries_columns : dict of str to 1-D ndarray, or None
        The same columns in the same order, read-only (what the metrics and ``timeseries.parquet`` are made
        from); None when the Result was given a DataFrame.
    metrics : dict (see :mod:`fsmc_lab.core.metrics`).  warnings : human-readable warnings (e.g. sampling
    stability).  info : what was drawn and checked.

    The constructor takes ``timeseries`` as a DataFrame or as a mapping of column name to 1-D array.
    """

    def __init__(self, status: str, timeseries: pd.DataFrame | Mapping[str, np.ndarray], metrics: dict,
                 diverged_at: float | None = None, reason: str | None = None, warnings: list | None = None,
                 info: dict | None = None) -> None:
        self.status, self.metrics, self.diverged_at, self.reason = status, metrics, diverged_at, reason
        self.warnings = [] if warnings is None else warnings
        self.info = {} if info is None else info
        if isinstance(timeseries, Mapping):
            self.timeseries_columns, self._table = dict(timeseries), None
        else:
            self.timeseries_columns, self._table = None, timeseries

    @property
    def timeseries(self) -> pd.DataFrame:
        if self._table is None:
            import pandas as pd

            self._table = pd.DataFrame(self.timeseries_columns)  # a dict of arrays is copied
        return self._table

    def __repr__(self) -> str:
        if self.timeseries_columns is not None:
            rows = len(next(iter(self.timeseries_columns.values()), ()))
            shape = f"{rows} rows × {len(self.timeseries_columns)} columns"
        else:
            shape = f"{self._table.shape[0]} rows × {self._table.shape[1]} columns"
        return (f"Result(status={self.status!r}, diverged_at={self.diverged_at!r}, reason={self.reason!r}, "
                f"timeseries: {shape}, {len(self.metrics)} metrics, {len(self.warnings)} warnings)")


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


#: ``sim.backend`` values: the compiled kernels, or the readable Python reference.
BACKENDS = ("fast", "python")
#: ``sim.dynamics`` values (the fast plant's dynamics: :class:`fsmc_lab.core.plant.FastPlant`).
DYNAMICS = ("compiled", "pinocchio")
#: ``sim.loop`` values (the fast backend's loop: :mod:`fsmc_lab.core.sim_compiled`, or Python's); ``sim.law`` too.
LOOPS = ("compiled", "python")

#: Stability limit of the loop figure K_d T: zero-order hold, and the law evaluated per RK4 stage (dt = T).
SAMPLING_LIMITS = {"zoh": 2.0, "per_stage": 2.785}


def _sampling_warning(figure: float, limit: float, mode: str, axis: int | None, when: float | None,
                      source: str) -> str | None:
    """One warning line for a loop figure ``figure`` at or near ``limit`` (None when far below)."""
    where = f" on task axis {axis}" if axis is not None else ""
    since = f" from t = {when:.3f} s" if when is not None else ""
    if figure >= limit:
        return (f"sampling: K_d*T = {figure:.2f}{where}{since} is above the stability limit {limit} of {mode} "
                f"control ({source}): expect chattering at the Nyquist frequency; raise the controller rate, "
                f"widen controller.phi or bound the slope")
    if figure >= 0.8 * limit:
        return f"sampling: K_d*T = {figure:.2f}{where}{since} is near the stability limit {limit} of {mode} control"
    return None


def check_sampling(controller, period: float, mode: str) -> tuple[list, dict]:
    """Before the run: the loop figure K_d T per axis of a controller with a static ``sampling_figure``.

    The figure uses the switching law's largest local slope (:meth:`SlidingModeController.sampling_figure`).
    Returns (warnings, info) with ``sampling_kd_t`` (per axis) and ``sampling_limit``.
    """
    if not hasattr(controller, "sampling_figure"):
        return [], {}
    figure = np.asarray(controller.sampling_figure(period), dtype=float)
    limit = SAMPLING_LIMITS[mode]
    info = {"sampling_kd_t": figure.tolist(), "sampling_limit": limit}
    axis = int(np.argmax(figure))
    source = getattr(controller, "sampling_source", "static gains")
    warning = _sampling_warning(float(figure[axis]), limit, mode, axis, 0.0, source)
    return ([warning] if warning else []), info


def sampling_metrics(t: np.ndarray, ctrl: dict, static: list | None, limit: float, mode: str) -> tuple[dict, list]:
    """After the run: the loop figure over time (``ctrl["zoh_figure"]``, adaptive laws) or the static one.

    Metrics ``zoh_figure_max``, ``zoh_figure_axis`` (task axis of the largest figure), ``zoh_limit``,
    ``zoh_above_limit_from`` (first time above the limit, s; None if never) and
    ``time_zoh_figure_above_limit`` (s); plus the warning for a time-varying figure.
    """
    if "zoh_figure" in ctrl and len(t):
        figure = np.asarray(ctrl["zoh_figure"])
        axes = np.asarray(ctrl["zoh_axis"]) if "zoh_axis" in ctrl else None
        above = np.flatnonzero(figure >= limit)
        worst = int(np.argmax(figure))
        # near or above the limit: from when (the first sample at 0.8 x limit, or above it)
        onset = np.flatnonzero(figure >= (limit if len(above) else 0.8 * limit))
        axis = int(axes[worst]) if axes is not None else None
        dt_log = float(t[1] - t[0]) if len(t) > 1 else 0.0
        metrics = {"zoh_figure_max": float(figure[worst]), "zoh_figure_axis": axis, "zoh_limit": limit,
                   "zoh_above_limit_from": float(t[above[0]]) if len(above) else None,
                   "time_zoh_figure_above_limit": float(len(above) * dt_log)}
        warning = _sampling_warning(float(figure[worst]), limit, mode, axis,
                                    float(t[onset[0]]) if len(onset) else None,
                                    "learned slopes of the fuzzy tables, largest value")
        return metrics, [warning] if warning else []
    if static:
        axis = int(np.argmax(static))
        worst = float(static[axis])
        return {"zoh_figure_max": worst, "zoh_figure_axis": axis, "zoh_limit": limit,
                "zoh_above_limit_from": float(t[0]) if worst >= limit and len(t) else None,
                "time_zoh_figure_above_limit": float(t[-1] - t[0]) if worst >= limit and len(t) > 1 else 0.0}, []
    return {}, []


#: A visited-state loop figure above the limit for at least this fraction of the samples warns: a transient
#: crossing of a steep region is not a limit cycle; a period-2 cycle keeps the state there.
VISITED_ABOVE_LIMIT_SHARE = 0.01


def visited_sampling_metrics(t: np.ndarray, figure: np.ndarray, limit: float, mode: str,
                             source: str) -> tuple[dict, list]:
    """The loop figure at the states the run visited (``figure``: samples × task axes).

    Metrics ``zoh_visited_p99`` (99th percentile of the largest axis), ``zoh_visited_axis`` (the axis most
    often above the limit, else the one with the largest p99), ``zoh_visited_above_limit_share`` (fraction
    of samples with any axis above), ``zoh_visited_above_limit_from`` (first such time, s; None if never).
    Warns when that share is at least :data:`VISITED_ABOVE_LIMIT_SHARE`.
    """
    if not len(t) or figure.size == 0:
        return {}, []
    above = figure >= limit
    any_above = above.any(axis=1)
    share = float(any_above.mean())
    per_axis = above.mean(axis=0)
    p99 = np.percentile(figure, 99, axis=0)
    axis = int(np.argmax(per_axis)) if per_axis.max() > 0 else int(np.argmax(p99))
    first = np.flatnonzero(any_above)
    metrics = {"zoh_visited_p99": float(p99.max()), "zoh_visited_axis": axis,
               "zoh_visited_above_limit_share": share,
               "zoh_visited_above_limit_from": float(t[first[0]]) if len(first) else None}
    if share < VISITED_ABOVE_LIMIT_SHARE:
        return metrics, []
    return metrics, [f"sampling: at the visited states K_d*T is above the stability limit {limit} of {mode} control "
                     f"{100 * share:.3g} % of the time (most on task axis {axis}, first at t = {t[first[0]]:.3f} s; "
                     f"{source}): expect chattering at the Nyquist frequency"]


def _timing(task, sim: SimConfig) -> tuple[float, float, float, int]:
    """(dt, control period, duration, control period / dt) from ``sim`` and the task's defaults, checked."""
    dt = sim.dt if sim.dt is not None else getattr(task, "dt", 0.5e-3)
    control_period = sim.control_period if sim.control_period is not None else getattr(
        task, "control_period", dt)
    duration = sim.duration if sim.duration is not None else task.duration
    if not dt > 0 or not control_period > 0 or not duration > 0:
        raise ValueError("sim.dt, sim.control_period and sim.duration must be > 0")
    ratio = int(round(control_period / dt))
    if ratio < 1 or abs(ratio * dt - control_period) > 1e-9 * control_period:
        raise ValueError(f"sim.control_period ({control_period}) must be a multiple of sim.dt ({dt})")
    if sim.control_mode not in SAMPLING_LIMITS:
        raise ValueError(f"sim.control_mode must be 'zoh' or 'per_stage', got {sim.control_mode!r}")
    if sim.backend not in BACKENDS:
        raise ValueError(f"sim.backend must be 'fast' or 'python', got {sim.backend!r}")
    if sim.dynamics not in DYNAMICS:
        raise ValueError(f"sim.dynamics must be 'compiled' or 'pinocchio', got {sim.dynamics!r}")
    if sim.loop not in LOOPS:
        raise ValueError(f"sim.loop must be 'compiled' or 'python', got {sim.loop!r}")
    if sim.law not in LOOPS:
        raise ValueError(f"sim.law must be 'compiled' or 'python', got {sim.law!r}")
    return dt, control_period, duration, ratio


def check_control_mode(task, controller, uncertainty, sim: SimConfig) -> None:
    """Raise ValueError when ``sim.control_mode=per_stage`` cannot run this controller, task or sensor
    (also called by the config layer, so a sweep refuses such a job before it starts)."""
    if sim.control_mode != "per_stage":
        return
    if controller.stateful or not getattr(task, "time_only", False):
        raise ValueError(f"sim.control_mode=per_stage needs a stateless controller and a time-only task "
                         f"(controller {controller.name}, task {task.name}); allowed with them: zoh")
    if not uncertainty.force_sensor().ideal:
        # Noise, delay and filter are defined per control sample, not per RK4 stage.
        raise ValueError("sim.control_mode=per_stage needs an ideal force sensor (no noise, bias, delay or filter)")


class RunLog:
    """Preallocated log, one row per control sample: scalars (t, f_n, f_d, δ) and the vectors of a sample.

    :meth:`record` writes one row with two assignments (no per-sample allocation besides the
    concatenation); :meth:`series` returns the arrays the metrics take, :meth:`columns` the table's columns.
    """

    def __init__(self, n_samples: int, n: int, e_width: int, signal_names: tuple[str, ...]) -> None:
        self.n, self.e_width, self.signal_names = n, e_width, signal_names
        self.scalars = np.zeros((n_samples, 4))
        blocks = (("q", n), ("qd", n), ("tau", n), ("tau_demanded", n), ("x", 3), ("x_d", 3),
                  ("f_meas", 3), ("e", e_width), ("ctrl", len(signal_names)))
        self.offsets, start = {}, 0
        for name, width in blocks:
            self.offsets[name] = slice(start, start + width)
            start += width
        self.vectors = np.zeros((n_samples, start))
        self.rows = 0

    def record(self, t, f_n, f_d, depth, q, qd, tau, tau_demanded, p, x_d, measured, e, signals) -> None:
        row = self.rows
        self.scalars[row] = (t, f_n, f_d, depth)
        self.vectors[row] = np.concatenate((q, qd, tau, tau_demanded, p, x_d, measured, e, signals))
        self.rows = row + 1

    def blocks(self) -> dict:
        rows = slice(0, self.rows)
        return {name: self.vectors[rows, cols] for name, cols in self.offsets.items()}

    def series(self) -> dict:
        """What :func:`fsmc_lab.core.metrics.compute_metrics` and the task/controller metrics take."""
        block = self.blocks()
        t, f_n, f_d, depth = (self.scalars[: self.rows, j] for j in range(4))
        return {"t": t, "f_n": f_n, "f_d": f_d, "tau": block["tau"], "tau_demanded": block["tau_demanded"],
                "e_task": block["e"], "depth": depth, "x": block["x"], "x_d": block["x_d"], "f_meas": block["f_meas"],
                "ctrl": {name: block["ctrl"][:, j] for j, name in enumerate(self.signal_names)}}

    def columns(self, saturating: bool) -> dict[str, np.ndarray]:
        """The run's time series (``timeseries.parquet``, :attr:`Result.timeseries`), column name to a read-only
        1-D array in table order; ``tau_demanded_*`` only when the robot has torque limits."""
        block = self.blocks()
        t, f_n, f_d, depth = (self.scalars[: self.rows, j] for j in range(4))
        n, m = self.n, self.e_width
        columns = {"t": t}
        labels = {"q": range(n), "qd": range(n), "tau": range(n), "x": "xyz", "x_d": "xyz", "e": range(m),
                  "f_meas": "xyz"}
        if saturating:
            labels["tau_demanded"] = range(n)
        for name, label_set in labels.items():
            for j, label in enumerate(label_set):
                columns[f"{name}_{label}"] = block[name][:, j]
        columns["f_n"], columns["f_d"] = f_n, f_d
        columns["f_err"] = f_n - f_d
        columns["depth"] = depth
        for j, name in enumerate(self.signal_names):
            columns[f"ctrl_{name}"] = block["ctrl"][:, j]
        for values in columns.values():
            values.flags.writeable = False  # views of the log: what was written stays what the table shows
        return columns


def saturate(tau: np.ndarray, limits: np.ndarray | None) -> np.ndarray:
    """The torque the actuators apply: ``tau`` clipped to ±``limits`` (unchanged when None)."""
    if limits is None:
        return tau
    return np.minimum(np.maximum(tau, -limits), limits)


def _saturation(limits: np.ndarray | None):
    """:func:`saturate` for the loop: a scalar check first (a small numpy op costs ~5 k instructions, the
    check a few hundred), the clip only when a joint is beyond its limit."""
    if limits is None:
        return lambda tau: tau
    bounds = limits.tolist()

    def clip(tau):
        for value, bound in zip(tau.tolist(), bounds, strict=True):
            if value > bound or value < -bound:
                return saturate(tau, limits)
        return tau

    return clip


def simulate(robot, task, controller, uncertainty, sim: SimConfig | None = None,
             progress: Callable[[float, float], None] | None = None) -> Result:
    """Run one closed-loop simulation.

    The loop integrates the plant with RK4 (:func:`rk4_step` over the ``stage`` derivative: the plant
    under the held torque, or with the law re-evaluated per stage) and, every control period, takes a
    control ``sample``: measure the force, update the reference, step the controller, saturate the torque
    at the robot's actuator limits (``robot.torque_limits``) and ``log`` the row (:class:`RunLog`).

    Parameters
    ----------
    robot : Robot
        The plant (true parameters, friction modelled, actuator limits).
    task : task object (see :mod:`fsmc_lab.core.tasks`)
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
    prepared = _prepare(robot, task, controller, uncertainty, sim, progress)
    wall_start = time.perf_counter()
    if prepared.loop is not None:
        from fsmc_lab.core.sim_compiled import run_chunks

        run_chunks(prepared.loop, prepared.n_steps, progress, prepared.progress_stride, prepared.duration)
        ended = prepared.finish_loop()
    else:
        ended = prepared.python_loop()
    return prepared.result(*ended, time.perf_counter() - wall_start)


def simulate_batch(runs, sim: SimConfig | None = None, batch_size: int = 64, keep_timeseries=None,
                   progress: Callable[[int], None] | None = None) -> list[Result]:
    """Many runs at once, e.g. the Monte Carlo draws of one experiment.

    runs : iterable of (robot, task, controller, uncertainty)
        Consumed ``batch_size`` at a time (a generator builds each batch's objects when it runs).
    keep_timeseries : callable, optional
        ``keep_timeseries(i)`` false: the i-th Result carries no time series (its metrics are made from it
        first), so a thousand draws do not hold a thousand logs.
    progress : callable, optional
        ``progress(done)`` after each batch, with the number of runs done.

    The runs of a batch that have one structure and whose whole loop has a kernel (``info["loop_backend"]``
    compiled) go through :func:`fsmc_lab.core.sim_compiled.run_batch`, in parallel over runs; the others one by
    one. Each Result equals :func:`simulate`'s for that run (its ``wall_time_s`` is its group's wall time divided
    by the group's size).
    """
    import itertools

    from fsmc_lab.core.sim_compiled import run_batch, share_logs

    results: list[Result] = []
    iterator = iter(runs)
    while chunk := list(itertools.islice(iterator, batch_size)):
        prepared = [_prepare(robot, task, controller, uncertainty, sim, None)
                    for robot, task, controller, uncertainty in chunk]
        done: list[Result | None] = [None] * len(prepared)
        groups: dict = {}
        for i, run in enumerate(prepared):
            if run.loop is None:
                start = time.perf_counter()
                done[i] = run.result(*run.python_loop(), time.perf_counter() - start)
            else:
                groups.setdefault((run.n_steps, run.loop.stops, *(a.shape for a in run.loop.arguments())), []).append(i)
        for group in groups.values():
            start = time.perf_counter()
            share_logs([prepared[i].loop for i in group])
            run_batch([prepared[i].loop for i in group], prepared[group[0]].n_steps)
            wall = (time.perf_counter() - start) / len(group)
            for i in group:
                run = prepared[i]
                done[i] = run.result(*run.finish_loop(), wall)
        for i, result in enumerate(done):
            if keep_timeseries is not None and not keep_timeseries(len(results)):
                result.timeseries_columns, result._table = {}, None
            elif prepared[i].loop is not None:  # its own copy: the batch's shared log is let go
                result.timeseries_columns = {name: _read_only(values.copy())
                                             for name, values in result.timeseries_columns.items()}
            results.append(result)
        if progress is not None:
            progress(len(results))
    return results


def _read_only(values: np.ndarray) -> np.ndarray:
    values.flags.writeable = False
    return values


class _Prepared:
    """A run set up for its loop (what :func:`_prepare` returns)."""

    def __init__(self, **parts) -> None:
        self.__dict__.update(parts)


def _prepare(robot, task, controller, uncertainty, sim: SimConfig | None, progress) -> _Prepared:
    """Everything of :func:`simulate` before its loop: the plant, the law, the reference and the log, the loop in
    Python (``python_loop``) and, when every part has a kernel, on the run kernels (``loop``, then
    ``finish_loop``), and ``result``."""
    sim = sim or SimConfig()
    dt, control_period, duration, ratio = _timing(task, sim)
    per_stage = sim.control_mode == "per_stage"
    check_control_mode(task, controller, uncertainty, sim)
    warnings, info = check_sampling(controller, control_period if not per_stage else dt / 2, sim.control_mode)
    info["control_period"] = control_period
    info["uncertainty"] = uncertainty.record()

    fast = sim.backend == "fast" and not per_stage
    if fast:  # numba is imported only here
        from fsmc_lab.core.plant import FastPlant
        plant = FastPlant(robot, task.contact_model(), uncertainty, sim.dynamics)
    else:
        plant = Plant(robot, task.contact_model(), uncertainty)
    sensor = uncertainty.force_sensor()
    ref = task.new_reference(uncertainty)
    q, qd = task.initial_state(robot)
    law, compiled = controller.step, None
    update_reference = task.update_reference
    if fast:
        plant.set_state(q, qd)
        q, qd = plant.q, plant.qd  # views of the fast plant's state, updated in place
        # A controller (a task) with a kernel offers it through compiled_step() (compiled_update_reference());
        # either returns None when this configuration has none, and the Python then runs.
        from fsmc_lab.core.controllers.task_space import law_dynamics

        with law_dynamics(sim.dynamics):  # the compiled law's nominal model on the same dynamics as the plant
            compiled = (controller.compiled_step() if sim.law == "compiled" and hasattr(controller, "compiled_step")
                        else None)
        if hasattr(task, "compiled_update_reference"):
            update_reference = task.compiled_update_reference() or update_reference
        # A Python law gets copies: it may keep q, q̇ between samples.
        law = compiled or (
            lambda t_now, q_now, qd_now, f, r: controller.step(t_now, q_now.copy(), qd_now.copy(), f, r))
    info["backend"] = "fast" if fast else "python"
    info["dynamics"] = sim.dynamics if fast else "pinocchio"
    info["law_backend"] = "compiled" if compiled else "python"
    info["reference_backend"] = "python" if update_reference == task.update_reference else "compiled"
    controller.reset()
    sensor.reset()
    if hasattr(task, "reset"):
        task.reset()

    limits = getattr(robot, "torque_limits", None)
    clip = _saturation(limits)
    n_steps = int(round(duration / dt))
    has_e = hasattr(controller, "task")
    log = RunLog(n_steps // ratio + 1, robot.n, robot.task_dim if has_e else 3, controller.signal_names)
    record, no_force = log.record, np.zeros(3)

    def sample(t_now, q_now, qd_now):
        """Control sample (after plant.contact at this state): measure, reference, law, saturate, log."""
        p, force, f_n, depth = plant.position.copy(), plant.force, plant.normal_force, plant.depth
        measured = sensor.measure(-force if force is not None else no_force, control_period)
        update_reference(ref, t_now, p, measured)
        demanded = law(t_now, q_now, qd_now, measured, ref)
        applied = clip(demanded)
        record(t_now, f_n, ref.force, depth, q_now, qd_now, applied, demanded, p, ref.position, measured,
               controller.task.e if has_e else ref.frame.T @ (p - ref.position), controller.signals)
        return applied, f_n, depth

    def control(t_now, q_now, qd_now):
        """Per-stage control: the law sees the state of this RK4 stage (plant.contact() was just called)."""
        task.update_reference(ref, t_now)
        exerted = -plant.force if plant.force is not None else no_force
        return clip(controller.step(t_now, q_now, qd_now, sensor.measure(exerted, control_period), ref))

    def stage_per_stage(t_now, q_now, qd_now):
        plant.contact(q_now, qd_now)
        return plant.acceleration_after_contact(t_now, q_now, qd_now, control(t_now, q_now, qd_now))

    stage = stage_per_stage if per_stage else (None if fast else plant.acceleration_held)
    progress_stride = max(1, n_steps // 200) if progress is not None else n_steps + 1
    loop = None
    if fast and sim.loop == "compiled":  # the whole loop in compiled calls when every part of it has a kernel
        from fsmc_lab.core.sim_compiled import compiled_loop

        loop = compiled_loop(plant, compiled, update_reference, ref, sensor, limits,
                             {"dt": dt, "ratio": ratio, "n_steps": n_steps, "max_speed": sim.max_joint_speed,
                              "max_penetration": sim.max_penetration, "control_period": control_period}, log)
    info["loop_backend"] = "compiled" if loop is not None else "python"

    def python_loop():
        """The loop: (k, status, reason, diverged_at) where it ended."""
        q_now, qd_now = q, qd
        tau = np.zeros(robot.n)
        for k in range(n_steps + 1):
            t = k * dt
            if k % progress_stride == 0 and progress is not None:
                progress(t, duration)
            if not fast:  # the fast plant's advance (and set_state) leaves this state's contact evaluated
                plant.contact(q_now, qd_now)
            if k % ratio == 0:
                tau, f_n, depth = sample(t, q_now, qd_now)
                if not (np.isfinite(tau).all() and math.isfinite(f_n)):
                    return k, "diverged", "non-finite torque or force", t
                if depth > sim.max_penetration:
                    return k, "diverged", f"penetration {depth:.3g} m > {sim.max_penetration}", t
            if k == n_steps:
                return k, "ok", None, None
            # RK4 on (q, q̇); the torque is held (or re-evaluated per stage). Contact at every stage.
            if fast:
                q_now, qd_now, speed = plant.advance(t, tau, dt)
            else:
                plant.held_torque = tau
                a1 = plant.acceleration_after_contact(t, q_now, qd_now, control(t, q_now, qd_now) if per_stage else tau)
                q_now, qd_now = rk4_step(stage, t, q_now, qd_now, a1, dt)
                # A NaN anywhere in the state reaches q̇ within a step, so one reduction checks both limits.
                speed = float(np.abs(qd_now).max())
            if not math.isfinite(speed):
                return k, "diverged", "non-finite state", t + dt
            if speed > sim.max_joint_speed:
                return k, "diverged", f"joint speed {speed:.3g} rad/s > {sim.max_joint_speed}", t + dt
        return n_steps, "ok", None, None  # pragma: no cover (the last step returns)

    def finish_loop():
        """After the compiled loop's last call: (k, status, reason, diverged_at), as :func:`python_loop` returns."""
        return loop.finish(ref, dt, sim.max_joint_speed, sim.max_penetration)

    def result(k, status, reason, diverged_at, wall) -> Result:
        return _result(k, status, reason, diverged_at, wall, log, task, controller, sim, info, warnings, limits, dt,
                       duration)

    return _Prepared(loop=loop, python_loop=python_loop, finish_loop=finish_loop, result=result, n_steps=n_steps,
                     duration=duration, progress_stride=progress_stride)


def _result(k, status, reason, diverged_at, wall, log, task, controller, sim, info, warnings, limits, dt,
            duration) -> Result:
    """The Result of a loop that ended at step ``k``: the metrics of the log, the run's figures, the info."""
    metrics, more = _run_metrics(log, task, controller, sim, info, limits)
    warnings.extend(more)
    simulated = k * dt
    metrics.update({
        "status": status,
        "diverged_at": diverged_at,
        "simulated_time": simulated,
        "wall_time_s": wall,
        "steps_per_second": k / wall if wall > 0 else float("nan"),
        "real_time_factor": simulated / wall if wall > 0 else float("nan"),
    })
    info.update({"dt": dt, "duration": duration,
                 "control_mode": sim.control_mode,
                 "torque_limits": limits.tolist() if limits is not None else None})
    return Result(status, log.columns(limits is not None), metrics, diverged_at, reason, warnings, info)


def _run_metrics(log: RunLog, task, controller, sim: SimConfig, info: dict, limits) -> tuple[dict, list]:
    """Core, task and controller metrics of the logged run, the loop figure and the saturation (with warnings)."""
    series = log.series()
    metrics = compute_metrics(series, sim.sse_sample_period, torque_limits=limits)
    # Task- and controller-specific metrics (per-lap contour errors, adaptive estimates, ...).
    for owner in (task, controller):
        if hasattr(owner, "metrics"):
            metrics.update(owner.metrics(series))
    zoh, warnings = sampling_metrics(series["t"], series["ctrl"], info.get("sampling_kd_t"),
                                     SAMPLING_LIMITS[sim.control_mode], sim.control_mode)
    metrics.update(zoh)
    if hasattr(controller, "visited_sampling_figure") and sim.control_mode == "zoh":
        figure = controller.visited_sampling_figure(series, info["control_period"])
        visited, more = visited_sampling_metrics(series["t"], figure, SAMPLING_LIMITS[sim.control_mode],
                                                 sim.control_mode, "the switching law's local slope along ė")
        metrics.update(visited)
        warnings.extend(more)
    if limits is not None and metrics.get("saturated_fraction", 0.0) > 0.0:
        fractions = metrics["saturated_fraction_per_joint"]
        joint = int(np.argmax(fractions))
        demanded = metrics["peak_torque_demanded_per_joint"][joint]
        warnings.append(f"actuator limits: the torque saturates {100 * metrics['saturated_fraction']:.3g} % of "
                        f"the time (most on joint {joint + 1}: {100 * fractions[joint]:.3g} %, demand up to "
                        f"{demanded:.1f} N m against {limits[joint]:.1f}); the plant applied the clipped torque")
    return metrics, warnings

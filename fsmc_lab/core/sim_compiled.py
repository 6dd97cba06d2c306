"""The loop of :func:`fsmc_lab.core.sim.simulate` on the run kernels (:mod:`fsmc_lab.kernels.run`): the arrays a
whole zero-order-hold run reads and writes, packed from the fast plant, the compiled law, the compiled reference
and the run's log, and the calls that run it in chunks — one run, or many runs of one structure at once
(Monte Carlo draws, :func:`run_batch`)."""

from __future__ import annotations

import math

import numpy as np

from fsmc_lab.kernels import run as kr
from fsmc_lab.kernels.references import (
    circle_reference,
    ellipse_reference,
    plane_reference,
    tilted_plane_reference,
)

#: The reference kernels the run kernel dispatches to.
REFERENCE_KINDS = {plane_reference: kr.PLANE, circle_reference: kr.CIRCLE, tilted_plane_reference: kr.TILTED_PLANE,
                   ellipse_reference: kr.ELLIPSE}
#: Steps per compiled call when nobody asks for progress (a Ctrl-C reaches Python between calls).
CHUNK_STEPS = 4096
#: The log's vector blocks in the order of :data:`fsmc_lab.kernels.run.LOG_Q` …
LOG_BLOCKS = ("q", "qd", "tau", "tau_demanded", "x", "x_d", "f_meas", "e", "ctrl")


class CompiledLoop:
    """One run's arrays for :func:`fsmc_lab.kernels.run.run_zoh`. The plant's, the law's and the reference's
    own arrays are passed (so the objects see the run's final state); the log's arrays are the
    :class:`~fsmc_lab.core.sim.RunLog`'s. ``law`` is the adapter's ``loop_arrays()``: the law's arrays, and for
    a law that keeps state on its controller a ``before(ref, q)`` (called here, with the first sample's q) and an
    ``after(samples)`` (called by :meth:`finish`)."""

    def __init__(self, plant, law, reference_kind: int, ref_work: np.ndarray, ref, limits, settings: dict,
                 log, reference=None, sensor=None) -> None:
        n = plant.n
        values = np.zeros(kr.SETTINGS_WIDTH)
        values[kr.DT], values[kr.RATIO], values[kr.N_STEPS] = settings["dt"], settings["ratio"], settings["n_steps"]
        values[kr.MAX_SPEED], values[kr.MAX_PENETRATION] = settings["max_speed"], settings["max_penetration"]
        values[kr.KE_NOMINAL] = ref.ke_nominal
        values[kr.HAS_LIMITS] = float(limits is not None)
        values[kr.LAW_KIND], values[kr.REFERENCE_KIND] = law["kind"], reference_kind
        values[kr.SIGNAL_ROW], values[kr.SIGNAL_COUNT] = law["signal_row"], law["signal_count"]
        values[kr.THETA_STRIDE] = law.get("theta_stride", 1)
        self.settings = values
        self.limits = np.asarray(limits, dtype=float) if limits is not None else np.zeros(n)
        self.plant = (plant.work, plant.scratch, plant.model, plant.surface, plant.friction)
        self.law = (law["law"], law["ts"], law["model"], law["scratch"])
        self.pose, self.acc6 = np.zeros((4, 3)), np.zeros(6)
        self.ref, self.ref_motion = ref_work, np.zeros((5, 3))
        self.ref_motion[0:3], self.ref_motion[3], self.ref_motion[4] = (
            ref.rotation, ref.angular_velocity, ref.angular_acceleration)
        # An adaptive law's compensator and its M(q), ĝ(q); placeholders of fixed rank for the others.
        self.adaptive = (law.get("theta", np.zeros((1, 1, 1))), law.get("tables", np.zeros((1, 1, 1))),
                         law.get("mass", np.zeros((n, n))), law.get("gravity", np.zeros(n)))
        # fsmhic's gains, matrices, fuzzy system, J̇ and nominal model without gravity; placeholders for the others.
        self.vsmrc = (law.get("gains", np.zeros((1, 1))), law.get("matrices", np.zeros((1, 1, 1))),
                      law.get("fuzzy", np.zeros((1, 1))), law.get("djac", np.zeros((6, n))),
                      law.get("model_without_gravity", np.zeros((1, 1))))
        self.after = law.get("after")
        if "before" in law:
            law["before"](ref, plant.work[kr.Q].copy())
        self.ref_object, self.reference, self.stops = ref, reference, ()
        self.records = np.zeros((1, 5))
        if reference_kind == kr.ELLIPSE:  # the task's recorded points, with a free row for every sample
            task = reference.task
            room = task._n_records + len(log.scalars) + 1
            if len(task._records) < room:
                task._records = np.concatenate([task._records, np.empty((room - len(task._records), 5))])
            self.records = task._records
            self.stops = lap_starts(settings["dt"], settings["ratio"], settings["n_steps"], task.period)
            task.compile_metrics()
        self.sensor, self.noise = pack_sensor(sensor, len(log.scalars), settings["control_period"])
        self.tau, self.demanded = np.zeros(n), np.zeros(n)
        self.log = log
        self.offsets = np.array([log.offsets[name].start for name in LOG_BLOCKS], dtype=np.int64)
        self.outcome = np.zeros(kr.OUTCOME_WIDTH)
        if reference_kind == kr.ELLIPSE:
            self.outcome[kr.N_RECORDS], self.outcome[kr.PHI_RAW] = reference.task._n_records, reference.task._phi_raw

    def at_stop(self, k: int) -> None:
        """The reference's Python part before the sample of step ``k`` (the ellipse's next lap: its contour
        fitted from the points recorded so far, then packed)."""
        task = self.reference.task
        task._n_records, task._phi_raw = int(self.outcome[kr.N_RECORDS]), float(self.outcome[kr.PHI_RAW])
        self.reference.start_sample(self.ref_object, k * float(self.settings[kr.DT]))

    def arguments(self) -> tuple:
        """The per-run arguments of the run kernels, in their order (after k_start, k_end)."""
        return (self.settings, self.limits, *self.plant, *self.law, self.pose, self.acc6, self.ref, self.ref_motion,
                *self.adaptive, *self.vsmrc, self.records, self.sensor, self.noise, self.tau, self.demanded, self.log.scalars,
                self.log.vectors)

    def advance(self, k_start: int, k_end: int) -> None:
        kr.run_zoh(k_start, k_end, *self.arguments(), self.offsets, self.outcome)

    def finish(self, ref, dt: float, max_speed: float, max_penetration: float) -> tuple:
        """After the last call: the log's rows and the reference's scalars set; returns (k, status, reason,
        diverged_at) as :func:`fsmc_lab.core.sim.simulate`'s loop leaves them."""
        outcome = self.outcome
        self.log.rows = int(outcome[kr.ROWS])
        ref.force, ref.force_rate = float(outcome[kr.F_D]), float(outcome[kr.F_D_RATE])
        ref.lap, ref.phase = int(outcome[kr.LAP]), float(outcome[kr.PHASE])
        if self.reference is not None and int(self.settings[kr.REFERENCE_KIND]) == kr.ELLIPSE:
            task = self.reference.task
            task._n_records, task._phi_raw = int(outcome[kr.N_RECORDS]), float(outcome[kr.PHI_RAW])
            if self.log.rows:  # the lap and phase of the last sample, as the Python reference sets them
                laps = float(self.log.scalars[self.log.rows - 1, 0]) / task.period
                ref.lap = int(math.floor(laps + 1e-12))
                ref.phase = laps - ref.lap
        if self.after is not None:  # the law's state the Python loop keeps on the controller, after each sample
            self.after(self.log.rows)
        return outcome_of(outcome, dt, max_speed, max_penetration)


def outcome_of(outcome: np.ndarray, dt: float, max_speed: float, max_penetration: float) -> tuple:
    """(k, status, reason, diverged_at) from a run kernel's outcome array, worded as the Python loop words them."""
    status, k, value = int(outcome[kr.STATUS]), int(outcome[kr.STEP]), float(outcome[kr.VALUE])
    t = k * dt
    if status == kr.NONFINITE_TORQUE:
        return k, "diverged", "non-finite torque or force", t
    if status == kr.PENETRATION:
        return k, "diverged", f"penetration {value:.3g} m > {max_penetration}", t
    if status == kr.NONFINITE_STATE:
        return k, "diverged", "non-finite state", t + dt
    if status == kr.JOINT_SPEED:
        return k, "diverged", f"joint speed {value:.3g} rad/s > {max_speed}", t + dt
    return k, "ok", None, None


def compiled_loop(plant, law_step, update_reference, ref, sensor, limits, settings: dict, log) -> CompiledLoop | None:
    """The run kernel's arrays for this run, or None when some part has no kernel of the whole loop (a law
    without one, a task without a reference kernel, Pinocchio's dynamics): the loop then runs in Python, each
    sample on the kernels it has."""
    if getattr(plant, "dynamics", None) != "compiled":
        return None
    adapter = getattr(law_step, "__self__", None)
    law = adapter.loop_arrays() if hasattr(adapter, "loop_arrays") else None
    kind = REFERENCE_KINDS.get(getattr(update_reference, "kernel", None))
    if law is None or kind is None:
        return None
    return CompiledLoop(plant, law, kind, update_reference.packed.work_for(ref), ref, limits, settings, log,
                        update_reference, sensor)


def pack_sensor(sensor, n_samples: int, control_period: float) -> tuple[np.ndarray, np.ndarray]:
    """(the sensor array, the noise of every sample) of a :class:`fsmc_lab.core.contact.ForceSensor` for the run
    kernel (:func:`fsmc_lab.kernels.run.measure`). The noise is drawn here, one row per sample, from the sensor's
    generator: the numbers its ``measure`` would draw one sample at a time, in the same order."""
    delay = 0 if sensor is None else sensor.delay_samples
    packed = np.zeros((kr.SENSOR_DELAY_LINE + max(delay, 1), kr.SENSOR_WIDTH))
    settings = packed[kr.SENSOR_SETTINGS]
    if sensor is None or sensor.ideal:
        settings[kr.IDEAL] = 1.0
        return packed, np.zeros((1, 3))
    packed[kr.SENSOR_BIAS, :3] = sensor.bias
    settings[kr.NOISE_STD], settings[kr.DELAY] = sensor.noise_std, delay
    if sensor.filter_time_constant > 0:
        settings[kr.FILTER_ON] = 1.0
        settings[kr.ALPHA] = control_period / (sensor.filter_time_constant + control_period)
    noise = sensor.rng.normal(0.0, sensor.noise_std, (n_samples, 3)) if sensor.noise_std > 0 else np.zeros((1, 3))
    return packed, noise


def lap_starts(dt: float, ratio: int, n_steps: int, period: float) -> tuple[int, ...]:
    """The steps whose control sample is a lap's first (lap = ⌊t / period + 1e-12⌋ as the ellipse computes it),
    step 0 included: where the compiled loop returns to Python for the next lap's contour."""
    steps = np.arange(0, n_steps + 1, ratio)
    laps = np.floor(steps * dt / period + 1e-12).astype(np.int64)
    return (0, *(int(k) for k in steps[1:][laps[1:] != laps[:-1]]))


def _boundaries(n_steps: int, stride: int, stops) -> list[int]:
    """Chunk starts: every ``stride`` steps and at every stop, in order."""
    return sorted(set(range(0, n_steps + 1, stride)) | {k for k in stops if k <= n_steps})


def run_chunks(loop: CompiledLoop, n_steps: int, progress, progress_stride: int, duration: float) -> None:
    """Steps 0 … n_steps in calls of ``progress_stride`` steps (``progress(t, duration)`` before each, at the
    steps the Python loop calls it), or of :data:`CHUNK_STEPS` without progress; a call also ends before each of
    the loop's stops (:meth:`CompiledLoop.at_stop`)."""
    stride = progress_stride if progress is not None else CHUNK_STEPS
    dt = float(loop.settings[kr.DT])
    starts = _boundaries(n_steps, stride, loop.stops)
    stops = set(loop.stops)
    for k_start, k_next in zip(starts, [*starts[1:], n_steps + 1], strict=True):
        if progress is not None and k_start % stride == 0:
            progress(k_start * dt, duration)
        if k_start in stops:
            loop.at_stop(k_start)
        loop.advance(k_start, k_next)
        if loop.outcome[kr.STATUS] != kr.RUNNING:
            return


def share_logs(loops: list[CompiledLoop]) -> None:
    """Put the logs of ``loops`` (of one structure, nothing logged yet) into one stacked array each, so that
    :func:`run_batch` runs them without copying them in and out."""
    for name in ("scalars", "vectors"):
        stacked = np.zeros((len(loops), *getattr(loops[0].log, name).shape))
        for loop, own in zip(loops, stacked, strict=True):
            setattr(loop.log, name, own)


def _stacked(column: tuple) -> tuple[np.ndarray, bool]:
    """(the stack of ``column``'s arrays, whether it is a copy): the array they are consecutive views of when they
    are (:func:`share_logs`), else a new stack."""
    base = column[0].base
    if (base is not None and base.shape == (len(column), *column[0].shape) and base.flags.c_contiguous
            and all(a.base is base and a.ctypes.data == base.ctypes.data + i * a.nbytes
                    for i, a in enumerate(column))):
        return base, False
    return np.stack(column), True


def run_batch(loops: list[CompiledLoop], n_steps: int, progress=None, duration: float = 0.0) -> None:
    """Many runs of one structure (same array shapes and stops: one robot, law and task, other draws) at once, in
    parallel over runs (:func:`fsmc_lab.kernels.run.run_zoh_batch`). Each run's arrays are stacked (the logs
    shared with :func:`share_logs` are not copied), run, and copied back — at a stop too, around each run's
    :meth:`CompiledLoop.at_stop` — so every run ends as :meth:`CompiledLoop.advance` would have left it alone."""
    offsets = loops[0].offsets
    if any(not np.array_equal(loop.offsets, offsets) or loop.stops != loops[0].stops for loop in loops):
        raise ValueError("a batch needs runs of one structure (the same log layout and stops)")
    columns = list(zip(*(loop.arguments() for loop in loops), strict=True))
    stacked = [_stacked(column) for column in columns]
    outcome = np.stack([loop.outcome for loop in loops])
    arrays = [array for array, _ in stacked]

    def copy_back() -> None:
        for i, loop in enumerate(loops):
            for own, (array, copied) in zip(loop.arguments(), stacked, strict=True):
                if copied:
                    own[...] = array[i]
            loop.outcome[:] = outcome[i]

    dt = float(loops[0].settings[kr.DT])
    starts = _boundaries(n_steps, CHUNK_STEPS, loops[0].stops)
    stops = set(loops[0].stops)
    for k_start, k_next in zip(starts, [*starts[1:], n_steps + 1], strict=True):
        if progress is not None and k_start % CHUNK_STEPS == 0:
            progress(k_start * dt, duration)
        if k_start in stops:
            copy_back()
            for i, loop in enumerate(loops):
                if loop.outcome[kr.STATUS] == kr.RUNNING:
                    loop.at_stop(k_start)
                for own, (array, copied) in zip(loop.arguments(), stacked, strict=True):
                    if copied:
                        array[i] = own
        kr.run_zoh_batch(k_start, k_next, *arrays, offsets, outcome)
        if (outcome[:, kr.STATUS] != kr.RUNNING).all():
            break
    copy_back()

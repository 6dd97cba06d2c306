"""Run kernels: a whole zero-order-hold run — plant, sensor, reference, law, actuator limits and log — in
compiled code from the first step to the last.

The compiled twin of the loop of :func:`fsmc_lab.core.sim.simulate` (the reference; ``docs/sampling.md``) for
the laws and tasks that have kernels of one call per sample: the sliding-mode family
(:func:`~fsmc_lab.kernels.laws.sliding_mode_sample`), the baselines
(:func:`~fsmc_lab.kernels.baselines.baseline_sample`), the adaptive laws (afhc, afcf,
:mod:`~fsmc_lab.kernels.adaptive`) and fsmhic (:func:`~fsmc_lab.kernels.fsmhic.fsmhic_sample`) on every task (the references of t alone, and the ellipse's, whose next
lap's contour is fitted in Python between two calls), with the force sensor's bias, noise (drawn beforehand),
delay and filter, on the dynamics kernels. Every control sample it measures
the force (−F_env), updates the reference, steps the law, clips the torque at the actuator limits, writes the
log row into preallocated arrays and checks for divergence; every step it advances the plant by one RK4 step
(:func:`~fsmc_lab.kernels.plant.rk4_advance`). The same kernels in the same order as the per-sample path:
bit for bit.

:func:`run_zoh` runs the steps ``k_start ≤ k < k_end`` and returns, so the caller can report progress and a
Ctrl-C reaches Python between chunks. :func:`run_zoh_batch` runs many runs of one structure (Monte Carlo
draws) in parallel over the first axis of every per-run array (``numba.prange``); each run's arithmetic is
that of :func:`run_zoh` alone.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from fsmc_lab.kernels import adaptive as ka
from fsmc_lab.kernels.adaptive import afcf_sample, afhc_sample
from fsmc_lab.kernels.baselines import baseline_sample
from fsmc_lab.kernels.dynamics import crba, frame_kinematics, jacobian_view, rnea
from fsmc_lab.kernels.fsmhic import fsmhic_sample
from fsmc_lab.kernels.laws import sliding_mode_sample
from fsmc_lab.kernels.plant import DEPTH, F_N, FORCE, POSITION, QD, SCALARS, Q, rk4_advance
from fsmc_lab.kernels.references import (
    ACCELERATION,
    FRAME,
    SURFACE_POINT,
    VELOCITY,
    circle_reference,
    ellipse_reference,
    plane_reference,
    tilted_plane_reference,
)
from fsmc_lab.kernels.references import POSITION as REF_POSITION
from fsmc_lab.kernels.references import SETTINGS as REF_SETTINGS
from fsmc_lab.kernels.task_space import E

#: Law kinds (the law's own packed array says which member of its family).
SLIDING_MODE, BASELINE, AFHC, AFCF, FSMHIC = 0, 1, 2, 3, 4
#: Reference kinds: the time-only reference kernels, and the ellipse's (it reads the tool point and the measured
#: force and records the contact points; its next lap's contour is fitted in Python between calls).
PLANE, CIRCLE, TILTED_PLANE, ELLIPSE = 0, 1, 2, 3
#: Entries of the settings array.
#: The controller's signals (what the log's ``ctrl_*`` columns read) are the SIGNAL_COUNT entries of the law's
#: array from the start of its row SIGNAL_ROW on (in row order: fsmhic's span several rows).
#: THETA_STRIDE: the adaptive laws' samples between two of their 10 ms figures (M(q), the slope bounds).
(DT, RATIO, N_STEPS, MAX_SPEED, MAX_PENETRATION, KE_NOMINAL, HAS_LIMITS, LAW_KIND, REFERENCE_KIND, SIGNAL_ROW,
 SIGNAL_COUNT, THETA_STRIDE) = range(12)
SETTINGS_WIDTH = 12
#: Entries of the outcome array: status, the step k it ended on, rows logged (= control samples taken), the
#: value that ended it (depth or speed), then the reference's last f_d, ḟ_d, lap and phase, and the ellipse's
#: recorded contact points and last raw polar angle.
STATUS, STEP, ROWS, VALUE, F_D, F_D_RATE, LAP, PHASE, N_RECORDS, PHI_RAW = range(10)
OUTCOME_WIDTH = 10
#: Status: running (the chunk ended), done (the last step), non-finite torque or force, penetration beyond
#: the limit (at the sample), non-finite state, joint speed beyond the limit (after the step).
RUNNING, DONE, NONFINITE_TORQUE, PENETRATION, NONFINITE_STATE, JOINT_SPEED = range(6)
#: Rows of the sensor array (width 8): the bias; [ideal (1/0), σ of the noise, delay (samples), filter α,
#: filter on (1/0), filter started (1/0), the delay line's next slot]; the filter's state; the delay line.
SENSOR_BIAS, SENSOR_SETTINGS, SENSOR_FILTERED, SENSOR_DELAY_LINE = 0, 1, 2, 3
IDEAL, NOISE_STD, DELAY, ALPHA, FILTER_ON, FILTER_STARTED, DELAY_SLOT = range(7)
SENSOR_WIDTH = 8
#: Start columns of the log's vector blocks (:class:`fsmc_lab.core.sim.RunLog`): q, q̇, τ, τ demanded, x,
#: x_d, f measured, e, the controller's signals.
LOG_Q, LOG_QD, LOG_TAU, LOG_TAU_DEMANDED, LOG_X, LOG_X_D, LOG_F_MEAS, LOG_E, LOG_CTRL = range(9)


@njit(cache=True)
def time_reference(kind, work, t, ke_nominal):
    """The reference of a time-only task at t into its block of ``work``; returns (f_d, ḟ_d, lap, phase)."""
    if kind == PLANE:
        f_d, rate, lap, phase = plane_reference(work, t, ke_nominal)
    elif kind == CIRCLE:
        f_d, rate, lap, phase = circle_reference(work, t, ke_nominal)
    else:
        f_d, rate, lap, phase = tilted_plane_reference(work, t, ke_nominal)
    return f_d, rate, float(lap), phase


@njit(cache=True)
def measure(sensor, noise, sample, f):
    """The sensor's output for the exerted force in ``f``, in place (:meth:`fsmc_lab.core.contact.ForceSensor.measure`:
    bias, the sample's noise row, the delay line, the first-order filter, in that order)."""
    settings = sensor[SENSOR_SETTINGS]
    for i in range(3):
        f[i] = f[i] + sensor[SENSOR_BIAS, i]
    if settings[NOISE_STD] > 0.0:
        for i in range(3):
            f[i] = f[i] + noise[sample, i]
    delay = int(settings[DELAY])
    if delay > 0:  # the oldest of the line out, this one in
        slot = SENSOR_DELAY_LINE + int(settings[DELAY_SLOT])
        for i in range(3):
            f[i], sensor[slot, i] = sensor[slot, i], f[i]
        settings[DELAY_SLOT] = (settings[DELAY_SLOT] + 1.0) % delay
    if settings[FILTER_ON] != 0.0:
        filtered = sensor[SENSOR_FILTERED]
        if settings[FILTER_STARTED] == 0.0:
            for i in range(3):
                filtered[i] = f[i]
            settings[FILTER_STARTED] = 1.0
        alpha = settings[ALPHA]
        for i in range(3):
            filtered[i] = filtered[i] + alpha * (f[i] - filtered[i])
            f[i] = filtered[i]


@njit(cache=True)
def law_sample(kind, law, ts, model, scratch, q, qd, p, rot, acc6, ref, rot_d, w_d, wd_d, force, f_d, f_d_rate,
               ke_nominal, adaptive, vsmrc, stride, tau):
    """One sample of the law into ``tau`` from the reference block ``ref``. ``adaptive``: the afhc/afcf arrays
    (Θ, the tables, M(q), ĝ(q)); ``vsmrc``: fsmhic's (gains, matrices, fuzzy system, J̇, the nominal model
    without gravity); ``stride``: an adaptive law's 10 ms sample."""
    frame = ref[FRAME:REF_POSITION].reshape((3, 3))
    x_d, v_d, a_d = ref[REF_POSITION:VELOCITY], ref[VELOCITY:ACCELERATION], ref[ACCELERATION:SURFACE_POINT]
    if kind == FSMHIC:
        gains, matrices, fuzzy, djac, model_without_gravity = vsmrc
        fsmhic_sample(law, ts, gains, matrices, fuzzy, model, model_without_gravity, scratch, djac, q, qd, p, rot,
                      x_d, v_d, a_d, frame, rot_d, w_d, wd_d, force, f_d, tau)
    elif kind == SLIDING_MODE:
        sliding_mode_sample(law, ts, model, scratch, q, qd, p, rot, acc6, x_d, v_d, a_d, frame, rot_d, w_d, wd_d,
                            force, tau)
    elif kind == BASELINE:
        baseline_sample(law, ts, model, scratch, q, qd, p, rot, x_d, v_d, a_d, frame, rot_d, w_d, force, f_d, tau)
    else:  # afhc, afcf: M(q) every 10 ms, ĝ(q), the Jacobian, then the sample (CompiledAdaptiveLaw.step)
        theta, tables, mass, gravity = adaptive
        n = q.shape[0]
        if stride:
            crba(model, scratch, q, mass)
        if law[ka.SETTINGS, ka.GRAVITY] != 0.0:
            zeros = np.zeros(n)
            rnea(model, scratch, q, zeros, zeros, gravity)
        else:
            gravity[:] = 0.0
        frame_kinematics(model, scratch, q, qd[:0], p, rot, acc6)
        jac6 = jacobian_view(scratch, n)
        surface_point = ref[SURFACE_POINT:REF_SETTINGS]
        if kind == AFHC:
            afhc_sample(law, theta, tables, ts, jac6, p, rot, qd, force, x_d, v_d, frame, rot_d, w_d, surface_point,
                        gravity, mass, f_d, f_d_rate, stride)
        else:
            afcf_sample(law, theta, tables, ts, jac6, p, rot, qd, x_d, v_d, frame, rot_d, w_d, surface_point,
                        gravity, mass, f_d, ke_nominal, stride)
        for j in range(n):
            tau[j] = law[ka.TAU, j]


@njit(cache=True)
def run_zoh(k_start, k_end, settings, limits, work, scratch, model, surface, friction, law, ts, law_model,
            law_scratch, pose, acc6, ref, ref_motion, theta, tables, mass, gravity, vsmrc_gains, vsmrc_matrices,
            vsmrc_fuzzy, vsmrc_djac, vsmrc_model, records, sensor, noise, tau, demanded, scalars_log, vectors_log,
            offsets, outcome):
    """Steps ``k_start ≤ k < k_end`` of a zero-order-hold run (the loop of :func:`fsmc_lab.core.sim.simulate`).

    ``work``/``scratch``/``model``/``surface``/``friction``: the plant (:class:`fsmc_lab.core.plant.FastPlant`),
    its contact at step ``k_start`` evaluated; ``law``/``ts``/``law_model``/``law_scratch``: the law's packed
    arrays and its nominal model; ``pose`` (4 × 3: the nominal tool point, then its rotation) and ``acc6``: the
    law's work arrays; ``ref``: the reference block
    (:class:`~fsmc_lab.core.tasks.references_compiled.PackedReference`); ``ref_motion`` (3 × 3 + 2 rows: R_d,
    ω_d, ω̇_d); ``theta``/``tables``/``mass``/``gravity``: an adaptive law's compensator and its M(q), ĝ(q)
    (placeholders for the other laws); ``vsmrc_*``: fsmhic's gains, matrices, fuzzy system, J̇ and nominal model
    without gravity (placeholders for the others); ``records``: the ellipse's recorded contact points (a free row for
    every sample left); ``sensor`` and ``noise`` (one row per sample, drawn beforehand from the sensor's
    generator): the force sensor (:func:`measure`); ``tau``: the held torque (kept between chunks); ``demanded``: scratch; the log's ``scalars_log``
    and ``vectors_log`` with the block starts ``offsets``; ``outcome`` (entries above) is updated."""
    dt, ratio, n_steps = settings[DT], int(settings[RATIO]), int(settings[N_STEPS])
    max_speed, max_penetration, ke_nominal = settings[MAX_SPEED], settings[MAX_PENETRATION], settings[KE_NOMINAL]
    has_limits, law_kind, ref_kind = settings[HAS_LIMITS] != 0.0, int(settings[LAW_KIND]), int(settings[REFERENCE_KIND])
    n = work.shape[1]
    m = ts.shape[1]
    signal_start = int(settings[SIGNAL_ROW]) * law.shape[1]
    signals = law.reshape(-1)[signal_start:signal_start + int(settings[SIGNAL_COUNT])]
    n_signals = signals.shape[0]
    q, qd = work[Q], work[QD]
    p_nominal, rot = pose[0], pose[1:4]
    rot_d, w_d, wd_d = ref_motion[0:3], ref_motion[3], ref_motion[4]
    measured = np.empty(3)
    row = int(outcome[ROWS])
    theta_stride = max(int(settings[THETA_STRIDE]), 1)
    adaptive = (theta, tables, mass, gravity)
    vsmrc = (vsmrc_gains, vsmrc_matrices, vsmrc_fuzzy, vsmrc_djac, vsmrc_model)
    for k in range(k_start, k_end):
        t = k * dt
        if k % ratio == 0:
            f_n, depth = work[SCALARS, F_N], work[SCALARS, DEPTH]
            in_contact = f_n > 0.0
            for i in range(3):
                measured[i] = -work[FORCE, i] if in_contact else 0.0
            if sensor[SENSOR_SETTINGS, IDEAL] == 0.0:
                measure(sensor, noise, row, measured)
            if ref_kind == ELLIPSE:
                f_d, rate, n_records, phi_raw = ellipse_reference(ref, t, ke_nominal, work[POSITION, :3], measured,
                                                                  records, int(outcome[N_RECORDS]), outcome[PHI_RAW])
                outcome[N_RECORDS], outcome[PHI_RAW] = n_records, phi_raw
                outcome[F_D], outcome[F_D_RATE] = f_d, rate
            else:
                f_d, rate, lap, phase = time_reference(ref_kind, ref, t, ke_nominal)
                outcome[F_D], outcome[F_D_RATE], outcome[LAP], outcome[PHASE] = f_d, rate, lap, phase
            law_sample(law_kind, law, ts, law_model, law_scratch, q, qd, p_nominal, rot, acc6, ref, rot_d, w_d,
                       wd_d, measured, f_d, rate, ke_nominal, adaptive, vsmrc, row % theta_stride == 0, demanded)
            beyond = False
            if has_limits:
                for j in range(n):
                    if demanded[j] > limits[j] or demanded[j] < -limits[j]:
                        beyond = True
            finite = math.isfinite(f_n)
            for j in range(n):
                value = demanded[j]
                if beyond:  # np.minimum(np.maximum(τ, −limits), limits), NaN kept
                    if value < -limits[j]:
                        value = -limits[j]
                    if value > limits[j]:
                        value = limits[j]
                tau[j] = value
                finite = finite and math.isfinite(value)
            scalars_log[row, 0], scalars_log[row, 1], scalars_log[row, 2], scalars_log[row, 3] = t, f_n, f_d, depth
            vectors = vectors_log[row]
            for j in range(n):
                vectors[offsets[LOG_Q] + j] = q[j]
                vectors[offsets[LOG_QD] + j] = qd[j]
                vectors[offsets[LOG_TAU] + j] = tau[j]
                vectors[offsets[LOG_TAU_DEMANDED] + j] = demanded[j]
            for i in range(3):
                vectors[offsets[LOG_X] + i] = work[POSITION, i]
                vectors[offsets[LOG_X_D] + i] = ref[REF_POSITION + i]
                vectors[offsets[LOG_F_MEAS] + i] = measured[i]
            for i in range(m):
                vectors[offsets[LOG_E] + i] = ts[E, i]
            for i in range(n_signals):
                vectors[offsets[LOG_CTRL] + i] = signals[i]
            row += 1
            outcome[ROWS] = row
            if not finite:
                outcome[STATUS], outcome[STEP] = NONFINITE_TORQUE, k
                return
            if depth > max_penetration:
                outcome[STATUS], outcome[STEP], outcome[VALUE] = PENETRATION, k, depth
                return
        if k == n_steps:
            outcome[STATUS], outcome[STEP] = DONE, k
            return
        speed = rk4_advance(work, scratch, model, surface, friction, tau, t, dt)
        if not math.isfinite(speed):
            outcome[STATUS], outcome[STEP] = NONFINITE_STATE, k
            return
        if speed > max_speed:
            outcome[STATUS], outcome[STEP], outcome[VALUE] = JOINT_SPEED, k, speed
            return
    outcome[STATUS], outcome[STEP] = RUNNING, k_end


@njit(cache=True, parallel=True)
def run_zoh_batch(k_start, k_end, settings, limits, work, scratch, model, surface, friction, law, ts, law_model,
                  law_scratch, pose, acc6, ref, ref_motion, theta, tables, mass, gravity, vsmrc_gains, vsmrc_matrices,
                  vsmrc_fuzzy, vsmrc_djac, vsmrc_model, records, sensor, noise, tau, demanded, scalars_log, vectors_log,
                  offsets, outcome):
    """:func:`run_zoh` for runs stacked along the first axis of every argument but ``k_start``, ``k_end`` and
    ``offsets``, in parallel (a run that has ended is left as it is)."""
    for d in prange(work.shape[0]):
        if outcome[d, STATUS] == RUNNING:
            run_zoh(k_start, k_end, settings[d], limits[d], work[d], scratch[d], model[d], surface[d], friction[d],
                    law[d], ts[d], law_model[d], law_scratch[d], pose[d], acc6[d], ref[d], ref_motion[d], theta[d],
                    tables[d], mass[d], gravity[d], vsmrc_gains[d], vsmrc_matrices[d], vsmrc_fuzzy[d], vsmrc_djac[d],
                    vsmrc_model[d], records[d], sensor[d], noise[d], tau[d], demanded[d], scalars_log[d],
                    vectors_log[d], offsets, outcome[d])

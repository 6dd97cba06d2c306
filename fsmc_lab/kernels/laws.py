"""Law kernels: the sliding-mode family (smc, fsmc1, fsmc2) per control sample, on every robot.

The compiled twin of :class:`fsmc_lab.core.controllers.sliding_mode.SlidingModeController` with its switching
laws (M99 §3–§4, eqs. (13)–(21); ``docs/controllers.md``) and the fuzzy systems of :mod:`fsmc_lab.core.fuzzy`
(the reference). Per task axis i, in task coordinates (e = x − x_d; :mod:`fsmc_lab.kernels.task_space`):

    s_i = ė_i + λ_i e_i,  ū_i = G_i (ẍ_di − λ_i ė_i + k_i y_i),  τ = M̂ J⁻¹(T ū − J̇q̇) + ĥ − τ̂_f + J_pᵀ f_e,

with y = −sat(s/φ) (smc), −F1(s/φ) (fsmc1) or the fsmc2 table output on the normalized phase plane. Pinocchio
gives the nominal model's kinematics and ``rnea``; one kernel (:func:`sliding_mode_position` for a 3-DOF task
vector, :func:`sliding_mode_pose` for 5 and 6 DOF) computes everything between them and
:func:`~fsmc_lab.kernels.task_space.task_torque` what comes after.

Equal to the reference to rounding: the task-space part as :mod:`~fsmc_lab.kernels.task_space` says; the
switching laws and fuzzy interpolations are the reference's scalar arithmetic, bit for bit.
"""

from __future__ import annotations

import math

from numba import njit

from fsmc_lab.kernels.dynamics import frame_kinematics, jacobian_view, rnea_placed
from fsmc_lab.kernels.task_space import (
    COMMAND,
    ED,
    JOINT_ACC,
    XDD_D,
    E,
    evaluate_pose,
    evaluate_position,
    joint_acceleration,
    task_torque,
)

SMC, FSMC1, FSMC2 = 0, 1, 2
#: Rows of the packed law (width ≥ 2m and ≥ the cores): λ, φ, k, G (first m columns); SETTINGS = [law kind,
#: G_d of fsmc2, number of s_p (or s/φ) cores, number of d cores]; SIGNALS = [s_0 … s_m−1, y_0 … y_m−1] (the
#: controller's ``signals``); the cores of the first and second input; the rule table (fsmc2: one row per d
#: set; fsmc1: its outputs in one row).
LAM, PHI, K, G, SETTINGS, SIGNALS, CORES_X, CORES_Y, TABLE = 0, 1, 2, 3, 4, 5, 6, 7, 8
SQRT2 = math.sqrt(2.0)


@njit(cache=True)
def fuzzy_locate(cores, x):
    """(i, w): sets i and i+1 fire with memberships 1 − w and w (:meth:`fsmc_lab.core.fuzzy.FuzzyPartition.locate`)."""
    last = cores.shape[0] - 2
    if x <= cores[0]:
        return 0, 0.0
    if x >= cores[last + 1]:
        return last, 1.0
    i = 0
    while i < last and cores[i + 1] <= x:  # bisect_right − 1, capped at the last interval
        i += 1
    return i, (x - cores[i]) / (cores[i + 1] - cores[i])


@njit(cache=True)
def fuzzy1(cores, outputs, x):
    """One-input TS singleton system: piecewise-linear interpolation (M99 eq. 14; FuzzySystem1)."""
    i, w = fuzzy_locate(cores, x)
    return (1.0 - w) * outputs[i] + w * outputs[i + 1]


@njit(cache=True)
def fuzzy2(cores_x, cores_y, table, x, y):
    """Two-input TS singleton system: bilinear interpolation of the rule table (M99 eq. 13; FuzzySystem2)."""
    i, wx = fuzzy_locate(cores_x, x)
    j, wy = fuzzy_locate(cores_y, y)
    return ((1.0 - wy) * ((1.0 - wx) * table[j, i] + wx * table[j, i + 1])
            + wy * ((1.0 - wx) * table[j + 1, i] + wx * table[j + 1, i + 1]))


@njit(cache=True)
def saturation_switching(e, ed, lam, phi):
    """y = −sat(s/φ) (M99 eq. 20; SaturationLaw)."""
    x = (ed + lam * e) / phi
    return -1.0 if x >= 1.0 else (1.0 if x <= -1.0 else -x)


@njit(cache=True)
def fuzzy1_switching(cores, outputs, e, ed, lam, phi):
    """y = −F1(s/φ) (M99 eq. 14, Table 1; FuzzyLaw1)."""
    return -fuzzy1(cores, outputs, (ed + lam * e) / phi)


@njit(cache=True)
def fuzzy2_switching(cores_sp, cores_d, table, d_gain, e, ed, lam, phi):
    """y(s_p, d) with e_N = λe/φ, ė_N = ė/φ, s_p = (e_N + ė_N)/√2, d = G_d|ė_N − e_N|/√2
    (M99 Fig. 2, eq. 13, Table 2 as reconstructed in ``docs/controllers.md#fsmc2``; FuzzyLaw2)."""
    e_n, ed_n = lam * e / phi, ed / phi
    sp = (e_n + ed_n) / SQRT2
    d = d_gain * abs(ed_n - e_n) / SQRT2
    return fuzzy2(cores_sp, cores_d, table, sp, d)


@njit(cache=True)
def sliding_mode_switching(law, ts):
    """y_i, s_i and ū_i = G_i (ẍ_di − λ_i ė_i + k_i y_i) per task axis from the task-space errors in ``ts``
    into the law's SIGNALS row and ``ts[COMMAND]`` (SlidingModeController.step between evaluate and torque)."""
    m = ts.shape[1]
    kind = int(law[SETTINGS, 0])
    d_gain = law[SETTINGS, 1]
    nx, ny = int(law[SETTINGS, 2]), int(law[SETTINGS, 3])
    cores_x, cores_y = law[CORES_X, :nx], law[CORES_Y, :ny]
    for i in range(m):
        e, ed, xdd = ts[E, i], ts[ED, i], ts[XDD_D, i]
        lam, phi = law[LAM, i], law[PHI, i]
        if kind == SMC:
            y = saturation_switching(e, ed, lam, phi)
        elif kind == FSMC1:
            y = fuzzy1_switching(cores_x, law[TABLE, :nx], e, ed, lam, phi)
        else:
            y = fuzzy2_switching(cores_x, cores_y, law[TABLE:TABLE + ny, :nx], d_gain, e, ed, lam, phi)
        law[SIGNALS, i] = ed + lam * e
        law[SIGNALS, m + i] = y
        ts[COMMAND, i] = law[G, i] * (xdd - lam * ed + law[K, i] * y)


@njit(cache=True)
def sliding_mode_position(law, ts, jac6, acc6, qd, p, x_d, v_d, a_d, frame):
    """One sample of the law up to rnea for a 3-DOF task vector: task-frame errors, switching, ū and
    q̈ = J⁻¹(R_t ū − J̇q̇) into ``ts[JOINT_ACC]``."""
    evaluate_position(ts, jac6, acc6, qd, p, x_d, v_d, a_d, frame)
    sliding_mode_switching(law, ts)
    joint_acceleration(ts)


@njit(cache=True)
def sliding_mode_pose(law, ts, jac6, acc6, qd, p, rot, x_d, v_d, a_d, frame, rot_d, w_d, wd_d):
    """:func:`sliding_mode_position` for a 5- or 6-DOF task vector (position, then tilt or rotation axes)."""
    evaluate_pose(ts, jac6, acc6, qd, p, rot, x_d, v_d, a_d, frame, rot_d, w_d, wd_d)
    sliding_mode_switching(law, ts)
    joint_acceleration(ts)


@njit(cache=True)
def sliding_mode_sample(law, ts, model, scratch, q, qd, p, rot, acc6, x_d, v_d, a_d, frame, rot_d, w_d, wd_d,
                        force, tau):
    """One whole sample of the law in one call, on the nominal model's dynamics kernels
    (:mod:`fsmc_lab.kernels.dynamics`): kinematics and J̇q̇, :func:`sliding_mode_position` (3-DOF; ``rot_d``
    and the angular references unused) or :func:`sliding_mode_pose`, rnea of the joint acceleration and the
    torque map, into ``tau``. The tool pose goes into ``p`` and ``rot``."""
    n = q.shape[0]
    frame_kinematics(model, scratch, q, qd, p, rot, acc6)
    jac6 = jacobian_view(scratch, n)
    if n == 3:
        sliding_mode_position(law, ts, jac6, acc6, qd, p, x_d, v_d, a_d, frame)
    else:
        sliding_mode_pose(law, ts, jac6, acc6, qd, p, rot, x_d, v_d, a_d, frame, rot_d, w_d, wd_d)
    rnea_placed(model, scratch, q, qd, ts[JOINT_ACC], tau)  # at frame_kinematics' placements
    task_torque(tau, ts, force)

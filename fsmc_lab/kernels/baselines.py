"""Baseline law kernels: ``hybrid_pi`` and ``impedance`` per control sample, on every robot.

The compiled twins of :class:`fsmc_lab.core.controllers.baselines.HybridPIController` (Raibert & Craig 1981) and
:class:`~fsmc_lab.core.controllers.baselines.ImpedanceController` (Hogan 1985), the references
(``docs/controllers.md#baselines``). Both command a task-space wrench F in task coordinates from the errors
of :mod:`fsmc_lab.kernels.task_space` and apply τ = J_rᵀ(T F) + ĝ(q):

- hybrid_pi: F_i = −S_i(K_p,i e_i + K_v,i ė_i); on the force axis (S_1 = 0)
  F_1 = f_d + K_fp (f_d − f_m) + I − K_fv ė_1 with f_m = n1·f and the integral
  I ← clip(I + K_fi (f_d − f_m) T, ±I_max) (forward Euler, anti-windup);
- impedance: F = −(K e + B ė), plus f_d on the normal with the ``series`` equilibrium.

The PI integral lives in the packed law's STATE row, which the controller's ``_integral`` views (so
``controller.integral`` and ``reset()`` read and clear the kernel's state). Equal to the reference to
rounding (n1·f, J q̇, the frame rotations and J_rᵀF are hand loops where numpy calls BLAS); the wrench and
integral arithmetic are the reference's, in its order.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from fsmc_lab.kernels.dynamics import frame_kinematics, jacobian_view, rnea_placed
from fsmc_lab.kernels.task_space import ED, FRAME, E, evaluate_pose, evaluate_position, jacobian_transpose_wrench

HYBRID_PI, IMPEDANCE = 0, 1
#: Rows of the packed law (width max(m, 6)). hybrid_pi: K_p, K_v, S (first m columns); impedance: K, B.
#: SETTINGS: [kind, force axis (1/0) or series equilibrium (1/0), K_fp, K_fi, K_fv, I_max]; PERIOD: [T];
#: STATE: [I]; SIGNALS: the controller's ``signals`` (hybrid_pi: I, F_1; impedance: F_1).
STIFFNESS, DAMPING, SELECTION, SETTINGS, PERIOD, STATE, SIGNALS = 0, 1, 2, 3, 4, 5, 6
ROWS = 7


@njit(cache=True)
def normal_force(ts, force):
    """f_m = n1·f, n1 the first column of the task frame R_t in ``ts``."""
    return ts[FRAME, 0] * force[0] + ts[FRAME + 1, 0] * force[1] + ts[FRAME + 2, 0] * force[2]


@njit(cache=True)
def hybrid_pi_wrench(law, ts, force, f_d, wrench):
    """The Raibert–Craig wrench (PD on position axes, PI + feedforward + damping on the normal) into
    ``wrench``, the integral stepped in law[STATE] (HybridPIController.step)."""
    m = ts.shape[1]
    for i in range(m):
        wrench[i] = -(law[STIFFNESS, i] * ts[E, i] + law[DAMPING, i] * ts[ED, i]) * law[SELECTION, i]
    if law[SETTINGS, 1] != 0.0:
        kfp, kfi, kfv, limit = law[SETTINGS, 2], law[SETTINGS, 3], law[SETTINGS, 4], law[SETTINGS, 5]
        f_m = normal_force(ts, force)
        error = f_d - f_m
        integral = law[STATE, 0]
        command = f_d + kfp * error + integral - kfv * ts[ED, 0]
        wrench[0] = command
        stepped = integral + kfi * error * law[PERIOD, 0]
        law[STATE, 0] = -limit if stepped < -limit else (limit if stepped > limit else stepped)
        law[SIGNALS, 0], law[SIGNALS, 1] = integral, command


@njit(cache=True)
def impedance_wrench(law, ts, f_d, wrench):
    """F = −(K e + B ė), + f_d on the normal with the series equilibrium (ImpedanceController.step)."""
    m = ts.shape[1]
    for i in range(m):
        wrench[i] = -(law[STIFFNESS, i] * ts[E, i] + law[DAMPING, i] * ts[ED, i])
    if law[SETTINGS, 1] != 0.0:
        wrench[0] += f_d  # = K_n (f_d / K_n): the spring's preload
    law[SIGNALS, 0] = wrench[0]


@njit(cache=True)
def gravity_compensated_torque(law, ts, force, f_d, tau):
    """The law's wrench, then τ = J_rᵀ(T F) + ĝ in place (``tau`` holds ĝ(q) on entry;
    _GravityCompensatedTaskLaw._torque)."""
    wrench = np.empty(ts.shape[1])
    if int(law[SETTINGS, 0]) == HYBRID_PI:
        hybrid_pi_wrench(law, ts, force, f_d, wrench)
    else:
        impedance_wrench(law, ts, f_d, wrench)
    jacobian_transpose_wrench(ts, wrench, tau)


@njit(cache=True)
def baseline_position(law, ts, jac6, qd, p, x_d, v_d, a_d, frame, force, f_d, tau):
    """One sample of a baseline for a 3-DOF task vector (no J̇q̇: these laws do not use it)."""
    evaluate_position(ts, jac6, np.zeros(6), qd, p, x_d, v_d, a_d, frame)
    gravity_compensated_torque(law, ts, force, f_d, tau)


@njit(cache=True)
def baseline_pose(law, ts, jac6, qd, p, rot, x_d, v_d, a_d, frame, rot_d, w_d, force, f_d, tau):
    """:func:`baseline_position` for a 5- or 6-DOF task vector (ω̇_d is not used: ẍ_d is not read)."""
    evaluate_pose(ts, jac6, np.zeros(6), qd, p, rot, x_d, v_d, a_d, frame, rot_d, w_d, w_d)
    gravity_compensated_torque(law, ts, force, f_d, tau)


@njit(cache=True)
def baseline_sample(law, ts, model, scratch, q, qd, p, rot, x_d, v_d, a_d, frame, rot_d, w_d, force, f_d, tau):
    """One whole sample of a baseline in one call, on the nominal model's dynamics kernels
    (:mod:`fsmc_lab.kernels.dynamics`): the tool pose into ``p`` and ``rot`` and the Jacobian, g(q) = rnea(q, 0,
    0) into ``tau``, then :func:`baseline_position` (3-DOF) or :func:`baseline_pose`."""
    n = q.shape[0]
    zeros = np.zeros(n)
    frame_kinematics(model, scratch, q, zeros[:0], p, rot, zeros)
    rnea_placed(model, scratch, q, zeros, zeros, tau)  # at frame_kinematics' placements
    jac6 = jacobian_view(scratch, n)
    if n == 3:
        baseline_position(law, ts, jac6, qd, p, x_d, v_d, a_d, frame, force, f_d, tau)
    else:
        baseline_pose(law, ts, jac6, qd, p, rot, x_d, v_d, a_d, frame, rot_d, w_d, force, f_d, tau)

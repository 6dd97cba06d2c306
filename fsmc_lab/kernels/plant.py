"""Plant kernels: the torque sum, the RK4 stage arithmetic, and the fast plant.

The compiled twin of :class:`fsmc_lab.core.sim.Plant` and :func:`fsmc_lab.core.sim.rk4_step` (the reference): the
plant M(q)q̈ + C q̇ + g = τ + τ_f(q̇) + J_pᵀF_env + τ_dist (``docs/architecture.md``) integrated by classical
RK4 with the contact at every stage. :func:`rk4_advance` is one whole step in one call: at each of the four
stages the tool's kinematics and Jacobian, the contact force, the joint friction, the torque sum and the
articulated-body algorithm (:mod:`fsmc_lab.kernels.dynamics`, checked against Pinocchio's), no Python between.

The run's state is one (ROWS, n) array (rows named below), so a kernel call passes few arguments (a numba
call costs ≈ 700 instructions plus ≈ 900 per array argument). The RK4 arithmetic is the reference's,
operation by operation (elementwise, no fused multiply-add): bit for bit. The torque sum's J_pᵀF and the
tool velocity J_p q̇ are hand loops where numpy calls BLAS: equal to a few ulps.
"""

from __future__ import annotations

import math

from numba import njit

from fsmc_lab.kernels.contact import contact_force
from fsmc_lab.kernels.dynamics import aba_placed, jacobian_view, kinematics
from fsmc_lab.kernels.friction import joint_friction

# Rows of the work array (width n ≥ 3; the 3-vectors use the first three columns).
Q, QD = 0, 1  # state at the start of the step (the result once the step is done)
Q_STAGE, QD_STAGE = 2, 3  # state of the stage being evaluated
QD2, QD3, QD4 = 4, 5, 6  # stage velocities (stage 1's is QD)
A1 = 7  # stage accelerations A1..A1+3
TAU_HELD, TOTAL, FRICTION, DISTURBANCE = 11, 12, 13, 14
FORCE, NORMAL, TOOL_VELOCITY = 15, 16, 17  # F_env, n1, J_p q̇ (3-vectors)
SCALARS = 18  # f_n, δ, disturbance on (1.0) / off
F_N, DEPTH, HAS_DISTURBANCE = 0, 1, 2
POSITION = 19  # the tool point (3-vector) at the stage state
DISTURBANCE_SHAPE = 20  # amplitude, ω = 2π f of τ_dist = A sin(ω t + φ)
AMPLITUDE, OMEGA = 0, 1
PHASES = 21  # φ per joint
ROWS = 22


@njit(cache=True)
def stage_contact(work, jac, p, surface):
    """Contact at the stage state: tool velocity v = J_p q̇, then F_env, n1, f_n and δ into ``work``."""
    qd = work[QD_STAGE]
    v = work[TOOL_VELOCITY]
    n = qd.shape[0]
    for r in range(3):
        acc = 0.0
        for j in range(n):
            acc += jac[r, j] * qd[j]
        v[r] = acc
    f_n, depth = contact_force(surface, p, v, work[NORMAL], work[FORCE])
    work[SCALARS, F_N] = f_n
    work[SCALARS, DEPTH] = depth


@njit(cache=True)
def plant_torque(work, jac, friction):
    """Σ τ = τ_held + τ_f(q̇) + J_pᵀF_env (+ τ_dist) at the stage state into row TOTAL
    (:meth:`fsmc_lab.core.sim.Plant.acceleration_after_contact`)."""
    total, tau, tau_f, force = work[TOTAL], work[TAU_HELD], work[FRICTION], work[FORCE]
    joint_friction(friction, work[QD_STAGE], tau_f)
    in_contact = work[SCALARS, F_N] > 0.0
    with_disturbance = work[SCALARS, HAS_DISTURBANCE] != 0.0
    for j in range(total.shape[0]):
        value = tau[j] + tau_f[j]
        if in_contact:
            value += jac[0, j] * force[0] + jac[1, j] * force[1] + jac[2, j] * force[2]
        if with_disturbance:
            value += work[DISTURBANCE, j]
        total[j] = value


@njit(cache=True)
def held_torque_sum(work, jac, tau, friction):
    """Stage 1 of a step: hold ``tau`` (zero-order hold) and sum the torques at the evaluated contact."""
    work[TAU_HELD, :] = tau
    plant_torque(work, jac, friction)


@njit(cache=True)
def contact_torque_sum(work, jac, p, surface, friction):
    """Stages 2–4: contact at the stage state, then the torque sum."""
    stage_contact(work, jac, p, surface)
    plant_torque(work, jac, friction)


@njit(cache=True)
def rk4_stage(work, a, stage, dt):
    """Store the acceleration of RK4 stage ``stage`` (0–3) and form the next stage state, or, after the last
    stage, the new state (:func:`fsmc_lab.core.sim.rk4_step`, the same operations in the same order).

    Returns max |q̇| after the last stage (NaN if the state is not finite), else 0."""
    half = 0.5 * dt
    q, qd, n = work[Q], work[QD], a.shape[0]
    work[A1 + stage, :] = a
    if stage < 3:
        step = dt if stage == 2 else half
        vel = qd if stage == 0 else work[QD2 + stage - 1]  # q̇ of this stage
        for i in range(n):
            work[Q_STAGE, i] = q[i] + step * vel[i]
            work[QD_STAGE, i] = qd[i] + step * a[i]
            work[QD2 + stage, i] = work[QD_STAGE, i]
        return 0.0
    sixth = dt / 6.0
    qd2, qd3, qd4 = work[QD2], work[QD3], work[QD4]
    a1, a2, a3, a4 = work[A1], work[A1 + 1], work[A1 + 2], work[A1 + 3]
    speed, finite = 0.0, True
    for i in range(n):
        q_new = q[i] + sixth * (qd[i] + qd4[i] + 2.0 * (qd2[i] + qd3[i]))
        qd_new = qd[i] + sixth * (a1[i] + a4[i] + 2.0 * (a2[i] + a3[i]))
        q[i], qd[i] = q_new, qd_new
        work[Q_STAGE, i], work[QD_STAGE, i] = q_new, qd_new
        finite = finite and math.isfinite(q_new) and math.isfinite(qd_new)
        speed = max(speed, abs(qd_new))
    return speed if finite else math.nan


@njit(cache=True)
def _disturbance(work, t):
    """τ_dist = A sin(ω t + φ) into row DISTURBANCE
    (:meth:`fsmc_lab.core.uncertainty.Uncertainty.torque_disturbance`)."""
    amplitude, omega = work[DISTURBANCE_SHAPE, AMPLITUDE], work[DISTURBANCE_SHAPE, OMEGA]
    for j in range(work.shape[1]):
        work[DISTURBANCE, j] = amplitude * math.sin(omega * t + work[PHASES, j])


@njit(cache=True)
def plant_contact(work, scratch, model, surface):
    """Tool point, Jacobian and contact force at the stage state (Q_STAGE, QD_STAGE)."""
    kinematics(model, scratch, work[Q_STAGE], work[POSITION, :3])
    stage_contact(work, jacobian_view(scratch, work.shape[1]), work[POSITION, :3], surface)


@njit(cache=True)
def rk4_advance(work, scratch, model, surface, friction, tau, t, dt):
    """One RK4 step under the held torque ``tau`` from the state whose contact :func:`plant_contact` last
    evaluated; ends with the contact of the new state evaluated (the next step's first stage, the next
    control sample's force). Returns max |q̇| (NaN when the state is not finite)."""
    n = work.shape[1]
    jac = jacobian_view(scratch, n)
    with_disturbance = work[SCALARS, HAS_DISTURBANCE] != 0.0
    half = 0.5 * dt
    speed = 0.0
    for stage in range(4):
        if stage == 0:
            if with_disturbance:
                _disturbance(work, t)
            held_torque_sum(work, jac, tau, friction)
        else:
            if with_disturbance:
                _disturbance(work, t + (dt if stage == 3 else half))
            plant_contact(work, scratch, model, surface)
            plant_torque(work, jac, friction)
        accel = work[A1 + stage]
        # At the joint placements plant_contact left at this stage's q: just above, or for stage 0 the state's
        # (this function's precondition: its Jacobian gave the contact torque above).
        aba_placed(model, scratch, work[Q_STAGE], work[QD_STAGE], work[TOTAL], accel)
        speed = rk4_stage(work, accel, stage, dt)
    if math.isfinite(speed):
        plant_contact(work, scratch, model, surface)
    return speed

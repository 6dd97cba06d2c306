"""Task-space kernels: the nominal model's task coordinates and torque map, shared by every task-space law.

The compiled twin of :class:`fsmc_lab.core.controllers.base.TaskSpaceModel` (the reference;
``docs/controllers.md#common-form``) for task dimension m = 3 (position), 5 (position and tool-axis tilt)
and 6 (position and rotation). With the task frame R_t = ref.frame (axis 1 = contact normal into the
surface), the error convention e = x − x_d (M99, J) and the tool rotation R = [r_1 r_2 a]:

- position rows: e = R_tᵀ(p − x_d), ė = R_tᵀ(J_p q̇ − ẋ_d), ẍ_d = R_tᵀẍ_d;
- 5 DOF, U = [r_1 r_2]: task rows UᵀJ_ω, e = Uᵀ(a_d × a), ė = UᵀJ_ω q̇ − Uᵀω_d, ẍ_d = Uᵀω̇_d;
- 6 DOF: e = R_tᵀ log(R R_dᵀ) (Pinocchio's ``log3``, :func:`log3`), ė = R_tᵀ(J_ω q̇ − ω_d), ẍ_d = R_tᵀω̇_d;

and a task acceleration command a (task coordinates) maps to the joint torque

    τ = rnea(q, q̇, J⁻¹(T a − J̇q̇)) − τ̂_f(q̇) + J_pᵀ f_e,   T a = [R_t a_p; a_o] (5 DOF), [R_t a_p; R_t a_o] (6 DOF),

(τ̂_f packed as zeros when the nominal model has no friction; M99 eq. 1 carries −f_e).

How a law uses them. :class:`CompiledTaskSpace` holds one packed state ``ts`` (rows below, width n = m) and
makes the Pinocchio calls (:meth:`~CompiledTaskSpace.kinematics`, :meth:`~CompiledTaskSpace.inverse_dynamics`)
with preallocated arrays. A law kernel calls :func:`evaluate_position` (m = 3) or :func:`evaluate_pose`
(m = 5, 6) from its own ``@njit`` code, reads ``ts[E]``, ``ts[ED]``, ``ts[XDD_D]``, writes its command into
``ts[COMMAND]`` and ends with :func:`joint_acceleration`; Python then calls ``rnea`` on ``ts[JOINT_ACC]`` and
:func:`task_torque`. Laws that map a wrench instead (τ = J_rᵀF + ĝ) use :func:`jacobian_transpose_wrench`.
So a sample costs two kernel calls with few array arguments (each costs ≈ 900 instructions).

Equal to the reference to rounding: the frame rotations, J q̇, J_pᵀf and the solve of J a = b are hand loops
where numpy calls BLAS/LAPACK (which fuse multiply-adds and reorder sums); ``log3`` is Pinocchio's
arithmetic in the same order.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from fsmc_lab.kernels.friction import joint_friction

#: Rows of the packed task-space state ``ts`` (width n = m; FRAME uses the first three columns).
E, ED, XDD_D = 0, 1, 2  # error, its rate, desired acceleration (task coordinates)
XDOT, BIAS = 3, 4  # task velocity J q̇ and J̇q̇ (the robot's task vector: world axes, tilt rates)
COMMAND = 5  # the law's task acceleration command a (task coordinates)
JOINT_ACC = 6  # J⁻¹(T a − J̇q̇), the input of rnea
QD = 7  # q̇ of the sample
FRAME = 8  # R_t, three rows
FRICTION = 11  # the nominal model's friction, four rows (:func:`fsmc_lab.kernels.friction.pack_friction`)
JAC = 15  # the m rows of the task Jacobian J; then two work rows (:func:`work_rows`)
TASK_DIMS = (3, 5, 6)

EPS = np.finfo(np.float64).eps
#: TaylorSeriesExpansion<double>::precision<2>() of Pinocchio's log3: ε^(1/3).
LOG3_PRECISION = math.pow(EPS, 1.0 / 3.0)


def state_rows(m: int) -> int:
    """Rows of the packed state for task dimension ``m``."""
    return JAC + m + 2


@njit(cache=True)
def work_rows(ts):
    """The state's two work rows after J (the kernels below allocate nothing per sample: ≈ 20 ns an array)."""
    m = ts.shape[1]
    return ts[JAC + m], ts[JAC + m + 1]


@njit(cache=True)
def solve_small(jac, rhs, out):
    """x with J x = b for a small square J (Gaussian elimination, partial pivoting, as LAPACK's gesv)."""
    n = rhs.shape[0]
    lu = np.empty((n, n + 1))
    for r in range(n):
        for c in range(n):
            lu[r, c] = jac[r, c]
        lu[r, n] = rhs[r]
    for col in range(n):
        pivot = col
        for r in range(col + 1, n):
            if abs(lu[r, col]) > abs(lu[pivot, col]):
                pivot = r
        if pivot != col:
            for c in range(n + 1):
                lu[col, c], lu[pivot, c] = lu[pivot, c], lu[col, c]
        for r in range(col + 1, n):
            factor = lu[r, col] / lu[col, col]
            for c in range(col, n + 1):
                lu[r, c] -= factor * lu[col, c]
    for r in range(n - 1, -1, -1):
        acc = lu[r, n]
        for c in range(r + 1, n):
            acc -= lu[r, c] * out[c]
        out[r] = acc / lu[r, r]


@njit(cache=True)
def lu_factor(jac, lu, pivots):
    """:func:`solve_small`'s elimination of J alone, for several right-hand sides: ``lu`` (n × n) gets U on and
    above the diagonal and each multiplier below it, ``pivots[col]`` the row swapped with ``col``. Each of
    U's entries is the one :func:`solve_small` computes, by the same operations. (For one right-hand side
    :func:`solve_small`, which eliminates b beside J in one pass, is faster: 95 against 140 ns at n = 3.)"""
    n = jac.shape[0]
    for r in range(n):
        for c in range(n):
            lu[r, c] = jac[r, c]
    for col in range(n):
        pivot = col
        for r in range(col + 1, n):
            if abs(lu[r, col]) > abs(lu[pivot, col]):
                pivot = r
        pivots[col] = pivot
        if pivot != col:
            for c in range(n):
                lu[col, c], lu[pivot, c] = lu[pivot, c], lu[col, c]
        for r in range(col + 1, n):
            factor = lu[r, col] / lu[col, col]
            for c in range(col + 1, n):
                lu[r, c] -= factor * lu[col, c]
            lu[r, col] = factor


@njit(cache=True)
def lu_solve(lu, pivots, rhs, out):
    """x with J x = b from :func:`lu_factor`'s factors: the same floats as ``solve_small(J, b, out)``. The row
    swaps are applied first (a swap only relabels rows; each row meets the same multipliers, in the same
    order, as in :func:`solve_small`), then the elimination and the back substitution."""
    n = rhs.shape[0]
    for r in range(n):
        out[r] = rhs[r]
    for col in range(n):
        pivot = int(pivots[col])
        if pivot != col:
            out[col], out[pivot] = out[pivot], out[col]
    for col in range(n):
        for r in range(col + 1, n):
            out[r] -= lu[r, col] * out[col]
    for r in range(n - 1, -1, -1):
        acc = out[r]
        for c in range(r + 1, n):
            acc -= lu[r, c] * out[c]
        out[r] = acc / lu[r, r]


@njit(cache=True)
def _theta_axis(i0, val, rot, axis):
    """Pinocchio's ``internal::compute_theta_axis<i0>`` (log3 near θ = π): the angle, the axis into ``axis``."""
    i1, i2 = (i0 + 1) % 3, (i0 + 2) % 3
    s = math.sqrt(val + EPS + EPS * EPS) * (1.0 if rot[i2, i1] >= rot[i1, i2] else -1.0)
    axis[i0] = s / 2.0
    axis[i1] = 1.0 / (2.0 * s) * (rot[i1, i0] + rot[i0, i1])
    axis[i2] = 1.0 / (2.0 * s) * (rot[i2, i0] + rot[i0, i2])
    w = 1.0 / (2.0 * s) * (rot[i2, i1] - rot[i1, i2])
    norm = math.sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2])
    for k in range(3):
        axis[k] /= norm
    return 2.0 * math.atan2(norm, w)


@njit(cache=True)
def log3(rot, out):
    """The rotation vector θu of a rotation matrix into ``out``: Pinocchio's ``log3`` (``spatial/log.hxx``,
    renormalized columns, acos with its expansions near θ = 0 and π, the diagonal branch past cos θ < −1 + ε^⅓)."""
    r = np.empty((3, 3))  # renormalize_rotation_matrix: c0/|c0|, c1/|c1|, c2 = c0 × c1, c0 = c1 × c2
    n0 = math.sqrt(rot[0, 0] * rot[0, 0] + rot[1, 0] * rot[1, 0] + rot[2, 0] * rot[2, 0])
    n1 = math.sqrt(rot[0, 1] * rot[0, 1] + rot[1, 1] * rot[1, 1] + rot[2, 1] * rot[2, 1])
    for k in range(3):
        r[k, 0] = rot[k, 0] / n0
        r[k, 1] = rot[k, 1] / n1
    r[0, 2] = r[1, 0] * r[2, 1] - r[2, 0] * r[1, 1]
    r[1, 2] = r[2, 0] * r[0, 1] - r[0, 0] * r[2, 1]
    r[2, 2] = r[0, 0] * r[1, 1] - r[1, 0] * r[0, 1]
    r[0, 0] = r[1, 1] * r[2, 2] - r[2, 1] * r[1, 2]
    r[1, 0] = r[2, 1] * r[0, 2] - r[0, 1] * r[2, 2]
    r[2, 0] = r[0, 1] * r[1, 2] - r[1, 1] * r[0, 2]
    tr = r[0, 0] + r[1, 1] + r[2, 2]
    cos_value = (tr - 1.0) / 2.0
    prec = LOG3_PRECISION
    if cos_value < -1.0 + prec:  # θ near π: the axis from the largest diagonal entry
        v0, v1, v2 = 2.0 * r[0, 0] - tr + 1.0, 2.0 * r[1, 1] - tr + 1.0, 2.0 * r[2, 2] - tr + 1.0
        if v0 >= v1:
            i0, val = (0, v0) if v0 >= v2 else (2, v2)
        else:
            i0, val = (1, v1) if v1 >= v2 else (2, v2)
        theta = _theta_axis(i0, val, r, out)
        for k in range(3):
            out[k] = theta * out[k]
        return
    acos_expansion = math.sqrt(2.0 * (1.0 - cos_value) + EPS * EPS)
    if tr <= 3.0 - prec:
        theta = math.acos(cos_value) if tr >= -1.0 + prec else math.pi - acos_expansion
    else:
        theta = acos_expansion
    a0 = 0.5 * (r[2, 1] - r[1, 2])
    a1 = 0.5 * (r[0, 2] - r[2, 0])
    a2 = 0.5 * (r[1, 0] - r[0, 1])
    squared = a0 * a0 + a1 * a1 + a2 * a2
    if theta >= prec:
        t = theta / math.sin(theta)
    else:
        t = 1.0 + squared / 6.0 + squared * squared * 3.0 / 40.0
    out[0], out[1], out[2] = t * a0, t * a1, t * a2


@njit(cache=True)
def task_kinematics(ts, jac6, acc6, rot, qd):
    """The task Jacobian J, J̇q̇ and J q̇ of the robot's task vector from the 6×n frame Jacobian and the
    frame's classical acceleration (world-aligned): position rows, then UᵀJ_ω (5 DOF, U = R[:, :2]) or J_ω
    (6 DOF) (:meth:`fsmc_lab.core.robots.robot.Robot.task_kinematics`). Copies q̇ into row QD."""
    m, n = ts.shape[1], qd.shape[0]
    for j in range(n):
        ts[QD, j] = qd[j]
    for r in range(3):
        for j in range(n):
            ts[JAC + r, j] = jac6[r, j]
        ts[BIAS, r] = acc6[r]
    if m == 5:
        for i in range(2):
            for j in range(n):
                ts[JAC + 3 + i, j] = rot[0, i] * jac6[3, j] + rot[1, i] * jac6[4, j] + rot[2, i] * jac6[5, j]
            ts[BIAS, 3 + i] = rot[0, i] * acc6[3] + rot[1, i] * acc6[4] + rot[2, i] * acc6[5]
    elif m == 6:
        for r in range(3, 6):
            for j in range(n):
                ts[JAC + r, j] = jac6[r, j]
            ts[BIAS, r] = acc6[r]
    for r in range(m):
        acc = 0.0
        for j in range(n):
            acc += ts[JAC + r, j] * qd[j]
        ts[XDOT, r] = acc


@njit(cache=True)
def position_errors(ts, p, x_d, v_d, a_d, frame):
    """e, ė, ẍ_d of the position rows in the task frame and R_t into rows FRAME (TaskSpaceModel.evaluate)."""
    for k in range(3):
        for i in range(3):
            ts[FRAME + k, i] = frame[k, i]
    d0, d1, d2 = p[0] - x_d[0], p[1] - x_d[1], p[2] - x_d[2]
    v0, v1, v2 = ts[XDOT, 0] - v_d[0], ts[XDOT, 1] - v_d[1], ts[XDOT, 2] - v_d[2]
    for i in range(3):
        ts[E, i] = frame[0, i] * d0 + frame[1, i] * d1 + frame[2, i] * d2
        ts[ED, i] = frame[0, i] * v0 + frame[1, i] * v1 + frame[2, i] * v2
        ts[XDD_D, i] = frame[0, i] * a_d[0] + frame[1, i] * a_d[1] + frame[2, i] * a_d[2]


@njit(cache=True)
def orientation_errors(ts, rot, rot_d, w_d, wd_d):
    """e, ė, ẍ_d of the orientation rows: tilt Uᵀ(a_d × a) and tilt rates (5 DOF), or R_tᵀ log(R R_dᵀ) and
    R_tᵀ(ω − ω_d) (6 DOF) (TaskSpaceModel.evaluate; needs :func:`task_kinematics` and :func:`position_errors`)."""
    m = ts.shape[1]
    if m == 5:
        # a_d × a, as np.cross
        c0 = rot_d[1, 2] * rot[2, 2] - rot_d[2, 2] * rot[1, 2]
        c1 = rot_d[2, 2] * rot[0, 2] - rot_d[0, 2] * rot[2, 2]
        c2 = rot_d[0, 2] * rot[1, 2] - rot_d[1, 2] * rot[0, 2]
        for i in range(2):
            ts[E, 3 + i] = rot[0, i] * c0 + rot[1, i] * c1 + rot[2, i] * c2
            ts[ED, 3 + i] = ts[XDOT, 3 + i] - (rot[0, i] * w_d[0] + rot[1, i] * w_d[1] + rot[2, i] * w_d[2])
            ts[XDD_D, 3 + i] = rot[0, i] * wd_d[0] + rot[1, i] * wd_d[1] + rot[2, i] * wd_d[2]
    elif m == 6:
        relative = np.empty((3, 3))  # R R_dᵀ
        for r in range(3):
            for c in range(3):
                relative[r, c] = rot[r, 0] * rot_d[c, 0] + rot[r, 1] * rot_d[c, 1] + rot[r, 2] * rot_d[c, 2]
        rotvec = np.empty(3)
        log3(relative, rotvec)
        w0, w1, w2 = ts[XDOT, 3] - w_d[0], ts[XDOT, 4] - w_d[1], ts[XDOT, 5] - w_d[2]
        for i in range(3):
            f0, f1, f2 = ts[FRAME, i], ts[FRAME + 1, i], ts[FRAME + 2, i]
            ts[E, 3 + i] = f0 * rotvec[0] + f1 * rotvec[1] + f2 * rotvec[2]
            ts[ED, 3 + i] = f0 * w0 + f1 * w1 + f2 * w2
            ts[XDD_D, 3 + i] = f0 * wd_d[0] + f1 * wd_d[1] + f2 * wd_d[2]


@njit(cache=True)
def evaluate_position(ts, jac6, acc6, qd, p, x_d, v_d, a_d, frame):
    """TaskSpaceModel.evaluate for m = 3: J, J̇q̇, J q̇ and the task-frame e, ė, ẍ_d into ``ts``."""
    task_kinematics(ts, jac6, acc6, frame, qd)  # the rotation is not read at m = 3
    position_errors(ts, p, x_d, v_d, a_d, frame)


@njit(cache=True)
def evaluate_pose(ts, jac6, acc6, qd, p, rot, x_d, v_d, a_d, frame, rot_d, w_d, wd_d):
    """TaskSpaceModel.evaluate for m = 5, 6 (R = the tool rotation; R_d, ω_d, ω̇_d = ref.rotation,
    ref.angular_velocity, ref.angular_acceleration)."""
    task_kinematics(ts, jac6, acc6, rot, qd)
    position_errors(ts, p, x_d, v_d, a_d, frame)
    orientation_errors(ts, rot, rot_d, w_d, wd_d)


@njit(cache=True)
def to_task_vector(ts, a, out):
    """T a: task coordinates (task frame) → the robot's task vector (TaskSpaceModel.to_task_vector)."""
    m = ts.shape[1]
    for r in range(3):
        out[r] = ts[FRAME + r, 0] * a[0] + ts[FRAME + r, 1] * a[1] + ts[FRAME + r, 2] * a[2]
    if m == 5:
        out[3], out[4] = a[3], a[4]
    elif m == 6:
        for r in range(3):
            out[3 + r] = ts[FRAME + r, 0] * a[3] + ts[FRAME + r, 1] * a[4] + ts[FRAME + r, 2] * a[5]


@njit(cache=True)
def joint_acceleration(ts):
    """q̈ = J⁻¹(T a − J̇q̇) of the command in row COMMAND into row JOINT_ACC (TaskSpaceModel.torque up to rnea)."""
    m = ts.shape[1]
    world = work_rows(ts)[1]
    to_task_vector(ts, ts[COMMAND], world)
    for r in range(m):
        world[r] -= ts[BIAS, r]
    solve_small(ts[JAC:JAC + m], world, ts[JOINT_ACC])


@njit(cache=True)
def task_torque(tau, ts, force):
    """τ = rnea − τ̂_f(q̇) + J_pᵀ f_e in place (TaskSpaceModel.torque after its rnea; M99 eq. 1 carries −f_e)."""
    n = tau.shape[0]
    tau_f = work_rows(ts)[0]  # n = m: J is square
    joint_friction(ts[FRICTION:FRICTION + 4], ts[QD], tau_f)
    for j in range(n):
        tau[j] = (tau[j] - tau_f[j]) + (ts[JAC, j] * force[0] + ts[JAC + 1, j] * force[1]
                                        + ts[JAC + 2, j] * force[2])


@njit(cache=True)
def jacobian_transpose_wrench(ts, wrench, out):
    """out += Jᵀ(T F) for a task-space wrench F in task coordinates (the baselines' J_rᵀF,
    ``docs/controllers.md#baselines``)."""
    m, n = ts.shape[1], out.shape[0]
    world = work_rows(ts)[1]
    to_task_vector(ts, wrench, world)
    for j in range(n):
        acc = 0.0
        for r in range(m):
            acc += ts[JAC + r, j] * world[r]
        out[j] += acc

"""Rigid-body dynamics of a serial chain of revolute joints: Featherstone's ABA, RNEA and CRBA, and the tool
frame's world-aligned Jacobian with its classical acceleration at q̈ = 0.

The compiled twins of ``pinocchio.aba``, ``rnea``, ``crba``, ``computeFrameJacobian(…, LOCAL_WORLD_ALIGNED)``
and ``getFrameClassicalAcceleration`` for the chains of :mod:`fsmc_lab.core.robots` (the oracle in
``tests/test_kernels_dynamics.py``). They read the model as one float array packed from Pinocchio's own
model (:func:`fsmc_lab.core.plant.pack_model`): per joint its placement in the parent joint's frame, its
unit axis, its 6×6 spatial inertia (Pinocchio's ``Inertia.matrix()``) and its armature (rotor inertia), and
in a last row the tool frame's placement in its joint's frame, that joint and the gravity vector.

Conventions are Pinocchio's: a motion is [v; ω], a force [f; n], each in the frame of its joint;
``liMi = placement · R_axis(q)`` maps the child's coordinates into the parent's. Joint i's parent is joint
i − 1 (a serial chain; the packer refuses any other tree). Scratch space is one flat float array
(:func:`scratch_size`), so that no call allocates.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# Columns of a joint's row of the packed model.
ROT, TRANS, AXIS, INERTIA, ARMATURE = 0, 9, 12, 15, 51
# Columns of the last row (the tool frame and the world).
FRAME_ROT, FRAME_TRANS, FRAME_JOINT, GRAVITY = 0, 9, 12, 13
MODEL_WIDTH = 52

# Scratch layout, in units of n (joints): offsets into the flat array.
_LI_R, _LI_T, _O_R, _O_T = 0, 9, 12, 21  # liMi and oMi per joint (3×3 row-major and 3), 24 per joint
_V, _C, _PA, _U, _ACC = 24, 30, 36, 42, 48  # 6-vectors per joint
_D, _SMALL_U = 54, 55  # scalars per joint
_IA = 56  # 6×6 per joint
_PER_JOINT = 92
# After the per-joint block: the tool frame (R, p), two 6×6 temporaries, one 6-vector, the Jacobian (6×n).
_TOOL_R, _TOOL_P, _TMP, _TMP2, _VEC = 0, 9, 12, 48, 84
_TAIL = 90


def scratch_size(n: int) -> int:
    """Length of the scratch array of an n-joint chain (its Jacobian included: :func:`jacobian_view`)."""
    return n * _PER_JOINT + _TAIL + 6 * n


@njit(cache=True)
def jacobian_view(scratch, n):
    """The 6×n world-aligned tool Jacobian [J_p; J_ω] kept in ``scratch`` by :func:`kinematics`."""
    start = n * _PER_JOINT + _TAIL
    return scratch[start:start + 6 * n].reshape((6, n))


def jacobian_of(scratch: np.ndarray, n: int) -> np.ndarray:
    """:func:`jacobian_view` for Python callers (a numpy view, no copy)."""
    start = n * _PER_JOINT + _TAIL
    return scratch[start:start + 6 * n].reshape((6, n))


@njit(cache=True)
def _joint_placement(model, scratch, i, q_i):
    """liMi = placement_i · R(axis_i, q_i) into the scratch (rotation row-major, translation)."""
    row = model[i]
    ax, ay, az = row[AXIS], row[AXIS + 1], row[AXIS + 2]
    c, s = math.cos(q_i), math.sin(q_i)
    k = 1.0 - c
    # Rodrigues: c I + s [a]x + (1 − c) a aᵀ.
    rj = (c + k * ax * ax, k * ax * ay - s * az, k * ax * az + s * ay,
          k * ay * ax + s * az, c + k * ay * ay, k * ay * az - s * ax,
          k * az * ax - s * ay, k * az * ay + s * ax, c + k * az * az)
    base = i * _PER_JOINT
    for r in range(3):
        for col in range(3):
            scratch[base + _LI_R + 3 * r + col] = (row[ROT + 3 * r] * rj[col] + row[ROT + 3 * r + 1] * rj[3 + col]
                                                   + row[ROT + 3 * r + 2] * rj[6 + col])
        scratch[base + _LI_T + r] = row[TRANS + r]


@njit(cache=True)
def _motion_to_child(scratch, i, parent_motion, out):
    """liMi⁻¹ · m: a motion [v; ω] of the parent's frame expressed in joint i's frame."""
    base = i * _PER_JOINT
    R, t = scratch[base + _LI_R:base + _LI_R + 9], scratch[base + _LI_T:base + _LI_T + 3]
    v0, v1, v2 = parent_motion[0], parent_motion[1], parent_motion[2]
    w0, w1, w2 = parent_motion[3], parent_motion[4], parent_motion[5]
    # v at the child's origin: v + ω × t
    u0 = v0 + w1 * t[2] - w2 * t[1]
    u1 = v1 + w2 * t[0] - w0 * t[2]
    u2 = v2 + w0 * t[1] - w1 * t[0]
    for r in range(3):
        out[r] = R[r] * u0 + R[3 + r] * u1 + R[6 + r] * u2
        out[3 + r] = R[r] * w0 + R[3 + r] * w1 + R[6 + r] * w2


@njit(cache=True)
def _force_to_parent(scratch, i, force, out):
    """out += liMi · f: a force [f; n] of joint i's frame added into the parent's frame."""
    base = i * _PER_JOINT
    R, t = scratch[base + _LI_R:base + _LI_R + 9], scratch[base + _LI_T:base + _LI_T + 3]
    f0 = R[0] * force[0] + R[1] * force[1] + R[2] * force[2]
    f1 = R[3] * force[0] + R[4] * force[1] + R[5] * force[2]
    f2 = R[6] * force[0] + R[7] * force[1] + R[8] * force[2]
    n0 = R[0] * force[3] + R[1] * force[4] + R[2] * force[5]
    n1 = R[3] * force[3] + R[4] * force[4] + R[5] * force[5]
    n2 = R[6] * force[3] + R[7] * force[4] + R[8] * force[5]
    out[0] += f0
    out[1] += f1
    out[2] += f2
    out[3] += n0 + t[1] * f2 - t[2] * f1
    out[4] += n1 + t[2] * f0 - t[0] * f2
    out[5] += n2 + t[0] * f1 - t[1] * f0


@njit(cache=True)
def _inertia_to_parent(scratch, n, i, inertia, out):
    """out += X* I X*ᵀ: a 6×6 (articulated or composite) inertia of joint i's frame added into the parent's,
    X* = [[R, 0], [[t]× R, R]] the force transform of liMi."""
    base = i * _PER_JOINT
    R, t = scratch[base + _LI_R:base + _LI_R + 9], scratch[base + _LI_T:base + _LI_T + 3]
    tail = n * _PER_JOINT
    x = scratch[tail + _TMP:tail + _TMP + 36].reshape((6, 6))
    p = scratch[tail + _TMP2:tail + _TMP2 + 36].reshape((6, 6))
    for r in range(6):
        for c in range(6):
            x[r, c] = 0.0
    for r in range(3):
        for c in range(3):
            x[r, c] = R[3 * r + c]
            x[3 + r, 3 + c] = R[3 * r + c]
    for c in range(3):  # [t]× R
        x[3, c] = t[1] * R[6 + c] - t[2] * R[3 + c]
        x[4, c] = t[2] * R[c] - t[0] * R[6 + c]
        x[5, c] = t[0] * R[3 + c] - t[1] * R[c]
    for r in range(6):  # p = X* I
        for c in range(6):
            acc = 0.0
            for k in range(6):
                acc += x[r, k] * inertia[k, c]
            p[r, c] = acc
    for r in range(6):  # out += p X*ᵀ
        for c in range(6):
            acc = 0.0
            for k in range(6):
                acc += p[r, k] * x[c, k]
            out[r, c] += acc


@njit(cache=True)
def _spatial_inertia(model, i):
    return model[i, INERTIA:INERTIA + 36].reshape((6, 6))


@njit(cache=True)
def _inertia_times(inertia, m, out):
    for r in range(6):
        acc = 0.0
        for k in range(6):
            acc += inertia[r, k] * m[k]
        out[r] = acc


@njit(cache=True)
def _bias_force(v, h, out):
    """out += v ×* h for a motion v = [v; ω] and a force h = [f; n]: [ω × f; ω × n + v × f]."""
    out[0] += v[4] * h[2] - v[5] * h[1]
    out[1] += v[5] * h[0] - v[3] * h[2]
    out[2] += v[3] * h[1] - v[4] * h[0]
    out[3] += v[4] * h[5] - v[5] * h[4] + v[1] * h[2] - v[2] * h[1]
    out[4] += v[5] * h[3] - v[3] * h[5] + v[2] * h[0] - v[0] * h[2]
    out[5] += v[3] * h[4] - v[4] * h[3] + v[0] * h[1] - v[1] * h[0]


@njit(cache=True)
def _velocity_pass(model, scratch, q, qd, n):
    """liMi, v_i and c_i = v_i × S_i q̇_i of every joint."""
    zero = scratch[n * _PER_JOINT + _VEC:n * _PER_JOINT + _VEC + 6]
    for r in range(6):
        zero[r] = 0.0
    for i in range(n):
        _joint_placement(model, scratch, i, q[i])
        base = i * _PER_JOINT
        v = scratch[base + _V:base + _V + 6]
        c = scratch[base + _C:base + _C + 6]
        parent = zero if i == 0 else scratch[base - _PER_JOINT + _V:base - _PER_JOINT + _V + 6]
        _motion_to_child(scratch, i, parent, v)
        ax, ay, az = model[i, AXIS] * qd[i], model[i, AXIS + 1] * qd[i], model[i, AXIS + 2] * qd[i]
        v[3] += ax
        v[4] += ay
        v[5] += az
        # c = v × [0; a q̇] = [v_lin × a q̇; ω × a q̇]
        c[0] = v[1] * az - v[2] * ay
        c[1] = v[2] * ax - v[0] * az
        c[2] = v[0] * ay - v[1] * ax
        c[3] = v[4] * az - v[5] * ay
        c[4] = v[5] * ax - v[3] * az
        c[5] = v[3] * ay - v[4] * ax


@njit(cache=True)
def _gravity_acceleration(model, n, out):
    """The base's spatial acceleration −g (gravity as an upward acceleration of the base)."""
    g = model[n, GRAVITY:GRAVITY + 3]
    out[0], out[1], out[2] = -g[0], -g[1], -g[2]
    out[3] = out[4] = out[5] = 0.0


@njit(cache=True)
def aba(model, scratch, q, qd, tau, qdd):
    """q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q)) into ``qdd`` (Featherstone's articulated-body algorithm, rotor
    inertia as armature: ``pinocchio.aba``)."""
    n = q.shape[0]
    _velocity_pass(model, scratch, q, qd, n)
    for i in range(n):
        base = i * _PER_JOINT
        ia = scratch[base + _IA:base + _IA + 36].reshape((6, 6))
        inertia = _spatial_inertia(model, i)
        for r in range(6):
            for c in range(6):
                ia[r, c] = inertia[r, c]
        v, pa = scratch[base + _V:base + _V + 6], scratch[base + _PA:base + _PA + 6]
        h = scratch[base + _U:base + _U + 6]  # U's slot as a temporary: I v
        _inertia_times(inertia, v, h)
        for r in range(6):
            pa[r] = 0.0
        _bias_force(v, h, pa)
    for i in range(n - 1, -1, -1):
        base = i * _PER_JOINT
        ia = scratch[base + _IA:base + _IA + 36].reshape((6, 6))
        pa, u_vec = scratch[base + _PA:base + _PA + 6], scratch[base + _U:base + _U + 6]
        c = scratch[base + _C:base + _C + 6]
        ax, ay, az = model[i, AXIS], model[i, AXIS + 1], model[i, AXIS + 2]
        for r in range(6):
            u_vec[r] = ia[r, 3] * ax + ia[r, 4] * ay + ia[r, 5] * az
        d = ax * u_vec[3] + ay * u_vec[4] + az * u_vec[5] + model[i, ARMATURE]
        u = tau[i] - (ax * pa[3] + ay * pa[4] + az * pa[5])
        scratch[base + _D], scratch[base + _SMALL_U] = d, u
        if i == 0:
            continue
        inv_d = 1.0 / d
        for r in range(6):
            for c2 in range(6):
                ia[r, c2] -= u_vec[r] * u_vec[c2] * inv_d
        tail = n * _PER_JOINT
        pa_new = scratch[tail + _VEC:tail + _VEC + 6]
        for r in range(6):
            acc = pa[r] + u_vec[r] * u * inv_d
            for k in range(6):
                acc += ia[r, k] * c[k]
            pa_new[r] = acc
        parent = base - _PER_JOINT
        _inertia_to_parent(scratch, n, i, ia, scratch[parent + _IA:parent + _IA + 36].reshape((6, 6)))
        _force_to_parent(scratch, i, pa_new, scratch[parent + _PA:parent + _PA + 6])
    tail = n * _PER_JOINT
    base_acc = scratch[tail + _VEC:tail + _VEC + 6]
    _gravity_acceleration(model, n, base_acc)
    for i in range(n):
        base = i * _PER_JOINT
        acc, c = scratch[base + _ACC:base + _ACC + 6], scratch[base + _C:base + _C + 6]
        u_vec = scratch[base + _U:base + _U + 6]
        parent = base_acc if i == 0 else scratch[base - _PER_JOINT + _ACC:base - _PER_JOINT + _ACC + 6]
        _motion_to_child(scratch, i, parent, acc)
        for r in range(6):
            acc[r] += c[r]
        dot = 0.0
        for r in range(6):
            dot += u_vec[r] * acc[r]
        a_i = (scratch[base + _SMALL_U] - dot) / scratch[base + _D]
        qdd[i] = a_i
        acc[3] += model[i, AXIS] * a_i
        acc[4] += model[i, AXIS + 1] * a_i
        acc[5] += model[i, AXIS + 2] * a_i


@njit(cache=True)
def rnea(model, scratch, q, qd, qdd, tau):
    """τ = M(q) q̈ + C(q, q̇) q̇ + g(q) into ``tau`` (recursive Newton–Euler, armature included:
    ``pinocchio.rnea``)."""
    n = q.shape[0]
    _velocity_pass(model, scratch, q, qd, n)
    tail = n * _PER_JOINT
    base_acc = scratch[tail + _VEC:tail + _VEC + 6]
    _gravity_acceleration(model, n, base_acc)
    for i in range(n):
        base = i * _PER_JOINT
        acc, c = scratch[base + _ACC:base + _ACC + 6], scratch[base + _C:base + _C + 6]
        v = scratch[base + _V:base + _V + 6]
        parent = base_acc if i == 0 else scratch[base - _PER_JOINT + _ACC:base - _PER_JOINT + _ACC + 6]
        _motion_to_child(scratch, i, parent, acc)
        for r in range(6):
            acc[r] += c[r]
        acc[3] += model[i, AXIS] * qdd[i]
        acc[4] += model[i, AXIS + 1] * qdd[i]
        acc[5] += model[i, AXIS + 2] * qdd[i]
        inertia = _spatial_inertia(model, i)
        f, h = scratch[base + _PA:base + _PA + 6], scratch[base + _U:base + _U + 6]
        _inertia_times(inertia, acc, f)
        _inertia_times(inertia, v, h)
        _bias_force(v, h, f)
    for i in range(n - 1, -1, -1):
        base = i * _PER_JOINT
        f = scratch[base + _PA:base + _PA + 6]
        tau[i] = (model[i, AXIS] * f[3] + model[i, AXIS + 1] * f[4] + model[i, AXIS + 2] * f[5]
                  + model[i, ARMATURE] * qdd[i])
        if i > 0:
            _force_to_parent(scratch, i, f, scratch[base - _PER_JOINT + _PA:base - _PER_JOINT + _PA + 6])


@njit(cache=True)
def crba(model, scratch, q, mass):
    """The joint-space inertia M(q), armature on the diagonal, both triangles, into ``mass`` (n×n; the
    composite-rigid-body algorithm: ``pinocchio.crba``, symmetrized)."""
    n = q.shape[0]
    for i in range(n):
        _joint_placement(model, scratch, i, q[i])
        base = i * _PER_JOINT
        ic = scratch[base + _IA:base + _IA + 36].reshape((6, 6))
        inertia = _spatial_inertia(model, i)
        for r in range(6):
            for c in range(6):
                ic[r, c] = inertia[r, c]
    tail = n * _PER_JOINT
    f = scratch[tail + _VEC:tail + _VEC + 6]
    for i in range(n - 1, -1, -1):
        base = i * _PER_JOINT
        ic = scratch[base + _IA:base + _IA + 36].reshape((6, 6))
        ax, ay, az = model[i, AXIS], model[i, AXIS + 1], model[i, AXIS + 2]
        for r in range(6):
            f[r] = ic[r, 3] * ax + ic[r, 4] * ay + ic[r, 5] * az
        mass[i, i] = ax * f[3] + ay * f[4] + az * f[5] + model[i, ARMATURE]
        moved = scratch[base + _U:base + _U + 6]
        for j in range(i, 0, -1):  # F carried up to joint j − 1's frame
            for r in range(6):
                moved[r] = 0.0
            _force_to_parent(scratch, j, f, moved)
            for r in range(6):
                f[r] = moved[r]
            value = model[j - 1, AXIS] * f[3] + model[j - 1, AXIS + 1] * f[4] + model[j - 1, AXIS + 2] * f[5]
            mass[j - 1, i] = value
            mass[i, j - 1] = value
        if i > 0:
            parent = base - _PER_JOINT
            _inertia_to_parent(scratch, n, i, ic, scratch[parent + _IA:parent + _IA + 36].reshape((6, 6)))


@njit(cache=True)
def kinematics(model, scratch, q, position):
    """Tool point ``position`` (world) and the world-aligned 6×n Jacobian [J_p; J_ω] (:func:`jacobian_view`)
    at ``q``; keeps oMi of every joint and the tool's rotation for :func:`classical_acceleration`
    (``pinocchio.computeFrameJacobian(…, LOCAL_WORLD_ALIGNED)``)."""
    n = q.shape[0]
    for i in range(n):
        _joint_placement(model, scratch, i, q[i])
        base = i * _PER_JOINT
        li_r, li_t = scratch[base + _LI_R:base + _LI_R + 9], scratch[base + _LI_T:base + _LI_T + 3]
        o_r, o_t = scratch[base + _O_R:base + _O_R + 9], scratch[base + _O_T:base + _O_T + 3]
        if i == 0:
            for k in range(9):
                o_r[k] = li_r[k]
            for k in range(3):
                o_t[k] = li_t[k]
            continue
        parent = base - _PER_JOINT
        p_r, p_t = scratch[parent + _O_R:parent + _O_R + 9], scratch[parent + _O_T:parent + _O_T + 3]
        for r in range(3):
            for c in range(3):
                o_r[3 * r + c] = p_r[3 * r] * li_r[c] + p_r[3 * r + 1] * li_r[3 + c] + p_r[3 * r + 2] * li_r[6 + c]
            o_t[r] = p_t[r] + p_r[3 * r] * li_t[0] + p_r[3 * r + 1] * li_t[1] + p_r[3 * r + 2] * li_t[2]
    frame = model[n]
    joint = int(frame[FRAME_JOINT])
    base = joint * _PER_JOINT
    o_r, o_t = scratch[base + _O_R:base + _O_R + 9], scratch[base + _O_T:base + _O_T + 3]
    tail = n * _PER_JOINT
    tool_r = scratch[tail + _TOOL_R:tail + _TOOL_R + 9]
    for r in range(3):
        for c in range(3):
            tool_r[3 * r + c] = (o_r[3 * r] * frame[FRAME_ROT + c] + o_r[3 * r + 1] * frame[FRAME_ROT + 3 + c]
                                 + o_r[3 * r + 2] * frame[FRAME_ROT + 6 + c])
        position[r] = (o_t[r] + o_r[3 * r] * frame[FRAME_TRANS] + o_r[3 * r + 1] * frame[FRAME_TRANS + 1]
                       + o_r[3 * r + 2] * frame[FRAME_TRANS + 2])
        scratch[tail + _TOOL_P + r] = position[r]
    jac = jacobian_view(scratch, n)
    for j in range(n):
        if j > joint:
            for r in range(6):
                jac[r, j] = 0.0
            continue
        b = j * _PER_JOINT
        o_r, o_t = scratch[b + _O_R:b + _O_R + 9], scratch[b + _O_T:b + _O_T + 3]
        ax, ay, az = model[j, AXIS], model[j, AXIS + 1], model[j, AXIS + 2]
        z0 = o_r[0] * ax + o_r[1] * ay + o_r[2] * az
        z1 = o_r[3] * ax + o_r[4] * ay + o_r[5] * az
        z2 = o_r[6] * ax + o_r[7] * ay + o_r[8] * az
        r0, r1, r2 = position[0] - o_t[0], position[1] - o_t[1], position[2] - o_t[2]
        jac[0, j] = z1 * r2 - z2 * r1
        jac[1, j] = z2 * r0 - z0 * r2
        jac[2, j] = z0 * r1 - z1 * r0
        jac[3, j], jac[4, j], jac[5, j] = z0, z1, z2


def tool_rotation_of(scratch: np.ndarray, n: int) -> np.ndarray:
    """The tool frame's rotation (3×3, world) of the last :func:`kinematics` call (a numpy view)."""
    start = n * _PER_JOINT + _TOOL_R
    return scratch[start:start + 9].reshape((3, 3))


@njit(cache=True)
def classical_acceleration(model, scratch, qd, out):
    """The tool's classical acceleration at q̈ = 0 in world axes, [p̈; ω̇] (J̇ q̇), into ``out`` (6), from the
    placements of the last :func:`kinematics` call (``pinocchio.getFrameClassicalAcceleration`` after
    ``forwardKinematics(q, q̇, 0)``, LOCAL_WORLD_ALIGNED).

    World-axis recursion along the chain: a joint's origin lies on its axis, so it moves with the parent
    body; ω_i = ω_{i−1} + z_i q̇_i, ω̇_i = ω̇_{i−1} + ω_{i−1} × z_i q̇_i, and a point r away from a body's known
    point accelerates by ω̇ × r + ω × (ω × r)."""
    n = qd.shape[0]
    joint = int(model[n, FRAME_JOINT])
    w0 = w1 = w2 = 0.0
    al0 = al1 = al2 = 0.0
    a0 = a1 = a2 = 0.0
    prev0 = prev1 = prev2 = 0.0
    for i in range(joint + 1):
        b = i * _PER_JOINT
        o_r, o_t = scratch[b + _O_R:b + _O_R + 9], scratch[b + _O_T:b + _O_T + 3]
        if i > 0:
            r0, r1, r2 = o_t[0] - prev0, o_t[1] - prev1, o_t[2] - prev2
            c0, c1, c2 = w1 * r2 - w2 * r1, w2 * r0 - w0 * r2, w0 * r1 - w1 * r0
            a0 += al1 * r2 - al2 * r1 + w1 * c2 - w2 * c1
            a1 += al2 * r0 - al0 * r2 + w2 * c0 - w0 * c2
            a2 += al0 * r1 - al1 * r0 + w0 * c1 - w1 * c0
        prev0, prev1, prev2 = o_t[0], o_t[1], o_t[2]
        ax, ay, az = model[i, AXIS], model[i, AXIS + 1], model[i, AXIS + 2]
        z0 = (o_r[0] * ax + o_r[1] * ay + o_r[2] * az) * qd[i]
        z1 = (o_r[3] * ax + o_r[4] * ay + o_r[5] * az) * qd[i]
        z2 = (o_r[6] * ax + o_r[7] * ay + o_r[8] * az) * qd[i]
        al0 += w1 * z2 - w2 * z1
        al1 += w2 * z0 - w0 * z2
        al2 += w0 * z1 - w1 * z0
        w0, w1, w2 = w0 + z0, w1 + z1, w2 + z2
    tail = n * _PER_JOINT
    p = scratch[tail + _TOOL_P:tail + _TOOL_P + 3]
    r0, r1, r2 = p[0] - prev0, p[1] - prev1, p[2] - prev2
    c0, c1, c2 = w1 * r2 - w2 * r1, w2 * r0 - w0 * r2, w0 * r1 - w1 * r0
    out[0] = a0 + al1 * r2 - al2 * r1 + w1 * c2 - w2 * c1
    out[1] = a1 + al2 * r0 - al0 * r2 + w2 * c0 - w0 * c2
    out[2] = a2 + al0 * r1 - al1 * r0 + w0 * c1 - w1 * c0
    out[3], out[4], out[5] = al0, al1, al2

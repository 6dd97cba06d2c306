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
def _velocity_pass(model, scratch, q, qd, n, placed):
    """liMi (unless ``placed``: the scratch holds them for this q), v_i and c_i = v_i × S_i q̇_i of every joint."""
    zero = scratch[n * _PER_JOINT + _VEC:n * _PER_JOINT + _VEC + 6]
    for r in range(6):
        zero[r] = 0.0
    for i in range(n):
        if not placed:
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
def _block(s, off, r0, c0):
    """The 3×3 block at (r0, c0) of the row-major 6×6 matrix at ``s[off:]``, as a 9-tuple."""
    o = off + 6 * r0 + c0
    return (s[o], s[o + 1], s[o + 2], s[o + 6], s[o + 7], s[o + 8], s[o + 12], s[o + 13], s[o + 14])


@njit(cache=True)
def _rotated(r, m):
    """R M Rᵀ of 9-tuples (row-major)."""
    a = (r[0] * m[0] + r[1] * m[3] + r[2] * m[6], r[0] * m[1] + r[1] * m[4] + r[2] * m[7],
         r[0] * m[2] + r[1] * m[5] + r[2] * m[8],
         r[3] * m[0] + r[4] * m[3] + r[5] * m[6], r[3] * m[1] + r[4] * m[4] + r[5] * m[7],
         r[3] * m[2] + r[4] * m[5] + r[5] * m[8],
         r[6] * m[0] + r[7] * m[3] + r[8] * m[6], r[6] * m[1] + r[7] * m[4] + r[8] * m[7],
         r[6] * m[2] + r[7] * m[5] + r[8] * m[8])
    return (a[0] * r[0] + a[1] * r[1] + a[2] * r[2], a[0] * r[3] + a[1] * r[4] + a[2] * r[5],
            a[0] * r[6] + a[1] * r[7] + a[2] * r[8],
            a[3] * r[0] + a[4] * r[1] + a[5] * r[2], a[3] * r[3] + a[4] * r[4] + a[5] * r[5],
            a[3] * r[6] + a[4] * r[7] + a[5] * r[8],
            a[6] * r[0] + a[7] * r[1] + a[8] * r[2], a[6] * r[3] + a[7] * r[4] + a[8] * r[5],
            a[6] * r[6] + a[7] * r[7] + a[8] * r[8])


@njit(cache=True)
def _times_skew(m, t0, t1, t2):
    """M [t]× of a 9-tuple: column k of [t]× is t × e_k."""
    return (m[1] * t2 - m[2] * t1, m[2] * t0 - m[0] * t2, m[0] * t1 - m[1] * t0,
            m[4] * t2 - m[5] * t1, m[5] * t0 - m[3] * t2, m[3] * t1 - m[4] * t0,
            m[7] * t2 - m[8] * t1, m[8] * t0 - m[6] * t2, m[6] * t1 - m[7] * t0)


@njit(cache=True)
def _skew_times(t0, t1, t2, m):
    """[t]× M of a 9-tuple: row r of the product is (t × column) read by rows."""
    return (t1 * m[6] - t2 * m[3], t1 * m[7] - t2 * m[4], t1 * m[8] - t2 * m[5],
            t2 * m[0] - t0 * m[6], t2 * m[1] - t0 * m[7], t2 * m[2] - t0 * m[8],
            t0 * m[3] - t1 * m[0], t0 * m[4] - t1 * m[1], t0 * m[5] - t1 * m[2])


@njit(cache=True)
def _articulated_to_parent(s, child, parent, li):
    """Add X* Iᵃ X*ᵀ of the symmetric 6×6 at ``s[child:]`` into ``s[parent:]``, X* the force transform of
    liMi = (R, t) at ``s[li:]``: rotate the three blocks (R M Rᵀ), then shift by t
    (A'' = A', B'' = B' − A'[t]×, C'' = C' + [t]×B' + ([t]×B')ᵀ − [t]×A'[t]×)."""
    r = (s[li], s[li + 1], s[li + 2], s[li + 3], s[li + 4], s[li + 5], s[li + 6], s[li + 7], s[li + 8])
    t0, t1, t2 = s[li + 9], s[li + 10], s[li + 11]
    a = _rotated(r, _block(s, child, 0, 0))
    b = _rotated(r, _block(s, child, 0, 3))
    c = _rotated(r, _block(s, child, 3, 3))
    at = _times_skew(a, t0, t1, t2)
    tb = _skew_times(t0, t1, t2, b)
    tat = _skew_times(t0, t1, t2, at)
    for i in range(3):
        for j in range(3):
            k = 3 * i + j
            s[parent + 6 * i + j] += a[k]
            upper = b[k] - at[k]
            s[parent + 6 * i + 3 + j] += upper
            s[parent + 6 * (3 + j) + i] += upper
            s[parent + 6 * (3 + i) + 3 + j] += c[k] + tb[k] + tb[3 * j + i] - tat[k]


@njit(cache=True)
def _pa_row(s, pa, uv, ia, cv, r, scale):
    """Row r of pa + Iᵃ c + U u / D."""
    o = ia + 6 * r
    return (s[pa + r] + s[uv + r] * scale + s[o] * s[cv] + s[o + 1] * s[cv + 1] + s[o + 2] * s[cv + 2]
            + s[o + 3] * s[cv + 3] + s[o + 4] * s[cv + 4] + s[o + 5] * s[cv + 5])


@njit(cache=True)
def aba(model, scratch, q, qd, tau, qdd):
    """q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q)) into ``qdd`` (Featherstone's articulated-body algorithm, rotor
    inertia as armature: ``pinocchio.aba``)."""
    _aba(model, scratch, q, qd, tau, qdd, False)


@njit(cache=True)
def aba_placed(model, scratch, q, qd, tau, qdd):
    """:func:`aba` right after :func:`kinematics` (or another kernel here) at the same ``q`` on the same model
    rows and scratch: the joint placements it left are the ones aba would compute (the same arithmetic, so
    the same floats), and are not computed again (≈ 60 ns a joint: a sine, a cosine, a 3 × 3 product)."""
    _aba(model, scratch, q, qd, tau, qdd, True)


@njit(cache=True)
def _aba(model, scratch, q, qd, tau, qdd, placed):
    """:func:`aba`, indexing the scratch directly (no array views: each would cost a reference count)."""
    n = q.shape[0]
    s = scratch
    _velocity_pass(model, s, q, qd, n, placed)
    for i in range(n):
        b = i * _PER_JOINT
        for k in range(36):
            s[b + _IA + k] = model[i, INERTIA + k]
        for r in range(6):  # h = I v into U's slot (a temporary here)
            acc = 0.0
            for k in range(6):
                acc += model[i, INERTIA + 6 * r + k] * s[b + _V + k]
            s[b + _U + r] = acc
        v0, v1, v2, w0, w1, w2 = s[b + _V], s[b + _V + 1], s[b + _V + 2], s[b + _V + 3], s[b + _V + 4], s[b + _V + 5]
        f0, f1, f2, n0, n1, n2 = s[b + _U], s[b + _U + 1], s[b + _U + 2], s[b + _U + 3], s[b + _U + 4], s[b + _U + 5]
        # pa = v ×* (I v) = [ω × f; ω × n + v × f]
        s[b + _PA] = w1 * f2 - w2 * f1
        s[b + _PA + 1] = w2 * f0 - w0 * f2
        s[b + _PA + 2] = w0 * f1 - w1 * f0
        s[b + _PA + 3] = w1 * n2 - w2 * n1 + v1 * f2 - v2 * f1
        s[b + _PA + 4] = w2 * n0 - w0 * n2 + v2 * f0 - v0 * f2
        s[b + _PA + 5] = w0 * n1 - w1 * n0 + v0 * f1 - v1 * f0
    for i in range(n - 1, -1, -1):
        b = i * _PER_JOINT
        ia, pa, uv, cv = b + _IA, b + _PA, b + _U, b + _C
        ax, ay, az = model[i, AXIS], model[i, AXIS + 1], model[i, AXIS + 2]
        for r in range(6):
            s[uv + r] = s[ia + 6 * r + 3] * ax + s[ia + 6 * r + 4] * ay + s[ia + 6 * r + 5] * az
        d = ax * s[uv + 3] + ay * s[uv + 4] + az * s[uv + 5] + model[i, ARMATURE]
        u = tau[i] - (ax * s[pa + 3] + ay * s[pa + 4] + az * s[pa + 5])
        s[b + _D], s[b + _SMALL_U] = d, u
        if i == 0:
            continue
        inv_d = 1.0 / d
        for r in range(6):
            scaled = s[uv + r] * inv_d
            for c in range(6):
                s[ia + 6 * r + c] -= scaled * s[uv + c]
        parent = b - _PER_JOINT
        _articulated_to_parent(s, ia, parent + _IA, b + _LI_R)
        # pa' = pa + Iᵃ c + U u / D, carried to the parent (liMi acting on a force)
        scale = u * inv_d
        p0, p1, p2 = _pa_row(s, pa, uv, ia, cv, 0, scale), _pa_row(s, pa, uv, ia, cv, 1, scale), \
            _pa_row(s, pa, uv, ia, cv, 2, scale)
        p3, p4, p5 = _pa_row(s, pa, uv, ia, cv, 3, scale), _pa_row(s, pa, uv, ia, cv, 4, scale), \
            _pa_row(s, pa, uv, ia, cv, 5, scale)
        li = b + _LI_R
        t0, t1, t2 = s[b + _LI_T], s[b + _LI_T + 1], s[b + _LI_T + 2]
        f0 = s[li] * p0 + s[li + 1] * p1 + s[li + 2] * p2
        f1 = s[li + 3] * p0 + s[li + 4] * p1 + s[li + 5] * p2
        f2 = s[li + 6] * p0 + s[li + 7] * p1 + s[li + 8] * p2
        pp = parent + _PA
        s[pp] += f0
        s[pp + 1] += f1
        s[pp + 2] += f2
        s[pp + 3] += s[li] * p3 + s[li + 1] * p4 + s[li + 2] * p5 + t1 * f2 - t2 * f1
        s[pp + 4] += s[li + 3] * p3 + s[li + 4] * p4 + s[li + 5] * p5 + t2 * f0 - t0 * f2
        s[pp + 5] += s[li + 6] * p3 + s[li + 7] * p4 + s[li + 8] * p5 + t0 * f1 - t1 * f0
    g = model[n, GRAVITY:GRAVITY + 3]
    a0, a1, a2, a3, a4, a5 = -g[0], -g[1], -g[2], 0.0, 0.0, 0.0  # the base's acceleration −g
    for i in range(n):
        b = i * _PER_JOINT
        li = b + _LI_R
        t0, t1, t2 = s[b + _LI_T], s[b + _LI_T + 1], s[b + _LI_T + 2]
        # liMi⁻¹ a_parent + c: v at the child's origin v + ω × t, then Rᵀ
        u0 = a0 + a4 * t2 - a5 * t1
        u1 = a1 + a5 * t0 - a3 * t2
        u2 = a2 + a3 * t1 - a4 * t0
        cv = b + _C
        c0 = s[li] * u0 + s[li + 3] * u1 + s[li + 6] * u2 + s[cv]
        c1 = s[li + 1] * u0 + s[li + 4] * u1 + s[li + 7] * u2 + s[cv + 1]
        c2 = s[li + 2] * u0 + s[li + 5] * u1 + s[li + 8] * u2 + s[cv + 2]
        c3 = s[li] * a3 + s[li + 3] * a4 + s[li + 6] * a5 + s[cv + 3]
        c4 = s[li + 1] * a3 + s[li + 4] * a4 + s[li + 7] * a5 + s[cv + 4]
        c5 = s[li + 2] * a3 + s[li + 5] * a4 + s[li + 8] * a5 + s[cv + 5]
        uv = b + _U
        dot = (s[uv] * c0 + s[uv + 1] * c1 + s[uv + 2] * c2 + s[uv + 3] * c3 + s[uv + 4] * c4
               + s[uv + 5] * c5)
        a_i = (s[b + _SMALL_U] - dot) / s[b + _D]
        qdd[i] = a_i
        a0, a1, a2 = c0, c1, c2
        a3, a4, a5 = c3 + model[i, AXIS] * a_i, c4 + model[i, AXIS + 1] * a_i, c5 + model[i, AXIS + 2] * a_i


@njit(cache=True)
def rnea(model, scratch, q, qd, qdd, tau):
    """τ = M(q) q̈ + C(q, q̇) q̇ + g(q) into ``tau`` (recursive Newton–Euler, armature included:
    ``pinocchio.rnea``)."""
    _rnea(model, scratch, q, qd, qdd, tau, False)


@njit(cache=True)
def rnea_placed(model, scratch, q, qd, qdd, tau):
    """:func:`rnea` at the joint placements the last kernel here left for the same ``q`` (see
    :func:`aba_placed`); ``model`` may differ from that kernel's in its inertias and gravity only."""
    _rnea(model, scratch, q, qd, qdd, tau, True)


@njit(cache=True)
def _rnea(model, scratch, q, qd, qdd, tau, placed):
    n = q.shape[0]
    _velocity_pass(model, scratch, q, qd, n, placed)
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
    point accelerates by ω̇ × r + ω × (ω × r). The world axes z_i are the Jacobian's angular rows, which that
    call stored."""
    n = qd.shape[0]
    joint = int(model[n, FRAME_JOINT])
    jac = jacobian_view(scratch, n)
    w0 = w1 = w2 = 0.0
    al0 = al1 = al2 = 0.0
    a0 = a1 = a2 = 0.0
    prev0 = prev1 = prev2 = 0.0
    for i in range(joint + 1):
        b = i * _PER_JOINT
        o_t = scratch[b + _O_T:b + _O_T + 3]
        if i > 0:
            r0, r1, r2 = o_t[0] - prev0, o_t[1] - prev1, o_t[2] - prev2
            c0, c1, c2 = w1 * r2 - w2 * r1, w2 * r0 - w0 * r2, w0 * r1 - w1 * r0
            a0 += al1 * r2 - al2 * r1 + w1 * c2 - w2 * c1
            a1 += al2 * r0 - al0 * r2 + w2 * c0 - w0 * c2
            a2 += al0 * r1 - al1 * r0 + w0 * c1 - w1 * c0
        prev0, prev1, prev2 = o_t[0], o_t[1], o_t[2]
        z0, z1, z2 = jac[3, i] * qd[i], jac[4, i] * qd[i], jac[5, i] * qd[i]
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


@njit(cache=True)
def tool_rotation_into(scratch, n, rotation):
    """The tool frame's rotation of the last :func:`kinematics` call into ``rotation`` (3×3, any layout)."""
    tail = n * _PER_JOINT
    for r in range(3):
        for c in range(3):
            rotation[r, c] = scratch[tail + _TOOL_R + 3 * r + c]


@njit(cache=True)
def _tool_pose_into(scratch, n, position, rotation):
    tail = n * _PER_JOINT
    for r in range(3):
        position[r] = scratch[tail + _TOOL_P + r]
    tool_rotation_into(scratch, n, rotation)


@njit(cache=True)
def frame_kinematics(model, scratch, q, qd, position, rotation, acc):
    """One call for a task-space law: :func:`kinematics` (the Jacobian stays in the scratch), the tool pose
    into ``position`` and ``rotation`` (any layout: Pinocchio's own ``oMf`` views) and, when ``qd`` has the
    joints' length, the classical acceleration into ``acc``."""
    n = q.shape[0]
    kinematics(model, scratch, q, position)
    _tool_pose_into(scratch, n, position, rotation)
    if qd.shape[0] == n:
        classical_acceleration(model, scratch, qd, acc)


@njit(cache=True)
def jacobian_time_variation(model, scratch, qd, djac):
    """dJ/dt of the world-aligned tool Jacobian into ``djac`` (6×n), from the placements of the last
    :func:`kinematics` call (``pinocchio.getFrameJacobianTimeVariation(…, LOCAL_WORLD_ALIGNED)``).

    Column j of J is [z_j × (p − o_j); z_j]; its derivative is [ż_j × (p − o_j) + z_j × (ṗ − ȯ_j); ż_j] with
    ż_j = ω_j × z_j, ȯ_j = ȯ_{j−1} + ω_{j−1} × (o_j − o_{j−1}) (a joint's origin lies on its axis, so it
    moves with the parent body) and ṗ = ȯ_J + ω_J × (p − o_J) at the tool's joint J; z_j is the Jacobian's
    angular row, which that call stored."""
    n = qd.shape[0]
    joint = int(model[n, FRAME_JOINT])
    tail = n * _PER_JOINT
    p = scratch[tail + _TOOL_P:tail + _TOOL_P + 3]
    jac = jacobian_view(scratch, n)
    # ȯ_j (rows 0–2), ż_j (rows 3–5): in the scratch's two 6×6 temporaries (no allocation) up to 12 joints
    tmp = scratch[tail + _TMP:tail + _TMP + 6 * n].reshape((6, n)) if n <= 12 else np.empty((6, n))
    w0 = w1 = w2 = 0.0
    v0 = v1 = v2 = 0.0
    prev0 = prev1 = prev2 = 0.0
    for j in range(joint + 1):
        o_t = scratch[j * _PER_JOINT + _O_T:j * _PER_JOINT + _O_T + 3]
        if j > 0:
            r0, r1, r2 = o_t[0] - prev0, o_t[1] - prev1, o_t[2] - prev2
            v0 += w1 * r2 - w2 * r1
            v1 += w2 * r0 - w0 * r2
            v2 += w0 * r1 - w1 * r0
        prev0, prev1, prev2 = o_t[0], o_t[1], o_t[2]
        z0, z1, z2 = jac[3, j], jac[4, j], jac[5, j]
        tmp[0, j], tmp[1, j], tmp[2, j] = v0, v1, v2
        tmp[3, j], tmp[4, j], tmp[5, j] = w1 * z2 - w2 * z1, w2 * z0 - w0 * z2, w0 * z1 - w1 * z0
        w0, w1, w2 = w0 + z0 * qd[j], w1 + z1 * qd[j], w2 + z2 * qd[j]
    r0, r1, r2 = p[0] - prev0, p[1] - prev1, p[2] - prev2
    pd0, pd1, pd2 = v0 + w1 * r2 - w2 * r1, v1 + w2 * r0 - w0 * r2, v2 + w0 * r1 - w1 * r0
    for j in range(n):
        if j > joint:
            for r in range(6):
                djac[r, j] = 0.0
            continue
        b = j * _PER_JOINT
        o_t = scratch[b + _O_T:b + _O_T + 3]
        z0, z1, z2 = jac[3, j], jac[4, j], jac[5, j]
        dz0, dz1, dz2 = tmp[3, j], tmp[4, j], tmp[5, j]
        r0, r1, r2 = p[0] - o_t[0], p[1] - o_t[1], p[2] - o_t[2]
        u0, u1, u2 = pd0 - tmp[0, j], pd1 - tmp[1, j], pd2 - tmp[2, j]
        djac[0, j] = dz1 * r2 - dz2 * r1 + z1 * u2 - z2 * u1
        djac[1, j] = dz2 * r0 - dz0 * r2 + z2 * u0 - z0 * u2
        djac[2, j] = dz0 * r1 - dz1 * r0 + z0 * u1 - z1 * u0
        djac[3, j], djac[4, j], djac[5, j] = dz0, dz1, dz2


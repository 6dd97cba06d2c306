"""Adaptive-law kernels: the decentralized adaptive fuzzy compensator and the afhc / afcf laws per sample.

The compiled twins of :class:`fsmc_lab.core.controllers.fuzzy_compensator.DecentralizedFuzzyCompensator` with its
tables (:class:`fsmc_lab.core.fuzzy.AdaptiveFuzzyTable`), of
:meth:`fsmc_lab.core.controllers.afhc.AdaptiveFuzzyHybridController.step` (HF95 §3–§4) and of
:meth:`fsmc_lab.core.controllers.afcf.AdaptiveFuzzyContourController.step` (HF96 §3), the references; the law is
described in ``docs/controllers.md#afhc`` and ``#afcf``. Per task axis j, in HF's signs (e = x_d − x):

    s = ė + Λe,  f_sj = Θ_jᵀ ξ_j(x_cj, s_j),  Θ_j += T γ_j s_Δj ξ_j (then the slope projection),
    f = K s + f_d + (k̂_e/λ1) ė_1 n1 + f_s,  τ = J_cᵀ f (+ ĝ),

with afhc's stiffness and surface estimation (HF95 eqs. 9–10) and virtual desired position in front.

The compensator is packed in two arrays: ``theta`` (m, n_s, n_x) — the compensator's own Θ, every table's
``theta`` is a view of it, so the kernel learns into the arrays Python reads — and ``tables`` (m, 4, w): rows
CORES_X, CORES_S, STEPS_S (the cores' differences, as the tables keep them) and AXIS (γ_j, α_j, β_j, the slope
bound and whether it is in force). The task coordinates are :mod:`fsmc_lab.kernels.task_space`'s.

Every 10 ms the kernel also bounds the learned slopes (before the update) and computes the loop figure
T λ_max(Ĥ_t⁻¹ D) and ‖Θ_j‖ (after it), as the controllers' ``_slope_bounds`` / ``_log_sampling`` do with
numpy: Ĥ_t⁻¹ = R_tᵀ J M̂⁻¹ Jᵀ R_t from Pinocchio's ``crba`` (the one Pinocchio call of such a sample), and,
because Ĥ_t⁻¹ = C Cᵀ is positive definite and D symmetric, λ_max(Ĥ⁻¹ D) is the largest eigenvalue of the
symmetric Cᵀ D C (:func:`largest_mode`, cyclic Jacobi) — numba's ``np.linalg`` would need SciPy.

Equal to the reference to rounding: the compensator (locate, basis products, dead zone, update,
projection, ∂f_s/∂s) and the estimation are the reference's scalar arithmetic in the same order, bit for
bit; the 3-vector dot products, the frame rotations and Jᵀ f are hand loops where numpy calls BLAS; the
10 ms inertia, bounds and figure are computed another way than numpy's inv/solve/eig (LAPACK), equal to
~1e-14 relative (``tests/test_kernels_adaptive.py``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from fsmc_lab.kernels.laws import fuzzy_locate
from fsmc_lab.kernels.task_space import (
    ED,
    JAC,
    XDOT,
    jacobian_transpose_wrench,
    orientation_errors,
    position_errors,
    task_kinematics,
)
from fsmc_lab.kernels.task_space import E as TS_E

#: Rows of a packed compensator table block (``tables[j]``) and the columns of its AXIS row.
CORES_X, CORES_S, STEPS_S, AXIS = 0, 1, 2, 3
GAMMA, LOWER, UPPER, SLOPE_MAX, BOUNDED = 0, 1, 2, 3, 4

#: Rows of a law's work array (width ≥ m, the signal count and 12): constants first, then what a sample writes.
K, LAM, SETTINGS, ORIGIN, ESTIMATES = 0, 1, 2, 3, 4
S, F, XC, SC, FS, SLOPES = 5, 6, 7, 8, 9, 10
LOCATED = 11  # four rows: i, k, w_x, w_s of the last evaluation per axis
TAU, SIGNALS, ZEROS = 15, 16, 17
ROWS = 18
#: Columns of the SETTINGS row (SLOPE_BOUND: 0 none, 1 axis, 2 coupled; THETA_NORMS: where ‖Θ_j‖ start in the
#: signals).
(PERIOD, GAMMA_KE, GAMMA_XI, KE_MIN, XD_RATE_ADAPTIVE, STIFFNESS_DAMPING, HAS_COMPENSATOR, GRAVITY, WORLD,
 SLOPE_BOUND, FRACTION, THETA_NORMS) = range(12)
SLOPE_BOUND_MODES = {"none": 0, "axis": 1, "coupled": 2}
#: Columns of the ESTIMATES row (afhc): k̂_e, ξ̂.
KE_HAT, XI_HAT = 0, 1


# ---------------------------------------------------------------------------------------------- compensator
@njit(cache=True)
def deadzone(s, lower, upper):
    """s_Δ = s − α below α, s − β above β, 0 between (HF95 eq. 35; :func:`fsmc_lab.core.fuzzy.deadzone`)."""
    if s < lower:
        return s - lower
    if s > upper:
        return s - upper
    return 0.0


@njit(cache=True)
def fuzzy_basis_output(theta, cores_x, cores_s, x, s, located):
    """f_s = Θᵀ ξ(x, s) with the four firing rules (HF95 eqs. 18, 24, Prop. 2; AdaptiveFuzzyTable.__call__).

    Keeps (i, k, w_x, w_s) of the firing cells in ``located`` for :func:`fuzzy_basis_update`."""
    i, wx = fuzzy_locate(cores_x, x)
    k, ws = fuzzy_locate(cores_s, s)
    located[0], located[1], located[2], located[3] = i, k, wx, ws
    return ((1.0 - ws) * ((1.0 - wx) * theta[k, i] + wx * theta[k, i + 1])
            + ws * ((1.0 - wx) * theta[k + 1, i] + wx * theta[k + 1, i + 1]))


@njit(cache=True)
def fuzzy_basis_update(theta, located, gain_dt):
    """Θ += γ s_Δ T · ξ on the four cells of the last evaluation (HF95 eq. 33, forward Euler;
    AdaptiveFuzzyTable.update)."""
    i, k, wx, ws = int(located[0]), int(located[1]), located[2], located[3]
    theta[k, i] += gain_dt * (1.0 - ws) * (1.0 - wx)
    theta[k, i + 1] += gain_dt * (1.0 - ws) * wx
    theta[k + 1, i] += gain_dt * ws * (1.0 - wx)
    theta[k + 1, i + 1] += gain_dt * ws * wx


@njit(cache=True)
def slope_projection(theta, steps, cap, col, row):
    """Restore ∂f/∂s ≤ cap in column ``col`` after an update of cells ``row``, ``row + 1``: the pair moves
    symmetrically onto the bound, the cells beyond just enough (AdaptiveFuzzyTable._project)."""
    excess = theta[row + 1, col] - theta[row, col] - cap * steps[row]
    if excess > 0.0:
        theta[row + 1, col] -= 0.5 * excess
        theta[row, col] += 0.5 * excess
    for r in range(row - 1, -1, -1):
        floor = theta[r + 1, col] - cap * steps[r]
        if theta[r, col] >= floor:
            break
        theta[r, col] = floor
    for r in range(row + 1, steps.shape[0]):
        ceiling = theta[r, col] + cap * steps[r]
        if theta[r + 1, col] <= ceiling:
            break
        theta[r + 1, col] = ceiling


@njit(cache=True)
def compensator_evaluate(theta, tables, x_c, s, located, out):
    """f_sj = Θ_jᵀ ξ_j(x_cj, s_j) for every axis into ``out`` (DecentralizedFuzzyCompensator.evaluate)."""
    n_s, n_x = theta.shape[1], theta.shape[2]
    for j in range(theta.shape[0]):
        out[j] = fuzzy_basis_output(theta[j], tables[j, CORES_X, :n_x], tables[j, CORES_S, :n_s], x_c[j], s[j],
                                    located[:, j])


@njit(cache=True)
def compensator_adapt(theta, tables, located, s, period):
    """Θ_j += T γ_j s_Δj ξ_j at the last evaluation, then the slope projection where a bound is in force
    (HF95 eqs. 33, 35; DecentralizedFuzzyCompensator.adapt)."""
    n_s = theta.shape[1]
    for j in range(theta.shape[0]):
        axis = tables[j, AXIS]
        s_delta = deadzone(s[j], axis[LOWER], axis[UPPER])
        if s_delta != 0.0:
            fuzzy_basis_update(theta[j], located[:, j], period * axis[GAMMA] * s_delta)
            if axis[BOUNDED] != 0.0:
                i, k = int(located[0, j]), int(located[1, j])
                steps = tables[j, STEPS_S, :n_s - 1]
                slope_projection(theta[j], steps, axis[SLOPE_MAX], i, k)
                slope_projection(theta[j], steps, axis[SLOPE_MAX], i + 1, k)


@njit(cache=True)
def compensator_s_slopes(theta, tables, x_c, s, out):
    """∂f_sj/∂s_j at (x_cj, s_j) per axis, 0 beyond the s universe (DecentralizedFuzzyCompensator.s_slopes)."""
    n_s, n_x = theta.shape[1], theta.shape[2]
    for j in range(theta.shape[0]):
        cores_s = tables[j, CORES_S, :n_s]
        if not cores_s[0] < s[j] < cores_s[n_s - 1]:
            out[j] = 0.0
            continue
        i, wx = fuzzy_locate(tables[j, CORES_X, :n_x], x_c[j])
        k, _ = fuzzy_locate(cores_s, s[j])
        th = theta[j]
        out[j] = ((1.0 - wx) * (th[k + 1, i] - th[k, i]) + wx * (th[k + 1, i + 1] - th[k, i + 1])) \
            / (cores_s[k + 1] - cores_s[k])


# ---------------------------------------------------------------------------------------------- sampling
@njit(cache=True)
def cholesky_lower(a, out):
    """L with L Lᵀ = a (a symmetric positive definite) into ``out``."""
    n = a.shape[0]
    for i in range(n):
        for j in range(i + 1):
            acc = a[i, j]
            for k in range(j):
                acc -= out[i, k] * out[j, k]
            out[i, j] = math.sqrt(acc) if i == j else acc / out[j, j]
        for j in range(i + 1, n):
            out[i, j] = 0.0


@njit(cache=True)
def symmetric_largest_eigenpair(a, vec):
    """λ_max of a small symmetric matrix and a unit eigenvector into ``vec`` (cyclic Jacobi rotations)."""
    n = a.shape[0]
    s = a.copy()
    v = np.eye(n)
    for _ in range(60):
        off, scale = 0.0, 0.0
        for p in range(n):
            scale += s[p, p] * s[p, p]
            for q in range(p + 1, n):
                off += s[p, q] * s[p, q]
        if off <= 1e-36 * scale:
            break
        for p in range(n - 1):
            for q in range(p + 1, n):
                if s[p, q] == 0.0:
                    continue
                theta = (s[q, q] - s[p, p]) / (2.0 * s[p, q])
                t = 1.0 / (abs(theta) + math.sqrt(theta * theta + 1.0))
                t = t if theta >= 0.0 else -t
                c = 1.0 / math.sqrt(t * t + 1.0)
                sn = t * c
                for k in range(n):  # s ← s G, v ← v G, then s ← Gᵀ s (G the rotation in the (p, q) plane)
                    skp, skq = s[k, p], s[k, q]
                    s[k, p], s[k, q] = c * skp - sn * skq, sn * skp + c * skq
                    vkp, vkq = v[k, p], v[k, q]
                    v[k, p], v[k, q] = c * vkp - sn * vkq, sn * vkp + c * vkq
                for k in range(n):
                    spk, sqk = s[p, k], s[q, k]
                    s[p, k], s[q, k] = c * spk - sn * sqk, sn * spk + c * sqk
    best = 0
    for k in range(1, n):
        if s[k, k] > s[best, best]:
            best = k
    for k in range(n):
        vec[k] = v[k, best]
    return s[best, best]


@njit(cache=True)
def largest_mode(inverse_inertia, damping, vec):
    """λ_max of Ĥ⁻¹ D and its eigenvector into ``vec``, for Ĥ⁻¹ = C Cᵀ positive definite and D symmetric:
    Ĥ⁻¹ D is similar to the symmetric Cᵀ D C (so its eigenvalues are real), v = C w."""
    m = damping.shape[0]
    chol = np.empty((m, m))
    cholesky_lower(inverse_inertia, chol)
    sym = congruence(chol, damping, True)  # Cᵀ D C
    w = np.empty(m)
    value = symmetric_largest_eigenpair(sym, w)
    for i in range(m):
        acc = 0.0
        for k in range(m):
            acc += chol[i, k] * w[k]
        vec[i] = acc
    return value


@njit(cache=True)
def task_inertia_inverse(ts, mass, frame, out):
    """Ĥ_t⁻¹ = R_tᵀ J M̂⁻¹ Jᵀ R_t (R_t on the position rows, and on the angular ones at m = 6): the inverse of
    the task-frame inertia (AdaptiveFuzzyHybridController._sampling_inertia inverted) from crba's upper triangle
    and the task Jacobian in ``ts``, with M̂ = L Lᵀ and A = J L⁻ᵀ, Ĥ⁻¹ = A Aᵀ."""
    m, n = ts.shape[1], mass.shape[0]
    sym = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            sym[i, j] = mass[min(i, j), max(i, j)]
    low = np.empty((n, n))
    cholesky_lower(sym, low)
    a = np.empty((m, n))
    for r in range(m):  # L a_rᵀ = J_rᵀ
        for j in range(n):
            acc = ts[JAC + r, j]
            for k in range(j):
                acc -= low[j, k] * a[r, k]
            a[r, j] = acc / low[j, j]
    b = a.copy()
    for i in range(3):
        for j in range(n):
            b[i, j] = frame[0, i] * a[0, j] + frame[1, i] * a[1, j] + frame[2, i] * a[2, j]
    if m == 6:  # the angular rows in the task frame too
        for i in range(3):
            for j in range(n):
                b[3 + i, j] = frame[0, i] * a[3, j] + frame[1, i] * a[4, j] + frame[2, i] * a[5, j]
    for i in range(m):
        for k in range(m):
            acc = 0.0
            for j in range(n):
                acc += b[i, j] * b[k, j]
            out[i, k] = acc


@njit(cache=True)
def congruence(axes, a, transpose):
    """P a Pᵀ, or Pᵀ a P with ``transpose`` (hand loops: numba's ``@`` would need SciPy's BLAS)."""
    m = a.shape[0]
    out = np.zeros((m, m))
    for i in range(m):
        for k in range(m):
            acc = 0.0
            for r in range(m):
                for c in range(m):
                    if transpose:
                        acc += axes[r, i] * a[r, c] * axes[c, k]
                    else:
                        acc += axes[i, r] * a[r, c] * axes[k, c]
            out[i, k] = acc
    return out


@njit(cache=True)
def compensator_axes(work, frame, m):
    """P: task axes → compensator axes (afcf's world axes: R_t on the position block, and on the angular block at
    m = 6; else the identity)."""
    axes = np.eye(m)
    if work[SETTINGS, WORLD] != 0.0:
        for r in range(3):
            for c in range(3):
                axes[r, c] = frame[r, c]
                if m == 6:
                    axes[3 + r, 3 + c] = frame[r, c]
    return axes


@njit(cache=True)
def slope_bounds_at(work, tables, inverse_inertia, axes, base):
    """The slope bounds at this pose into the packed tables (:func:`fsmc_lab.core.controllers.fuzzy_compensator.
    sampling_slope_bounds` in the compensator's axes, Ĥ_c⁻¹ = P Ĥ_t⁻¹ Pᵀ, base_c = diag(P diag(base) Pᵀ)):
    m_j = 1/(Ĥ_c⁻¹)_jj, c = 2·fraction/(T λ_max(Ĥ_c⁻¹ diag(m))) (coupled) or 2·fraction/T (axis),
    bound_j = max(c m_j − base_j, 0)."""
    m = base.shape[0]
    inverse_c = congruence(axes, inverse_inertia, False)
    mass = np.empty(m)
    for j in range(m):
        mass[j] = 1.0 / inverse_c[j, j]
    spread = 1.0
    if work[SETTINGS, SLOPE_BOUND] == 2.0:
        spread = largest_mode(inverse_c, np.diag(mass), np.empty(m))
    rate = 2.0 * work[SETTINGS, FRACTION] / (work[SETTINGS, PERIOD] * spread)
    for j in range(m):
        base_c = 0.0
        for k in range(m):
            base_c += axes[j, k] * axes[j, k] * base[k]
        tables[j, AXIS, SLOPE_MAX] = max(rate * mass[j] - base_c, 0.0)
        tables[j, AXIS, BOUNDED] = 1.0


@njit(cache=True)
def sampling_figure(work, theta, inverse_inertia, axes, base, slopes):
    """Every 10 ms after the update: zoh_figure = T λ_max(Ĥ_t⁻¹ D), D = diag(base) + Pᵀ diag(∂f_s/∂s) P, and
    zoh_axis, the task axis of that mode (the controllers' sampling_figure_at, docs/sampling.md#the-loop-figure),
    and ‖Θ_j‖ (Frobenius) into the signals."""
    m = base.shape[0]
    damping = congruence(axes, np.diag(slopes[:m]), True)
    for j in range(m):
        damping[j, j] += base[j]
    vec = np.empty(m)
    figure = work[SETTINGS, PERIOD] * largest_mode(inverse_inertia, damping, vec)
    axis = 0
    for j in range(1, m):
        if abs(vec[j]) > abs(vec[axis]):
            axis = j
    sig = work[SIGNALS]
    n_signals = int(work[SETTINGS, THETA_NORMS]) + m + 2
    sig[n_signals - 1], sig[n_signals - 2] = figure, axis
    if work[SETTINGS, HAS_COMPENSATOR] != 0.0:
        start = int(work[SETTINGS, THETA_NORMS])
        for j in range(m):
            acc = 0.0
            for r in range(theta.shape[1]):
                for c in range(theta.shape[2]):
                    acc += theta[j, r, c] * theta[j, r, c]
            sig[start + j] = math.sqrt(acc)


@njit(cache=True)
def sampling_setup(work, ts, mass, frame, m, ke):
    """(Ĥ_t⁻¹, P, base) of a 10 ms sample: base = K, plus k̂_e/λ1 on the normal axis with the stiffness damping."""
    inverse_inertia = np.empty((m, m))
    task_inertia_inverse(ts, mass, frame, inverse_inertia)
    base = work[K, :m].copy()
    if work[SETTINGS, STIFFNESS_DAMPING] != 0.0:
        base[0] += ke / work[LAM, 0]
    return inverse_inertia, compensator_axes(work, frame, m), base


# ---------------------------------------------------------------------------------------------- the laws
@njit(cache=True)
def task_coordinates(work, ts, jac6, p, rot, qd, x_d, v_d, frame, rot_d, w_d):
    """TaskSpaceModel.evaluate (m = 5, 6) into ``ts``: J, J q̇, e, ė. J̇q̇ and ẍ_d are not read by these
    laws (τ = J_cᵀ f has no model terms): zeros go in."""
    zeros = work[ZEROS]
    task_kinematics(ts, jac6, zeros, rot, qd)
    position_errors(ts, p, x_d, v_d, zeros, frame)
    orientation_errors(ts, rot, rot_d, w_d, zeros)


@njit(cache=True)
def sliding_vector_force(work, e, ed, m):
    """s = ė + Λe in HF's signs (s = −(Λe + ė) in the project's) and f = K s (HF95 eq. 4, HF96 eq. 13)."""
    for j in range(m):
        s = -(work[LAM, j] * e[j] + ed[j])
        work[S, j] = s
        work[F, j] = work[K, j] * s


@njit(cache=True)
def wrench_torque(work, ts, gravity, n):
    """τ = J_cᵀ(T f) (+ ĝ(q)) into row TAU (HF95 eq. 13, HF96 eq. 16, no model terms)."""
    tau = work[TAU, :n]
    tau[:] = 0.0
    jacobian_transpose_wrench(ts, work[F], tau)
    if work[SETTINGS, GRAVITY] != 0.0:
        for j in range(n):
            tau[j] = tau[j] + gravity[j]


@njit(cache=True)
def stiffness_surface_estimation(work, x_c1, f_c1):
    """(e_p, k̂_e⁺, k̂̇_e, ξ̂̇): e_p = f_c1 − (k̂_e x_c1 − ξ̂), k̂̇_e = γ1 e_p x_c1, ξ̂̇ = −γ2 e_p, forward Euler
    with the projection k̂_e ≥ σ (HF95 eqs. 9–10 and the remark after Prop. 1)."""
    settings = work[SETTINGS]
    ke_hat, xi_hat, period = work[ESTIMATES, KE_HAT], work[ESTIMATES, XI_HAT], settings[PERIOD]
    e_p = f_c1 - (ke_hat * x_c1 - xi_hat)
    ke_rate = settings[GAMMA_KE] * e_p * x_c1
    xi_rate = -settings[GAMMA_XI] * e_p
    ke_next = ke_hat + period * ke_rate
    if ke_next < settings[KE_MIN]:
        ke_next = settings[KE_MIN]
        ke_rate = (ke_next - ke_hat) / period
    return e_p, ke_next, ke_rate, xi_rate


@njit(cache=True)
def afhc_sample(work, theta, tables, ts, jac6, p, rot, qd, force, x_d, v_d, frame, rot_d, w_d, surface_point,
                gravity, mass, f_d, df_d, stride):
    """One afhc sample (AdaptiveFuzzyHybridController.step between its Pinocchio calls and its 10 ms
    figure): estimation, virtual desired position x̂_d1 = (f_d + ξ̂)/k̂_e and its rate, s, f = K s + f_d +
    (k̂_e/λ1) ė_1 + f_s, the compensator update, τ = J_cᵀ f, the signals (HF95 eqs. 4–10, 13, 24, 33, 35).
    On a 10 ms ``stride`` sample also the slope bounds (before the update) and the loop figure and ‖Θ_j‖
    (after it), from ``mass`` = crba of the controller's model at q."""
    m, n = ts.shape[1], qd.shape[0]
    settings = work[SETTINGS]
    task_coordinates(work, ts, jac6, p, rot, qd, x_d, v_d, frame, rot_d, w_d)
    e, ed = ts[TS_E], ts[ED]
    offset0, offset1, offset2 = p[0] - surface_point[0], p[1] - surface_point[1], p[2] - surface_point[2]
    x_c1 = frame[0, 0] * offset0 + frame[1, 0] * offset1 + frame[2, 0] * offset2
    xd_c1 = frame[0, 0] * ts[XDOT, 0] + frame[1, 0] * ts[XDOT, 1] + frame[2, 0] * ts[XDOT, 2]
    f_c1 = frame[0, 0] * force[0] + frame[1, 0] * force[1] + frame[2, 0] * force[2]
    ke_hat, xi_hat = work[ESTIMATES, KE_HAT], work[ESTIMATES, XI_HAT]
    e_p, ke_next, ke_rate, xi_rate = stiffness_surface_estimation(work, x_c1, f_c1)

    xd1 = (f_d + xi_hat) / ke_hat
    xd1_rate = df_d / ke_hat
    if settings[XD_RATE_ADAPTIVE] != 0.0:
        xd1_rate += xi_rate / ke_hat - (f_d + xi_hat) * ke_rate / (ke_hat * ke_hat)
    e[0] = x_c1 - xd1
    ed[0] = xd_c1 - xd1_rate
    sliding_vector_force(work, e, ed, m)
    f = work[F]
    f[0] += f_d
    if settings[STIFFNESS_DAMPING] != 0.0:
        f[0] += ke_hat / work[LAM, 0] * (-ed[0])

    has_compensator = settings[HAS_COMPENSATOR] != 0.0
    if stride:
        inverse_inertia, axes, base = sampling_setup(work, ts, mass, frame, m, ke_hat)
        if has_compensator and settings[SLOPE_BOUND] != 0.0:
            slope_bounds_at(work, tables, inverse_inertia, axes, base)
    if has_compensator:
        x_c, s = work[XC], work[S]
        x_c[0] = x_c1
        x_c[1] = frame[0, 1] * offset0 + frame[1, 1] * offset1 + frame[2, 1] * offset2
        x_c[2] = frame[0, 2] * offset0 + frame[1, 2] * offset1 + frame[2, 2] * offset2
        for j in range(3, m):
            x_c[j] = e[j]  # −e_m (docs/robots.md#five-dof-tilt-coordinates)
        compensator_evaluate(theta, tables, x_c, s, work[LOCATED:LOCATED + 4], work[FS])
        for j in range(m):
            f[j] += work[FS, j]
        compensator_adapt(theta, tables, work[LOCATED:LOCATED + 4], s, settings[PERIOD])
    wrench_torque(work, ts, gravity, n)

    work[ESTIMATES, KE_HAT] = ke_next
    work[ESTIMATES, XI_HAT] = xi_hat + settings[PERIOD] * xi_rate
    sig = work[SIGNALS]
    sig[0], sig[1], sig[2], sig[3] = ke_hat, xi_hat, e_p, xd1
    for j in range(m):
        sig[4 + j] = work[S, j]
        if has_compensator:
            sig[4 + m + j] = work[FS, j]
    if stride:
        if has_compensator:
            compensator_s_slopes(theta, tables, work[XC], work[S], work[SLOPES])
        else:
            work[SLOPES, :m] = 0.0
        base[0] = work[K, 0] + ke_next / work[LAM, 0] if settings[STIFFNESS_DAMPING] != 0.0 else work[K, 0]
        sampling_figure(work, theta, inverse_inertia, axes, base, work[SLOPES])


@njit(cache=True)
def afcf_sample(work, theta, tables, ts, jac6, p, rot, qd, x_d, v_d, frame, rot_d, w_d, surface_point, gravity,
                mass, f_d, ke_nominal, stride):
    """One afcf sample (AdaptiveFuzzyContourController.step between its Pinocchio calls and its 10 ms
    figure): s, F = K s + f_d n1 + (k̂_e/λ1) ė_1 n1 + f_s on the world (R f_s) or moving-frame axes, the
    compensator update, τ = Jᵀ F (+ ĝ), the signals (HF96 eqs. 13–22): position only (3 DOF), tilt axes (5 DOF),
    or rotation-vector axes (6 DOF, in world axes with the world-frame compensator, as the position block).
    ``stride``: the 10 ms slope bounds and loop figure, as in :func:`afhc_sample`."""
    m, n = ts.shape[1], qd.shape[0]
    settings = work[SETTINGS]
    task_coordinates(work, ts, jac6, p, rot, qd, x_d, v_d, frame, rot_d, w_d)
    e, ed = ts[TS_E], ts[ED]
    sliding_vector_force(work, e, ed, m)
    f, s = work[F], work[S]
    f[0] += f_d
    if settings[STIFFNESS_DAMPING] != 0.0:
        f[0] += ke_nominal / work[LAM, 0] * (-ed[0])
    has_compensator = settings[HAS_COMPENSATOR] != 0.0
    world = settings[WORLD] != 0.0
    if stride:
        inverse_inertia, axes, base = sampling_setup(work, ts, mass, frame, m, ke_nominal)
        if has_compensator and settings[SLOPE_BOUND] != 0.0:
            slope_bounds_at(work, tables, inverse_inertia, axes, base)
    if has_compensator:
        x_c, s_c, f_s = work[XC], work[SC], work[FS]
        if world:  # x_c = x_p − origin, s_c = R_t s (world axes)
            for r in range(3):
                x_c[r] = p[r] - work[ORIGIN, r]
                s_c[r] = frame[r, 0] * s[0] + frame[r, 1] * s[1] + frame[r, 2] * s[2]
        else:  # x_c = R_tᵀ(x_p − x̂), s_c = s (moving-frame axes)
            d0, d1, d2 = p[0] - surface_point[0], p[1] - surface_point[1], p[2] - surface_point[2]
            for r in range(3):
                x_c[r] = frame[0, r] * d0 + frame[1, r] * d1 + frame[2, r] * d2
                s_c[r] = s[r]
        if world and m == 6:  # 6 DOF: the rotation-vector axes in world axes too, R_t e_ω and R_t s_ω
            for r in range(3):
                x_c[3 + r] = frame[r, 0] * e[3] + frame[r, 1] * e[4] + frame[r, 2] * e[5]
                s_c[3 + r] = frame[r, 0] * s[3] + frame[r, 1] * s[4] + frame[r, 2] * s[5]
        else:
            for j in range(3, m):
                x_c[j] = e[j]  # −e_m, rad
                s_c[j] = s[j]
        compensator_evaluate(theta, tables, x_c, s_c, work[LOCATED:LOCATED + 4], f_s)
        if world:
            for r in range(3):
                f[r] += frame[0, r] * f_s[0] + frame[1, r] * f_s[1] + frame[2, r] * f_s[2]
        else:
            for r in range(3):
                f[r] += f_s[r]
        if world and m == 6:
            for r in range(3):
                f[3 + r] += frame[0, r] * f_s[3] + frame[1, r] * f_s[4] + frame[2, r] * f_s[5]
        else:
            for j in range(3, m):
                f[j] += f_s[j]
        compensator_adapt(theta, tables, work[LOCATED:LOCATED + 4], s_c, settings[PERIOD])
    wrench_torque(work, ts, gravity, n)

    sig = work[SIGNALS]
    sig[0] = math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
    for j in range(m):
        sig[1 + j] = s[j]
        if has_compensator:
            sig[1 + m + j] = work[FS, j]
    if stride:
        if has_compensator:
            compensator_s_slopes(theta, tables, work[XC], work[SC], work[SLOPES])
        else:
            work[SLOPES, :m] = 0.0
        sampling_figure(work, theta, inverse_inertia, axes, base, work[SLOPES])

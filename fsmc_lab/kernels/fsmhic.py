"""Law kernels: Jafari's fuzzy sliding mode hybrid impedance control (VSMRC, J §III) per control sample.

The compiled twin of :meth:`fsmc_lab.core.controllers.fsmhic.FsmhicController.step` (the reference; its module
docstring and ``docs/controllers.md#fsmhic`` give the law and our choices where J is silent). Per sample,
in task coordinates r (task frame R_t = ref.frame, J's sign e = x − x_d), with S the selection:

- errors (J eq. 18): e = S(r − r_d), ė, ė_I = ṙ − S ṙ_d, e_f = F_r − (I − S) F_d (:func:`impedance_errors`);
- switching function (J eq. 20): s_s = ė_I + F1 e + F2 z (:func:`switching_function`), with z(0) from
  ``z_initial`` (:func:`initial_compensator_state`);
- dynamic compensator (J eq. 19): ż = A z + K_pz e − F2⁻¹F1 ė + K_vz ė_I + K_fz e_f, forward Euler
  (:func:`compensator_rate`);
- ṡ_s: filtered backward difference (:func:`sliding_rate_estimate`);
- equivalent acceleration (J eqs. 24–27): r̈_eq = S r̈_d − F1 ė − F2 ż (:func:`equivalent_acceleration`);
- reaching law: fuzzy (J §III.C, Table 1), −sgn(s_s) (J eq. 30) or −sat(s_s/φ) (:func:`reaching_law`), plus
  −D s_s and the robust term K δ_T τ_fs with δ_T of our reading of J eq. (31) (:func:`robust_bound`);
- joint-space form (J eq. 8, Theorem 3.1): q̇ − q̇_eq = J_r⁻¹s_s, q̈_eq = J_r⁻¹(r̈_eq − J̇_r q̇ + J̇_r(q̇ − q̇_eq)),
  τ = rnea(q, q̇, q̈_eq) − Ĉ(q̇ − q̇_eq) − τ̂_f + J_pᵀf + J_rᵀ(−D s_s + E τ_fs + K τ_df) (:func:`vsmrc_torque`);
- cond(J) for the log (:func:`jacobian_condition`).

The task coordinates (J, J̇q̇, e, ė, ẍ_d of :class:`~fsmc_lab.core.controllers.base.TaskSpaceModel`), T a, the
solve of J a = b and the map rnea − τ̂_f + J_pᵀf are :mod:`fsmc_lab.kernels.task_space`'s, called from
:func:`vsmrc_command`. Pinocchio calls (:class:`CompiledFsmhic`): ``computeCoriolisMatrix`` (which also
fills the joint Jacobians and their time variation), ``updateFramePlacement``, ``getFrameJacobian``,
``getFrameJacobianTimeVariation`` and ``rnea``: J̇q̇ is formed here as J̇·q̇, which equals the frame's
classical acceleration the reference asks Pinocchio for (to rounding), and saves three calls per sample.

Equal to the reference to rounding: the law's arithmetic is the reference's elementwise arithmetic in its
order (the gain matrices are diagonal by default, so their products are exact whatever the order); the
frame rotations, the solves, J̇q̇ and the transposed products are hand loops where numpy calls
BLAS/LAPACK, and cond(J) comes from a one-sided Jacobi SVD instead of LAPACK's (≤ 2e-14 relative at
cond ≤ 100). Cost on the 6-DOF PUMA (callgrind): ≈ 93 k instructions per sample against ≈ 770 k for the
reference (cond(J) ≈ 18 k of it, numpy's ``linalg.cond`` ≈ 106 k).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from fsmc_lab.kernels.dynamics import (
    crba,
    jacobian_time_variation,
    jacobian_view,
    kinematics,
    rnea_placed,
    tool_rotation_into,
)
from fsmc_lab.kernels.laws import fuzzy2
from fsmc_lab.kernels.task_space import (
    BIAS,
    ED,
    FRAME,
    JAC,
    JOINT_ACC,
    XDD_D,
    XDOT,
    evaluate_pose,
    evaluate_position,
    jacobian_transpose_wrench,
    lu_factor,
    lu_solve,
    solve_small,
    task_torque,
    to_task_vector,
)
from fsmc_lab.kernels.task_space import E as ERR

FUZZY, SIGN, SATURATION = 0, 1, 2
REACHING_CODES = {"fuzzy": FUZZY, "sign": SIGN, "saturation": SATURATION}
#: Rows of the packed gains (width m): S, I − S, σ, σ̇, E, D, δ_0, three rows of settings, then φ.
SEL, FORCE_AXES, SIGMA, SIGMA_DOT, REACHING_GAIN, DAMPING, BOUND = 0, 1, 2, 3, 4, 5, 6
SETTINGS = 7  # [reaching law (FUZZY/SIGN/SATURATION), z(0) on the surface (1/0), e_f on position axes (1/0)]
TIMING = 8  # [control period T, low-pass factor α of ṡ_s, 0]
ROBUST = 9  # [K, ε_M, ε_G]
BOUNDARY_LAYER = 10  # φ of the saturation law
CONDITION = 11  # [cond J's Jacobi sweeps started from the last sample's rotation (1) or from J itself (0)]
GAIN_ROWS = 12
#: The gain matrices (m×m each).
A, F1, F2, KPZ, KVZ, KFZ, F2_INV, F2_INV_F1 = range(8)
MATRICES = 8
#: Rows of the law's state (width m). Z, S_PREV, SDOT persist between samples (the controller's ``z``,
#: ``_s_prev``, ``_sdot`` are views); S, REACH, Z_OLD, COND hold the signals (contiguous: s, E τ_fs, z, cond J).
Z, S_PREV, SDOT = 0, 1, 2
S, REACH, Z_OLD, COND = 3, 4, 5, 6
E_SEL, ED_SEL, ED_I, E_F, ZDOT, RDD_EQ, LAW, EXTRA, DELTA_QD, CORIOLIS_DELTA, RDOT = range(7, 18)
FLAGS = 18  # [started (1/0), samples since V was last set to I]
MASS = 19  # M̂(q) (m rows), then ĝ(q) (row MASS + m): read by the robust term only; then V (m rows, basis_row)


#: Samples between two restarts of the tracked SVD from V = I (each rotation rounds V; a restart costs one
#: sweep series from J itself, ≈ 3 µs, once per 256 samples).
BASIS_RESTART = 256


@njit(cache=True)
def basis_row(m):
    """First row of V, the right singular vectors of J at the last sample (m rows; J is square)."""
    return MASS + m + 1


#: The work rows after V (offsets from :func:`work_row`): a row of zeros (never written), δ/2 and q̇ − δ/2 for
#: rnea, two task vectors, J̇'s angular product (5 DOF), J̇q̇ (two rows, six values), the LU pivots, the SVD's
#: column norms, its columns (m rows), the LU factors of J (m rows). Kept in the law so that a sample allocates
#: nothing (each array numba allocates costs ≈ 20 ns).
W_ZERO, W_HALF, W_REDUCED, W_WORLD, W_DJAC, W_ANGULAR, W_ACC6, W_PIVOTS, W_NORMS, W_SVD = 0, 1, 2, 3, 4, 5, 6, 8, 9, 10


@njit(cache=True)
def work_row(m):
    """First of the law's work rows (after V)."""
    return MASS + 2 * m + 1


def law_rows(m: int) -> int:
    """Rows of the law's state for task dimension ``m``."""
    return work_row(m) + W_SVD + 2 * m


@njit(cache=True)
def _row_dot(mat, i, v):
    """(M v)_i, summed in column order."""
    acc = 0.0
    for j in range(v.shape[0]):
        acc += mat[i, j] * v[j]
    return acc


@njit(cache=True)
def task_coordinate_velocity(ts, out):
    """ṙ = [R_tᵀẋ_p; R_tᵀω] (6 DOF), [R_tᵀẋ_p; tilt rates] (5 DOF), R_tᵀẋ_p (3 DOF) from ts[XDOT]
    (FsmhicController.step, ``rdot``)."""
    m = ts.shape[1]
    for i in range(3):
        out[i] = ts[FRAME, i] * ts[XDOT, 0] + ts[FRAME + 1, i] * ts[XDOT, 1] + ts[FRAME + 2, i] * ts[XDOT, 2]
    if m == 6:
        for i in range(3):
            out[3 + i] = (ts[FRAME, i] * ts[XDOT, 3] + ts[FRAME + 1, i] * ts[XDOT, 4]
                          + ts[FRAME + 2, i] * ts[XDOT, 5])
    elif m == 5:
        out[3], out[4] = ts[XDOT, 3], ts[XDOT, 4]


@njit(cache=True)
def impedance_errors(ts, law, gains, force, f_d):
    """J eq. (18): e = S(r − r_d), ė = S(ṙ − ṙ_d), ė_I = (I − S)ṙ + S(ṙ − ṙ_d), e_f = F_r − (I − S)F_d with
    F_r = R_tᵀf the measured force in task coordinates (zero moment), e_f = 0 on position axes unless
    ``tangential_force_error``."""
    m = ts.shape[1]
    task_coordinate_velocity(ts, law[RDOT])
    keep_tangential = gains[SETTINGS, 2] != 0.0
    for i in range(m):
        sel, free = gains[SEL, i], gains[FORCE_AXES, i]
        law[E_SEL, i] = sel * ts[ERR, i]
        law[ED_SEL, i] = sel * ts[ED, i]
        law[ED_I, i] = free * law[RDOT, i] + sel * ts[ED, i]
        f_r = 0.0
        if i < 3:
            f_r = ts[FRAME, i] * force[0] + ts[FRAME + 1, i] * force[1] + ts[FRAME + 2, i] * force[2]
        e_f = f_r - free * (f_d if i == 0 else 0.0)
        law[E_F, i] = e_f if keep_tangential or sel == 0.0 else 0.0


@njit(cache=True)
def initial_compensator_state(law, gains, matrices):
    """z(0) = −F2⁻¹(ė_I(0) + F1 e(0)) (``sliding``: s_s(0) = 0) or 0 (``zero``) (FsmhicController.step)."""
    m = law.shape[1]
    on_surface = gains[SETTINGS, 1] != 0.0
    v = np.empty(m)
    for i in range(m):
        v[i] = law[ED_I, i] + _row_dot(matrices[F1], i, law[E_SEL])
    for i in range(m):
        law[Z, i] = -_row_dot(matrices[F2_INV], i, v) if on_surface else 0.0


@njit(cache=True)
def switching_function(law, matrices):
    """J eq. (20): s_s = ė_I + F1 e + F2 z into row S."""
    for i in range(law.shape[1]):
        law[S, i] = (law[ED_I, i] + _row_dot(matrices[F1], i, law[E_SEL])) + _row_dot(matrices[F2], i, law[Z])


@njit(cache=True)
def compensator_rate(law, matrices):
    """J eq. (19): ż = A z + K_pz e − F2⁻¹F1 ė + K_vz ė_I + K_fz e_f into row ZDOT (gains of J eq. 23)."""
    for i in range(law.shape[1]):
        law[ZDOT, i] = ((((_row_dot(matrices[A], i, law[Z]) + _row_dot(matrices[KPZ], i, law[E_SEL]))
                          - _row_dot(matrices[F2_INV_F1], i, law[ED_SEL])) + _row_dot(matrices[KVZ], i, law[ED_I]))
                        + _row_dot(matrices[KFZ], i, law[E_F]))


@njit(cache=True)
def sliding_rate_estimate(law, gains, started):
    """ṡ_s: backward difference of s_s over T through the low-pass ṡ ← ṡ + α(raw − ṡ), α = T/(τ + T)
    (docs/controllers.md#fsmhic); no update at the first sample. Then s_prev ← s_s."""
    period, alpha = gains[TIMING, 0], gains[TIMING, 1]
    for i in range(law.shape[1]):
        if started:
            raw = (law[S, i] - law[S_PREV, i]) * (1.0 / period)
            law[SDOT, i] += alpha * (raw - law[SDOT, i])
        law[S_PREV, i] = law[S, i]


@njit(cache=True)
def equivalent_acceleration(ts, law, gains, matrices):
    """J eqs. (24)–(27): r̈_eq = S r̈_d − F1 ė − F2 ż into row RDD_EQ."""
    for i in range(law.shape[1]):
        law[RDD_EQ, i] = ((gains[SEL, i] * ts[XDD_D, i] - _row_dot(matrices[F1], i, law[ED_SEL]))
                          - _row_dot(matrices[F2], i, law[ZDOT]))


@njit(cache=True)
def reaching_law(law, gains, fuzzy):
    """τ_fs,i = FS(s_s,i/σ_i, ṡ_s,i/σ̇_i) on J Table 1 (``fuzzy``, J §III.C; ``fuzzy`` packs the cores in row 0
    and the table below), −sgn(s_s,i) (``sign``, J eq. 30) or −sat(s_s,i/φ_i) (``saturation``) into row LAW;
    −D s_s + E τ_fs into row EXTRA."""
    code = gains[SETTINGS, 0]
    cores, table = fuzzy[0], fuzzy[1:]
    for i in range(law.shape[1]):
        s = law[S, i]
        if code == FUZZY:
            value = fuzzy2(cores, cores, table, s / gains[SIGMA, i], law[SDOT, i] / gains[SIGMA_DOT, i])
        elif code == SATURATION:
            value = -min(max(s / gains[BOUNDARY_LAYER, i], -1.0), 1.0)
        else:
            value = -np.sign(s)
        law[LAW, i] = value
        law[EXTRA, i] = -gains[DAMPING, i] * s + gains[REACHING_GAIN, i] * value


@njit(cache=True)
def robust_bound(ts, law, gains, out):
    """δ_T = ε_M |M̂_r||r̈_eq| + ε_G |Ĝ_r| + δ_0 with M̂_r = J_r⁻ᵀM̂J_r⁻¹, Ĝ_r = J_r⁻ᵀĝ, J_r = blockdiag(R_tᵀ, …)J
    (our reading of J eq. 31; FsmhicController._robust_bound). M̂ and ĝ are in rows MASS… of ``law``."""
    m = law.shape[1]
    jac_r = np.empty((m, m))  # T J with T = blockdiag(R_tᵀ, R_tᵀ) (6), blockdiag(R_tᵀ, I) (5), R_tᵀ (3)
    for j in range(m):
        for i in range(3):
            jac_r[i, j] = (ts[FRAME, i] * ts[JAC, j] + ts[FRAME + 1, i] * ts[JAC + 1, j]
                           + ts[FRAME + 2, i] * ts[JAC + 2, j])
        if m == 6:
            for i in range(3):
                jac_r[3 + i, j] = (ts[FRAME, i] * ts[JAC + 3, j] + ts[FRAME + 1, i] * ts[JAC + 4, j]
                                   + ts[FRAME + 2, i] * ts[JAC + 5, j])
        elif m == 5:
            jac_r[3, j], jac_r[4, j] = ts[JAC + 3, j], ts[JAC + 4, j]
    inverse = np.empty((m, m))  # J_r⁻¹, column by column
    unit, column = np.zeros(m), np.empty(m)
    for k in range(m):
        unit[k] = 1.0
        solve_small(jac_r, unit, column)
        unit[k] = 0.0
        for r in range(m):
            inverse[r, k] = column[r]
    mass = law[MASS:MASS + m]
    left = np.empty((m, m))  # J_r⁻ᵀ M̂, then M̂_r = (J_r⁻ᵀ M̂) J_r⁻¹ (numpy's order)
    for i in range(m):
        for b in range(m):
            acc = 0.0
            for a in range(m):
                acc += inverse[a, i] * mass[a, b]
            left[i, b] = acc
    gravity = law[MASS + m]
    eps_m, eps_g = gains[ROBUST, 1], gains[ROBUST, 2]
    for i in range(m):
        inertia_term, gravity_r = 0.0, 0.0
        for k in range(m):
            inertia_ik = 0.0
            for b in range(m):
                inertia_ik += left[i, b] * inverse[b, k]
            inertia_term += abs(inertia_ik) * abs(law[RDD_EQ, k])
        for a in range(m):
            gravity_r += inverse[a, i] * gravity[a]
        out[i] = eps_m * inertia_term + eps_g * abs(gravity_r) + gains[BOUND, i]


@njit(cache=True)
def jacobian_condition(jac):
    """cond₂(J) = σ_max/σ_min (numpy's ``linalg.cond``, which calls LAPACK's SVD) by a one-sided Jacobi SVD
    (Hestenes): rotate column pairs of A = Jᵀ… until they are orthogonal; the singular values are then the
    column norms. The squared norms are updated with each rotation (‖a_p‖² − tγ, ‖a_q‖² + tγ) and
    recomputed at the end."""
    rows, cols = jac.shape
    a = np.empty((cols, rows))  # the columns of J as rows (contiguous)
    norms = np.zeros(cols)
    for c in range(cols):
        for r in range(rows):
            a[c, r] = jac[r, c]
            norms[c] += jac[r, c] * jac[r, c]
    return _jacobi_condition(a, norms, a[:0, :0], False)


@njit(cache=True)
def jacobian_condition_tracked(jac, basis, a, norms):
    """cond₂(J) by :func:`jacobian_condition`'s one-sided Jacobi SVD and stopping rule (compared squared), its
    sweeps started from the columns of J V, V = ``basis`` (n × n, orthogonal: the previous call's right singular
    vectors, updated in place with each rotation; the identity at a run's first sample). J moves little between
    two samples, so J V is nearly column-orthogonal and one or two sweeps do what six or seven do from J itself
    (the singular values are the column norms of J V whatever the orthogonal V). ``a`` (n × n) and ``norms``
    (n) are its work space: the columns of J V as rows (contiguous), their squared norms."""
    rows, cols = jac.shape
    for c in range(cols):
        norms[c] = 0.0
    for c in range(cols):
        for r in range(rows):
            acc = 0.0
            for k in range(cols):
                acc += jac[r, k] * basis[k, c]
            a[c, r] = acc
            norms[c] += acc * acc
    return _jacobi_condition(a, norms, basis, True)


@njit(cache=True)
def _jacobi_condition(a, norms, basis, tracked):
    """The sweeps of the two functions above on the columns ``a`` (as rows) with squared norms ``norms``, then
    σ_max/σ_min of the final column norms. ``tracked``: each rotation is also applied to ``basis``'s columns,
    and a pair counts as orthogonal when γ² ≤ 1e-30 ‖a_p‖²‖a_q‖² (no square root); otherwise when
    |γ| ≤ 1e-15 √(‖a_p‖²‖a_q‖²), the fresh SVD's rule, kept as it was (its floats are saved runs')."""
    cols, rows = a.shape
    for _sweep in range(60):
        rotated = False
        for p in range(cols - 1):
            for q in range(p + 1, cols):
                gamma = 0.0
                for r in range(rows):
                    gamma += a[p, r] * a[q, r]
                if tracked:
                    if gamma * gamma <= 1e-30 * (norms[p] * norms[q]):
                        continue
                elif abs(gamma) <= 1e-15 * math.sqrt(norms[p] * norms[q]):
                    continue
                rotated = True
                zeta = (norms[q] - norms[p]) / (2.0 * gamma)
                t = math.copysign(1.0, zeta) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
                c = 1.0 / math.sqrt(1.0 + t * t)
                s = c * t
                for r in range(rows):
                    ap, aq = a[p, r], a[q, r]
                    a[p, r], a[q, r] = c * ap - s * aq, s * ap + c * aq
                if tracked:
                    for r in range(cols):
                        vp, vq = basis[r, p], basis[r, q]
                        basis[r, p], basis[r, q] = c * vp - s * vq, s * vp + c * vq
                norms[p] -= t * gamma
                norms[q] += t * gamma
        if not rotated:
            break
    largest, smallest = 0.0, math.inf
    for c in range(cols):
        norm = 0.0
        for r in range(rows):
            norm += a[c, r] * a[c, r]
        norm = math.sqrt(norm)
        largest, smallest = max(largest, norm), min(smallest, norm)
    return largest / smallest if smallest > 0.0 else math.inf


@njit(cache=True)
def vsmrc_command(ts, law, gains, matrices, fuzzy, jac6, djac6, qd, p, rot, x_d, v_d, a_d, frame, rot_d,
                  w_d, wd_d, force, f_d):
    """One sample of FsmhicController.step up to its rnea call: the task coordinates into ``ts``
    (:mod:`fsmc_lab.kernels.task_space`), J eqs. (18)–(20), (24)–(27), the reaching law and robust term into
    ``law``, q̈_eq into ts[JOINT_ACC], q̇ − q̇_eq into row DELTA_QD, z ← z + T ż and the signals. Ĉ(q̇ − q̇_eq)
    goes into row CORIOLIS_DELTA after it (:func:`coriolis_delta` or :func:`fsmhic_sample`)."""
    m = ts.shape[1]
    w = work_row(m)
    acc6 = law[w + W_ACC6:w + W_ACC6 + 2].reshape(-1)[:6]  # J̇q̇ (world-aligned): the classical acceleration at q̈ = 0
    for r in range(6):
        acc6[r] = _row_dot(djac6, r, qd)
    if m == 3:
        evaluate_position(ts, jac6, acc6, qd, p, x_d, v_d, a_d, frame)
    else:
        evaluate_pose(ts, jac6, acc6, qd, p, rot, x_d, v_d, a_d, frame, rot_d, w_d, wd_d)
    started = law[FLAGS, 0] != 0.0
    impedance_errors(ts, law, gains, force, f_d)
    if not started:
        initial_compensator_state(law, gains, matrices)
    switching_function(law, matrices)
    compensator_rate(law, matrices)
    sliding_rate_estimate(law, gains, started)
    equivalent_acceleration(ts, law, gains, matrices)
    reaching_law(law, gains, fuzzy)
    jac = ts[JAC:JAC + m]
    lu, pivots = law[w + W_SVD + m:w + W_SVD + 2 * m], law[w + W_PIVOTS]
    lu_factor(jac, lu, pivots)  # J once for both solves (each the floats solve_small gives)
    # q̇ − q̇_eq = J_r⁻¹ s_s (in the robot's task vector: J⁻¹ T s_s)
    world = law[w + W_WORLD]
    to_task_vector(ts, law[S], world)
    lu_solve(lu, pivots, world, law[DELTA_QD])
    # q̈_eq = J⁻¹(T r̈_eq − J̇q̇ + J̇_r(q̇ − q̇_eq)), J̇_r = [J̇_p; UᵀJ̇_ω] (5 DOF) or the first m rows (3, 6 DOF)
    djac_delta = law[w + W_DJAC]
    for r in range(3):
        djac_delta[r] = _row_dot(djac6, r, law[DELTA_QD])
    if m == 6:
        for r in range(3, 6):
            djac_delta[r] = _row_dot(djac6, r, law[DELTA_QD])
    elif m == 5:
        angular = law[w + W_ANGULAR]
        for r in range(3):
            angular[r] = _row_dot(djac6, 3 + r, law[DELTA_QD])
        for i in range(2):
            djac_delta[3 + i] = rot[0, i] * angular[0] + rot[1, i] * angular[1] + rot[2, i] * angular[2]
    to_task_vector(ts, law[RDD_EQ], world)
    for r in range(m):
        world[r] = (world[r] - ts[BIAS, r]) + djac_delta[r]
    lu_solve(lu, pivots, world, ts[JOINT_ACC])
    robust_gain = gains[ROBUST, 0]
    if robust_gain > 0.0:
        bound = np.empty(m)
        robust_bound(ts, law, gains, bound)
        for i in range(m):
            law[EXTRA, i] = law[EXTRA, i] + robust_gain * bound[i] * law[LAW, i]
    period = gains[TIMING, 0]
    for i in range(m):
        law[REACH, i] = gains[REACHING_GAIN, i] * law[LAW, i]
        law[Z_OLD, i] = law[Z, i]
        law[Z, i] = law[Z, i] + period * law[ZDOT, i]
    if gains[CONDITION, 0] != 0.0:
        basis = law[basis_row(m):basis_row(m) + m]
        if not started or law[FLAGS, 1] >= BASIS_RESTART:  # V = I: rounding in V does not build up over a run
            law[FLAGS, 1] = 0.0
            for r in range(m):
                for c in range(m):
                    basis[r, c] = 1.0 if r == c else 0.0
        law[FLAGS, 1] += 1.0
        law[COND, 0] = jacobian_condition_tracked(jac, basis, law[w + W_SVD:w + W_SVD + m], law[w + W_NORMS])
    else:
        law[COND, 0] = jacobian_condition(jac)
    law[FLAGS, 0] = 1.0


@njit(cache=True)
def coriolis_delta(law, coriolis):
    """Ĉ(q̇ − q̇_eq) into row CORIOLIS_DELTA of ``law`` from the matrix Ĉ(q, q̇) (Pinocchio's)."""
    for j in range(coriolis.shape[0]):
        law[CORIOLIS_DELTA, j] = _row_dot(coriolis, j, law[DELTA_QD])


@njit(cache=True)
def fsmhic_sample(law, ts, gains, matrices, fuzzy, model, model_without_gravity, scratch, djac, q, qd, p, rot,
                  x_d, v_d, a_d, frame, rot_d, w_d, wd_d, force, f_d, tau):
    """One whole sample of the law into ``tau`` on the dynamics kernels alone (the run kernel's; the
    per-sample path calls Pinocchio for the same figures): the tool pose, J and J̇, M̂(q) and ĝ(q) for the
    robust term, :func:`vsmrc_command`, rnea(q, q̇, q̈_eq) − Ĉ(q̇ − q̇_eq) (two rnea calls, below) and
    :func:`vsmrc_torque`."""
    n, m = q.shape[0], law.shape[1]
    w = work_row(m)  # J is square, n = m
    zeros = law[w + W_ZERO]
    kinematics(model, scratch, q, p)
    tool_rotation_into(scratch, n, rot)
    jacobian_time_variation(model, scratch, qd, djac)
    if gains[ROBUST, 0] > 0.0:
        crba(model, scratch, q, law[MASS:MASS + m])
        rnea_placed(model, scratch, q, zeros, zeros, law[MASS + m])  # neither touches the placements J̇ and J read
    vsmrc_command(ts, law, gains, matrices, fuzzy, jacobian_view(scratch, n), djac, qd, p, rot, x_d, v_d, a_d,
                  frame, rot_d, w_d, wd_d, force, f_d)
    # rnea(q, q̇, q̈_eq) − Ĉ(q, q̇) δ with δ = q̇ − q̇_eq and Ĉ Pinocchio's (Christoffel-consistent) C, whose polar
    # form is rnea's velocity product c(x) = C(q, x) x: c(q̇) − C(q, q̇) δ = c(q̇ − δ/2) − c(δ/2), so two rnea
    # calls, the second without gravity, into tau and the row CORIOLIS_DELTA that vsmrc_torque subtracts.
    half, reduced = law[w + W_HALF], law[w + W_REDUCED]
    for j in range(n):
        half[j] = 0.5 * law[DELTA_QD, j]
        reduced[j] = qd[j] - half[j]
    rnea_placed(model, scratch, q, reduced, ts[JOINT_ACC], tau)  # at the placements kinematics left above
    rnea_placed(model_without_gravity, scratch, q, half, zeros, law[CORIOLIS_DELTA])
    vsmrc_torque(tau, ts, law, force)


@njit(cache=True)
def vsmrc_torque(tau, ts, law, force):
    """τ = rnea − Ĉ(q̇ − q̇_eq) − τ̂_f + J_pᵀf + J_rᵀ(−D s_s + E τ_fs + K τ_df) in place (FsmhicController.step
    after its rnea; J Theorem 3.1 in joint space)."""
    for j in range(tau.shape[0]):
        tau[j] = tau[j] - law[CORIOLIS_DELTA, j]
    task_torque(tau, ts, force)
    jacobian_transpose_wrench(ts, law[EXTRA], tau)

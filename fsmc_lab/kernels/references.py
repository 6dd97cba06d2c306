"""Reference kernels: every task's desired signals per control sample.

The compiled twins of the tasks' ``update_reference`` (the readable reference; models in ``docs/tasks.md``):

- :func:`plane_reference` — :meth:`fsmc_lab.core.tasks.plane.PlaneTask.update_reference` (M99 §5: cycloidal force
  ramp-hold-release, one rest-to-rest circle, implicit force control x_d1 = x_c1 + f_d/k̂_e, M99 §2);
- :func:`circle_reference` — :meth:`fsmc_lab.core.tasks.circle.CircleTask.update_reference` (HF95 §5:
  f_d = F(1 − e^(−t/τ_f)), the circle with its ``jump`` or ``ramp`` start);
- :func:`tilted_plane_reference` — :meth:`fsmc_lab.core.tasks.tilted_plane.TiltedPlaneTask.update_reference`
  (J §IV: constant F_d, the circle on the tilted plane after ``circle_start`` with a cycloidal speed ramp);
- :func:`ellipse_reference` — :meth:`fsmc_lab.core.tasks.ellipse.EllipseTask.update_reference` (HF96 §2,
  eqs. (4)–(12): moving frame from the measured force, contact point x_s = x_p − f/k̂_e, x_pd =
  x_s + e_t + (f_d/k̂_e) n1 on the virtual contour of the lap, recording of the contact points by polar
  angle). The least-squares fit of the next lap's contour stays in Python (once per lap).

The reference's arrays live in one float array per run (:class:`PackedReference`): ``[frame (3 × 3, row
major) | x_pd | ẋ_pd | ẍ_pd | surface point | the task's settings ...]``. :meth:`PackedReference.work_for`
rebinds ``ref.frame``, ``ref.position``, ``ref.velocity``, ``ref.acceleration`` and ``ref.surface_point`` to
views of it once (values kept), so a kernel call passes one array for all of them and the controllers and
the log read the same numpy arrays as before. The scalars (f_d, ḟ_d, lap, phase) are returned and set by
the caller.

Bit for bit with the reference on this machine: the scalar arithmetic is the reference's, operation by
operation (the reference's ``x ** 2`` is libm's ``pow``, not ``x * x``: :func:`python_square`; a parameter's
square is precomputed in Python), numpy's ``a @ b`` of two 3-vectors is OpenBLAS's ``ddot``, which on FMA CPUs
sums ``fma(a₂, b₂, fma(a₁, b₁, a₀b₀))`` (:func:`dot3` does the same), and ``np.sum`` of a Fourier series'
terms is numpy's pairwise summation (:func:`numpy_sum`). A BLAS whose ``ddot`` does not fuse makes the dot
products differ in the last bit.
"""

from __future__ import annotations

import math

from numba import njit
from numba.core import types
from numba.extending import intrinsic

#: Offsets of the reference block in a packed work array, then where the task's settings start.
FRAME, POSITION, VELOCITY, ACCELERATION, SURFACE_POINT, SETTINGS = 0, 9, 12, 15, 18, 21
TWO_PI = 2.0 * math.pi

# ---------------------------------------------------------------------------------------------------- packing


# ---------------------------------------------------------------------------------------------------- arithmetic


@intrinsic
def fused_multiply_add(typingctx, a, b, c):
    """a·b + c rounded once (LLVM's ``fma``)."""
    signature = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, sig, args):
        return builder.fma(*args)

    return signature, codegen


@njit(cache=True)
def dot3(a, b):
    """numpy's ``a @ b`` of two 3-vectors: OpenBLAS's ``ddot``, fma(a₂, b₂, fma(a₁, b₁, a₀b₀)) on FMA CPUs."""
    return fused_multiply_add(a[2], b[2], fused_multiply_add(a[1], b[1], a[0] * b[0]))


@njit(cache=True)
def numpy_sum(values, n):
    """``np.sum(values[:n])`` in numpy's order: below 8 terms one by one, else 8 partial sums combined pairwise
    and the rest one by one (numpy's pairwise summation for fewer than 128 terms)."""
    if n < 8:
        total = 0.0
        for i in range(n):
            total += values[i]
        return total
    r0, r1, r2, r3 = values[0], values[1], values[2], values[3]
    r4, r5, r6, r7 = values[4], values[5], values[6], values[7]
    i = 8
    while i + 8 <= n:
        r0 += values[i]
        r1 += values[i + 1]
        r2 += values[i + 2]
        r3 += values[i + 3]
        r4 += values[i + 4]
        r5 += values[i + 5]
        r6 += values[i + 6]
        r7 += values[i + 7]
        i += 8
    total = 0.0 + (((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7)))
    while i < n:
        total += values[i]
        i += 1
    return total


@njit(cache=True)
def python_square(x):
    """``x ** 2`` as CPython computes it: libm's pow(x, 2.0), which differs from x·x in the last bit for ~0.1 %
    of x here. The exponent is written 2 + 0·x so LLVM cannot rewrite pow(x, 2) as x·x (numba's ``x ** 2``)."""
    if math.isinf(x):
        return x * x
    return math.pow(x, 2.0 + 0.0 * x)


@njit(cache=True)
def cycloid(tau):
    """s(τ) = τ − sin(2πτ)/2π on [0, 1] and its τ-derivatives (:func:`fsmc_lab.core.tasks.base.cycloid`)."""
    if tau <= 0.0:
        return 0.0, 0.0, 0.0
    if tau >= 1.0:
        return 1.0, 0.0, 0.0
    w = TWO_PI
    return tau - math.sin(w * tau) / w, 1.0 - math.cos(w * tau), w * math.sin(w * tau)


@njit(cache=True)
def implicit_force_target(ref, point, velocity, acceleration, n1, depth, rate, accel_n):
    """x_pd = point + depth n1, ẋ_pd = velocity + rate n1, ẍ_pd = acceleration + accel_n n1, written into the
    reference block (implicit force control, M99 §2: the normal coordinate is the surface + f_d/k̂_e)."""
    for i in range(3):
        ref[POSITION + i] = point[i] + depth * n1[i]
        ref[VELOCITY + i] = velocity[i] + rate * n1[i]
        ref[ACCELERATION + i] = acceleration[i] + accel_n * n1[i]


# ---------------------------------------------------------------------------------------------------- plane (M99)

#: Settings of :func:`plane_reference` (offsets after ``SETTINGS``).
(PLANE_FORCE_PEAK, PLANE_FORCE_RISE, PLANE_RELEASE_START, PLANE_RELEASE, PLANE_RISE_SQUARED, PLANE_RELEASE_SQUARED,
 PLANE_CENTER_Y, PLANE_CENTER_Z, PLANE_RADIUS, PLANE_DURATION, PLANE_DURATION_SQUARED) = range(11)


@njit(cache=True)
def force_ramp_hold_release(t, peak, rise, release_start, release, rise_squared, release_squared):
    """f_d, ḟ_d, f̈_d: 0 → peak over [0, rise], hold, → 0 over [release_start, +release]
    (:func:`fsmc_lab.core.tasks.base.force_ramp_hold_release`; M99 §5)."""
    if t < rise:
        s, ds, dds = cycloid(t / rise)
        return peak * s, peak * ds / rise, peak * dds / rise_squared
    if t < release_start:
        return peak, 0.0, 0.0
    s, ds, dds = cycloid((t - release_start) / release)
    return peak * (1.0 - s), -peak * ds / release, -peak * dds / release_squared


@njit(cache=True)
def plane_reference(work, t, ke_nominal):
    """M99 §5 plane task at t (:meth:`fsmc_lab.core.tasks.plane.PlaneTask.update_reference`): the rest-to-rest
    circle in (y, z), x_d1 = x_c1 + f_d/k̂_e. Writes the reference block; returns (f_d, ḟ_d, lap 0, phase)."""
    p = work[SETTINGS:]
    f_d, df_d, ddf_d = force_ramp_hold_release(t, p[PLANE_FORCE_PEAK], p[PLANE_FORCE_RISE], p[PLANE_RELEASE_START],
                                               p[PLANE_RELEASE], p[PLANE_RISE_SQUARED], p[PLANE_RELEASE_SQUARED])
    duration = p[PLANE_DURATION]
    s, ds, dds = cycloid(t / duration)
    theta = 2 * math.pi * s
    dtheta = 2 * math.pi * ds / duration
    ddtheta = 2 * math.pi * dds / p[PLANE_DURATION_SQUARED]
    c, sn = math.cos(theta), math.sin(theta)
    r = p[PLANE_RADIUS]
    inv_ke = 1.0 / ke_nominal
    work[POSITION] = work[SURFACE_POINT] + f_d * inv_ke
    work[POSITION + 1] = p[PLANE_CENTER_Y] + r * c
    work[POSITION + 2] = p[PLANE_CENTER_Z] + r * sn
    work[VELOCITY] = df_d * inv_ke
    work[VELOCITY + 1] = -r * sn * dtheta
    work[VELOCITY + 2] = r * c * dtheta
    work[ACCELERATION] = ddf_d * inv_ke
    dtheta_squared = python_square(dtheta)
    work[ACCELERATION + 1] = -r * c * dtheta_squared - r * sn * ddtheta
    work[ACCELERATION + 2] = -r * sn * dtheta_squared + r * c * ddtheta
    return f_d, df_d, 0, min(t / duration, 1.0)


# ---------------------------------------------------------------------------------------------------- circle (HF95)

#: Settings of :func:`circle_reference`.
(CIRCLE_RAMP, CIRCLE_RAMP_TIME, CIRCLE_PERIOD, CIRCLE_RADIUS, CIRCLE_CENTER, CIRCLE_FORCE_FINAL,
 CIRCLE_FORCE_TIME_CONSTANT) = 0, 1, 2, 3, 4, 7, 8


@njit(cache=True)
def circle_angle(p, t):
    """θ, θ̇, θ̈ of the HF95 circle: θ = ωt (``jump``) or the cycloidal speed ramp θ̇ = ω S(t/T_r) then
    θ = ω(t − T_r/2) (``ramp``) (:meth:`fsmc_lab.core.tasks.circle.CircleTask.angle`)."""
    omega = 2.0 * math.pi / p[CIRCLE_PERIOD]
    ramp, ramp_time = p[CIRCLE_RAMP] != 0.0, p[CIRCLE_RAMP_TIME]
    if not ramp or t >= ramp_time:
        offset = 0.5 * ramp_time if ramp else 0.0
        return omega * (max(t, 0.0) - offset), (omega if t >= 0.0 else 0.0), 0.0
    if t <= 0.0:
        return 0.0, 0.0, 0.0
    w = TWO_PI
    tau = t / ramp_time
    theta = omega * ramp_time * (0.5 * tau * tau + (math.cos(w * tau) - 1.0) / (w * w))
    dtheta = omega * (tau - math.sin(w * tau) / w)
    ddtheta = omega * (1.0 - math.cos(w * tau)) / ramp_time
    return theta, dtheta, ddtheta


@njit(cache=True)
def circle_reference(work, t, ke_nominal):
    """HF95 §5 circle task at t (:meth:`fsmc_lab.core.tasks.circle.CircleTask.update_reference`): the circle, its
    normal coordinate moved to the nominal surface + f_d/k̂_e, f_d = F(1 − e^(−t/τ_f)). Writes the reference
    block; returns (f_d, ḟ_d, lap, phase)."""
    p = work[SETTINGS:]
    tau_f, final = p[CIRCLE_FORCE_TIME_CONSTANT], p[CIRCLE_FORCE_FINAL]
    decay = math.exp(-max(t, 0.0) / tau_f)
    rate = final / tau_f
    f_d, df_d, ddf_d = final * (1.0 - decay), rate * decay, -rate / tau_f * decay
    theta, dtheta, ddtheta = circle_angle(p, t)
    c, s = math.cos(theta), math.sin(theta)
    r = p[CIRCLE_RADIUS]
    cx, cy, cz = p[CIRCLE_CENTER], p[CIRCLE_CENTER + 1], p[CIRCLE_CENTER + 2]
    point = (cx + r * c, cy + r * s, cz)
    velocity = (-r * s * dtheta, r * c * dtheta, 0.0)
    dtheta_squared = python_square(dtheta)
    acceleration = (-r * c * dtheta_squared - r * s * ddtheta, -r * s * dtheta_squared + r * c * ddtheta, 0.0)
    frame = work[FRAME:POSITION].reshape((3, 3))
    n1 = (frame[0, 0], frame[1, 0], frame[2, 0])
    inv_ke = 1.0 / ke_nominal
    offset = (point[0] - work[SURFACE_POINT], point[1] - work[SURFACE_POINT + 1], point[2] - work[SURFACE_POINT + 2])
    normal_shift = f_d * inv_ke - dot3(n1, offset)
    implicit_force_target(work, point, velocity, acceleration, n1, normal_shift, df_d * inv_ke, ddf_d * inv_ke)
    laps = t / p[CIRCLE_PERIOD]
    lap = int(math.floor(laps + 1e-12))
    return f_d, df_d, lap, laps - lap


# ---------------------------------------------------------------------------------------------------- tilted plane (J)

#: Settings of :func:`tilted_plane_reference`: the circle's timing, radius, centre, the constant frame's n2, n3
#: and the plane's normal n1, F_d.
(TILTED_START, TILTED_RAMP, TILTED_OMEGA, TILTED_RADIUS, TILTED_CENTER, TILTED_N2, TILTED_N3, TILTED_NORMAL,
 TILTED_FORCE) = 0, 1, 2, 3, 4, 7, 10, 13, 16


@njit(cache=True)
def tilted_plane_angle(p, t):
    """φ, φ̇, φ̈ of J's circle: 0 until ``circle_start``, then the cycloidal speed ramp to ω over T_r, then
    φ = ω(t − t_c − T_r/2) (:meth:`fsmc_lab.core.tasks.tilted_plane.TiltedPlaneTask.angle_at`)."""
    tau = t - p[TILTED_START]
    if tau <= 0.0:
        return 0.0, 0.0, 0.0
    w, ramp = p[TILTED_OMEGA], p[TILTED_RAMP]
    if tau >= ramp:
        return w * (tau - 0.5 * ramp), w, 0.0
    x = tau / ramp
    two_pi = TWO_PI
    s, ds, _ = cycloid(x)
    phi = w * ramp * (0.5 * x * x + (math.cos(two_pi * x) - 1.0) / (two_pi * two_pi))
    return phi, w * s, w * ds / ramp


@njit(cache=True)
def tilted_plane_reference(work, t, ke_nominal):
    """J §IV tilted-plane task at t (:meth:`fsmc_lab.core.tasks.tilted_plane.TiltedPlaneTask.update_reference`):
    the circle c + r(cos φ n2 + sin φ n3) moved to the nominal plane + F_d/k̂_e along n1. Writes the
    reference block; returns (F_d, 0, lap, phase)."""
    p = work[SETTINGS:]
    phi, dphi, ddphi = tilted_plane_angle(p, t)
    c, s, r = math.cos(phi), math.sin(phi), p[TILTED_RADIUS]
    n2, n3 = p[TILTED_N2:TILTED_N2 + 3], p[TILTED_N3:TILTED_N3 + 3]
    normal, center = p[TILTED_NORMAL:TILTED_NORMAL + 3], p[TILTED_CENTER:TILTED_CENTER + 3]
    force = p[TILTED_FORCE]
    surface = work[SURFACE_POINT:SETTINGS]
    offset = (surface[0] - center[0], surface[1] - center[1], surface[2] - center[2])
    depth = dot3(normal, offset) + force / ke_nominal
    for i in range(3):
        radial, tangent = c * n2[i] + s * n3[i], -s * n2[i] + c * n3[i]
        work[POSITION + i] = (center[i] + r * radial) + depth * normal[i]
        work[VELOCITY + i] = r * dphi * tangent
        work[ACCELERATION + i] = r * ddphi * tangent - r * dphi * dphi * radial
    return force, 0.0, int(phi // (2.0 * math.pi)), (phi / (2.0 * math.pi)) % 1.0


# ---------------------------------------------------------------------------------------------------- ellipse (HF96)

#: Settings of :func:`ellipse_reference`: ω, z_0, A, F, F_s, τ_f, the force threshold, the nominal centre, then
#: the lap's virtual contour (storage kind, harmonics H, Fourier coefficients of r(θ) or of X(ψ) and Y(ψ), each
#: [a_0, a_1, b_1, …]) and scratch space for the series' terms.
(ELLIPSE_OMEGA, ELLIPSE_Z0, ELLIPSE_AMPLITUDE, ELLIPSE_FORCE_FINAL, ELLIPSE_FORCE_STEP, ELLIPSE_FORCE_TIME_CONSTANT,
 ELLIPSE_THRESHOLD, ELLIPSE_CENTER, CONTOUR_KIND, CONTOUR_HARMONICS, CONTOUR) = 0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11
POLAR, PHASE = 0, 1
#: Largest harmonics of a contour (the task's schema allows 0–40).
MAX_HARMONICS = 40
SERIES_WIDTH = 2 * MAX_HARMONICS + 1
SCRATCH = CONTOUR + 2 * SERIES_WIDTH
ELLIPSE_SETTINGS_WIDTH = SCRATCH + 3 * MAX_HARMONICS
#: Columns of the recorded contact points: t, x_s (3), unwrapped polar angle φ about the nominal centre.
RECORD_T, RECORD_X, RECORD_PHI, RECORD_WIDTH = 0, 1, 4, 5


@njit(cache=True)
def fourier_series(coefficients, harmonics, theta, terms):
    """f, f′, f″ of f(θ) = a_0 + Σ_h (a_h cos hθ + b_h sin hθ) (:meth:`fsmc_lab.core.tasks.ellipse.FourierSeries.__call__`,
    its sums in numpy's order); ``terms`` (3, ≥ H) is scratch."""
    if harmonics == 0:
        return coefficients[0], 0.0, 0.0
    for k in range(harmonics):
        h = float(k + 1)
        a, b = coefficients[1 + 2 * k], coefficients[2 + 2 * k]
        c, s = math.cos(h * theta), math.sin(h * theta)
        ac, bs = a * c, b * s
        terms[0, k] = ac + bs
        terms[1, k] = h * (b * c - a * s)
        terms[2, k] = h * h * (ac + bs)
    return (coefficients[0] + numpy_sum(terms[0], harmonics), numpy_sum(terms[1], harmonics),
            -numpy_sum(terms[2], harmonics))


@njit(cache=True)
def virtual_contour(p, t, terms):
    """x̂(t), ẋ̂, ẍ̂ of the lap's virtual contour with the nominal height z_0 + A(1 − cos θ), θ = ωt
    (:meth:`fsmc_lab.core.tasks.ellipse.EllipseTask.virtual`; polar P = c + r(θ)(cos θ, sin θ) or phase
    P = c + (X(ψ), Y(ψ)), docs/tasks.md#ellipse)."""
    w = p[ELLIPSE_OMEGA]
    theta = w * t
    harmonics = int(p[CONTOUR_HARMONICS])
    cx, cy = p[ELLIPSE_CENTER], p[ELLIPSE_CENTER + 1]
    if p[CONTOUR_KIND] == POLAR:
        r, dr, ddr = fourier_series(p[CONTOUR:], harmonics, theta, terms)
        c, s = math.cos(theta), math.sin(theta)
        x, y = cx + r * c, cy + r * s
        dx, dy = dr * c - r * s, dr * s + r * c
        ddx, ddy = (ddr - r) * c - 2.0 * dr * s, (ddr - r) * s + 2.0 * dr * c
    else:
        x, dx, ddx = fourier_series(p[CONTOUR:], harmonics, theta, terms)
        y, dy, ddy = fourier_series(p[CONTOUR + SERIES_WIDTH:], harmonics, theta, terms)
        x, y = cx + x, cy + y
    amplitude = p[ELLIPSE_AMPLITUDE]
    z, dz, ddz = p[ELLIPSE_Z0] + amplitude * (1.0 - math.cos(theta)), amplitude * math.sin(theta), \
        amplitude * math.cos(theta)
    ww = w * w
    return (x, y, z), (w * dx, w * dy, w * dz), (ww * ddx, ww * ddy, ww * ddz)


@njit(cache=True)
def record_contact_point(p, t, x_s, records, n_records, phi_raw):
    """Append (t, x_s, φ) to the recorded contact points, φ the polar angle about the nominal centre unwrapped
    against the previous point (:meth:`fsmc_lab.core.tasks.ellipse.EllipseTask._record`). Returns the new count
    and the raw (wrapped) angle."""
    raw = math.atan2(x_s[1] - p[ELLIPSE_CENTER + 1], x_s[0] - p[ELLIPSE_CENTER])
    if n_records > 0:
        step = (raw - phi_raw + math.pi) % (2.0 * math.pi) - math.pi
        phi = records[n_records - 1, RECORD_PHI] + step
    else:
        phi = raw
    records[n_records, RECORD_T] = t
    for i in range(3):
        records[n_records, RECORD_X + i] = x_s[i]
    records[n_records, RECORD_PHI] = phi
    return n_records + 1, raw


@njit(cache=True)
def ellipse_reference(work, t, ke_nominal, tool_position, measured_force, records, n_records, phi_raw):
    """HF96 contour tracking at one measured sample (:meth:`fsmc_lab.core.tasks.ellipse.EllipseTask.update_reference`
    with a measurement; HF96 eqs. (4)–(12), docs/tasks.md#ellipse).

    n1 = f/‖f‖ when ‖f‖ > threshold (then x_s is recorded), else the last n1; x_s = x_p − f/k̂_e;
    e_t = e_v − (e_v·n1) n1 with e_v = x̂ − x_s; x_pd = x_s + e_t + (f_d/k̂_e) n1, ẋ_pd = (I − n1n1ᵀ) x̂̇ +
    (ḟ_d/k̂_e) n1, ẍ_pd = x̂̈ + (f̈_d/k̂_e) n1; n2 = the normalized tangential x̂̇ (else the last n2 made
    orthogonal to n1), n3 = n1 × n2; surface point = x̂. ``records`` must have a free row.
    Returns (f_d, ḟ_d, the new record count, the last raw polar angle).
    """
    p = work[SETTINGS:]
    frame = work[FRAME:POSITION].reshape((3, 3))
    tau = p[ELLIPSE_FORCE_TIME_CONSTANT]
    decay = p[ELLIPSE_FORCE_STEP] * math.exp(-max(t, 0.0) / tau)
    f_d, df_d, ddf_d = p[ELLIPSE_FORCE_FINAL] - decay, decay / tau, -decay / (tau * tau)
    inv_ke = 1.0 / ke_nominal
    x_hat, v_hat, a_hat = virtual_contour(p, t, work[SETTINGS + SCRATCH:].reshape((3, MAX_HARMONICS)))
    f = measured_force
    f_n = math.sqrt(dot3(f, f))
    x_s = (tool_position[0] - f[0] * inv_ke, tool_position[1] - f[1] * inv_ke, tool_position[2] - f[2] * inv_ke)
    if f_n > p[ELLIPSE_THRESHOLD]:
        n1 = (f[0] / f_n, f[1] / f_n, f[2] / f_n)
        n_records, phi_raw = record_contact_point(p, t, x_s, records, n_records, phi_raw)
    else:
        n1 = (frame[0, 0], frame[1, 0], frame[2, 0])
    e_v = (x_hat[0] - x_s[0], x_hat[1] - x_s[1], x_hat[2] - x_s[2])
    e_vn = dot3(e_v, n1)
    v_n = dot3(v_hat, n1)
    v_t = (v_hat[0] - v_n * n1[0], v_hat[1] - v_n * n1[1], v_hat[2] - v_n * n1[2])
    for i in range(3):
        e_t = e_v[i] - e_vn * n1[i]
        work[POSITION + i] = x_s[i] + e_t + f_d * inv_ke * n1[i]
        work[VELOCITY + i] = v_t[i] + df_d * inv_ke * n1[i]
        work[ACCELERATION + i] = a_hat[i] + ddf_d * inv_ke * n1[i]
    speed = math.sqrt(dot3(v_t, v_t))
    if speed > 1e-9:
        n2 = (v_t[0] / speed, v_t[1] / speed, v_t[2] / speed)
    else:
        last = (frame[0, 1], frame[1, 1], frame[2, 1])
        last_n = dot3(last, n1)
        n2 = (last[0] - last_n * n1[0], last[1] - last_n * n1[1], last[2] - last_n * n1[2])
    norm = math.sqrt(dot3(n2, n2))
    n2 = (n2[0] / norm, n2[1] / norm, n2[2] / norm)
    n3 = (n1[1] * n2[2] - n1[2] * n2[1], n1[2] * n2[0] - n1[0] * n2[2], n1[0] * n2[1] - n1[1] * n2[0])
    for i in range(3):
        frame[i, 0], frame[i, 1], frame[i, 2] = n1[i], n2[i], n3[i]
        work[SURFACE_POINT + i] = x_hat[i]
    return f_d, df_d, n_records, phi_raw

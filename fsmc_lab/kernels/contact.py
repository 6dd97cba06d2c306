"""Contact kernels: penetration of every surface and the penalty force with Coulomb friction.

The compiled twins of :mod:`fsmc_lab.core.contact` (the reference; the model is described in
``docs/contact.md``): δ and the inward normal n1 of a plane (any orientation, so the tilted plane too) and of
the elliptic cylinder with its exact closest point, then f_n = k_e δ + b_e δ̇ (> 0 only in contact) and
F_env = −f_n n1 − μ f_n v_t/√(‖v_t‖² + v_ε²).

A surface is packed in one float array (:func:`pack_surface`) so a stage passes one argument:
``[kind, k_e, b_e, μ, v_ε, geometry...]`` with kind 0 = plane (geometry n1, n1·point) and 1 = elliptic
cylinder (geometry c_x, c_y, a, b, cos θ, sin θ, z_min, z_max).

Same arithmetic as the reference, operation by operation, except the 3-vector dot products (numpy's go
through BLAS, which may fuse and reorder) and ``hypot`` (numba's and CPython's differ in the last bit for
~0.2 % of inputs): the kernels agree with :mod:`fsmc_lab.core.contact` to a few ulps, not bit for bit.
"""

from __future__ import annotations

import math

from numba import njit

PLANE, ELLIPTIC_CYLINDER = 0, 1
#: Offsets in a packed surface.
KIND, STIFFNESS, DAMPING, FRICTION, SMOOTHING, GEOMETRY = 0, 1, 2, 3, 4, 5
SURFACE_WIDTH = GEOMETRY + 8


@njit(cache=True)
def plane_penetration(surface, p, n1):
    """δ = n1·p − n1·p₀ of :meth:`fsmc_lab.core.contact.Plane.penetration`; writes n1."""
    g = GEOMETRY
    n1[0], n1[1], n1[2] = surface[g], surface[g + 1], surface[g + 2]
    return n1[0] * p[0] + n1[1] * p[1] + n1[2] * p[2] - surface[g + 3]


@njit(cache=True)
def ellipse_root(n0, d, z1, g):
    """Root σ > 0 of F(σ) = (n0/(σ + d))² + (z1/σ)² − 1: safeguarded Newton
    (:meth:`fsmc_lab.core.contact.EllipticCylinder._root`, Eberly 2013)."""
    lo = z1
    hi = 1.0 if g < 0.0 else math.hypot(n0, z1)
    sigma = min(max(1.0, lo), hi)
    step_old = hi - lo
    for _ in range(200):
        t0, t1 = n0 / (sigma + d), z1 / sigma
        f = t0 * t0 + t1 * t1 - 1.0
        if f > 0.0:
            lo = sigma
        elif f < 0.0:
            hi = sigma
        else:
            return sigma
        df = -2.0 * (t0 * t0 / (sigma + d) + t1 * t1 / sigma)
        new = sigma - f / df
        if not (lo < new < hi and abs(new - sigma) <= 0.5 * step_old):
            new = math.sqrt(lo) * math.sqrt(hi) if hi > 4.0 * lo else 0.5 * (lo + hi)
        step_old = abs(new - sigma)
        sigma = new
        if step_old <= 2e-16 * sigma or hi - lo <= 2e-16 * hi:
            return sigma
    return sigma


@njit(cache=True)
def ellipse_closest_point(a, b, u, v):
    """Closest point of the ellipse (a cos t, b sin t) to local (u, v), inside or outside
    (:meth:`fsmc_lab.core.contact.EllipticCylinder._closest_point_local`, Eberly 2013)."""
    swap = a < b
    e0, e1 = (b, a) if swap else (a, b)
    y0, y1 = (abs(v), abs(u)) if swap else (abs(u), abs(v))
    if y1 > 1e-100 * e1:
        if y0 > 1e-100 * e0:
            z0, z1 = y0 / e0, y1 / e1
            g = z0 * z0 + z1 * z1 - 1.0
            if g != 0.0:
                r0 = (e0 / e1) ** 2
                d = (e0 - e1) * (e0 + e1) / (e1 * e1)
                sigma = ellipse_root(r0 * z0, d, z1, g)
                x0, x1 = r0 * y0 / (sigma + d), y1 / sigma
            else:
                x0, x1 = y0, y1
        else:
            x0, x1 = 0.0, e1
    else:
        numer, denom = e0 * y0, e0 * e0 - e1 * e1
        if numer < denom:
            ratio = numer / denom
            x0, x1 = e0 * ratio, e1 * math.sqrt(max(1.0 - ratio * ratio, 0.0))
        else:
            x0, x1 = e0, 0.0
    if swap:
        x0, x1 = x1, x0
    return math.copysign(x0, u), math.copysign(x1, v)


@njit(cache=True)
def elliptic_cylinder_penetration(surface, p, n1):
    """δ (closest-point distance, positive inside) of :meth:`fsmc_lab.core.contact.EllipticCylinder.penetration`;
    writes the inward normal n1 at the closest point."""
    g = GEOMETRY
    cx, cy, a, b, cos, sin = surface[g], surface[g + 1], surface[g + 2], surface[g + 3], surface[g + 4], \
        surface[g + 5]
    dx, dy = p[0] - cx, p[1] - cy
    u, v = cos * dx + sin * dy, -sin * dx + cos * dy
    px, py = ellipse_closest_point(a, b, u, v)
    t = math.atan2(py / b, px / a)
    ct, st = math.cos(t), math.sin(t)
    px, py = a * ct, b * st
    nx, ny = b * ct, a * st
    norm = math.hypot(nx, ny)
    nx, ny = nx / norm, ny / norm
    inside = (u / a) ** 2 + (v / b) ** 2 < 1.0
    distance = math.hypot(u - px, v - py)
    depth = distance if inside else -distance
    if not (surface[g + 6] <= p[2] <= surface[g + 7]):
        depth = min(depth, -1.0)
    n1[0] = -(cos * nx - sin * ny)
    n1[1] = -(sin * nx + cos * ny)
    n1[2] = 0.0
    return depth


@njit(cache=True)
def penalty_force(surface, depth, n1, v, force):
    """F_env on the robot and f_n (:meth:`fsmc_lab.core.contact.ContactModel.force`): f_n = k_e δ + b_e n1·v when
    δ > 0 and positive, F_env = −f_n n1 − μ f_n v_t/√(‖v_t‖² + v_ε²). Writes ``force`` (zero out of
    contact) and returns f_n (0 out of contact)."""
    force[0], force[1], force[2] = 0.0, 0.0, 0.0
    if depth <= 0.0:
        return 0.0
    v_n = n1[0] * v[0] + n1[1] * v[1] + n1[2] * v[2]
    f_n = surface[STIFFNESS] * depth + surface[DAMPING] * v_n
    if f_n <= 0.0:
        return 0.0
    for i in range(3):
        force[i] = -f_n * n1[i]
    mu = surface[FRICTION]
    if mu > 0.0:
        t0, t1, t2 = v[0] - v_n * n1[0], v[1] - v_n * n1[1], v[2] - v_n * n1[2]
        speed = math.sqrt(t0 * t0 + t1 * t1 + t2 * t2 + surface[SMOOTHING] ** 2)
        scale = mu * f_n / speed
        force[0] -= scale * t0
        force[1] -= scale * t1
        force[2] -= scale * t2
    return f_n


@njit(cache=True)
def contact_force(surface, p, v, n1, force):
    """Penetration of the packed surface at tool point ``p`` and the contact force at tool velocity ``v``.

    Writes n1 and F_env; returns (f_n, δ)."""
    if surface[KIND] == PLANE:
        depth = plane_penetration(surface, p, n1)
    else:
        depth = elliptic_cylinder_penetration(surface, p, n1)
    return penalty_force(surface, depth, n1, v, force), depth


@njit(cache=True)
def contour_offsets(surface, xy, out):
    """Each horizontal point (x, y) of ``xy`` (N × 2) as its local offset (u − a cos t, v − b sin t) from its
    closest ellipse point into ``out`` (N × 2): :meth:`fsmc_lab.core.contact.EllipticCylinder.distance_to_contour`
    before its ``math.hypot`` (Python's is correctly rounded, libm's is not: the caller takes it, bit for bit)."""
    g = GEOMETRY
    cx, cy, a, b, cos, sin = surface[g], surface[g + 1], surface[g + 2], surface[g + 3], surface[g + 4], \
        surface[g + 5]
    for k in range(xy.shape[0]):
        dx, dy = xy[k, 0] - cx, xy[k, 1] - cy
        u, v = cos * dx + sin * dy, -sin * dx + cos * dy
        px, py = ellipse_closest_point(a, b, u, v)
        t = math.atan2(py / b, px / a)
        out[k, 0], out[k, 1] = u - a * math.cos(t), v - b * math.sin(t)

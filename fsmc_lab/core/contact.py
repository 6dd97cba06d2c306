"""Contact environment: surfaces, penalty normal force with Coulomb friction, and the force sensor.

docs/contact.md. The normal n1 points **into** the surface (the direction the tool pushes). Penetration δ is
the depth of the tool point inside the surface along n1; the normal force the tool exerts is
f_n = max(k_e δ + b_e δ̇, 0) for δ > 0 and 0 otherwise (contact can be lost and regained). The surface
pushes back on the robot with F_env = −f_n n1 − μ f_n v_t/‖v_t‖ (friction smoothed near v_t = 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


class Plane:
    """Plane through ``point`` with unit normal ``normal`` pointing into the material.

    Examples
    --------
    >>> plane = Plane(point=(0.3, 0.0, 0.0), normal=(1.0, 0.0, 0.0))
    >>> plane.penetration(np.array([0.301, 0.0, 0.0]))[0]
    0.001...
    """

    def __init__(self, point, normal) -> None:
        self.point = np.asarray(point, dtype=float)
        n = np.asarray(normal, dtype=float)
        self.normal = n / np.linalg.norm(n)
        self.offset = float(self.normal @ self.point)

    def penetration(self, p: np.ndarray) -> tuple[float, np.ndarray]:
        """(δ, n1): signed depth (positive inside) and the inward unit normal at the closest point."""
        return float(self.normal @ p) - self.offset, self.normal

    def closest_point(self, p: np.ndarray) -> np.ndarray:
        """Projection of ``p`` on the undeformed surface."""
        depth, n = self.penetration(p)
        return p - depth * n

    @classmethod
    def rotated_about_y(cls, point, angle_rad: float) -> Plane:
        """Horizontal plane (material below, n1 = −z) tilted about the world y axis by ``angle_rad``.

        J's tilted surface: n1 = Ry(θ)(0, 0, −1) = (−sin θ, 0, −cos θ).
        """
        return cls(point, (-math.sin(angle_rad), 0.0, -math.cos(angle_rad)))


class EllipticCylinder:
    """Elliptic cylinder with vertical axis: centre (c_x, c_y), semi-axes a (along x, rotated by
    ``angle_rad`` about z) and b, spanning z in ``z_range``. The tool is outside and pushes in.

    Penetration is the exact closest-point distance to the ellipse in the horizontal plane (global
    closest point, inside and outside), positive inside; n1 is the inward normal at the closest point.
    Outside the height range there is no contact.
    """

    def __init__(self, center, semi_axes, z_range, angle_rad: float = 0.0) -> None:
        self.center = np.asarray(center, dtype=float)[:2]
        self.a, self.b = (float(v) for v in semi_axes)
        if not (self.a > 0 and self.b > 0):
            raise ValueError("semi_axes must be positive")
        self.z_range = (float(z_range[0]), float(z_range[1]))
        self.angle = float(angle_rad)
        self.cos_angle, self.sin_angle = math.cos(self.angle), math.sin(self.angle)

    def _local(self, p: np.ndarray) -> tuple[float, float]:
        dx, dy = p[0] - self.center[0], p[1] - self.center[1]
        return self.cos_angle * dx + self.sin_angle * dy, -self.sin_angle * dx + self.cos_angle * dy

    def closest_parameter(self, u: float, v: float) -> float:
        """Angle t of the ellipse point (a cos t, b sin t) closest to local (u, v) (global minimum)."""
        px, py = self._closest_point_local(u, v)
        return math.atan2(py / self.b, px / self.a)

    def _closest_point_local(self, u: float, v: float) -> tuple[float, float]:
        """Closest ellipse point to local (u, v), inside or outside (after Eberly, "Distance from a point
        to an ellipse, an ellipsoid, or a hyperellipsoid", 2013).

        Reflected into the first quadrant with the major semi-axis e0 first, the closest point is
        x = (r0 y0/(σ + d), y1/σ) with z = y/e, r0 = (e0/e1)², d = r0 − 1 and σ > 0 the unique root of
        the decreasing convex F(σ) = (r0 z0/(σ + d))² + (z1/σ)² − 1 (σ = 1 on the ellipse). Solving for σ
        rather than s = σ − 1 keeps x1 = y1/σ accurate near the major axis inside the ellipse, where
        σ → 0. (A Newton iteration on the angle from a radial guess converges to the wrong stationary
        point for many points inside the ellipse, by up to the whole semi-major axis.)
        """
        swap = self.a < self.b
        e0, e1 = (self.b, self.a) if swap else (self.a, self.b)
        y0, y1 = (abs(v), abs(u)) if swap else (abs(u), abs(v))
        # Below 1e-100 of a semi-axis a coordinate is taken as 0: the closest point is continuous there
        # and the root σ would underflow.
        if y1 > 1e-100 * e1:
            if y0 > 1e-100 * e0:
                z0, z1 = y0 / e0, y1 / e1
                g = z0 * z0 + z1 * z1 - 1.0
                if g != 0.0:
                    r0 = (e0 / e1) ** 2
                    d = (e0 - e1) * (e0 + e1) / (e1 * e1)
                    sigma = self._root(r0 * z0, d, z1, g)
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
        x0, x1 = (x1, x0) if swap else (x0, x1)
        return math.copysign(x0, u), math.copysign(x1, v)

    @staticmethod
    def _root(n0: float, d: float, z1: float, g: float) -> float:
        """Root σ > 0 of F(σ) = (n0/(σ + d))² + (z1/σ)² − 1 (see :meth:`_closest_point_local`).

        Safeguarded Newton (Numerical Recipes' rtsafe): Newton steps while they stay in the bracket and
        at least halve the step, otherwise bisection, geometric while the bracket spans a factor > 4.
        """
        lo = z1  # F(lo) >= 0
        hi = 1.0 if g < 0.0 else math.hypot(n0, z1)  # F(hi) <= 0; F(1) = g
        sigma = min(max(1.0, lo), hi)  # the root is 1 on the ellipse: start there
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

    def penetration(self, p: np.ndarray) -> tuple[float, np.ndarray]:
        u, v = self._local(p)
        t = self.closest_parameter(u, v)
        ct, st = math.cos(t), math.sin(t)
        px, py = self.a * ct, self.b * st
        # Outward normal of the ellipse at t is (b cos t, a sin t), normalized.
        nx, ny = self.b * ct, self.a * st
        norm = math.hypot(nx, ny)
        nx, ny = nx / norm, ny / norm
        inside = (u / self.a) ** 2 + (v / self.b) ** 2 < 1.0
        distance = math.hypot(u - px, v - py)
        depth = distance if inside else -distance
        if not (self.z_range[0] <= p[2] <= self.z_range[1]):
            depth = min(depth, -1.0)
        # Inward normal in world axes.
        n1 = np.array([-(self.cos_angle * nx - self.sin_angle * ny), -(self.sin_angle * nx + self.cos_angle * ny), 0.0])
        return depth, n1

    def closest_point(self, p: np.ndarray) -> np.ndarray:
        u, v = self._local(p)
        t = self.closest_parameter(u, v)
        px, py = self.a * math.cos(t), self.b * math.sin(t)
        return np.array([self.center[0] + self.cos_angle * px - self.sin_angle * py,
                         self.center[1] + self.sin_angle * px + self.cos_angle * py, p[2]])

    def distance_to_contour(self, xy: np.ndarray) -> np.ndarray:
        """Horizontal closest-point distance of points (N, 2) to the ellipse (unsigned), m."""
        out = np.empty(len(xy))
        for k, (x, y) in enumerate(xy):
            u, v = self._local((x, y))
            t = self.closest_parameter(u, v)
            out[k] = math.hypot(u - self.a * math.cos(t), v - self.b * math.sin(t))
        return out


@dataclass
class ContactModel:
    """Penalty contact with Coulomb friction (docs/contact.md).

    surface : Plane or EllipticCylinder
        Geometry with ``penetration(p) -> (δ, n1)``.
    stiffness : float
        k_e, N/m (> 0).
    damping : float
        b_e, N s/m (≥ 0).
    friction_coefficient : float
        μ (≥ 0).
    friction_smoothing : float
        v_ε of the smoothed direction v_t/√(‖v_t‖² + v_ε²), m/s.
    """

    surface: object
    stiffness: float
    damping: float = 0.0
    friction_coefficient: float = 0.0
    friction_smoothing: float = 1e-3

    def __post_init__(self) -> None:
        if not self.stiffness > 0:
            raise ValueError("contact stiffness k_e must be > 0")
        if self.damping < 0 or self.friction_coefficient < 0:
            raise ValueError("contact damping and friction coefficient must be >= 0")

    def force(self, p: np.ndarray, v: np.ndarray) -> tuple[np.ndarray | None, float, float, np.ndarray]:
        """Contact force on the robot at tool position ``p`` and velocity ``v``.

        Returns
        -------
        F_env : (3,) force of the surface on the robot (None when out of contact, to save work);
        f_n : normal force magnitude the tool exerts, N (≥ 0);
        depth : penetration δ, m (negative out of contact); n1 : inward normal.
        """
        depth, n1 = self.surface.penetration(p)
        if depth <= 0.0:
            return None, 0.0, depth, n1
        v_n = float(n1 @ v)
        f_n = self.stiffness * depth + self.damping * v_n
        if f_n <= 0.0:
            return None, 0.0, depth, n1
        force = -f_n * n1
        if self.friction_coefficient > 0.0:
            v_t = v - v_n * n1
            speed = math.sqrt(float(v_t @ v_t) + self.friction_smoothing**2)
            force = force - (self.friction_coefficient * f_n / speed) * v_t
        return force, f_n, depth, n1


class ForceSensor:
    """The controller's view of the contact force: optional bias, Gaussian noise, delay and filter.

    Returns the force the tool exerts on the environment (−F_env), in world axes.

    Parameters
    ----------
    noise_std : float
        σ of white noise per axis, N (seeded by ``rng``).
    bias : array (3,)
        Constant offset, N.
    delay_samples : int
        Pure delay in control samples.
    filter_time_constant : float
        First-order low-pass time constant, s (0 = none).
    rng : numpy Generator, optional
        Source of the noise (required when ``noise_std > 0``).
    """

    def __init__(self, noise_std: float = 0.0, bias=(0.0, 0.0, 0.0), delay_samples: int = 0,
                 filter_time_constant: float = 0.0, rng: np.random.Generator | None = None) -> None:
        if noise_std > 0 and rng is None:
            raise ValueError("a noisy force sensor needs a seeded rng")
        self.noise_std = float(noise_std)
        self.bias = np.asarray(bias, dtype=float)
        self.delay_samples = int(delay_samples)
        self.filter_time_constant = float(filter_time_constant)
        self.rng = rng
        self.ideal = self.noise_std == 0 and not self.bias.any() and self.delay_samples == 0 \
            and self.filter_time_constant == 0
        self.reset()

    def reset(self) -> None:
        self._buffer = [np.zeros(3) for _ in range(self.delay_samples)]
        self._filtered = None

    def measure(self, exerted_force: np.ndarray, dt: float) -> np.ndarray:
        """Sensor output for the true exerted force at this control sample (period ``dt``)."""
        if self.ideal:
            return exerted_force
        f = exerted_force + self.bias
        if self.noise_std > 0:
            f = f + self.rng.normal(0.0, self.noise_std, 3)
        if self.delay_samples:
            self._buffer.append(f)
            f = self._buffer.pop(0)
        if self.filter_time_constant > 0:
            if self._filtered is None:
                self._filtered = f.copy()
            alpha = dt / (self.filter_time_constant + dt)
            self._filtered = self._filtered + alpha * (f - self._filtered)
            f = self._filtered
        return f

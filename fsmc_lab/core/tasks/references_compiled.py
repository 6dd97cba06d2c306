"""The tasks' references on the kernels of :mod:`fsmc_lab.kernels.references`: each task's settings packed into
the array its kernel reads, and the Python side of a compiled reference."""

from __future__ import annotations

import math

import numpy as np

from fsmc_lab.kernels.contact import GEOMETRY, SURFACE_WIDTH, contour_offsets
from fsmc_lab.kernels.references import (
    ACCELERATION,
    CONTOUR,
    CONTOUR_HARMONICS,
    CONTOUR_KIND,
    ELLIPSE_SETTINGS_WIDTH,
    FRAME,
    MAX_HARMONICS,
    PHASE,
    POLAR,
    POSITION,
    SERIES_WIDTH,
    SETTINGS,
    SURFACE_POINT,
    VELOCITY,
)


class PackedReference:
    """A :class:`fsmc_lab.core.tasks.base.Reference`'s arrays as views of one float array, with the task's settings.

    Parameters
    ----------
    settings : (n,) float array
        What the task's kernel reads after the reference block (copied into each work array).
    """

    def __init__(self, settings: np.ndarray) -> None:
        self.settings = np.asarray(settings, dtype=float)
        self.work = np.zeros(0)
        self._views: tuple = ()

    def work_for(self, ref) -> np.ndarray:
        """The work array whose views are ``ref``'s arrays (binding ``ref`` first if it is not yet)."""
        views = self._views
        if views and ref.frame is views[0] and ref.position is views[1] and ref.velocity is views[2] \
                and ref.acceleration is views[3] and ref.surface_point is views[4]:
            return self.work
        return self.bind(ref)

    def bind(self, ref) -> np.ndarray:
        """A new work array holding ``ref``'s current values; ``ref``'s arrays become views of it."""
        work = np.zeros(SETTINGS + len(self.settings))
        work[FRAME:POSITION] = np.asarray(ref.frame, dtype=float).reshape(-1)
        for offset, name in ((POSITION, "position"), (VELOCITY, "velocity"), (ACCELERATION, "acceleration"),
                             (SURFACE_POINT, "surface_point")):
            work[offset:offset + 3] = getattr(ref, name)
        work[SETTINGS:] = self.settings
        ref.frame = work[FRAME:POSITION].reshape(3, 3)
        ref.position, ref.velocity = work[POSITION:VELOCITY], work[VELOCITY:ACCELERATION]
        ref.acceleration, ref.surface_point = work[ACCELERATION:SURFACE_POINT], work[SURFACE_POINT:SETTINGS]
        self.work = work
        self._views = (ref.frame, ref.position, ref.velocity, ref.acceleration, ref.surface_point)
        return work


def time_reference(kernel, settings: np.ndarray):
    """``update_reference(ref, t, tool_position=None, measured_force=None)`` of a task whose reference depends
    on t only, by ``kernel(work, t, k̂_e) -> (f_d, ḟ_d, lap, phase)``."""
    packed = PackedReference(settings)

    def update_reference(ref, t, tool_position=None, measured_force=None) -> None:
        ref.force, ref.force_rate, ref.lap, ref.phase = kernel(packed.work_for(ref), t, ref.ke_nominal)

    update_reference.kernel, update_reference.packed = kernel, packed  # what a whole compiled run calls instead
    return update_reference


def pack_plane(task) -> np.ndarray:
    """Settings of :func:`plane_reference` from a :class:`fsmc_lab.core.tasks.plane.PlaneTask`."""
    return np.array([task.force_peak, task.force_rise, task.force_release_start, task.force_release,
                     task.force_rise**2, task.force_release**2, task.center[0], task.center[1], task.radius,
                     task.duration, task.duration**2], dtype=float)


def pack_circle(task) -> np.ndarray:
    """Settings of :func:`circle_reference` from a :class:`fsmc_lab.core.tasks.circle.CircleTask`."""
    return np.array([task.speed_profile == "ramp", task.ramp_time, task.period, task.radius, *task.center,
                     task.force_final, task.force_time_constant], dtype=float)


def pack_tilted_plane(task) -> np.ndarray:
    """Settings of :func:`tilted_plane_reference` from a :class:`fsmc_lab.core.tasks.tilted_plane.TiltedPlaneTask`."""
    return np.array([task.circle_start, task.circle_ramp, task.omega, task.radius, *task.center_point,
                     *task.frame[:, 1], *task.frame[:, 2], *task.normal, task.force], dtype=float)


def pack_ellipse(task) -> np.ndarray:
    """Settings of :func:`ellipse_reference` from an :class:`fsmc_lab.core.tasks.ellipse.EllipseTask` (the contour
    part left empty: :func:`pack_contour` fills it per lap)."""
    settings = np.zeros(ELLIPSE_SETTINGS_WIDTH)
    settings[:CONTOUR_KIND] = (task.omega, task.z0, task.height_amplitude, task.force_final, task.force_step,
                               task.force_time_constant, task.force_threshold, *task.nominal_center)
    return settings


def pack_contour(work: np.ndarray, contour) -> None:
    """Write a lap's virtual contour (:class:`~fsmc_lab.core.tasks.ellipse.PolarContour` or
    :class:`~fsmc_lab.core.tasks.ellipse.PhaseContour` about the nominal centre) into a work array."""
    settings = work[SETTINGS:]
    series = [contour.radius] if hasattr(contour, "radius") else [contour.x, contour.y]
    harmonics = series[0].harmonics
    if any(s.harmonics != harmonics for s in series) or harmonics > MAX_HARMONICS:
        raise ValueError(f"no ellipse reference kernel for a contour with {harmonics} harmonics")
    settings[CONTOUR_KIND] = POLAR if len(series) == 1 else PHASE
    settings[CONTOUR_HARMONICS] = harmonics
    for k, s in enumerate(series):
        start = CONTOUR + k * SERIES_WIDTH
        settings[start:start + len(s.coefficients)] = s.coefficients


class CompiledContourDistance:
    """:meth:`fsmc_lab.core.contact.EllipticCylinder.distance_to_contour` of ``surface`` on the kernel
    :func:`~fsmc_lab.kernels.contact.contour_offsets` (the closest points) and Python's ``math.hypot`` of the
    offsets, some 50 times faster (the ellipse's metrics measure every recorded contact point). Equal to the
    Python's inside the ellipse; outside, the root's bracket takes libm's hypot (the Python's is correctly
    rounded), which moves a distance by up to an ulp."""

    def __init__(self, surface) -> None:
        self.packed = np.zeros(SURFACE_WIDTH)
        self.packed[GEOMETRY:GEOMETRY + 6] = (surface.center[0], surface.center[1], surface.a, surface.b,
                                              surface.cos_angle, surface.sin_angle)

    def __call__(self, xy: np.ndarray) -> np.ndarray:
        xy = np.ascontiguousarray(xy, dtype=float).reshape(-1, 2)
        offsets = np.empty_like(xy)
        contour_offsets(self.packed, xy, offsets)
        return np.fromiter(map(math.hypot, offsets[:, 0].tolist(), offsets[:, 1].tolist()), float, len(xy))

"""Task ``plane`` (M99 §5): press 10 N on the plane x = 0.30 m while drawing a circle on it.

Model: docs/tasks.md#plane. The surface is x = x_c (n1 = +x); f_d rises 0 → 10 N cycloidally over [0, 0.25] s,
holds, and falls to 0 over [2.75, 3.0] s. The paper's Fig. 3 path is unreadable: we use a circle of
radius 0.05 m around (y, z) = (0.30, 0.972) m (the paper's (0.3, 0.3) read relative to the shoulder),
one revolution rest to rest with cycloidal time scaling over the whole run, starting at θ = 0, where
q0 ≈ [1.194, −0.314, 0.303] rad (reconstruction, docs/tasks.md#plane). Implicit force control (M99 §2): the desired
normal coordinate is x_d1 = x_c1 + f_d/k̂_e; k_e and the plane are known to the controller.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from fsmc_lab.core.contact import ContactModel, Plane
from fsmc_lab.core.schema import core_fields, default_of, param
from fsmc_lab.core.tasks.base import (
    CONFIG_ONLY_KEYS,
    Reference,
    TaskConf,
    cycloid,
    force_ramp_hold_release,
    told_stiffness,
    told_surface_offset,
)


@dataclass
class PlaneTaskConf(TaskConf):
    """Config schema of ``plane`` (``conf/task/plane.yaml``); the fields of :class:`PlaneTask`."""

    name: str = param("plane", choices=("plane",))
    robot: str = param("puma560_3link")
    surface_x: float = param(0.30, "m")
    force_peak: float = param(10.0, "N", ">= 0")
    force_rise: float = param(0.25, "s", "> 0")
    force_release_start: float = param(2.75, "s", ">= 0")
    force_release: float = param(0.25, "s", "> 0")
    center: list[float] = param([0.30, 0.972], "m", length=2)
    radius: float = param(0.05, "m", ">= 0")
    q_guess: list[float] = param([1.194, -0.314, 0.303], "rad", length=(3, "joints"))


@dataclass
class PlaneTask(core_fields(PlaneTaskConf, skip=CONFIG_ONLY_KEYS)):
    """M99 plane task.

    ke : float
        True environment stiffness, N/m.
    be : float
        True environment damping, N s/m.
    ke_nominal : float or None
        The controller's k̂_e (None = the true value, as in M99).
    surface_x : float
        Plane position along world x, m.
    force_peak : float
        Held desired force, N.
    force_rise, force_release_start, force_release : float
        Force profile times, s.
    center : (y, z)
        Circle centre on the plane, m.
    radius : float
        Circle radius, m (0 = hold the start point).
    duration : float
        Run length, s (the circle takes the whole run).
    """

    name: str = field(default="plane", init=False)
    default_robot: str = field(default=default_of(PlaneTaskConf, "robot"), init=False)

    def __post_init__(self) -> None:
        if self.ke <= 0:
            raise ValueError("task.ke must be > 0")
        self.surface = Plane((self.surface_x, 0.0, 0.0), (1.0, 0.0, 0.0))
        self.time_only = True  # the reference depends on t only (allows per-stage control)

    def contact_model(self) -> ContactModel:
        return ContactModel(self.surface, self.ke, self.be)

    def new_reference(self, uncertainty=None) -> Reference:
        ref = Reference()
        ref.ke_nominal = told_stiffness(self.ke, self.ke_nominal, uncertainty)
        ref.surface_point[:] = (self.surface_x + told_surface_offset(uncertainty), 0.0, 0.0)
        ref.frame[:] = np.eye(3)  # n1 = +x, n2 = +y, n3 = +z
        # Tool axis (5/6-DOF robots on this task): pointing into the plane.
        ref.rotation[:] = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
        return ref

    def path(self, t: float) -> tuple[tuple, tuple, tuple]:
        """Tangential path point, velocity and acceleration in (y, z), m, m/s, m/s²."""
        s, ds, dds = cycloid(t / self.duration)
        theta = 2 * math.pi * s
        dtheta = 2 * math.pi * ds / self.duration
        ddtheta = 2 * math.pi * dds / self.duration**2
        c, sn = math.cos(theta), math.sin(theta)
        r = self.radius
        return ((self.center[0] + r * c, self.center[1] + r * sn),
                (-r * sn * dtheta, r * c * dtheta),
                (-r * c * dtheta**2 - r * sn * ddtheta, -r * sn * dtheta**2 + r * c * ddtheta))

    def update_reference(self, ref: Reference, t: float, tool_position=None, measured_force=None) -> None:
        f_d, df_d, ddf_d = force_ramp_hold_release(t, self.force_peak, self.force_rise,
                                                   self.force_release_start, self.force_release)
        (y, z), (vy, vz), (ay, az) = self.path(t)
        ref.force, ref.force_rate = f_d, df_d
        inv_ke = 1.0 / ref.ke_nominal
        # Implicit force control: x_d1 = x_c1 + f_d / k̂_e (M99 §2).
        ref.position[:] = (ref.surface_point[0] + f_d * inv_ke, y, z)
        ref.velocity[:] = (df_d * inv_ke, vy, vz)
        ref.acceleration[:] = (ddf_d * inv_ke, ay, az)
        ref.phase = min(t / self.duration, 1.0)

    def compiled_update_reference(self):
        """:meth:`update_reference` by the kernel :func:`fsmc_lab.kernels.references.plane_reference`
        (fast backend)."""
        from fsmc_lab.core.tasks.references_compiled import pack_plane, time_reference
        from fsmc_lab.kernels.references import plane_reference

        return time_reference(plane_reference, pack_plane(self))

    def initial_state(self, robot) -> tuple[np.ndarray, np.ndarray]:
        """At rest on the undeformed surface at the path's first point (inverse kinematics)."""
        pos, _, _ = self.path(0.0)
        target = np.array([self.surface_x, pos[0], pos[1]])
        guess = np.zeros(robot.n)
        guess[: min(3, robot.n)] = self.q_guess[: min(3, robot.n)]
        ref = self.new_reference()
        q0 = robot.inverse_kinematics_position(target, guess, target_axis=(
            ref.rotation[:, 2] if robot.task_dim == 5 else ref.rotation if robot.task_dim == 6 else None))
        return q0, np.zeros(robot.n)

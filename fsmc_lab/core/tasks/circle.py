"""Task ``circle`` (HF95 §5): press on a horizontal surface of unknown stiffness and position while
drawing a circle on it with the tool pointing down.

Model: docs/tasks.md#circle. The surface is the horizontal plane through the circle's centre, material below the
tool: n1 = −z (into the surface). Task frame R = [n1 n2 n3] with n2 = +x, n3 = n1 × n2 = −y.
Desired tool axis: straight down (the 5-DOF task's tilt error is zero when a = −z).

Truth and what the controller knows (HF95 §5: k_e = 10 000 N/m, x_s = 5 mm, k̂_e(0) = 5000, ξ̂(0) = 0):

- the **true** surface passes through ``center`` (our reading: the robot's placement, cond(J) and joint
  margins are fixed by where it really draws the circle, docs/robots.md#arm5dof: centre (0.50, 0, 0.50) gives
  cond(J) 6.9–7.3 with the tool down);
- the **nominal** surface the controller is told about (``Reference.surface_point``) lies
  ``surface_offset`` further along n1, i.e. the true surface is displaced from the nominal one by
  ``surface_offset`` *towards the tool* (docs/tasks.md#circle: default 5 mm). In HF95's coordinates, with x_c1 the tool
  coordinate along n1 measured from the nominal surface, the true surface is at x_s = −surface_offset.
  An ``uncertainty.surface_offset`` adds to it (same sign, as in the plane task);
- the controller's stiffness is ``ke_nominal`` (× ``uncertainty.ke_scale``); the truth is ``ke``.

Desired signals: f_d = F (1 − e^(−t/τ_f)) (HF95: 10 − 10 e^(−t) N); the circle of radius 0.05 m and
period 4 s, counter-clockwise seen from above, starting at θ = 0 (centre + r·x̂). The paper does not say
how the circle starts; ``speed_profile`` chooses:

- ``jump`` (default, the literal reading of HF95's x_d(t) = c + r(cos ωt, sin ωt)): θ = ωt, so the
  desired tangential speed jumps from 0 to rω = 78.5 mm/s at t = 0 (the robot starts at rest);
- ``ramp``: the angular speed rises smoothly, θ̇ = ω·S(t/T_r) with the cycloidal step
  S(τ) = τ − sin(2πτ)/2π over ``ramp_time`` T_r (acceleration continuous, jerk finite); afterwards
  θ = ω(t − T_r/2), so the circle then lags the ``jump`` one by T_r/2.

Periods and laps are counted on the clock (0–4 s, 4–8 s, …), as in HF95 Figs. 3–4.

The reference's normal coordinate is the implicit-force-control target for the controllers that use it
(smc, fsmc1, fsmc2): nominal surface + f_d/k̂_e along n1 (docs/tasks.md#implicit-force-control), with its first two
derivatives. ``afhc`` builds its own virtual desired position from its estimates and uses only the tangential part.

The robot starts at rest at the circle's first point on the **true** undeformed surface (zero force),
by inverse kinematics with the tool pointing down.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from fsmc_lab.core.contact import ContactModel, Plane
from fsmc_lab.core.metrics import per_window_rms
from fsmc_lab.core.schema import core_fields, default_of, param
from fsmc_lab.core.tasks.base import CONFIG_ONLY_KEYS, Reference, TaskConf, told_stiffness, told_surface_offset

SPEED_PROFILES = ("jump", "ramp")


@dataclass
class CircleTaskConf(TaskConf):
    """Config schema of ``circle`` (``conf/task/circle.yaml``); the fields of :class:`CircleTask`."""

    name: str = param("circle", choices=("circle",))
    robot: str = param("arm5dof")
    duration: float = param(12.0, "s", "> 0")
    ke_nominal: float | None = param(5_000.0, "N/m", "> 0")
    surface_offset: float = param(0.005, "m")
    center: list[float] = param([0.50, 0.0, 0.50], "m", length=3)
    radius: float = param(0.05, "m", "> 0")
    period: float = param(4.0, "s", "> 0")
    speed_profile: str = param("jump", choices=SPEED_PROFILES)
    ramp_time: float = param(1.0, "s", "> 0")
    force_final: float = param(10.0, "N", ">= 0")
    force_time_constant: float = param(1.0, "s", "> 0")
    q_guess: list[float] = param([0.276, 0.871, -3.346, 0.0, -0.666], "rad", length="joints")


#: Task frame [n1 n2 n3]: n1 = −z into the surface, n2 = +x, n3 = n1 × n2 = −y (a proper rotation).
FRAME = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]])
#: Desired tool rotation: tool z axis straight down (x along +x, y along −y); only the z column matters
#: on the 5-DOF arm, whose roll about the tool axis is not controlled.
TOOL_DOWN = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])


@dataclass
class CircleTask(core_fields(CircleTaskConf, skip=CONFIG_ONLY_KEYS)):
    """HF95 circle task (docs/tasks.md#circle).

    Parameters
    ----------
    ke : float
        True environment stiffness k_e, N/m.
    be : float
        True environment damping b_e, N s/m.
    ke_nominal : float or None
        The controller's k̂_e (the initial estimate of adaptive controllers), N/m; None = the truth.
    surface_offset : float
        Displacement of the true surface from the nominal one, towards the tool, m (HF95: 5 mm).
    center : (x, y, z)
        Circle centre on the true surface, m.
    radius : float
        Circle radius, m.
    period : float
        Time per lap, s (also the window of the per-period metrics).
    speed_profile : str
        ``jump`` (θ = ωt from rest) or ``ramp`` (smooth cycloidal speed ramp over ``ramp_time``).
    ramp_time : float
        Duration of the speed ramp, s (``ramp`` only).
    force_final : float
        F of f_d = F(1 − e^(−t/τ_f)), N.
    force_time_constant : float
        τ_f, s.
    duration : float
        Run length, s (HF95: three laps).
    q_guess : tuple
        Inverse-kinematics seed for the start pose (elbow up, wrist flipped so q3, q5 stay inside their
        limits; margins 15–25°, docs/robots.md#arm5dof).
    """

    name: str = field(default="circle", init=False)
    default_robot: str = field(default=default_of(CircleTaskConf, "robot"), init=False)

    def __post_init__(self) -> None:
        if self.ke <= 0:
            raise ValueError("task.ke must be > 0")
        if self.be < 0:
            raise ValueError("task.be must be >= 0")
        if self.ke_nominal is not None and self.ke_nominal <= 0:
            raise ValueError("task.ke_nominal must be > 0")
        if self.radius < 0 or self.period <= 0 or self.duration <= 0 or self.force_time_constant <= 0:
            raise ValueError("task.radius must be >= 0 and task.period, duration, force_time_constant > 0")
        if self.speed_profile not in SPEED_PROFILES:
            raise ValueError(f"task.speed_profile must be one of {', '.join(SPEED_PROFILES)}, "
                             f"got {self.speed_profile!r}")
        if self.speed_profile == "ramp" and not self.ramp_time > 0:
            raise ValueError("task.ramp_time must be > 0 with speed_profile=ramp")
        self.center = tuple(float(c) for c in self.center)
        if len(self.center) != 3:
            raise ValueError("task.center needs (x, y, z)")
        self.surface = Plane(self.center, FRAME[:, 0])  # the true surface; normal n1 = −z, into the material
        self.time_only = True  # the reference depends on t only
        self._offset_total = self.surface_offset

    # ------------------------------------------------------------------ environment and reference
    def contact_model(self) -> ContactModel:
        return ContactModel(self.surface, self.ke, self.be)

    def new_reference(self, uncertainty=None) -> Reference:
        """The reference with what the controller is told: nominal surface point (circle centre projected
        on the nominal surface) and k̂_e."""
        ref = Reference()
        # Kept for metrics(): the true surface's coordinate along n1 from the nominal one is −offset.
        self._offset_total = self.surface_offset + told_surface_offset(uncertainty)
        ref.ke_nominal = told_stiffness(self.ke, self.ke_nominal, uncertainty)
        n1 = FRAME[:, 0]
        ref.surface_point[:] = np.asarray(self.center) + self._offset_total * n1
        ref.frame[:] = FRAME
        ref.rotation[:] = TOOL_DOWN
        return ref

    def angle(self, t: float) -> tuple[float, float, float]:
        """Path angle θ(t) and its first two time derivatives, rad, rad/s, rad/s²."""
        omega = 2.0 * math.pi / self.period
        if self.speed_profile == "jump" or t >= self.ramp_time:
            offset = 0.0 if self.speed_profile == "jump" else 0.5 * self.ramp_time
            return omega * (max(t, 0.0) - offset), (omega if t >= 0.0 else 0.0), 0.0
        if t <= 0.0:
            return 0.0, 0.0, 0.0
        w = 2.0 * math.pi
        tau = t / self.ramp_time
        # θ̇ = ω S(τ), S = τ − sin(2πτ)/2π; θ = ω T_r ∫S = ω T_r (τ²/2 + (cos(2πτ) − 1)/(2π)²).
        theta = omega * self.ramp_time * (0.5 * tau * tau + (math.cos(w * tau) - 1.0) / (w * w))
        dtheta = omega * (tau - math.sin(w * tau) / w)
        ddtheta = omega * (1.0 - math.cos(w * tau)) / self.ramp_time
        return theta, dtheta, ddtheta

    def path(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Tangential path point (on the true surface), velocity and acceleration in world axes."""
        theta, dtheta, ddtheta = self.angle(t)
        c, s = math.cos(theta), math.sin(theta)
        r = self.radius
        cx, cy, cz = self.center
        return (np.array([cx + r * c, cy + r * s, cz]),
                np.array([-r * s * dtheta, r * c * dtheta, 0.0]),
                np.array([-r * c * dtheta**2 - r * s * ddtheta, -r * s * dtheta**2 + r * c * ddtheta, 0.0]))

    def desired_force(self, t: float) -> tuple[float, float, float]:
        """f_d, ḟ_d, f̈_d of f_d = F(1 − e^(−t/τ_f)) (HF95 §5)."""
        decay = math.exp(-max(t, 0.0) / self.force_time_constant)
        rate = self.force_final / self.force_time_constant
        return self.force_final * (1.0 - decay), rate * decay, -rate / self.force_time_constant * decay

    def update_reference(self, ref: Reference, t: float, tool_position=None, measured_force=None) -> None:
        f_d, df_d, ddf_d = self.desired_force(t)
        pos, vel, acc = self.path(t)
        n1 = ref.frame[:, 0]
        inv_ke = 1.0 / ref.ke_nominal
        # Tangential part of the path; normal coordinate = nominal surface + f_d / k̂_e
        # (docs/tasks.md#implicit-force-control).
        normal_shift = f_d * inv_ke - float(n1 @ (pos - ref.surface_point))
        ref.position[:] = pos + normal_shift * n1
        ref.velocity[:] = vel + df_d * inv_ke * n1
        ref.acceleration[:] = acc + ddf_d * inv_ke * n1
        ref.force, ref.force_rate = f_d, df_d
        laps = t / self.period
        ref.lap = int(math.floor(laps + 1e-12))
        ref.phase = laps - ref.lap

    def compiled_update_reference(self):
        """:meth:`update_reference` by the kernel :func:`fsmc_lab.kernels.references.circle_reference`
        (fast backend)."""
        from fsmc_lab.core.tasks.references_compiled import pack_circle, time_reference
        from fsmc_lab.kernels.references import circle_reference

        return time_reference(circle_reference, pack_circle(self))

    def initial_state(self, robot) -> tuple[np.ndarray, np.ndarray]:
        """At rest at the circle's first point on the true undeformed surface, tool pointing down."""
        if robot.task_dim != 5:
            raise ValueError(f"task circle needs the 5-DOF tool-axis task (arm5dof), not {robot.name}")
        pos, _, _ = self.path(0.0)
        guess = np.asarray(self.q_guess, dtype=float)[: robot.n]
        q0 = robot.inverse_kinematics_position(pos, guess, target_axis=TOOL_DOWN[:, 2])
        return q0, np.zeros(robot.n)

    # ------------------------------------------------------------------ metrics
    def metrics(self, series: dict) -> dict:
        """Per-period RMS of the force error, the tangential error and the tool-axis tilt (every controller),
        and, when the controller logs stiffness estimates (``ke_hat``, ``xi_hat``), their final errors against
        the truth (k_e and k_e x_s with x_s = −offset, docs/metrics.md#per-period-and-per-lap)."""
        t = series["t"]
        force_error = series["f_n"] - series["f_d"]
        tangential = np.linalg.norm(series["e_task"][:, 1:3], axis=1) if len(t) else np.zeros(0)
        out = {
            "force_rms_per_period": per_window_rms(t, force_error, self.period),
            "tangential_rms_per_period": per_window_rms(t, tangential, self.period),
        }
        e_task = series["e_task"]
        if e_task.shape[1] == 5 and len(t):  # tilt of the tool axis from the desired one, rad
            out["tilt_rms_per_period"] = per_window_rms(t, np.linalg.norm(e_task[:, 3:5], axis=1), self.period)
        ctrl = series.get("ctrl", {})
        if "ke_hat" in ctrl and len(t):
            out["ke_hat_error_final"] = float(ctrl["ke_hat"][-1] / self.ke - 1.0)
        if "xi_hat" in ctrl and len(t):
            out["xi_true"] = -self.ke * self._offset_total
            out["xi_hat_error_final"] = float(ctrl["xi_hat"][-1] - out["xi_true"])
        return out

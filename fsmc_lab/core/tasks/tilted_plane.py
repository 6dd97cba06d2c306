"""Task ``tilted_plane`` (J §IV): approach a tilted plane through free space, hit it, then press F_d on it
while drawing a circle, against Coulomb friction.

Model: docs/tasks.md#tilted_plane. The paper gives neither the angle, the placement, the start height nor the
circle's timing; every choice below is our reconstruction and is configurable.

Surface
    The horizontal plane (material below) rotated about the world y axis by θ (``angle_deg``, default 30°)
    through ``center`` c = (0.45, 0, 0.60) m: n1 = Ry(θ)(0, 0, −1) = (−sin θ, 0, −cos θ), into the surface.
    True stiffness k_e = 10 000 N/m, b_e = 0, friction μ = 0.2 (J: "unknown stiffness k_e with unknown
    friction coefficient μ = 0.2"). The controller is told k̂_e = ``ke_nominal`` (None = the truth) times
    ``uncertainty.ke_scale`` and the nominal plane (c shifted by ``uncertainty.surface_offset`` along n1);
    ``fsmhic`` uses neither (its force axis has no stiffness term), the implicit-force controllers (smc,
    impedance) do.

Task frame
    R_t = [n1 n2 n3] = Ry(θ)·[(0, 0, −1), (1, 0, 0), (0, −1, 0)]: n2 = (cos θ, 0, −sin θ) runs down the slope
    in the x–z plane, n3 = n1 × n2 = −y. Constant, so Ṙ_t = 0 (J's F_t = −M_r V_t − C_r V_t vanishes).

Desired signals
    - f_d = ``force`` (J: F_d = 10 N) from t = 0, constant: it is what drives fsmhic's free-space approach
      (on the force axis M_d ë + C_d ė = F_d, so the approach speed tends to F_d/C_d; J eqs. 15–16).
    - Tool rotation R_d = [−n2, ŷ, n1]: the tool z axis along n1 (pushing into the plane); the x and y
      columns are those of the checked start pose (docs/tasks.md#tilted_plane).
    - Position: the circle c + r(cos φ n2 + sin φ n3), r = ``radius`` (0.05 m), first point φ = 0 at
      c + r n2, plus (f_d/k̂_e) n1 along the normal (the implicit-force target of smc/impedance; fsmhic's
      selection matrix drops the normal component of r_d). φ stays 0 until ``circle_start`` (after the
      impact has settled), then the angular speed rises smoothly to 2π/``circle_period`` over
      ``circle_ramp`` with the cycloidal step S(τ) = τ − sin(2πτ)/2π (φ̈ continuous, φ⃛ finite);
      afterwards φ = ω(t − t_c − T_r/2). ẋ_d and ẍ_d (centripetal term included) are analytic.

Initial state
    At rest, ``start_height`` h0 (default 19 mm) above the circle's first point along the normal, tool
    along n1, by inverse kinematics from ``q_guess`` (the checked pose of docs/tasks.md#tilted_plane). h0 fixes the
    impact time of fsmhic, t_imp ≈ M_d/C_d + h0 C_d/F_d (docs/tasks.md#tilted_plane: 0.292 s for h0 = 19 mm and the
    docs/controllers.md#fsmhic gains; J reports ≈ 0.29 s), not the controller. ``initial_offset`` (task frame, m)
    displaces the start, e.g. to test the reaching phase.

    J's q(0) = [0.22, 2.1, 2.5, 0, 2.43, −0.28] rad is **not usable** (docs/tasks.md#tilted_plane): q5 = 139° is outside
    its ±100° limit, the tool axis points up and sideways and cond(J) ≈ 18.5. ``q_initial`` accepts an explicit
    pose (the paper's, for instance); every start pose is checked modulo whole turns (:meth:`wrap_pose`), and
    :meth:`initial_state` raises ``ValueError`` when a joint is within ``joint_margin_deg`` of a limit for every
    turn or cond(J) > ``max_condition``.
    ``initial_condition`` keeps cond(J(q0)) for the record (the checked path has 6.9–7.0).

Metrics (:meth:`metrics`, from :func:`fsmc_lab.core.metrics.impact_metrics`): impact time and peak force,
contact losses after the impact, force error RMS after the impact transient (``impact_settle``), and the
circle's tangential error RMS/max from ``circle_start`` on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from fsmc_lab.core.contact import ContactModel, Plane
from fsmc_lab.core.metrics import impact_metrics
from fsmc_lab.core.schema import core_fields, default_of, param
from fsmc_lab.core.tasks.base import CONFIG_ONLY_KEYS, Reference, TaskConf, cycloid, told_stiffness, told_surface_offset


@dataclass
class TiltedPlaneTaskConf(TaskConf):
    """Config schema of ``tilted_plane`` (``conf/task/tilted_plane.yaml``); the fields of :class:`TiltedPlaneTask`."""

    name: str = param("tilted_plane", choices=("tilted_plane",))
    robot: str = param("puma560")
    dt: float = param(0.001, "s", "> 0")
    control_period: float = param(0.001, "s", "> 0")
    duration: float = param(20.0, "s", "> 0")
    friction: float = param(0.2, "mu", ">= 0")
    friction_smoothing: float = param(0.001, "m/s", "> 0")
    angle_deg: float = param(30.0, "deg", "(-90, 90)")
    center: list[float] = param([0.45, 0.0, 0.60], "m", length=3)
    radius: float = param(0.05, "m", "> 0")
    force: float = param(10.0, "N", ">= 0")
    start_height: float = param(0.019, "m", ">= 0")
    circle_start: float = param(1.0, "s", ">= 0")
    circle_ramp: float = param(1.0, "s", "> 0")
    circle_period: float = param(4.0, "s", "> 0")
    impact_settle: float = param(0.2, "s", ">= 0")
    q_guess: list[float] = param([0.2749, 0.9198, -3.3387, 0.1443, -1.2332, 0.1915], "rad")
    q_initial: list[float] | None = param(None, "rad", length="joints")
    initial_offset: list[float] = param([0.0, 0.0, 0.0], "m", length=3)
    max_condition: float = param(30.0, "", ">= 1")
    joint_margin_deg: float = param(5.0, "deg", ">= 0")

#: J §IV's q(0), rad: outside the q5 limit, kept to show why it is refused (docs/tasks.md#tilted_plane).
PAPER_Q0 = (0.22, 2.1, 2.5, 0.0, 2.43, -0.28)


def tilted_frame(angle_rad: float) -> np.ndarray:
    """Task frame [n1 n2 n3] of the plane tilted about world y by ``angle_rad`` (n1 into the surface)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[-s, c, 0.0], [0.0, 0.0, -1.0], [-c, -s, 0.0]])


@dataclass
class TiltedPlaneTask(core_fields(TiltedPlaneTaskConf, skip=CONFIG_ONLY_KEYS)):
    """J tilted-plane task (docs/tasks.md#tilted_plane).

    Parameters
    ----------
    ke, be : float
        True environment stiffness (N/m) and damping (N s/m).
    ke_nominal : float or None
        The controller's k̂_e, N/m (None = the truth); scaled by ``uncertainty.ke_scale``.
    friction : float
        Coulomb friction coefficient μ of the surface (J: 0.2).
    friction_smoothing : float
        v_ε of the smoothed friction direction, m/s.
    angle_deg : float
        Tilt of the plane about world y, degrees (J: not given; 30).
    center : (x, y, z)
        Point of the plane and centre of the circle, m.
    radius : float
        Circle radius, m.
    force : float
        Desired normal force F_d, N (constant from t = 0).
    start_height : float
        h0, start distance from the circle's first point along −n1, m.
    circle_start : float
        When the circle starts, s (after the impact has settled).
    circle_ramp : float
        Duration of the smooth angular-speed ramp, s (0 = speed jump).
    circle_period : float
        Time per lap at full speed, s.
    duration : float
        Run length, s (J: 20).
    impact_settle : float
        Length of the impact transient excluded from the "after impact" force RMS, s.
    q_guess : tuple
        IK start (6 values; the first n are used).
    q_initial : tuple or None
        Explicit start pose (rad) instead of IK; checked like any other.
    initial_offset : (3,)
        Start displacement in task-frame axes (n1, n2, n3), m.
    max_condition : float
        Largest cond(J(q0)) accepted.
    joint_margin_deg : float
        Smallest distance of q0 from a joint limit, degrees.
    """

    name: str = field(default="tilted_plane", init=False)
    default_robot: str = field(default=default_of(TiltedPlaneTaskConf, "robot"), init=False)

    def __post_init__(self) -> None:
        if not self.ke > 0:
            raise ValueError("task.ke must be > 0")
        if self.friction < 0 or self.be < 0:
            raise ValueError("task.friction and task.be must be >= 0")
        if not (self.radius >= 0 and self.circle_period > 0 and self.circle_ramp >= 0 and self.circle_start >= 0):
            raise ValueError("task.radius, circle_start, circle_ramp must be >= 0 and circle_period > 0")
        if self.start_height < 0:
            raise ValueError("task.start_height must be >= 0 (the tool starts outside the surface)")
        self.angle = math.radians(self.angle_deg)
        self.frame = tilted_frame(self.angle)
        self.normal = self.frame[:, 0].copy()
        self.center_point = np.asarray(self.center, dtype=float)
        self.surface = Plane.rotated_about_y(self.center_point, self.angle)
        # R_d = [−n2, ŷ, n1]: tool z along n1 (a proper rotation: (−n2) × ŷ = n1).
        self.tool_rotation = np.column_stack([-self.frame[:, 1], [0.0, 1.0, 0.0], self.normal])
        self.omega = 2.0 * math.pi / self.circle_period
        self.time_only = True  # the reference depends on t only
        self.initial_condition = float("nan")

    # ------------------------------------------------------------------ environment and reference
    def contact_model(self) -> ContactModel:
        return ContactModel(self.surface, self.ke, self.be, friction_coefficient=self.friction,
                            friction_smoothing=self.friction_smoothing)

    def new_reference(self, uncertainty=None) -> Reference:
        ref = Reference()
        ref.ke_nominal = told_stiffness(self.ke, self.ke_nominal, uncertainty)
        ref.surface_point[:] = self.center_point + told_surface_offset(uncertainty) * self.normal
        ref.frame[:] = self.frame
        ref.rotation[:] = self.tool_rotation
        return ref

    def angle_at(self, t: float) -> tuple[float, float, float]:
        """Circle angle φ(t) and its first two derivatives (rad, rad/s, rad/s²)."""
        tau = t - self.circle_start
        if tau <= 0.0:
            return 0.0, 0.0, 0.0
        w, ramp = self.omega, self.circle_ramp
        if tau >= ramp:
            return w * (tau - 0.5 * ramp), w, 0.0
        x = tau / ramp
        two_pi = 2.0 * math.pi
        s, ds, _ = cycloid(x)
        # φ = ω T_r ∫₀ˣ S(u) du,  ∫₀ˣ (u − sin 2πu / 2π) du = x²/2 + (cos 2πx − 1)/4π².
        phi = w * ramp * (0.5 * x * x + (math.cos(two_pi * x) - 1.0) / two_pi**2)
        return phi, w * s, w * ds / ramp

    def path(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Circle point, velocity and acceleration on the undeformed plane (world), m, m/s, m/s²."""
        phi, dphi, ddphi = self.angle_at(t)
        n2, n3 = self.frame[:, 1], self.frame[:, 2]
        c, s, r = math.cos(phi), math.sin(phi), self.radius
        radial, tangent = c * n2 + s * n3, -s * n2 + c * n3
        return (self.center_point + r * radial, r * dphi * tangent,
                r * ddphi * tangent - r * dphi * dphi * radial)

    def update_reference(self, ref: Reference, t: float, tool_position=None, measured_force=None) -> None:
        point, velocity, acceleration = self.path(t)
        ref.force, ref.force_rate = self.force, 0.0
        # Normal component: nominal plane + f_d/k̂_e (implicit force control target).
        depth = float(self.normal @ (ref.surface_point - self.center_point)) + self.force / ref.ke_nominal
        ref.position[:] = point + depth * self.normal
        ref.velocity[:] = velocity
        ref.acceleration[:] = acceleration
        phi = self.angle_at(t)[0]
        ref.lap = int(phi // (2.0 * math.pi))
        ref.phase = (phi / (2.0 * math.pi)) % 1.0

    def compiled_update_reference(self):
        """:meth:`update_reference` by the kernel :func:`fsmc_lab.kernels.references.tilted_plane_reference`
        (fast backend)."""
        from fsmc_lab.core.tasks.references_compiled import pack_tilted_plane, time_reference
        from fsmc_lab.kernels.references import tilted_plane_reference

        return time_reference(tilted_plane_reference, pack_tilted_plane(self))

    # ------------------------------------------------------------------ initial state
    def start_point(self) -> np.ndarray:
        """Tool point at t = 0: h0 above the circle's first point along −n1, plus ``initial_offset``."""
        first, _, _ = self.path(0.0)
        return first - self.start_height * self.normal + self.frame @ np.asarray(self.initial_offset, dtype=float)

    def initial_state(self, robot) -> tuple[np.ndarray, np.ndarray]:
        """At rest at :meth:`start_point` with the tool along n1 (IK), or at ``q_initial``; checked.

        Raises ``ValueError`` when the pose is within ``joint_margin_deg`` of a joint limit or its task
        Jacobian has cond(J) > ``max_condition`` (near-singular: the task-space controllers invert J).
        """
        if self.q_initial is not None:
            q0 = np.asarray(self.q_initial, dtype=float)[: robot.n]
            if len(q0) != robot.n:
                raise ValueError(f"task.q_initial needs {robot.n} values for robot {robot.name}")
        else:
            guess = np.zeros(robot.n)
            guess[: min(len(self.q_guess), robot.n)] = self.q_guess[: robot.n]
            axis = {5: self.tool_rotation[:, 2], 6: self.tool_rotation}.get(robot.task_dim)
            q0 = robot.inverse_kinematics_position(self.start_point(), guess, target_axis=axis)
        q0 = self.wrap_pose(robot, q0)
        self.check_pose(robot, q0)
        return q0, np.zeros(robot.n)

    def wrap_pose(self, robot, q: np.ndarray) -> np.ndarray:
        """``q`` with each joint moved by a whole turn into its limits less the margin where one fits.

        Every joint is revolute, so q and q ± 2π are one pose: J's q3 = 143.2° is −216.8°, inside [−225°, 45°].
        A joint no turn brings inside is left as given (and :meth:`check_pose` refuses it).
        """
        margin = math.radians(self.joint_margin_deg)
        low, high = robot.q_lower + margin, robot.q_upper - margin
        out = np.array(q, dtype=float)
        for j in range(robot.n):
            turned = out[j] + 2.0 * math.pi * math.ceil((low[j] - out[j]) / (2.0 * math.pi))  # smallest ≥ low
            if not low[j] <= out[j] <= high[j] and turned <= high[j]:
                out[j] = turned
        return out

    def check_pose(self, robot, q: np.ndarray) -> float:
        """cond(J(q)) of the task Jacobian; ValueError near a joint limit or a singularity. A joint counts as
        inside its limits when a whole turn brings it there (:meth:`wrap_pose`)."""
        margin = math.radians(self.joint_margin_deg)
        low, high = robot.q_lower + margin, robot.q_upper - margin
        wrapped = self.wrap_pose(robot, q)
        bad = [j for j in range(robot.n) if not low[j] <= wrapped[j] <= high[j]]
        if bad:
            listed = ", ".join(f"q{j + 1} = {math.degrees(q[j]):.1f}° not in [{math.degrees(robot.q_lower[j]):.0f}°, "
                               f"{math.degrees(robot.q_upper[j]):.0f}°] for any whole turn" for j in bad)
            raise ValueError(f"tilted_plane: start pose outside the joint limits less a {self.joint_margin_deg:g}° "
                             f"margin: {listed} (J's printed q(0) is one such pose, docs/tasks.md#tilted_plane)")
        _, _, jac, _, _ = robot.task_kinematics(q, np.zeros(robot.n))
        cond = float(np.linalg.cond(jac))
        if not cond <= self.max_condition:
            raise ValueError(f"tilted_plane: start pose is near a singularity, cond(J) = {cond:.3g} > "
                             f"task.max_condition = {self.max_condition:g}")
        self.initial_condition = cond
        return cond

    # ------------------------------------------------------------------ metrics
    def metrics(self, series: dict) -> dict:
        out = impact_metrics(series["t"], series["f_n"], series["f_d"], series["e_task"], series["tau"],
                             settle=self.impact_settle, motion_start=self.circle_start)
        out["initial_jacobian_condition"] = self.initial_condition
        out["approach_speed_max"] = approach_speed_max(series["t"], series["x"], series["f_n"], self.normal)
        return out


def approach_speed_max(t: np.ndarray, x: np.ndarray, f_n: np.ndarray, normal: np.ndarray) -> float:
    """The largest tool speed toward the surface, n1·ẋ (m/s), over the free-space approach (the samples before
    the first with f_n > 0; the whole run when it never touches). ẋ by central differences of the logged tool
    point. J eq. (16): the objective impedance keeps it below F_d/C_d. NaN with fewer than 3 samples."""
    if len(t) < 3:
        return float("nan")
    touching = np.nonzero(f_n > 0.0)[0]
    end = int(touching[0]) if len(touching) else len(t)
    if end < 2:
        return float("nan")
    speed = np.gradient(x @ np.asarray(normal, dtype=float), t)
    return float(np.max(speed[:end]))

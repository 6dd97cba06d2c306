"""Task ``ellipse`` (HF96 §2, §4): follow the contour of an elliptic cylinder of unknown shape with a moving
task frame and repetitive contour correction.

Model: docs/tasks.md#ellipse. The truth — semi-axes, centre and orientation of an elliptic cylinder standing on a table
— is configuration (``semi_axes``, ``center``, ``angle_deg``) and unknown to the controller. What the
controller is told: the nominal centre (``nominal_center``), the stiffness k̂_e (HF96: k_e = 10 N/mm known;
``ke_nominal`` × ``uncertainty.ke_scale``) and the initial virtual desired contour, a circle of radius
``radius`` around the nominal centre with a sinusoidal height (HF96 §4, period 4 s):

    x̂(t) = c + r(θ)(cos θ, sin θ),  z(t) = z_0 + A(1 − cos θ),  θ = ωt, ω = 2π/T, r ≡ R in lap 1.

f_d = F − F_s e^(−t/τ_f) (HF96: 10 − 5 e^(−t) N); the robot starts at rest pressed into the surface by
f_d(0)/k_e (5 N) at the foot of the normal from the first virtual point, tool pointing down (the arm cannot
hold the tool horizontal, docs/robots.md#arm5dof; the tool point is the centre of a ball tip of radius → 0).

The repetitive contour correction belongs to the task, so every controller consumes the same signals
(HF96 eqs. (4)–(12), choices of docs/tasks.md#ellipse), once per control sample from the tool position x_p and the
measured force f (the force the tool exerts, into the surface):

- moving frame: n1 = f/‖f‖ when ‖f‖ > ``force_threshold``, else the last n1 (and no contact point);
  n2 = normalized (I − n1n1ᵀ) x̂̇ (HF96's n2 = e_t/‖e_t‖ flips when ‖e_t‖ ≈ 0 and is undefined at t = 0),
  the last n2 when that vanishes; n3 = n1 × n2. R = [n1 n2 n3] is a proper rotation;
- contact point on the undeformed surface x_s = x_p − f/k̂_e = x_p − (f_n/k̂_e) n1 — back along −n1, since
  n1 points into the surface (HF96 writes x_s = x_p + f_c/k_e with f_c = −f the force on the robot);
- e_v = x̂ − x_s, e_t = e_v − (e_v·n1) n1, desired position x_pd = x_s + e_t + (f_d/k̂_e) n1 (eq. 12) with
  ẋ_pd = (I − n1n1ᵀ) x̂̇ + (ḟ_d/k̂_e) n1 and the full ẍ_pd = x̂̈ + (f̈_d/k̂_e) n1 (projecting it drops the
  centripetal term). Controllers never differentiate x_pd (it contains the measured force);
- contour storage (``contour_storage``): ``polar`` (default, docs/tasks.md#ellipse) keeps every contact point by its
  polar angle φ about the nominal centre (unwrapped); at each lap change the last full turn of points,
  φ ∈ (φ_last − 2π, φ_last], is fitted by a least-squares Fourier series r(θ) with ``harmonics`` harmonics,
  and the next lap follows x̂ = c + r(θ)(cos θ, sin θ) on the nominal timing θ = ωt and height z(t).
  ``phase`` is HF96's literal "same phase" x̂_{k+1}(t) = x_s(t − T) (x(ψ), y(ψ) fitted over the previous
  lap's phase ψ): it replays lap 1's timing and adds the tool's lag every lap (docs/tasks.md#ellipse). A fit covering
  less than ``min_coverage`` of a turn keeps the previous contour (``contour_updates_skipped``).

``Reference.surface_point`` is the virtual contour point x̂(t): the controller's current nominal surface
(``afhc`` measures x_c1 from it).

Feasibility (docs/tasks.md#ellipse): inside the object the virtual point must stay between the surface and its centre of
curvature, d < ρ at the foot of its normal (on the major axis: R > a − b²/a); the contact point then moves
ρ/(ρ − d) times faster than the foot of a point on the surface. The constructor refuses an initial contour
that violates it and warns when the speed ratio exceeds ``speed_ratio_warn``.

Metrics: per lap, the RMS and max closest-point horizontal distance from the lap's virtual contour to the
true ellipse (``contour_rms_per_lap``, ``contour_max_per_lap``; lap 1 for 60 × 45 mm: 5.45 / 10.0 mm), the
force error, ‖x_pd − x_p‖ (HF96 Fig. 5) and tangential error RMS per lap, the distance of the recorded
contact points from the true ellipse, how far the virtual and the contact point run behind the nominal
polar angle, and the virtual contours themselves (72 points per lap, for plots).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from fsmc_lab.core.contact import ContactModel, EllipticCylinder
from fsmc_lab.core.metrics import per_window_rms
from fsmc_lab.core.schema import core_fields, default_of, param
from fsmc_lab.core.tasks.base import CONFIG_ONLY_KEYS, Reference, TaskConf, told_stiffness

CONTOUR_STORAGES = ("polar", "phase")


@dataclass
class EllipseTaskConf(TaskConf):
    """Config schema of ``ellipse`` (``conf/task/ellipse.yaml``); the fields of :class:`EllipseTask`."""

    name: str = param("ellipse", choices=("ellipse",))
    robot: str = param("arm5dof")
    duration: float = param(12.0, "s", "> 0")
    semi_axes: list[float] = param([0.060, 0.045], "m", "> 0", length=2)
    center: list[float] = param([0.50, 0.0], "m", length=2)
    angle_deg: float = param(0.0, "deg")
    nominal_center: list[float] = param([0.50, 0.0], "m", length=2)
    radius: float = param(0.05, "m", "> 0")
    period: float = param(4.0, "s", "> 0")
    table_height: float = param(0.465, "m")
    cylinder_height: float = param(0.07, "m", "> 0")
    path_base: float = param(0.01, "m", ">= 0")
    height_amplitude: float = param(0.025, "m", ">= 0")
    force_final: float = param(10.0, "N", ">= 0")
    force_step: float = param(5.0, "N")
    force_time_constant: float = param(1.0, "s", "> 0")
    force_threshold: float = param(0.5, "N", ">= 0")
    contour_storage: str = param("polar", choices=CONTOUR_STORAGES)
    harmonics: int = param(8, "", ">= 0")
    min_coverage: float = param(0.75, "turn", "(0, 1]")
    speed_ratio_warn: float = param(3.0, "", "> 0")
    q_guess: dict[str, list[float]] = param({"arm5dof": [0.271, 0.807, -3.309, 0.0, -0.639],
                                             "puma560": [0.271, 0.706, -3.289, 0.0, -0.558, 0.0],
                                             "puma560_3link": [0.271, 0.494, -3.210]}, "rad")


#: Desired tool rotation: tool z axis straight down (as on the circle task); only the z column matters on
#: the 5-DOF arm, whose roll about the tool axis is not controlled.
TOOL_DOWN = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])
#: Points per lap of the contour metrics (uniform in θ, i.e. in time) and of the stored plot contours.
METRIC_POINTS = 720
PLOT_POINTS = 72
#: Angular bins of the coverage check.
COVERAGE_BINS = 72


class FourierSeries:
    """f(θ) = a_0 + Σ_{h=1..H} (a_h cos hθ + b_h sin hθ), coefficients [a_0, a_1, b_1, …, a_H, b_H]."""

    def __init__(self, coefficients) -> None:
        self.coefficients = np.asarray(coefficients, dtype=float)
        self.harmonics = (len(self.coefficients) - 1) // 2
        self._h = np.arange(1, self.harmonics + 1, dtype=float)
        self._a = self.coefficients[1::2]
        self._b = self.coefficients[2::2]

    @classmethod
    def fit(cls, angle: np.ndarray, value: np.ndarray, harmonics: int) -> FourierSeries:
        """Least-squares fit to samples (angle, value), rad and any unit."""
        h = np.arange(1, harmonics + 1)
        phase = np.outer(angle, h)
        design = np.empty((len(angle), 2 * harmonics + 1))
        design[:, 0] = 1.0
        design[:, 1::2] = np.cos(phase)
        design[:, 2::2] = np.sin(phase)
        coefficients, *_ = np.linalg.lstsq(design, value, rcond=None)
        return cls(coefficients)

    def __call__(self, theta: float) -> tuple[float, float, float]:
        """f, f′, f″ at θ."""
        if self.harmonics == 0:
            return float(self.coefficients[0]), 0.0, 0.0
        c, s = np.cos(self._h * theta), np.sin(self._h * theta)
        ac, bs = self._a * c, self._b * s
        value = self.coefficients[0] + float(np.sum(ac + bs))
        d1 = float(np.sum(self._h * (self._b * c - self._a * s)))
        d2 = -float(np.sum(self._h * self._h * (ac + bs)))
        return value, d1, d2

    def values(self, theta: np.ndarray) -> np.ndarray:
        """f at many angles."""
        phase = np.outer(theta, self._h)
        return self.coefficients[0] + np.cos(phase) @ self._a + np.sin(phase) @ self._b


class PolarContour:
    """Planar closed curve P(θ) = c + r(θ)(cos θ, sin θ) about the nominal centre c (docs/tasks.md#ellipse)."""

    def __init__(self, center, radius: FourierSeries) -> None:
        self.center = np.asarray(center, dtype=float)
        self.radius = radius

    def point(self, theta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """P, dP/dθ, d²P/dθ² (m, m/rad, m/rad²)."""
        r, dr, ddr = self.radius(theta)
        c, s = math.cos(theta), math.sin(theta)
        # u = (c, s), u⊥ = (−s, c): P′ = r′u + r u⊥, P″ = (r″ − r)u + 2r′u⊥.
        return (np.array([self.center[0] + r * c, self.center[1] + r * s]),
                np.array([dr * c - r * s, dr * s + r * c]),
                np.array([(ddr - r) * c - 2.0 * dr * s, (ddr - r) * s + 2.0 * dr * c]))

    def points(self, theta: np.ndarray) -> np.ndarray:
        r = self.radius.values(theta)
        return np.column_stack((self.center[0] + r * np.cos(theta), self.center[1] + r * np.sin(theta)))


class PhaseContour:
    """Planar closed curve P(ψ) = c + (X(ψ), Y(ψ)) over the lap phase ψ (HF96's "same phase" storage)."""

    def __init__(self, center, x: FourierSeries, y: FourierSeries) -> None:
        self.center = np.asarray(center, dtype=float)
        self.x, self.y = x, y

    def point(self, theta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        x, dx, ddx = self.x(theta)
        y, dy, ddy = self.y(theta)
        return (np.array([self.center[0] + x, self.center[1] + y]), np.array([dx, dy]), np.array([ddx, ddy]))

    def points(self, theta: np.ndarray) -> np.ndarray:
        return np.column_stack((self.center[0] + self.x.values(theta), self.center[1] + self.y.values(theta)))


def curvature_check(surface: EllipticCylinder, points: np.ndarray) -> tuple[float, float]:
    """(margin, speed ratio) of a closed virtual contour, points (N, 2) in order, against the true ellipse
    (docs/tasks.md#ellipse).

    The contact point settles at the foot of the normal from the virtual point. That foot is unique and moves
    continuously only while the virtual point stays off the ellipse's medial axis, the segment of the major
    axis between the two vertices' centres of curvature, |u| ≤ a − b²/a (on it two feet are equally near and
    the contact would jump): on a centred circle of radius R this is the R > a − b²/a of docs/tasks.md#ellipse. Near the
    foot, with radius of curvature ρ there and distance d, the contact point moves ρ/(ρ − d) times as fast as the foot
    of a virtual point on the surface would (inside the ellipse; ρ/(ρ + d) < 1 outside).

    Returns the margin, m — the smaller of min(ρ − d) over the points inside the ellipse and, where the
    contour crosses the major axis at u*, |u*| − (a − b²/a) (negative: it crosses the medial axis) — and the
    largest speed ratio (inf when the margin is ≤ 0).
    """
    a, b = surface.a, surface.b
    medial_end = a - b * b / a
    margin, ratio = math.inf, 0.0
    local = [surface._local((x, y)) for x, y in points]
    for u, v in local:
        t = surface.closest_parameter(u, v)
        d = math.hypot(u - a * math.cos(t), v - b * math.sin(t))
        rho = (a * a * math.sin(t) ** 2 + b * b * math.cos(t) ** 2) ** 1.5 / (a * b)
        gap = rho - d if (u / a) ** 2 + (v / b) ** 2 < 1.0 else rho + d
        margin = min(margin, gap)
        ratio = max(ratio, rho / gap if gap > 0 else math.inf)
    for (u0, v0), (u1, v1) in zip(local, local[1:] + local[:1], strict=True):
        if (v0 <= 0.0 < v1) or (v1 <= 0.0 < v0):  # crosses the major axis
            u = u0 + (u1 - u0) * (0.0 - v0) / (v1 - v0)
            margin = min(margin, abs(u) - medial_end)
    if margin <= 0.0:
        ratio = math.inf
    return float(margin), float(ratio)


@dataclass
class EllipseTask(core_fields(EllipseTaskConf, skip=CONFIG_ONLY_KEYS)):
    """HF96 contour following of an unknown elliptic cylinder (module docstring; docs/tasks.md#ellipse).

    Parameters
    ----------
    ke : float
        True environment stiffness k_e, N/m (HF96: 10 N/mm).
    be : float
        True environment damping b_e, N s/m.
    ke_nominal : float or None
        The controller's k̂_e, N/m (None = the truth, as in HF96); × ``uncertainty.ke_scale``.
    semi_axes : (a, b)
        True semi-axes, m (HF96's are unreadable: default 60 × 45 mm, docs/tasks.md#ellipse).
    center : (x, y)
        True centre of the ellipse, m.
    angle_deg : float
        True orientation of the semi-axis a about z, deg.
    nominal_center : (x, y)
        Centre the controller is told: the initial circle's centre and the pole of the polar storage, m.
    radius : float
        Radius R of the initial virtual circle, m (HF96: 50 mm).
    period : float
        Time per lap T, s (HF96: 4 s; also the window of the per-lap metrics).
    table_height : float
        z_t, the bottom of the cylinder, m.
    cylinder_height : float
        Height of the cylinder above z_t, m (docs/tasks.md#ellipse: 0.07; the path must stay off its rims).
    path_base : float
        z_0 − z_t, height of the path's lowest point above the table, m.
    height_amplitude : float
        A of z = z_0 + A(1 − cos θ), m (HF96: 25 mm).
    force_final, force_step : float
        F and F_s of f_d = F − F_s e^(−t/τ_f), N (HF96: 10 and 5; f_d(0) = F − F_s is the initial force).
    force_time_constant : float
        τ_f, s.
    force_threshold : float
        Below this measured force the frame keeps its last n1 and no contact point is recorded, N.
    contour_storage : str
        ``polar`` (store by polar angle, docs/tasks.md#ellipse) or ``phase`` (HF96's same phase).
    harmonics : int
        Harmonics of the periodic least-squares fit of the stored contour.
    min_coverage : float
        Fraction of a turn (in 5° bins) the stored points must cover to replace the contour.
    speed_ratio_warn : float
        Warn when the initial contour makes the contact point run this many times faster (docs/tasks.md#ellipse).
    duration : float
        Run length, s (three laps).
    q_guess : dict
        Inverse-kinematics seed of the start pose per robot name, rad.
    """

    name: str = field(default="ellipse", init=False)
    default_robot: str = field(default=default_of(EllipseTaskConf, "robot"), init=False)

    def __post_init__(self) -> None:
        if not self.ke > 0 or self.be < 0:
            raise ValueError("task.ke must be > 0 and task.be >= 0")
        if self.ke_nominal is not None and not self.ke_nominal > 0:
            raise ValueError("task.ke_nominal must be > 0")
        self.semi_axes = tuple(float(v) for v in self.semi_axes)
        self.center = tuple(float(v) for v in self.center)
        self.nominal_center = tuple(float(v) for v in self.nominal_center)
        if len(self.semi_axes) != 2 or min(self.semi_axes) <= 0:
            raise ValueError(f"task.semi_axes needs two positive values [a, b] (m), got {list(self.semi_axes)}")
        for key in ("center", "nominal_center"):
            if len(getattr(self, key)) != 2:
                raise ValueError(f"task.{key} needs [x, y] (m), got {list(getattr(self, key))}")
        for key in ("radius", "period", "duration", "force_time_constant", "cylinder_height"):
            if not getattr(self, key) > 0:
                raise ValueError(f"task.{key} must be > 0")
        if self.path_base < 0 or self.height_amplitude < 0 \
                or self.path_base + 2.0 * self.height_amplitude > self.cylinder_height:
            raise ValueError("the path height z_0 + A(1 - cos θ) must stay within the cylinder: need "
                             "0 <= task.path_base and task.path_base + 2 task.height_amplitude <= "
                             "task.cylinder_height")
        if self.force_step > self.force_final or self.force_final - self.force_step <= self.force_threshold:
            raise ValueError("the initial force f_d(0) = task.force_final - task.force_step must exceed "
                             "task.force_threshold (the start is in contact)")
        if self.contour_storage not in CONTOUR_STORAGES:
            raise ValueError(f"task.contour_storage must be one of {', '.join(CONTOUR_STORAGES)}, "
                             f"got {self.contour_storage!r}")
        if int(self.harmonics) != self.harmonics or not 0 <= self.harmonics <= 40:
            raise ValueError("task.harmonics must be an integer in [0, 40]")
        self.harmonics = int(self.harmonics)
        if not 0 < self.min_coverage <= 1:
            raise ValueError("task.min_coverage must be in (0, 1]")
        z_t = self.table_height
        self.surface = EllipticCylinder(self.center, self.semi_axes, (z_t, z_t + self.cylinder_height),
                                        math.radians(self.angle_deg))
        self.z0 = z_t + self.path_base
        self.omega = 2.0 * math.pi / self.period
        self.time_only = False  # the reference depends on the measured force and tool position
        # Feasibility of the initial virtual contour (docs/tasks.md#ellipse): refuse beyond the centre of curvature.
        theta = np.linspace(0.0, 2.0 * math.pi, METRIC_POINTS, endpoint=False)
        initial = self._initial_contour()
        self.curvature_margin, self.contact_speed_ratio = curvature_check(self.surface, initial.points(theta))
        a, b = self.semi_axes
        if self.curvature_margin <= 0.0:
            raise ValueError(
                f"task ellipse: the initial virtual contour (circle R = {self.radius * 1e3:.1f} mm about "
                f"{list(self.nominal_center)}) passes beyond the centre of curvature of the {a * 1e3:.1f} x "
                f"{b * 1e3:.1f} mm ellipse by {-self.curvature_margin * 1e3:.2f} mm (needs R > a - b^2/a = "
                f"{(a - b * b / a) * 1e3:.1f} mm on a centred major axis): the contact point would jump; "
                f"enlarge task.radius or start the virtual contour outside the object")
        if self.contact_speed_ratio > self.speed_ratio_warn:
            warnings.warn(
                f"task ellipse: the initial virtual contour passes {self.curvature_margin * 1e3:.1f} mm before "
                f"the centre of curvature; the contact point runs up to {self.contact_speed_ratio:.1f}x faster "
                f"than on the surface (expect large lap-1 errors or contact loss)", stacklevel=3)
        self.dt, self.control_period = 0.5e-3, 0.5e-3  # defaults; the config layer sets them
        self.reset()

    # ------------------------------------------------------------------ environment
    def contact_model(self) -> ContactModel:
        return ContactModel(self.surface, self.ke, self.be)

    @property
    def path_center(self) -> np.ndarray:
        """Centre of the nominal path (nominal centre, mid height), m: what the controller is told."""
        return np.array([*self.nominal_center, self.z0 + self.height_amplitude])

    def _initial_contour(self):
        if self.contour_storage == "polar":
            return PolarContour(self.nominal_center, FourierSeries([self.radius]))
        return PhaseContour(self.nominal_center, FourierSeries([0.0, self.radius, 0.0]),
                            FourierSeries([0.0, 0.0, self.radius]))

    def desired_force(self, t: float) -> tuple[float, float, float]:
        """f_d, ḟ_d, f̈_d of f_d = F − F_s e^(−t/τ_f) (HF96 §4)."""
        decay = self.force_step * math.exp(-max(t, 0.0) / self.force_time_constant)
        tau = self.force_time_constant
        return self.force_final - decay, decay / tau, -decay / (tau * tau)

    def height(self, theta: float) -> tuple[float, float, float]:
        """z, dz/dθ, d²z/dθ² of the nominal height z_0 + A(1 − cos θ)."""
        amplitude = self.height_amplitude
        return self.z0 + amplitude * (1.0 - math.cos(theta)), amplitude * math.sin(theta), \
            amplitude * math.cos(theta)

    def virtual(self, t: float, lap: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Virtual desired contour x̂(t), ẋ̂, ẍ̂ of lap ``lap`` (default: the current one), world, m."""
        contour = self._contours[min(self._lap if lap is None else lap, len(self._contours) - 1)]
        theta = self.omega * t
        xy, dxy, ddxy = contour.point(theta)
        z, dz, ddz = self.height(theta)
        w = self.omega
        return (np.array([xy[0], xy[1], z]), w * np.array([dxy[0], dxy[1], dz]),
                w * w * np.array([ddxy[0], ddxy[1], ddz]))

    # ------------------------------------------------------------------ reference
    def new_reference(self, uncertainty=None) -> Reference:
        """The reference with what the controller is told (k̂_e) and the frame at the start."""
        ref = Reference()
        ref.ke_nominal = told_stiffness(self.ke, self.ke_nominal, uncertainty)
        ref.rotation[:] = TOOL_DOWN
        self._start_frame(ref)
        self.update_reference(ref, 0.0)
        return ref

    @staticmethod
    def _inward_normal(velocity: np.ndarray) -> np.ndarray:
        """Horizontal unit normal of a counter-clockwise contour pointing into it (left of the motion)."""
        normal = np.array([-velocity[1], velocity[0], 0.0])
        return normal / math.sqrt(float(normal @ normal))

    def _start_frame(self, ref: Reference) -> None:
        """n1 = inward normal of the initial virtual contour, n2 along its velocity (before any force)."""
        _, v, _ = self.virtual(0.0, lap=0)
        n1 = self._inward_normal(v)
        n2 = v - float(v @ n1) * n1
        n2 /= np.linalg.norm(n2)
        ref.frame[:, 0], ref.frame[:, 1], ref.frame[:, 2] = n1, n2, np.cross(n1, n2)

    def reset(self) -> None:
        """Back to lap 1: initial contour, no recorded contact points."""
        self._contours = [self._initial_contour()]
        self._lap = 0
        # Recorded contact points, rows [t, x_s (3), φ] (φ unwrapped), the first _n_records valid; room for a
        # point per control sample of the run (grown if needed).
        self._records = np.empty((min(int(self.duration / self.control_period) + 2, 1 << 16), 5))
        self._n_records = 0
        self._phi_raw = 0.0
        self.contour_updates_skipped = 0
        self._distance_to_contour = self.surface.distance_to_contour

    def compile_metrics(self) -> None:
        """Until the next :meth:`reset`, the metrics' distances to the contour on the kernel
        (:class:`~fsmc_lab.core.tasks.references_compiled.CompiledContourDistance`, what the compiled loop uses:
        the distance of every recorded contact point costs 0.3 µs instead of 15). Equal to the Python's but for
        points outside the ellipse, where libm's hypot in the kernel's root bracket moves the distance by an ulp."""
        from fsmc_lab.core.tasks.references_compiled import CompiledContourDistance

        self._distance_to_contour = CompiledContourDistance(self.surface)

    @property
    def _record_t(self) -> np.ndarray:
        return self._records[:self._n_records, 0]

    @property
    def _record_xyz(self) -> np.ndarray:
        return self._records[:self._n_records, 1:4]

    @property
    def _record_phi(self) -> np.ndarray:
        return self._records[:self._n_records, 4]

    def _reserve_record(self) -> None:
        """Keep a free row for the next recorded point (the compiled reference writes it unchecked)."""
        if self._n_records == len(self._records):
            self._records = np.concatenate([self._records, np.empty_like(self._records)])

    def update_reference(self, ref: Reference, t: float, tool_position=None, measured_force=None) -> None:
        """Moving frame, contact point and desired signals at time t (module docstring).

        Without a measurement (``tool_position`` None, e.g. gain design along the nominal path) the contact
        point is taken on the virtual contour and nothing is recorded.
        """
        f_d, df_d, ddf_d = self.desired_force(t)
        laps = t / self.period
        lap = int(math.floor(laps + 1e-12))
        frame = ref.frame
        n1 = frame[:, 0].copy()
        inv_ke = 1.0 / ref.ke_nominal
        measured = tool_position is not None and measured_force is not None
        if measured:
            while self._lap < lap:
                self._next_contour()
        x_hat, v_hat, a_hat = self.virtual(t, lap if not measured else None)
        if measured:
            force = np.asarray(measured_force, dtype=float)
            f_n = math.sqrt(float(force @ force))
            x_s = np.asarray(tool_position, dtype=float) - force * inv_ke
            if f_n > self.force_threshold:
                n1 = force / f_n
                self._record(t, x_s)
        else:
            n1 = self._inward_normal(v_hat)
            x_s = x_hat
        e_v = x_hat - x_s
        e_t = e_v - float(e_v @ n1) * n1
        ref.position[:] = x_s + e_t + f_d * inv_ke * n1
        v_t = v_hat - float(v_hat @ n1) * n1
        ref.velocity[:] = v_t + df_d * inv_ke * n1
        ref.acceleration[:] = a_hat + ddf_d * inv_ke * n1
        speed = math.sqrt(float(v_t @ v_t))
        n2 = v_t / speed if speed > 1e-9 else frame[:, 1] - float(frame[:, 1] @ n1) * n1
        n2 = n2 / math.sqrt(float(n2 @ n2))
        frame[:, 0], frame[:, 1], frame[:, 2] = n1, n2, np.cross(n1, n2)
        ref.force, ref.force_rate = f_d, df_d
        ref.surface_point[:] = x_hat
        ref.lap = lap
        ref.phase = laps - lap

    def compiled_update_reference(self):
        """:meth:`update_reference` by the kernel :func:`fsmc_lab.kernels.references.ellipse_reference` (fast
        backend): same arguments, same state (lap, contours, recorded points). A call without a measurement
        runs the Python; the fit of the next lap's contour stays in Python (once per lap)."""
        from fsmc_lab.core.tasks.references_compiled import PackedReference, pack_contour, pack_ellipse
        from fsmc_lab.kernels.references import ellipse_reference

        packed, python_update = PackedReference(pack_ellipse(self)), self.update_reference
        packed_contour = [None, None]  # (work array, contour) last written into it

        def start_sample(ref, t):
            """The Python part of a sample at t: the lap's contour fitted (at a lap's first sample) and packed.
            Returns (the work array, lap, laps)."""
            work = packed.work_for(ref)
            laps = t / self.period
            lap = int(math.floor(laps + 1e-12))
            while self._lap < lap:
                self._next_contour()
            contour = self._contours[-1]
            if contour is not packed_contour[1] or work is not packed_contour[0]:
                pack_contour(work, contour)
                packed_contour[:] = work, contour
            return work, lap, laps

        def update_reference(ref, t, tool_position=None, measured_force=None) -> None:
            if tool_position is None or measured_force is None:
                return python_update(ref, t, tool_position, measured_force)
            work, lap, laps = start_sample(ref, t)
            records = self._records  # with a free row: reset, _record and _reserve_record keep one
            ref.force, ref.force_rate, self._n_records, self._phi_raw = ellipse_reference(
                work, t, ref.ke_nominal, tool_position, measured_force, records, self._n_records, self._phi_raw)
            if self._n_records == len(records):
                self._reserve_record()
            ref.lap, ref.phase = lap, laps - lap

        # What a whole compiled run (core/sim_compiled.py) calls instead: the kernel, its packed reference, the
        # sample's Python part (at the laps' first samples) and this task (its recorded points).
        update_reference.kernel, update_reference.packed = ellipse_reference, packed
        update_reference.start_sample, update_reference.task = start_sample, self
        return update_reference

    def _record(self, t: float, x_s: np.ndarray) -> None:
        dx, dy = x_s[0] - self.nominal_center[0], x_s[1] - self.nominal_center[1]
        raw = math.atan2(dy, dx)
        n = self._n_records
        if n:
            step = (raw - self._phi_raw + math.pi) % (2.0 * math.pi) - math.pi
            phi = self._records[n - 1, 4] + step
        else:
            phi = raw
        self._phi_raw = raw
        self._records[n] = (t, x_s[0], x_s[1], x_s[2], phi)
        self._n_records = n + 1
        self._reserve_record()

    def _next_contour(self) -> None:
        """Fit the contour of the next lap from the stored contact points (or keep the current one)."""
        self._lap += 1
        contour = self._fit_contour()
        if contour is None:
            contour = self._contours[-1]
            self.contour_updates_skipped += 1
        self._contours.append(contour)

    def _fit_contour(self):
        if not self._n_records:
            return None
        phi, xyz = self._record_phi, self._record_xyz
        cx, cy = self.nominal_center
        if self.contour_storage == "polar":
            keep = phi > phi[-1] - 2.0 * math.pi
            angle = phi[keep]
        else:
            t = np.asarray(self._record_t)
            keep = (t >= (self._lap - 1) * self.period) & (t < self._lap * self.period)
            angle = self.omega * t[keep]
        if not keep.any():
            return None
        bins = np.floor(np.mod(angle, 2.0 * math.pi) / (2.0 * math.pi) * COVERAGE_BINS).astype(int)
        if len(np.unique(bins)) < self.min_coverage * COVERAGE_BINS:
            return None
        dx, dy = xyz[keep, 0] - cx, xyz[keep, 1] - cy
        if self.contour_storage == "polar":
            return PolarContour(self.nominal_center, FourierSeries.fit(angle, np.hypot(dx, dy), self.harmonics))
        return PhaseContour(self.nominal_center, FourierSeries.fit(angle, dx, self.harmonics),
                            FourierSeries.fit(angle, dy, self.harmonics))

    def initial_state(self, robot) -> tuple[np.ndarray, np.ndarray]:
        """At rest, pressed f_d(0)/k_e into the true surface at the foot of the normal from the first virtual
        point, tool pointing down (5/6 DOF)."""
        if robot.task_dim not in (3, 5, 6):
            raise ValueError(f"task ellipse needs a 3-, 5- or 6-dimensional task space, not {robot.name}")
        x_hat, _, _ = self.virtual(0.0, lap=0)
        foot = self.surface.closest_point(x_hat)
        _, n1 = self.surface.penetration(foot)
        f0, _, _ = self.desired_force(0.0)
        start = foot + (f0 / self.ke) * n1
        guess = self.q_guess.get(robot.name)
        if guess is None:
            raise ValueError(f"task.q_guess has no start-pose seed for robot {robot.name!r}")
        guess = np.asarray(guess, dtype=float)
        if guess.shape != (robot.n,):
            raise ValueError(f"task.q_guess.{robot.name} needs {robot.n} values")
        axis = None if robot.task_dim == 3 else (TOOL_DOWN[:, 2] if robot.task_dim == 5 else TOOL_DOWN)
        q0 = robot.inverse_kinematics_position(start, guess, target_axis=axis)
        return q0, np.zeros(robot.n)

    # ------------------------------------------------------------------ results
    def contours(self) -> list:
        """The virtual contour of every lap started so far (lap 1 = the initial circle)."""
        return list(self._contours)

    def contact_points(self) -> np.ndarray:
        """Recorded contact points x_s (N, 3), m."""
        return self._record_xyz.copy()

    def true_contour(self, n: int = PLOT_POINTS, z: float | None = None) -> np.ndarray:
        """Points (n, 3) of the true ellipse at height z (default: the path's mean height)."""
        t = np.linspace(0.0, 2.0 * math.pi, n + 1)
        s = self.surface
        u, v = s.a * np.cos(t), s.b * np.sin(t)
        height = self.z0 + self.height_amplitude if z is None else z
        return np.column_stack((s.center[0] + s.cos_angle * u - s.sin_angle * v,
                                s.center[1] + s.sin_angle * u + s.cos_angle * v,
                                np.full(n + 1, height)))

    def contour_path(self, lap: int, n: int = PLOT_POINTS) -> np.ndarray:
        """The virtual contour of ``lap`` (0-based) as a closed 3-D strip at the nominal height, m."""
        theta = np.linspace(0.0, 2.0 * math.pi, n + 1)
        xy = self._contours[lap].points(theta)
        z = self.z0 + self.height_amplitude * (1.0 - np.cos(theta))
        return np.column_stack((xy, z))

    def recording_paths(self) -> dict:
        """Extra 3-D line strips for the recording: the true ellipse, each lap's virtual contour and the
        recorded contact path (HF96 Fig. 7 in 3-D)."""
        paths = {"contour/true_ellipse": self.true_contour(180)}
        for lap in range(len(self._contours)):
            paths[f"contour/virtual_lap_{lap + 1}"] = self.contour_path(lap, 180)
        points = self.contact_points()
        if len(points) > 1:
            stride = max(1, len(points) // 4000)
            paths["contour/contact_path"] = points[::stride]
        return paths

    def metrics(self, series: dict) -> dict:
        """Per-lap contour, force, position and tangential errors (HF96; docs/metrics.md#per-period-and-per-lap)."""
        t = series["t"]
        if not len(t):
            return {}
        force_error = series["f_n"] - series["f_d"]
        position_error = np.linalg.norm(series["x_d"] - series["x"], axis=1)
        tangential = np.linalg.norm(series["e_task"][:, 1:3], axis=1)
        out = {
            "force_rms_per_lap": per_window_rms(t, force_error, self.period),
            "position_rms_per_lap": per_window_rms(t, position_error, self.period),
            "tangential_rms_per_lap": per_window_rms(t, tangential, self.period),
            # the height z of the path (HF96's ellipse rises and falls along the lap)
            "height_rms_per_lap": per_window_rms(t, series["x_d"][:, 2] - series["x"][:, 2], self.period),
        }
        n_laps = min(len(out["force_rms_per_lap"]), len(self._contours))
        theta = np.linspace(0.0, 2.0 * math.pi, METRIC_POINTS, endpoint=False)
        plot_theta = np.linspace(0.0, 2.0 * math.pi, PLOT_POINTS, endpoint=False)
        rms, peak, shapes = [], [], []
        for lap in range(n_laps):
            contour = self._contours[lap]
            distance = self._distance_to_contour(contour.points(theta))
            rms.append(float(np.sqrt(np.mean(distance**2))))
            peak.append(float(np.max(distance)))
            shapes.append(np.round(contour.points(plot_theta), 7).tolist())
        out["contour_rms_per_lap"], out["contour_max_per_lap"] = rms, peak
        points = self.contact_points()
        times = np.asarray(self._record_t)
        on_surface = []
        for lap in range(n_laps):
            mask = (times >= lap * self.period) & (times < (lap + 1) * self.period)
            if mask.any():
                d = self._distance_to_contour(points[mask, :2])
                on_surface.append(float(np.sqrt(np.mean(d**2))))
            else:
                on_surface.append(float("nan"))
        out["contact_point_error_rms_per_lap"] = on_surface
        # Timing along the contour: how far (polar angle about the nominal centre) the virtual point and the
        # contact point run behind the nominal angle θ = ωt, mean per lap (HF96's "same phase" storage makes
        # the virtual lag grow by the tool's lag every lap, docs/tasks.md#ellipse).
        cx, cy = self.nominal_center
        virtual_lag = []
        for lap in range(n_laps):
            xy = self._contours[lap].points(theta)
            polar = np.arctan2(xy[:, 1] - cy, xy[:, 0] - cx)
            virtual_lag.append(float(np.mean(np.angle(np.exp(1j * (theta - polar))))))
        out["virtual_lag_per_lap"] = virtual_lag
        phi = np.asarray(self._record_phi)
        contact_lag = []
        for lap in range(n_laps):
            mask = (times >= lap * self.period) & (times < (lap + 1) * self.period)
            contact_lag.append(float(np.mean(self.omega * times[mask] - phi[mask])) if mask.any() else float("nan"))
        out["contact_lag_per_lap"] = contact_lag
        out["contour_updates_skipped"] = self.contour_updates_skipped
        out["curvature_margin"] = self.curvature_margin
        out["contact_speed_ratio"] = self.contact_speed_ratio
        out["virtual_contour_xy_per_lap"] = shapes
        return out

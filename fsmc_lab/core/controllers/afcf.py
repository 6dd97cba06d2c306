"""``afcf``: adaptive fuzzy hybrid force/position control for contour following (Hsu & Fu, ICRA 1996).

PD on the sliding vector plus the decentralized adaptive fuzzy compensator of
:mod:`fsmc_lab.core.controllers.fuzzy_compensator`, on the moving frame and desired position of the ellipse
task (HF96 §3). With ``sim.backend=fast`` the law runs compiled (:mod:`fsmc_lab.kernels.adaptive`);
:meth:`AdaptiveFuzzyContourController.step` is its readable reference.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fsmc_lab.core.controllers.base import TaskSpaceModel
from fsmc_lab.core.controllers.fuzzy_compensator import (
    SLOPE_BOUNDS,
    AdaptiveFuzzyRotationConf,
    DecentralizedFuzzyCompensator,
    FuzzyCompensatorConf,
    axis_values,
    build_compensator,
    loop_figure,
    merged_params,
    sampling_slope_bounds,
    sliding_pd_gains,
)
from fsmc_lab.core.schema import defaults, param

COMPENSATOR_FRAMES = ("world", "task")


class AdaptiveFuzzyContourController:
    """``afcf``: HF96 adaptive fuzzy hybrid force/position control for contour following (docs/controllers.md#afcf).

    It consumes the moving frame R = [n1 n2 n3] and the desired position x_pd, ẋ_pd, ẍ_pd the ellipse task
    builds from the measured force (HF96 §2, eqs. (4)–(12); the repetitive contour correction is the
    task's), and applies HF96 §3 in HF's signs e = x_d − x:

    - e = [x_pd − x_p; e_orientation], s = ė + Λe (eq. 13; tilt axes as in ``afhc``,
      docs/robots.md#five-dof-tilt-coordinates);
    - F = K s + f_d + f_e + f_s (eq. 16), τ = Jᵀ F, no model terms (HF96's simulation), with
      f_d = f_dm n1 (eq. 5), f_e = (k̂_e/λ1) n1 n1ᵀ ė the "additional compensation" of eq. (14) (garbled;
      read, as in ``afhc``, from the closed loop K_s = diag(k̂_e/λ1 + k1, k2, …) it must produce, eq. (15));
      k̂_e is the task's (known in HF96), not adapted;
    - f_s: the decentralized adaptive fuzzy compensator shared with ``afhc``
      (:class:`DecentralizedFuzzyCompensator`, eqs. (17)–(22)): one table per axis on (x_cj, s_j),
      Θ̇_j = γ s_Δj ξ_j. HF96 writes e, s, F and x_c in the world frame {W}: ``compensator_frame = world``
      (default) runs the tables on world axes with x_c = x_p − origin (the nominal path centre the task
      gives), so a table remembers what it learned at a place of the contour from one lap to the next;
      ``task`` runs them on the moving-frame axes with x_c = Rᵀ(x_p − x̂) (x̂ the virtual contour point,
      ``Reference.surface_point``), like ``afhc`` on a fixed frame. Tilt axes (5 DOF): inputs −e_m, as afhc.

    Parameters
    ----------
    model : Robot
        The controller's nominal model (kinematics; gravity only with ``gravity_compensation``).
    k, lam : array (m,)
        K (N/(m/s), N·m/(rad/s)) and Λ (1/s) per task axis (moving frame).
    compensator : DecentralizedFuzzyCompensator or None
        f_s; None = no fuzzy term (PD on s only).
    compensator_frame : str
        ``world`` or ``task`` (see above).
    origin : (3,) array
        Origin of the world-frame position inputs, m.
    stiffness_damping : bool
        Whether F includes (k̂_e/λ1) ė_1 on n1 (f_e above).
    gravity_compensation : bool
        Add ĝ(q) of the controller's model (a variant; HF96 uses none).
    control_period : float
        T, s (the integration step of the fuzzy update).
    slope_bound, slope_bound_fraction : str, float
        As in ``afhc``: ``coupled`` or ``axis`` bound each table's learned slope ∂f_sj/∂s_j (in the
        compensator's axes) so that the (coupled / per-axis) loop figure stays below fraction × 2 at the
        current pose (refreshed every 10 ms); ``none`` = HF96's update. Default ``axis``, 0.7.

    Signals also include ``zoh_figure`` (max Re λ(T Ĥ_t⁻¹ D), D = diag(K (+ k̂_e/λ1)) + Pᵀ diag(∂f_s/∂s) P with
    P the task → compensator axes) and ``zoh_axis``, every 10 ms.
    """

    name = "afcf"
    stateful = True

    def __init__(self, model, k, lam, compensator: DecentralizedFuzzyCompensator | None,
                 compensator_frame: str, origin, stiffness_damping: bool, gravity_compensation: bool,
                 control_period: float, slope_bound: str = "none", slope_bound_fraction: float = 0.8) -> None:
        self.model = model
        self.task = TaskSpaceModel(model)
        m = model.task_dim
        self.m = m
        self.k, self.lam = sliding_pd_gains(model, k, lam, compensator)
        if compensator_frame not in COMPENSATOR_FRAMES:
            raise ValueError(f"controller.compensator_frame must be one of {', '.join(COMPENSATOR_FRAMES)}, "
                             f"got {compensator_frame!r}")
        if not control_period > 0:
            raise ValueError("the control period must be > 0")
        self.compensator = compensator
        self.world = compensator_frame == "world"
        self.compensator_frame = compensator_frame
        self.origin = np.asarray(origin, dtype=float).reshape(3)
        self.stiffness_damping = bool(stiffness_damping)
        self.gravity_compensation = bool(gravity_compensation)
        self.control_period = float(control_period)
        axes = range(m)
        self.signal_names = ("e_p_norm", *(f"s_hf_{j}" for j in axes), *(f"fs_{j}" for j in axes),
                             *(f"theta_norm_{j}" for j in axes), "zoh_axis", "zoh_figure")
        self.signals = np.zeros(len(self.signal_names))
        self.task_force = np.zeros(m)
        self.s = np.zeros(m)
        self.x_c = np.zeros(m)
        self.s_c = np.zeros(m)
        self.theta_stride = max(1, int(round(0.01 / self.control_period)))  # ‖Θ‖ logged every 10 ms
        if slope_bound not in ("coupled", "axis", "none") or not 0 < slope_bound_fraction <= 1:
            raise ValueError(f"controller.slope_bound must be coupled, axis or none (got {slope_bound!r}) and "
                             f"controller.slope_bound_fraction in (0, 1] (got {slope_bound_fraction})")
        self.slope_bound, self.slope_bound_fraction = slope_bound, float(slope_bound_fraction)
        self._rot = np.eye(m)
        self.reset()

    def reset(self) -> None:
        """Θ = 0 (HF96 §4: initial parameter matrix set to zero)."""
        if self.compensator is not None:
            self.compensator.reset()
            self.compensator.set_slope_bounds(None)  # set from the pose every 10 ms (slope_bound: coupled or axis)
        self.signals[:] = 0.0
        self.sample_count = 0

    def compiled_step(self):
        """This law on the kernels (:mod:`fsmc_lab.kernels.adaptive`, same signature as :meth:`step`), or None."""
        from fsmc_lab.core.controllers.adaptive_compiled import compiled_adaptive_law

        return compiled_adaptive_law(self)

    def _sampling_inertia(self, q, qd, frame) -> tuple[np.ndarray, np.ndarray]:
        """(Ĥ_t, P): task-frame inertia of the controller's model and the task → compensator axes rotation."""
        inertia, _ = self.model.task_dynamics(q, qd)
        rot = self._rot
        rot[:3, :3] = frame
        if self.m == 6:
            rot[3:, 3:] = frame
        inertia_t = rot.T @ inertia @ rot
        axes = np.eye(self.m)
        if self.world:
            axes[:3, :3] = frame
            if self.m == 6:
                axes[3:, 3:] = frame
        return inertia_t, axes

    def _base_damping(self, ke_nominal: float) -> np.ndarray:
        base = self.k.copy()
        if self.stiffness_damping:
            base[0] += ke_nominal / self.lam[0]
        return base

    def sampling_figure_at(self, q, qd, frame, slopes, ke_nominal: float) -> tuple[float, int]:
        """(figure, task axis) of the sampled velocity loop with the learned slopes (class docstring)."""
        return self._loop_figure(self._sampling_inertia(q, qd, frame), slopes, ke_nominal)

    def _loop_figure(self, inertia, slopes, ke_nominal: float) -> tuple[float, int]:
        inertia_t, axes = inertia
        damping = np.diag(self._base_damping(ke_nominal)) + axes.T @ np.diag(slopes) @ axes
        return loop_figure(inertia_t, damping, self.control_period)

    def _slope_bounds(self, inertia, ref) -> np.ndarray:
        """The bounds on the learned slopes at this pose, in the compensator's axes (``slope_bound``)."""
        inertia_t, axes = inertia
        base_c = np.diag(axes @ np.diag(self._base_damping(ref.ke_nominal)) @ axes.T)
        return sampling_slope_bounds(axes @ inertia_t @ axes.T, base_c, self.control_period,
                                     self.slope_bound_fraction, coupled=self.slope_bound == "coupled")

    def _log_sampling(self, slopes, inertia, ref) -> None:
        """Every 10 ms: ‖Θ_j‖ and the loop figure with the learned ``slopes`` into the signals."""
        sig, m = self.signals, self.m
        if self.compensator is not None:
            sig[1 + 2 * m:1 + 3 * m] = self.compensator.theta_norms()
        sig[-1], sig[-2] = self._loop_figure(inertia, slopes, ref.ke_nominal)

    def step(self, t, q, qd, force, ref) -> np.ndarray:
        task = self.task
        task.evaluate(q, qd, ref)
        m = self.m
        e, ed = task.e, task.ed  # project signs (x − x_d), task frame
        s = self.s
        np.multiply(self.lam, e, out=s)
        s += ed
        s *= -1.0  # HF: s = ė + Λe with e = x_d − x
        f = self.task_force
        np.multiply(self.k, s, out=f)
        f[0] += ref.force
        if self.stiffness_damping:
            f[0] += ref.ke_nominal / self.lam[0] * (-ed[0])
        comp = self.compensator
        stride = self.sample_count % self.theta_stride == 0
        inertia = self._sampling_inertia(q, qd, ref.frame) if stride else None  # for the bounds and the figure
        if comp is not None and self.slope_bound != "none" and stride:
            comp.set_slope_bounds(self._slope_bounds(inertia, ref))
        if comp is not None:
            frame, x_c, s_c = ref.frame, self.x_c, self.s_c
            rotate = self.world and m == 6  # 6 DOF: rotation-vector axes are in the task frame too
            if self.world:
                x_c[:3] = task.position - self.origin
                s_c[:3] = frame @ s[:3]
            else:
                x_c[:3] = frame.T @ (task.position - ref.surface_point)
                s_c[:3] = s[:3]
            x_c[3:] = frame @ e[3:] if rotate else e[3:]  # −e_m (docs/robots.md#five-dof-tilt-coordinates), rad
            s_c[3:] = frame @ s[3:] if rotate else s[3:]
            f_s = comp.evaluate(x_c, s_c)
            if self.world:
                f[:3] += frame.T @ f_s[:3]
                f[3:] += frame.T @ f_s[3:] if rotate else f_s[3:]
            else:
                f += f_s
            comp.adapt(s_c, self.control_period)
        tau = task.jac.T @ task.to_task_vector(f)
        if self.gravity_compensation:
            tau = tau + self.model.gravity(q)

        sig = self.signals
        sig[0] = float(np.linalg.norm(e[:3]))
        sig[1:1 + m] = s
        if comp is not None:
            sig[1 + m:1 + 2 * m] = comp.output
        if stride:
            self._log_sampling(comp.s_slopes(self.x_c, self.s_c) if comp is not None else np.zeros(m), inertia,
                               ref)
        self.sample_count += 1
        return tau

    def metrics(self, series: dict) -> dict:
        """The compensator's end-of-run metrics (:meth:`DecentralizedFuzzyCompensator.run_metrics`)."""
        t, ctrl = series["t"], series["ctrl"]
        if not len(t) or self.compensator is None:
            return {}
        return self.compensator.run_metrics(ctrl)


#: Our defaults (HF96 prints none): the gains of ``afhc`` (docs/controllers.md#afhc); world-frame position universes
#: about the nominal path centre (±80 mm covers a contour of up to 80 mm radius, ±40 mm the 50 mm height sweep). Two
#: departures, both from a mechanism found on the ellipse task (reports/notes/hsufu1996.md):
#: ``gravity_compensation`` on — without it gravity pulls the tool off the wall (26 N outwards at the start
#: vertex, of which the PD force loop passes 1/(1 + KΛ/k_e) = 1/7) and contact is lost at 0.14 s, before
#: the tables (Θ(0) = 0) have learnt it; the tilt s universe ±2 rad/s instead of ±0.5 — the learned slope of
#: the tilt tables otherwise reaches the zero-order-hold limit in lap 3 and the torque chatters at 1 kHz
#: (the afhc finding, module docstring).
@dataclass
class AfcfRotationConf(AdaptiveFuzzyRotationConf):
    s_universe: list[float] = param([-2.0, 2.0], "rad/s", length=2, order="<")


@dataclass
class AfcfConf(FuzzyCompensatorConf):
    """Config schema of ``afcf`` (``conf/controller/afcf.yaml``)."""

    x_universe: list[list[float]] = param([[-0.080, 0.080], [-0.080, 0.080], [-0.040, 0.040]], "m", length=3,
                                          order="<")
    rotation: AfcfRotationConf = param(AfcfRotationConf)
    compensator_frame: str = param("world", choices=COMPENSATOR_FRAMES)
    # axis: each compensator axis bounded on its own (the coupled bound caps world x at 0.9e3 N/(m/s) and
    # costs lap 3 a quarter of its force accuracy; the run's zoh_figure checks the coupled modes)
    slope_bound: str = param("axis", choices=SLOPE_BOUNDS)
    slope_bound_fraction: float = param(0.7, "", "(0, 1]")
    origin: list[float] | None = param(None, "m", length=3)
    gravity_compensation: bool = param(True)


AFCF_DEFAULTS = defaults(AfcfConf)


def build_afcf(name: str, robot, nominal, task, control_period: float,
               params: dict) -> AdaptiveFuzzyContourController:
    """Build ``afcf`` from its config keys (``conf/controller/afcf.yaml``; defaults :data:`AFCF_DEFAULTS`).

    Parameters
    ----------
    k, lam, gamma : per position axis (3 values or a scalar).  deadzone : [α, β], m/s.
    x_universe : three [lower, upper], m (world: about ``origin``; task: along n1, n2, n3 from x̂).
    s_universe : [lower, upper], m/s.  n_sets : sets per input.
    rotation : dict of k, lam, gamma, deadzone, x_universe, s_universe for the orientation axes.
    fuzzy : use the compensator.  compensator_frame : ``world`` or ``task``.
    origin : [x, y, z] of the world-frame inputs, m; None = the task's ``path_center`` (else the world origin).
    stiffness_damping, gravity_compensation : see :class:`AdaptiveFuzzyContourController`.
    """
    if name != "afcf":
        raise ValueError(f"build_afcf builds afcf, not {name!r}")
    p, rotation = merged_params(name, params, AFCF_DEFAULTS)
    if len(p["deadzone"]) != 2 or len(rotation["deadzone"]) != 2:
        raise ValueError("controller.deadzone needs [lower, upper]")
    m = nominal.task_dim
    origin = p["origin"]
    if origin is None:
        origin = getattr(task, "path_center", None)
        origin = np.zeros(3) if origin is None else origin
    if len(origin) != 3:
        raise ValueError("controller.origin needs [x, y, z] (m)")
    compensator = build_compensator(m, p, rotation) if p["fuzzy"] else None
    return AdaptiveFuzzyContourController(
        nominal,
        k=axis_values(p["k"], rotation["k"], m, "k"),
        lam=axis_values(p["lam"], rotation["lam"], m, "lam"),
        compensator=compensator, compensator_frame=p["compensator_frame"], origin=origin,
        stiffness_damping=p["stiffness_damping"], gravity_compensation=p["gravity_compensation"],
        control_period=control_period,
        slope_bound=p["slope_bound"], slope_bound_fraction=p["slope_bound_fraction"],
    )


__all__ = ["AFCF_DEFAULTS", "AdaptiveFuzzyContourController", "AfcfConf", "build_afcf"]

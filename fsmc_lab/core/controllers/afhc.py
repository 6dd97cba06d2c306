"""``afhc``: adaptive fuzzy hybrid force/position control (Hsu & Fu, ICRA 1995).

- :class:`DecentralizedFuzzyCompensator`: one adaptive TS table f_sj = Θ_jᵀ ξ_j(x_cj, s_j) per task axis
  with the deadzone update Θ̇_j = γ_j s_Δj ξ_j (HF95 §4.2, eqs. (24), (33), (35); HF96 reuses it).
- :class:`AdaptiveFuzzyHybridController` (``afhc``): on-line stiffness/surface estimation, virtual
  desired position, PD on the sliding vector plus the compensator (HF95 §3–§4, docs/controllers.md#afhc).
- :class:`AdaptiveFuzzyContourController` (``afcf``, end of the module): HF96 §3 on the ellipse task's moving
  frame, PD on the sliding vector plus the same compensator (docs/controllers.md#afcf).

Sign convention. HF95 writes every error as desired − actual, e = x_d − x; the project writes
e = x − x_d (docs/robots.md#conventions). This module computes the law in HF95's signs (the equations below can be read
against the paper) and logs ``task.e`` / ``task.ed`` in the project's: ``task.e = −e_HF``.

The law, per control period T (HF95 eqs. (4)–(10), (13), (24); reconstruction choices in docs/controllers.md#afhc):

- x_c1 = n1·(p − p_s): tool coordinate along the contact normal n1 (into the surface) from the
  *nominal* surface point p_s the task gives; f_c1 = n1·f_meas, the measured normal force.
- virtual force f̂_c1 = k̂_e x_c1 − ξ̂ (ξ̂ estimates k_e x_s), e_p = f_c1 − f̂_c1;
  k̂̇_e = γ1 e_p x_c1 (eq. 9), ξ̂̇ = −γ2 e_p (eq. 10), with the projection k̂_e ≥ σ (HF95 remark after
  Prop. 1): forward Euler, then k̂_e clamped at σ. The adaptation is not gated on contact (a force gate
  deadlocks when the surface lies beyond x̂_d1(0), docs/controllers.md#afhc).
- virtual desired normal position x̂_d1 = (f_d1 + ξ̂)/k̂_e; its rate is ḟ_d1/k̂_e, or, with
  ``xd_rate_includes_adaptation``, the full derivative (ḟ_d1 + ξ̂̇)/k̂_e − (f_d1 + ξ̂) k̂̇_e/k̂_e²
  (docs/controllers.md#afhc: cuts the first force spike, raises the peak torque).
- e = [x̂_d1 − x_c1, x_d2 − x_c2, x_d3 − x_c3, e_tilt], s = ė + Λe (HF95 eq. 4). Tilt axes: e_tilt =
  e_m = Uᵀ(a × a_d) of docs/robots.md#five-dof-tilt-coordinates, with rates from the tilt velocities Uᵀω.
- f = K s + f_d + f̂_s + f_s, τ = J_cᵀ f (HF95 eqs. (4), (13) with no model terms, as in its simulation),
  J_c = [R_tᵀ J_p; Uᵀ J_ω]. f_d = [f_d1, 0, …]. f̂_s = [(k̂_e/λ1) ė_1, 0, …] is HF95 eq. (4)'s
  "additional compensator" — garbled in the paper; we read it from the closed loop it must produce,
  K_s = diag(k̂_e/λ1 + k1, k2, …) (eq. 7): with e_f = k̂_e e_1 − e_p (eq. 5) the term
  (k̂_e/λ1) ė_1 turns −k̂_e e_1 into −(k̂_e/λ1) s_1. ``stiffness_damping`` switches it.
  ``gravity_compensation`` adds ĝ(q) of the controller's model (a variant; docs/tasks.md#circle).
- f_s: the decentralized compensator on (x_cj, s_j); position inputs are the task-frame tool
  coordinates from p_s (x_c1 as above, x_c2, x_c3 along n2, n3), tilt inputs −e_m (docs/controllers.md#afhc).

Signals (``ctrl_*`` columns): ``ke_hat`` (N/m), ``xi_hat`` (N), ``e_p`` (N), ``xd1_hat`` (m, from the nominal
surface), ``s_hf_j`` (HF95 sign, m/s or rad/s), ``fs_j`` (fuzzy output, N or N·m), ``theta_norm_j`` (‖Θ_j‖)
``zoh_axis`` and ``zoh_figure`` (:meth:`AdaptiveFuzzyHybridController.sampling_figure_at`; the last three
every 10 ms).

Sampling (our finding with the gains of docs/controllers.md#afhc): the update integrates s_Δ per cell, so cells on
either side of s = 0 drift apart and each table learns a slope ∂f_s/∂s that adds to K. The fastest sampled mode
of the 5-DOF arm couples the n2 translation with a tool tilt (K alone: figure 0.52 at the start pose);
the learned slopes of the position tables (a few 1000 N/(m/s), needed for the force tracking) plus
those of the tilt tables (≈ 150–200 N·m/(rad/s), where a ±0.5 rad/s universe has 0.05 rad/s cells) push
``zoh_figure`` past 2 and the torque chatters at 1 kHz in bursts. Force and tangential errors are not
affected; no tilt learning removes it (with a 9× larger tilt error), a wider tilt s universe or a smaller
tilt γ reduces it (``experiments/hsufu1995_tilt.yaml``). The default ``slope_bound: coupled``
bounds each table's slope from the sampling rate and the current pose
(:func:`~fsmc_lab.core.controllers.fuzzy_compensator.sampling_slope_bounds`), which keeps the figure below
0.8 × 2; ``slope_bound: none`` is the paper's update. ``zoh_axis`` is the task axis of the fastest mode.

With ``sim.backend=fast`` the law runs compiled (:mod:`fsmc_lab.kernels.adaptive`, :meth:`compiled_step` of
either controller); the ``step`` methods here are its readable reference.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fsmc_lab.core.controllers.base import TaskSpaceModel
from fsmc_lab.core.controllers.fuzzy_compensator import (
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


class AdaptiveFuzzyHybridController:
    """``afhc``: HF95 adaptive fuzzy hybrid force/position control (module docstring for the law).

    Parameters
    ----------
    model : Robot
        The controller's nominal model (kinematics; gravity only with ``gravity_compensation``).
    k : array (m,)
        PD gain K per task axis: N/(m/s) on position axes, N·m/(rad/s) on tilt axes.
    lam : array (m,)
        Λ per task axis, 1/s.
    compensator : DecentralizedFuzzyCompensator or None
        The fuzzy term f_s; None = no fuzzy term (the "PD only" comparison of HF95 §5).
    gamma_ke, gamma_xi : float
        γ1 (1/(m² s)·... k̂̇_e = γ1 e_p x_c1, N/m per N·m per s) and γ2 (ξ̂̇ = −γ2 e_p, 1/s).
    ke_min : float
        σ of the projection k̂_e ≥ σ > 0, N/m.
    ke_initial : float or None
        k̂_e(0), N/m; None = the task's nominal stiffness (``Reference.ke_nominal``, read at the first step).
    xi_initial : float
        ξ̂(0), N.
    xd_rate_includes_adaptation : bool
        Whether ẋ̂_d1 includes the terms from k̂̇_e and ξ̂̇.
    stiffness_damping : bool
        Whether f includes HF95 eq. (4)'s (k̂_e/λ1) ė_1 on the normal axis (our reconstruction).
    gravity_compensation : bool
        Add ĝ(q) of the controller's model to τ.
    control_period : float
        T, s (the integration step of the adaptation laws).
    period : float or None
        Window of the per-period metrics, s (the task's lap period).
    slope_bound : str
        ``coupled``: bound each table's learned slope ∂f_sj/∂s_j so that the loop figure T λ_max(Ĥ_t⁻¹ D)
        stays below ``slope_bound_fraction`` × 2 at the current pose (bounds refreshed every 10 ms);
        ``axis``: each axis's own figure T (K_j + slope_j)/m_j below it (weaker: the circle's coupled tilt
        mode still chatters)
        (:func:`~fsmc_lab.core.controllers.fuzzy_compensator.sampling_slope_bounds`; projection after each update).
        ``none``: HF95's unbounded update.
    slope_bound_fraction : float
        Fraction of the zero-order-hold limit 2 the bounded loop figure may use, (0, 1].
    """

    name = "afhc"
    stateful = True

    def __init__(self, model, k, lam, compensator: DecentralizedFuzzyCompensator | None,
                 gamma_ke: float, gamma_xi: float, ke_min: float, ke_initial: float | None,
                 xi_initial: float, xd_rate_includes_adaptation: bool, stiffness_damping: bool,
                 gravity_compensation: bool, control_period: float, period: float | None = None,
                 slope_bound: str = "none", slope_bound_fraction: float = 0.8) -> None:
        self.model = model
        self.task = TaskSpaceModel(model)
        m = model.task_dim
        self.m = m
        self.k, self.lam = sliding_pd_gains(model, k, lam, compensator)
        if not ke_min > 0:
            raise ValueError("controller.ke_min (sigma) must be > 0")
        if ke_initial is not None and ke_initial < ke_min:
            raise ValueError("controller.ke_initial must be >= controller.ke_min")
        if gamma_ke < 0 or gamma_xi < 0 or not control_period > 0:
            raise ValueError("controller.gamma_ke and gamma_xi must be >= 0, the control period > 0")
        self.compensator = compensator
        self.gamma_ke, self.gamma_xi, self.ke_min = float(gamma_ke), float(gamma_xi), float(ke_min)
        self.ke_initial = None if ke_initial is None else float(ke_initial)
        self.xi_initial = float(xi_initial)
        self.xd_rate_includes_adaptation = bool(xd_rate_includes_adaptation)
        self.stiffness_damping = bool(stiffness_damping)
        self.gravity_compensation = bool(gravity_compensation)
        self.control_period = float(control_period)
        self.period = period
        if slope_bound not in ("coupled", "axis", "none") or not 0 < slope_bound_fraction <= 1:
            raise ValueError(f"controller.slope_bound must be coupled, axis or none (got {slope_bound!r}) and "
                             f"controller.slope_bound_fraction in (0, 1] (got {slope_bound_fraction})")
        self.slope_bound, self.slope_bound_fraction = slope_bound, float(slope_bound_fraction)
        axes = range(m)
        self.signal_names = ("ke_hat", "xi_hat", "e_p", "xd1_hat", *(f"s_hf_{j}" for j in axes),
                             *(f"fs_{j}" for j in axes), *(f"theta_norm_{j}" for j in axes), "zoh_axis",
                             "zoh_figure")
        self.signals = np.zeros(len(self.signal_names))
        self.task_force = np.zeros(m)
        self.s = np.zeros(m)
        self.x_c = np.zeros(m)
        # ‖Θ‖ and the sampling diagnostic are refreshed every 10 ms (held in between)
        self.theta_stride = max(1, int(round(0.01 / self.control_period)))
        self._frame6 = np.eye(m)
        self.reset()

    def reset(self) -> None:
        """Θ = 0, k̂_e = k̂_e(0), ξ̂ = ξ̂(0)."""
        if self.compensator is not None:
            self.compensator.reset()
            self.compensator.set_slope_bounds(None)  # set from the pose every 10 ms (slope_bound: coupled or axis)
        self.ke_hat = self.ke_initial  # None until the first step reads the task's nominal value
        self.xi_hat = self.xi_initial
        self.signals[:] = 0.0
        self.sample_count = 0

    def compiled_step(self):
        """This law on the kernels (:mod:`fsmc_lab.kernels.adaptive`, same signature as :meth:`step`), or None."""
        from fsmc_lab.core.controllers.adaptive_compiled import compiled_adaptive_law

        return compiled_adaptive_law(self)

    def start_estimates(self, ref) -> None:
        """k̂_e(0) = the task's nominal stiffness (at least σ) when ``ke_initial`` is None."""
        if self.ke_hat is None:
            self.ke_hat = max(float(ref.ke_nominal), self.ke_min)

    def step(self, t, q, qd, force, ref) -> np.ndarray:
        task = self.task
        task.evaluate(q, qd, ref)
        self.start_estimates(ref)
        ke_hat, xi_hat = self.ke_hat, self.xi_hat
        frame = ref.frame
        n1 = frame[:, 0]
        offset = task.position - ref.surface_point
        x_c1 = float(n1 @ offset)
        xd_c1 = float(n1 @ task.velocity[:3])
        f_c1 = float(n1 @ force)

        # Stiffness and surface estimation (HF95 §3, eqs. 9–10, projection remark).
        e_p = f_c1 - (ke_hat * x_c1 - xi_hat)
        ke_rate = self.gamma_ke * e_p * x_c1
        xi_rate = -self.gamma_xi * e_p
        ke_next = ke_hat + self.control_period * ke_rate
        if ke_next < self.ke_min:
            ke_next = self.ke_min
            ke_rate = (ke_next - ke_hat) / self.control_period

        # Virtual desired normal position and its rate.
        f_d, df_d = ref.force, ref.force_rate
        xd1 = (f_d + xi_hat) / ke_hat
        xd1_rate = df_d / ke_hat
        if self.xd_rate_includes_adaptation:
            xd1_rate += xi_rate / ke_hat - (f_d + xi_hat) * ke_rate / (ke_hat * ke_hat)

        # Errors in the project convention (logged), then HF95's e = −e_project, s = ė + Λe.
        e, ed = task.e, task.ed
        e[0] = x_c1 - xd1
        ed[0] = xd_c1 - xd1_rate
        lam, k, s = self.lam, self.k, self.s
        np.multiply(lam, e, out=s)
        s += ed
        s *= -1.0
        f = self.task_force
        np.multiply(k, s, out=f)
        f[0] += f_d
        if self.stiffness_damping:
            f[0] += ke_hat / lam[0] * (-ed[0])

        comp = self.compensator
        stride = self.sample_count % self.theta_stride == 0
        inertia = self._sampling_inertia(q, qd, frame) if stride else None  # for the bounds and the figure
        if comp is not None and self.slope_bound != "none" and stride:
            comp.set_slope_bounds(self._slope_bounds(inertia, ref))
        if comp is not None:
            x_c = self.x_c
            x_c[0] = x_c1
            x_c[1] = float(frame[:, 1] @ offset)
            x_c[2] = float(frame[:, 2] @ offset)
            x_c[3:] = e[3:]  # −e_m, tilt of a from a_d (docs/robots.md#five-dof-tilt-coordinates)
            f_s = comp.evaluate(x_c, s)
            f += f_s
            comp.adapt(s, self.control_period)

        tau = task.jac.T @ task.to_task_vector(f)
        if self.gravity_compensation:
            tau = tau + self.model.gravity(q)

        self.ke_hat = ke_next
        self.xi_hat = xi_hat + self.control_period * xi_rate

        sig, m = self.signals, self.m
        sig[0], sig[1], sig[2], sig[3] = ke_hat, xi_hat, e_p, xd1
        sig[4:4 + m] = s
        if comp is not None:
            sig[4 + m:4 + 2 * m] = comp.output
        if stride:
            self._log_sampling(comp.s_slopes(self.x_c, s) if comp is not None else np.zeros(m), inertia, ref)
        self.sample_count += 1
        return tau

    def _slope_bounds(self, inertia, ref) -> np.ndarray:
        """The bounds on the learned slopes at this pose (``slope_bound``; k̂_e before this sample's update)."""
        base = self.k.copy()
        if self.stiffness_damping:
            base[0] += self.ke_hat / self.lam[0]
        return sampling_slope_bounds(inertia, base, self.control_period, self.slope_bound_fraction,
                                     coupled=self.slope_bound == "coupled")

    def _log_sampling(self, slopes, inertia, ref) -> None:
        """Every 10 ms: ‖Θ_j‖ and the loop figure with the learned ``slopes`` into the signals."""
        sig, m = self.signals, self.m
        if self.compensator is not None:
            sig[4 + 2 * m:4 + 3 * m] = self.compensator.theta_norms()
        sig[-1], sig[-2] = self._loop_figure(inertia, slopes)

    def _sampling_inertia(self, q, qd, frame) -> np.ndarray:
        """Ĥ_t: the task-frame inertia of the controller's model at (q, q̇)."""
        inertia, _ = self.model.task_dynamics(q, qd)
        rot = self._frame6
        rot[:3, :3] = frame
        return rot.T @ inertia @ rot

    def sampling_figure_at(self, q, qd, frame, slopes) -> tuple[float, int]:
        """Largest real part of the eigenvalues of T Ĥ_t⁻¹ D, D = diag(K + ∂f_s/∂s (+ k̂_e/λ1)): the coupled
        form of K_d T (docs/sampling.md#the-loop-figure). The sampled velocity loop v⁺ = (I − T Ĥ_t⁻¹ D) v has an
        eigenvalue below −1, a limit cycle at the Nyquist frequency, once this exceeds 2.

        The learned slopes of the fuzzy tables add to K. Ĥ_t = task-frame inertia of the controller's model
        (an estimate of the plant's); position feedback and contact stiffness are left out (they matter at
        low frequency, not at the Nyquist frequency). Returns (figure, task axis of that mode).
        """
        return self._loop_figure(self._sampling_inertia(q, qd, frame), slopes)

    def _loop_figure(self, inertia, slopes) -> tuple[float, int]:
        damping = self.k + slopes
        if self.stiffness_damping:
            damping[0] += self.ke_hat / self.lam[0]
        return loop_figure(inertia, np.diag(damping), self.control_period)

    def metrics(self, series: dict) -> dict:
        """e_p RMS per period, when |e_p| last exceeded 1 N, final estimates and fuzzy outputs
        (docs/metrics.md#per-period-and-per-lap)."""
        from fsmc_lab.core.metrics import per_window_rms

        t, ctrl = series["t"], series["ctrl"]
        if not len(t):
            return {}
        e_p = ctrl["e_p"]
        window = self.period if self.period else float(t[-1] - t[0]) or 1.0
        above = np.flatnonzero(np.abs(e_p) >= 1.0)
        if not len(above):
            settled = float(t[0])
        elif above[-1] + 1 < len(t):
            settled = float(t[above[-1] + 1])
        else:
            settled = float("nan")  # still above 1 N at the end
        out = {
            "ep_rms_per_period": per_window_rms(t, e_p, window),
            "ep_below_1N_after": settled,
            "ke_hat_final": float(ctrl["ke_hat"][-1]),
            "xi_hat_final": float(ctrl["xi_hat"][-1]),
        }
        if self.compensator is not None:
            out.update(self.compensator.run_metrics(ctrl))
        # zoh_figure_max and the time above the limit: fsmc_lab.core.sim.sampling_metrics (every law)
        return out


@dataclass
class AfhcConf(FuzzyCompensatorConf):
    """Config schema of ``afhc`` (``conf/controller/afhc.yaml``): docs/controllers.md#afhc gains that worked on the
    5-DOF arm at 2 kHz (HF95 prints none). Per position axis (normal, n2, n3); tilt axes in ``rotation``."""

    x_universe: list[list[float]] = param([[-0.020, 0.030], [-0.070, 0.070], [-0.070, 0.070]], "m", length=3,
                                          order="<")
    rotation: AdaptiveFuzzyRotationConf = param(AdaptiveFuzzyRotationConf)
    gamma_ke: float = param(2.0e7, "1/(m^2 s)", ">= 0")
    gamma_xi: float = param(20.0, "1/s", ">= 0")
    ke_min: float = param(1000.0, "N/m", "> 0")
    ke_initial: float | None = param(None, "N/m", "> 0")
    xi_initial: float = param(0.0, "N")
    xd_rate_includes_adaptation: bool = param(True)
    gravity_compensation: bool = param(False)


AFHC_DEFAULTS = defaults(AfhcConf)


def build_afhc(name: str, robot, nominal, task, control_period: float,
               params: dict) -> AdaptiveFuzzyHybridController:
    """Build ``afhc`` from its config keys (``conf/controller/afhc.yaml``; defaults :data:`AFHC_DEFAULTS`).

    Parameters
    ----------
    k, lam, gamma : per position axis (3 values or a scalar).  deadzone : [α, β], m/s.
    x_universe : three [lower, upper], m.  s_universe : [lower, upper], m/s.  n_sets : sets per input.
    rotation : dict of k, lam, gamma, deadzone (rad/s), x_universe (rad), s_universe (rad/s) for tilt axes.
    fuzzy : use the adaptive fuzzy compensator.  gamma_ke, gamma_xi, ke_min, ke_initial, xi_initial,
    xd_rate_includes_adaptation, stiffness_damping, gravity_compensation : see
    :class:`AdaptiveFuzzyHybridController`.
    """
    if name != "afhc":
        raise ValueError(f"build_afhc builds afhc, not {name!r}")
    p, rotation = merged_params(name, params, AFHC_DEFAULTS)
    m = nominal.task_dim
    if m != 5:
        raise ValueError(f"afhc runs on the 5-DOF tool-axis task (arm5dof), not {robot.name}")
    for key in ("deadzone",):
        if len(p[key]) != 2 or len(rotation[key]) != 2:
            raise ValueError(f"controller.{key} needs [lower, upper]")
    compensator = build_compensator(m, p, rotation) if p["fuzzy"] else None
    return AdaptiveFuzzyHybridController(
        nominal,
        k=axis_values(p["k"], rotation["k"], m, "k"),
        lam=axis_values(p["lam"], rotation["lam"], m, "lam"),
        compensator=compensator,
        gamma_ke=p["gamma_ke"], gamma_xi=p["gamma_xi"], ke_min=p["ke_min"], ke_initial=p["ke_initial"],
        xi_initial=p["xi_initial"], xd_rate_includes_adaptation=p["xd_rate_includes_adaptation"],
        stiffness_damping=p["stiffness_damping"], gravity_compensation=p["gravity_compensation"],
        control_period=control_period, period=getattr(task, "period", None),
        slope_bound=p["slope_bound"], slope_bound_fraction=p["slope_bound_fraction"],
    )


__all__ = ["AFHC_DEFAULTS", "AdaptiveFuzzyHybridController", "AfhcConf", "build_afhc"]

"""Adaptive fuzzy hybrid force/position control (Hsu & Fu, ICRA 1995) and its fuzzy compensator.

- :class:`DecentralizedFuzzyCompensator`: one adaptive TS table f_sj = Θ_jᵀ ξ_j(x_cj, s_j) per task axis
  with the deadzone update Θ̇_j = γ_j s_Δj ξ_j (HF95 §4.2, eqs. (24), (33), (35); HF96 reuses it).
- :class:`AdaptiveFuzzyHybridController` (``afhc``): on-line stiffness/surface estimation, virtual
  desired position, PD on the sliding vector plus the compensator (HF95 §3–§4, SPEC §6.4).
- :class:`AdaptiveFuzzyContourController` (``afcf``, end of the module): HF96 §3 on the ellipse task's moving
  frame, PD on the sliding vector plus the same compensator (SPEC §6.5).

Sign convention. HF95 writes every error as desired − actual, e = x_d − x; the project writes
e = x − x_d (SPEC §1). This module computes the law in HF95's signs (the equations below can be read
against the paper) and logs ``task.e`` / ``task.ed`` in the project's: ``task.e = −e_HF``.

The law, per control period T (HF95 eqs. (4)–(10), (13), (24); reconstruction choices in SPEC §6.4):

- x_c1 = n1·(p − p_s): tool coordinate along the contact normal n1 (into the surface) from the
  *nominal* surface point p_s the task gives; f_c1 = n1·f_meas, the measured normal force.
- virtual force f̂_c1 = k̂_e x_c1 − ξ̂ (ξ̂ estimates k_e x_s), e_p = f_c1 − f̂_c1;
  k̂̇_e = γ1 e_p x_c1 (eq. 9), ξ̂̇ = −γ2 e_p (eq. 10), with the projection k̂_e ≥ σ (HF95 remark after
  Prop. 1): forward Euler, then k̂_e clamped at σ. The adaptation is not gated on contact (a force gate
  deadlocks when the surface lies beyond x̂_d1(0), SPEC §6.4).
- virtual desired normal position x̂_d1 = (f_d1 + ξ̂)/k̂_e; its rate is ḟ_d1/k̂_e, or, with
  ``xd_rate_includes_adaptation``, the full derivative (ḟ_d1 + ξ̂̇)/k̂_e − (f_d1 + ξ̂) k̂̇_e/k̂_e²
  (SPEC §6.4: cuts the first force spike, doubles the peak torque).
- e = [x̂_d1 − x_c1, x_d2 − x_c2, x_d3 − x_c3, e_tilt], s = ė + Λe (HF95 eq. 4). Tilt axes: e_tilt =
  e_m = Uᵀ(a × a_d) of SPEC §2, with rates from the tilt velocities Uᵀω.
- f = K s + f_d + f̂_s + f_s, τ = J_cᵀ f (HF95 eqs. (4), (13) with no model terms, as in its simulation),
  J_c = [R_tᵀ J_p; Uᵀ J_ω]. f_d = [f_d1, 0, …]. f̂_s = [(k̂_e/λ1) ė_1, 0, …] is HF95 eq. (4)'s
  "additional compensator" — garbled in the paper; we read it from the closed loop it must produce,
  K_s = diag(k̂_e/λ1 + k1, k2, …) (eq. 7): with e_f = k̂_e e_1 − e_p (eq. 5) the term
  (k̂_e/λ1) ė_1 turns −k̂_e e_1 into −(k̂_e/λ1) s_1. ``stiffness_damping`` switches it.
  ``gravity_compensation`` adds ĝ(q) of the controller's model (a variant; SPEC §4 circle).
- f_s: the decentralized compensator on (x_cj, s_j); position inputs are the task-frame tool
  coordinates from p_s (x_c1 as above, x_c2, x_c3 along n2, n3), tilt inputs −e_m (SPEC §6.4).

Signals (``ctrl_*`` columns): ``ke_hat`` (N/m), ``xi_hat`` (N), ``e_p`` (N), ``xd1_hat`` (m, from the nominal
surface), ``s_hf_j`` (HF95 sign, m/s or rad/s), ``fs_j`` (fuzzy output, N or N·m), ``theta_norm_j`` (‖Θ_j‖)
and ``zoh_figure`` (:meth:`AdaptiveFuzzyHybridController.sampling_figure_at`; the last two every 10 ms).

Sampling (our finding with the SPEC §6.4 gains): the update integrates s_Δ per cell, so cells on either
side of s = 0 drift apart and each table learns a slope ∂f_s/∂s that adds to K. The fastest sampled mode
of the 5-DOF arm couples the n2 translation with a tool tilt (K alone: figure 0.52 at the start pose);
the learned slopes of the position tables (a few 1000 N/(m/s), needed for the force tracking) plus
those of the tilt tables (≈ 150–200 N·m/(rad/s), where a ±0.5 rad/s universe has 0.05 rad/s cells) push
``zoh_figure`` past 2 and the torque chatters at 1 kHz in bursts. Force and tangential errors are not
affected; no tilt learning removes it (with a 9× larger tilt error), a wider tilt s universe or a smaller
tilt γ reduces it (``experiments/hsufu1995_tilt.yaml``).
"""

from __future__ import annotations

import numpy as np

from fsmc_lab.controllers.base import TaskSpaceModel
from fsmc_lab.fuzzy import AdaptiveFuzzyTable, deadzone


def uniform_cores(lower: float, upper: float, n_sets: int) -> np.ndarray:
    """``n_sets`` triangular-set cores spread evenly over the universe [lower, upper]."""
    if not upper > lower or n_sets < 2:
        raise ValueError(f"a fuzzy universe needs lower < upper and at least 2 sets, got "
                         f"[{lower}, {upper}] with {n_sets}")
    return np.linspace(lower, upper, int(n_sets))


class DecentralizedFuzzyCompensator:
    """Adaptive fuzzy compensator, one two-input table per task axis (HF95 §4.2; HF96 §3).

    For axis j, rules "if x_cj is L and s_j is M then f_sj is Q" on triangular fuzzy partitions form
    f_sj = Θ_jᵀ ξ_j(x_cj, s_j), ξ_j the normalized firing strengths (fuzzy basis functions, eq. 18); only
    the four rules around (x_cj, s_j) fire (HF95 Prop. 2), inputs beyond a universe are clamped to its
    edge. Θ_j(0) = 0. After each evaluation :meth:`adapt` integrates Θ̇_j = γ_j s_Δj ξ_j over the period
    (forward Euler), with the deadzone s_Δj = s_j − α_j below α_j, s_j − β_j above β_j, 0 between (eq. 35).
    Signs are HF95's: s = ė + Λe with e = desired − actual, and f_s adds to the commanded force.

    Parameters
    ----------
    cores_x, cores_s : list of arrays
        Per axis, the cores of the position input (m or rad) and of the sliding-variable input
        (m/s or rad/s).
    gamma : array
        γ_j per axis, N/(m/s) per second on position axes (N·m/(rad/s)/s on tilt axes).
    deadzone_lower, deadzone_upper : array
        α_j ≤ 0 ≤ β_j per axis, m/s (rad/s).
    """

    def __init__(self, cores_x, cores_s, gamma, deadzone_lower, deadzone_upper) -> None:
        m = len(cores_x)
        if not len(cores_s) == len(gamma) == len(deadzone_lower) == len(deadzone_upper) == m:
            raise ValueError("the fuzzy compensator needs cores_x, cores_s, gamma and deadzones for every axis")
        self.tables = [AdaptiveFuzzyTable(cx, cs) for cx, cs in zip(cores_x, cores_s, strict=True)]
        self.gamma = np.asarray(gamma, dtype=float)
        self.lower = np.asarray(deadzone_lower, dtype=float)
        self.upper = np.asarray(deadzone_upper, dtype=float)
        if np.any(self.gamma < 0):
            raise ValueError("fuzzy adaptation gains gamma must be >= 0")
        if np.any(self.lower > 0) or np.any(self.upper < 0):
            raise ValueError("the deadzone must contain zero: lower <= 0 <= upper")
        self.m = m
        self.output = np.zeros(m)
        self._gamma, self._lower, self._upper = self.gamma.tolist(), self.lower.tolist(), self.upper.tolist()

    @property
    def n_rules(self) -> int:
        """Total number of rules (Σ_j 21 × 21 with the HF95 partitions)."""
        return sum(t.theta.size for t in self.tables)

    def reset(self) -> None:
        """Θ = 0 on every axis (HF95 §5: initial parameter matrices set to zero)."""
        for table in self.tables:
            table.reset()
        self.output[:] = 0.0

    def evaluate(self, x_c, s) -> np.ndarray:
        """f_s at inputs x_c (m,) and s (m,) (HF signs); fills and returns :attr:`output`."""
        out = self.output
        for j, table in enumerate(self.tables):
            out[j] = table(x_c[j], s[j])
        return out

    def adapt(self, s, period: float) -> None:
        """Θ_j += T γ_j s_Δj ξ_j at the point of the last :meth:`evaluate`."""
        for j, table in enumerate(self.tables):
            s_delta = deadzone(s[j], self._lower[j], self._upper[j])
            if s_delta != 0.0:
                table.update(period * self._gamma[j] * s_delta)

    def s_slopes(self, x_c, s) -> np.ndarray:
        """∂f_sj/∂s_j at (x_cj, s_j) per axis: the gain the learned table adds to K (0 beyond a universe)."""
        out = np.zeros(self.m)
        for j, table in enumerate(self.tables):
            cores_s = table.partition_s.cores
            if not cores_s[0] < s[j] < cores_s[-1]:
                continue  # clamped input: flat
            i, wx = table.partition_x.locate(x_c[j])
            k, _ = table.partition_s.locate(s[j])
            th = table.theta
            out[j] = ((1.0 - wx) * (th[k + 1, i] - th[k, i]) + wx * (th[k + 1, i + 1] - th[k, i + 1])) \
                / (cores_s[k + 1] - cores_s[k])
        return out

    def theta_norms(self) -> np.ndarray:
        """‖Θ_j‖ (Frobenius) per axis."""
        return np.array([float(np.linalg.norm(t.theta)) for t in self.tables])


def _sliding_pd_gains(model, k, lam, compensator) -> tuple[np.ndarray, np.ndarray]:
    """Checked K and Λ of the PD-on-sliding-vector law f = K s (+ …), one value per task axis."""
    m = model.task_dim
    k, lam = np.asarray(k, dtype=float), np.asarray(lam, dtype=float)
    if k.shape != (m,) or lam.shape != (m,):
        raise ValueError(f"controller.k and controller.lam need {m} values (one per task axis) for {model.name}")
    if np.any(k < 0) or np.any(lam <= 0):
        raise ValueError("controller.k must be >= 0 and controller.lam > 0")
    if compensator is not None and compensator.m != m:
        raise ValueError(f"the fuzzy compensator has {compensator.m} axes, the robot {m}")
    return k, lam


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
    """

    name = "afhc"
    stateful = True

    def __init__(self, model, k, lam, compensator: DecentralizedFuzzyCompensator | None,
                 gamma_ke: float, gamma_xi: float, ke_min: float, ke_initial: float | None,
                 xi_initial: float, xd_rate_includes_adaptation: bool, stiffness_damping: bool,
                 gravity_compensation: bool, control_period: float, period: float | None = None) -> None:
        self.model = model
        self.task = TaskSpaceModel(model)
        m = model.task_dim
        self.m = m
        self.k, self.lam = _sliding_pd_gains(model, k, lam, compensator)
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
        axes = range(m)
        self.signal_names = ("ke_hat", "xi_hat", "e_p", "xd1_hat", *(f"s_hf_{j}" for j in axes),
                             *(f"fs_{j}" for j in axes), *(f"theta_norm_{j}" for j in axes), "zoh_figure")
        self.signals = np.zeros(len(self.signal_names))
        self._force = np.zeros(m)
        self._s = np.zeros(m)
        self._x_c = np.zeros(m)
        # ‖Θ‖ and the sampling diagnostic are refreshed every 10 ms (held in between)
        self._theta_stride = max(1, int(round(0.01 / self.control_period)))
        self._frame6 = np.eye(m)
        self.reset()

    def reset(self) -> None:
        """Θ = 0, k̂_e = k̂_e(0), ξ̂ = ξ̂(0)."""
        if self.compensator is not None:
            self.compensator.reset()
        self.ke_hat = self.ke_initial  # None until the first step reads the task's nominal value
        self.xi_hat = self.xi_initial
        self.signals[:] = 0.0
        self._steps = 0

    def step(self, t, q, qd, force, ref) -> np.ndarray:
        task = self.task
        task.evaluate(q, qd, ref)
        if self.ke_hat is None:
            self.ke_hat = max(float(ref.ke_nominal), self.ke_min)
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
        lam, k, s = self.lam, self.k, self._s
        np.multiply(lam, e, out=s)
        s += ed
        s *= -1.0
        f = self._force
        np.multiply(k, s, out=f)
        f[0] += f_d
        if self.stiffness_damping:
            f[0] += ke_hat / lam[0] * (-ed[0])

        comp = self.compensator
        if comp is not None:
            x_c = self._x_c
            x_c[0] = x_c1
            x_c[1] = float(frame[:, 1] @ offset)
            x_c[2] = float(frame[:, 2] @ offset)
            x_c[3:] = e[3:]  # −e_m of SPEC §2 (tilt of a from a_d), rad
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
            if self._steps % self._theta_stride == 0:
                sig[4 + 2 * m:4 + 3 * m] = comp.theta_norms()
        if self._steps % self._theta_stride == 0:
            slopes = comp.s_slopes(self._x_c, s) if comp is not None else np.zeros(m)
            sig[-1] = self.sampling_figure_at(q, qd, frame, slopes)
        self._steps += 1
        return tau

    def sampling_figure_at(self, q, qd, frame, slopes) -> float:
        """Largest real part of the eigenvalues of T Ĥ_t⁻¹ D, D = diag(K + ∂f_s/∂s (+ k̂_e/λ1)): the coupled
        form of K_d T (SPEC §4 plane). The sampled velocity loop v⁺ = (I − T Ĥ_t⁻¹ D) v has an eigenvalue
        below −1, a limit cycle at the Nyquist frequency, once this exceeds 2.

        The learned slopes of the fuzzy tables add to K. Ĥ_t = task-frame inertia of the controller's model
        (an estimate of the plant's); position feedback and contact stiffness are left out (they matter at
        low frequency, not at the Nyquist frequency).
        """
        inertia, _ = self.model.task_dynamics(q, qd)
        rot = self._frame6
        rot[:3, :3] = frame
        inertia_t = rot.T @ inertia @ rot
        damping = self.k + slopes
        if self.stiffness_damping:
            damping[0] += self.ke_hat / self.lam[0]
        step = self.control_period * np.linalg.solve(inertia_t, np.diag(damping))
        return float(np.max(np.linalg.eigvals(step).real))

    def metrics(self, series: dict) -> dict:
        """e_p RMS per period, when |e_p| last exceeded 1 N, final estimates and fuzzy outputs (SPEC §8)."""
        from fsmc_lab.metrics import per_window_rms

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
            out["fuzzy_output_final"] = [float(ctrl[f"fs_{j}"][-1]) for j in range(self.m)]
        figure = ctrl["zoh_figure"]
        out["zoh_figure_max"] = float(np.max(figure))
        out["time_zoh_figure_above_2"] = float(np.count_nonzero(figure > 2.0) * (t[1] - t[0])) if len(t) > 1 else 0.0
        return out


def _axis_values(position, rotation, m: int, name: str) -> np.ndarray:
    pos = np.broadcast_to(np.asarray(position, dtype=float), (3,))
    return np.concatenate([pos, np.full(m - 3, float(rotation))]) if m > 3 else pos.copy()


#: SPEC §6.4 gains that worked on the 5-DOF arm at 2 kHz (HF95 prints none). Per position axis
#: (normal, n2, n3); tilt axes in ``rotation``.
AFHC_DEFAULTS = {
    "k": [2000.0, 2000.0, 2000.0],
    "lam": [30.0, 30.0, 30.0],
    "gamma": [2.0e4, 2.0e4, 2.0e4],
    "deadzone": [-0.0005, 0.0005],
    "x_universe": [[-0.020, 0.030], [-0.070, 0.070], [-0.070, 0.070]],
    "s_universe": [-0.1, 0.1],
    "n_sets": 21,
    "rotation": {"k": 20.0, "lam": 30.0, "gamma": 200.0, "deadzone": [-0.0005, 0.0005],
                 "x_universe": [-0.05, 0.05], "s_universe": [-0.5, 0.5]},
    "fuzzy": True,
    "gamma_ke": 2.0e7,
    "gamma_xi": 20.0,
    "ke_min": 1000.0,
    "ke_initial": None,
    "xi_initial": 0.0,
    "xd_rate_includes_adaptation": True,
    "stiffness_damping": True,
    "gravity_compensation": False,
}


def build_compensator(m: int, params: dict, rotation: dict) -> DecentralizedFuzzyCompensator:
    """The per-axis compensator from config values (universes, set count, γ, deadzones)."""
    n_sets = int(params["n_sets"])
    x_universe = [list(u) for u in params["x_universe"]]
    if len(x_universe) != 3:
        raise ValueError("controller.x_universe needs one [lower, upper] per position axis (3)")
    cores_x = [uniform_cores(lo, hi, n_sets) for lo, hi in x_universe]
    cores_s = [uniform_cores(*params["s_universe"], n_sets) for _ in range(3)]
    lower = [float(params["deadzone"][0])] * 3
    upper = [float(params["deadzone"][1])] * 3
    for _ in range(m - 3):
        cores_x.append(uniform_cores(*rotation["x_universe"], n_sets))
        cores_s.append(uniform_cores(*rotation["s_universe"], n_sets))
        lower.append(float(rotation["deadzone"][0]))
        upper.append(float(rotation["deadzone"][1]))
    gamma = _axis_values(params["gamma"], rotation["gamma"], m, "gamma")
    return DecentralizedFuzzyCompensator(cores_x, cores_s, gamma, lower, upper)


def _merged_params(name: str, params: dict, defaults: dict) -> tuple[dict, dict]:
    """Config keys over ``defaults`` (unknown keys, also under ``rotation``, refused): (params, rotation)."""
    unknown = set(params) - set(defaults)
    if unknown:
        raise ValueError(f"unknown parameter(s) {sorted(unknown)} for controller {name!r}")
    rotation = {**defaults["rotation"], **(params.get("rotation") or {})}
    unknown = set(rotation) - set(defaults["rotation"])
    if unknown:
        raise ValueError(f"unknown parameter(s) controller.rotation.{sorted(unknown)[0]} for {name!r}")
    return {**defaults, **params, "rotation": rotation}, rotation


def build_adaptive_fuzzy(name: str, robot, nominal, task, control_period: float,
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
        raise ValueError(f"build_adaptive_fuzzy builds afhc, not {name!r}")
    p, rotation = _merged_params(name, params, AFHC_DEFAULTS)
    m = nominal.task_dim
    if m != 5:
        raise ValueError(f"afhc runs on the 5-DOF tool-axis task (arm5dof), not {robot.name}")
    for key in ("deadzone",):
        if len(p[key]) != 2 or len(rotation[key]) != 2:
            raise ValueError(f"controller.{key} needs [lower, upper]")
    compensator = build_compensator(m, p, rotation) if p["fuzzy"] else None
    return AdaptiveFuzzyHybridController(
        nominal,
        k=_axis_values(p["k"], rotation["k"], m, "k"),
        lam=_axis_values(p["lam"], rotation["lam"], m, "lam"),
        compensator=compensator,
        gamma_ke=p["gamma_ke"], gamma_xi=p["gamma_xi"], ke_min=p["ke_min"], ke_initial=p["ke_initial"],
        xi_initial=p["xi_initial"], xd_rate_includes_adaptation=p["xd_rate_includes_adaptation"],
        stiffness_damping=p["stiffness_damping"], gravity_compensation=p["gravity_compensation"],
        control_period=control_period, period=getattr(task, "period", None),
    )


__all__ = ["AFHC_DEFAULTS", "AdaptiveFuzzyHybridController", "DecentralizedFuzzyCompensator",
           "build_adaptive_fuzzy", "build_compensator", "uniform_cores"]


# ------------------------------------------------------------------------------------------------ afcf (HF96)
COMPENSATOR_FRAMES = ("world", "task")


class AdaptiveFuzzyContourController:
    """``afcf``: HF96 adaptive fuzzy hybrid force/position control for contour following (SPEC §6.5).

    It consumes the moving frame R = [n1 n2 n3] and the desired position x_pd, ẋ_pd, ẍ_pd the ellipse task
    builds from the measured force (HF96 §2, eqs. (4)–(12); the repetitive contour correction is the
    task's), and applies HF96 §3 in HF's signs e = x_d − x:

    - e = [x_pd − x_p; e_orientation], s = ė + Λe (eq. 13; tilt axes as in ``afhc``, SPEC §2);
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
    """

    name = "afcf"
    stateful = True

    def __init__(self, model, k, lam, compensator: DecentralizedFuzzyCompensator | None,
                 compensator_frame: str, origin, stiffness_damping: bool, gravity_compensation: bool,
                 control_period: float) -> None:
        self.model = model
        self.task = TaskSpaceModel(model)
        m = model.task_dim
        self.m = m
        self.k, self.lam = _sliding_pd_gains(model, k, lam, compensator)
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
                             *(f"theta_norm_{j}" for j in axes))
        self.signals = np.zeros(len(self.signal_names))
        self._force = np.zeros(m)
        self._s = np.zeros(m)
        self._x_c = np.zeros(m)
        self._s_c = np.zeros(m)
        self._theta_stride = max(1, int(round(0.01 / self.control_period)))  # ‖Θ‖ logged every 10 ms
        self.reset()

    def reset(self) -> None:
        """Θ = 0 (HF96 §4: initial parameter matrix set to zero)."""
        if self.compensator is not None:
            self.compensator.reset()
        self.signals[:] = 0.0
        self._steps = 0

    def step(self, t, q, qd, force, ref) -> np.ndarray:
        task = self.task
        task.evaluate(q, qd, ref)
        m = self.m
        e, ed = task.e, task.ed  # project signs (x − x_d), task frame
        s = self._s
        np.multiply(self.lam, e, out=s)
        s += ed
        s *= -1.0  # HF: s = ė + Λe with e = x_d − x
        f = self._force
        np.multiply(self.k, s, out=f)
        f[0] += ref.force
        if self.stiffness_damping:
            f[0] += ref.ke_nominal / self.lam[0] * (-ed[0])
        comp = self.compensator
        if comp is not None:
            frame, x_c, s_c = ref.frame, self._x_c, self._s_c
            rotate = self.world and m == 6  # 6 DOF: rotation-vector axes are in the task frame too
            if self.world:
                x_c[:3] = task.position - self.origin
                s_c[:3] = frame @ s[:3]
            else:
                x_c[:3] = frame.T @ (task.position - ref.surface_point)
                s_c[:3] = s[:3]
            x_c[3:] = frame @ e[3:] if rotate else e[3:]  # −e_m of SPEC §2 (5 DOF), rad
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
            if self._steps % self._theta_stride == 0:
                sig[1 + 2 * m:1 + 3 * m] = comp.theta_norms()
        self._steps += 1
        return tau

    def metrics(self, series: dict) -> dict:
        """Final fuzzy outputs (N, N·m) per compensator axis."""
        t, ctrl = series["t"], series["ctrl"]
        if not len(t) or self.compensator is None:
            return {}
        return {"fuzzy_output_final": [float(ctrl[f"fs_{j}"][-1]) for j in range(self.m)]}


#: Our defaults (HF96 prints none): the SPEC §6.4 gains of ``afhc``; world-frame position universes about the
#: nominal path centre (±80 mm covers a contour of up to 80 mm radius, ±40 mm the 50 mm height sweep). Two
#: departures, both from a mechanism found on the ellipse task (reports/notes/hsufu1996.md):
#: ``gravity_compensation`` on — without it gravity pulls the tool off the wall (26 N outwards at the start
#: vertex, of which the PD force loop passes 1/(1 + KΛ/k_e) = 1/7) and contact is lost at 0.14 s, before
#: the tables (Θ(0) = 0) have learnt it; the tilt s universe ±2 rad/s instead of ±0.5 — the learned slope of
#: the tilt tables otherwise reaches the zero-order-hold limit in lap 3 and the torque chatters at 1 kHz
#: (the afhc finding, module docstring).
AFCF_DEFAULTS = {
    "k": [2000.0, 2000.0, 2000.0],
    "lam": [30.0, 30.0, 30.0],
    "gamma": [2.0e4, 2.0e4, 2.0e4],
    "deadzone": [-0.0005, 0.0005],
    "x_universe": [[-0.080, 0.080], [-0.080, 0.080], [-0.040, 0.040]],
    "s_universe": [-0.1, 0.1],
    "n_sets": 21,
    "rotation": {**AFHC_DEFAULTS["rotation"], "s_universe": [-2.0, 2.0]},
    "fuzzy": True,
    "compensator_frame": "world",
    "origin": None,
    "stiffness_damping": True,
    "gravity_compensation": True,
}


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
    p, rotation = _merged_params(name, params, AFCF_DEFAULTS)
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
        k=_axis_values(p["k"], rotation["k"], m, "k"),
        lam=_axis_values(p["lam"], rotation["lam"], m, "lam"),
        compensator=compensator, compensator_frame=p["compensator_frame"], origin=origin,
        stiffness_damping=p["stiffness_damping"], gravity_compensation=p["gravity_compensation"],
        control_period=control_period,
    )


__all__ += ["AFCF_DEFAULTS", "AdaptiveFuzzyContourController", "build_afcf"]

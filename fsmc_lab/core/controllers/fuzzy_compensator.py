"""The decentralized adaptive fuzzy compensator shared by ``afhc`` (HF95) and ``afcf`` (HF96).

One adaptive TS table f_sj = Θ_jᵀ ξ_j(x_cj, s_j) per task axis with the deadzone update
Θ̇_j = γ_j s_Δj ξ_j (HF95 §4.2, eqs. (24), (33), (35); HF96 §3 reuses it), the checked PD gains of the
law f = K s + …, and the config keys both controllers share (:data:`COMPENSATOR_DEFAULTS`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fsmc_lab.core.fuzzy import AdaptiveFuzzyTable, deadzone
from fsmc_lab.core.schema import MISSING, defaults, param


@dataclass
class AdaptiveFuzzyRotationConf:
    """Tilt-axis gains and universes shared by afhc and afcf (HF95 prints none; they worked on the 5-DOF
    arm at 2 kHz). afcf widens ``s_universe``."""

    k: float = param(20.0, "N m/(rad/s)", ">= 0")
    lam: float = param(30.0, "1/s", "> 0")
    gamma: float = param(200.0, "N m/(rad/s) per s", ">= 0")
    deadzone: list[float] = param([-0.0005, 0.0005], "rad/s", length=2, order="<=")
    x_universe: list[float] = param([-0.05, 0.05], "rad", length=2, order="<")
    s_universe: list[float] = param([-0.5, 0.5], "rad/s", length=2, order="<")


#: How the learned slopes ∂f_s/∂s are bounded from the control period (:func:`sampling_slope_bounds`):
#: ``coupled`` (the coupled loop figure), ``axis`` (each axis on its own) or ``none`` (HF95/HF96 as printed).
SLOPE_BOUNDS = ("coupled", "axis", "none")


@dataclass
class FuzzyCompensatorConf:
    """Keys of the PD-on-sliding-vector law and the compensator that afhc and afcf share (per position
    axis: normal, n2, n3; tilt axes in ``rotation``)."""

    name: str = param(MISSING, choices=("afhc", "afcf"))
    k: list[float] = param([2000.0, 2000.0, 2000.0], "N/(m/s)", ">= 0", length=3, per_axis=True)
    lam: list[float] = param([30.0, 30.0, 30.0], "1/s", "> 0", length=3, per_axis=True)
    gamma: list[float] = param([2.0e4, 2.0e4, 2.0e4], "N/(m/s) per s", ">= 0", length=3, per_axis=True)
    deadzone: list[float] = param([-0.0005, 0.0005], "m/s", length=2, order="<=")
    s_universe: list[float] = param([-0.1, 0.1], "m/s", length=2, order="<")
    n_sets: int = param(21, "", ">= 2")
    fuzzy: bool = param(True)
    stiffness_damping: bool = param(True)
    # coupled | axis: bound the learned slopes so the loop figure stays below slope_bound_fraction x 2 | none
    slope_bound: str = param("coupled", choices=SLOPE_BOUNDS)
    slope_bound_fraction: float = param(0.8, "", "(0, 1]")


ROTATION_DEFAULTS = defaults(AdaptiveFuzzyRotationConf)
COMPENSATOR_DEFAULTS = defaults(FuzzyCompensatorConf)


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
        # Θ of every axis in one (m, n_s, n_x) array when the tables have one size (each table's theta a view),
        # so a compiled law learns into the arrays this object reads (fsmc_lab/kernels/adaptive.py); else None.
        self.theta = None
        shapes = {table.theta.shape for table in self.tables}
        if len(shapes) == 1:
            self.theta = np.zeros((m, *shapes.pop()))
            for table, theta in zip(self.tables, self.theta, strict=True):
                table.theta = theta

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

    def set_slope_bounds(self, bounds) -> None:
        """Bound ∂f_sj/∂s_j ≤ bounds[j] from now on (projection after each update); None = unbounded."""
        for j, table in enumerate(self.tables):
            table.slope_max = None if bounds is None else float(bounds[j])

    def slope_bounds(self) -> list | None:
        """The bounds in force, per axis (None when unbounded)."""
        if self.tables[0].slope_max is None:
            return None
        return [t.slope_max for t in self.tables]

    def run_metrics(self, ctrl: dict) -> dict:
        """End-of-run metrics of a law that logs the compensator outputs as ``fs_j``: final fuzzy output
        per axis (N, N·m), the largest learned slope ∂f_sj/∂s_j and the slope bounds in force."""
        return {"fuzzy_output_final": [float(ctrl[f"fs_{j}"][-1]) for j in range(self.m)],
                "learned_slope_max": [table.max_s_slope() for table in self.tables],
                "slope_bounds": self.slope_bounds()}


def loop_figure(inertia: np.ndarray, damping: np.ndarray, period: float) -> tuple[float, int]:
    """(max Re λ(T H⁻¹ D), axis): the coupled K_d T of the sampled velocity loop v⁺ = (I − T H⁻¹ D) v.

    It has an eigenvalue below −1 (a limit cycle at the Nyquist frequency) once the figure exceeds 2
    (``docs/sampling.md``). ``axis`` is the task axis with the largest component of that mode.
    """
    values, vectors = np.linalg.eig(period * np.linalg.solve(inertia, damping))
    worst = int(np.argmax(values.real))
    return float(values[worst].real), int(np.argmax(np.abs(vectors[:, worst])))


def sampling_slope_bounds(inertia: np.ndarray, base_damping: np.ndarray, period: float,
                          fraction: float, coupled: bool = True) -> np.ndarray:
    """Per-axis bound on the learned slope ∂f_sj/∂s_j that keeps the loop figure below ``fraction`` × 2.

    With m_j = 1/(H⁻¹)_jj the effective mass (inertia) of axis j and D = diag(c m_j) every axis gets the same
    damping rate c. ``coupled``: c = 2·fraction / (T λ_max(H⁻¹ diag(m))) makes T λ_max(H⁻¹ D) = 2·fraction,
    and because λ_max(H⁻¹ D) grows with every D_j, any damping K_j + slope_j ≤ c m_j stays inside (a
    guarantee at this pose, conservative when one axis needs most of the headroom). Otherwise c = 2·fraction/T,
    each axis's own figure T D_j/m_j ≤ 2·fraction (no guarantee for the coupled modes: the run's
    ``zoh_figure`` checks them). Bound_j = c m_j − base_j (base = K, plus k̂_e/λ1 on the normal axis), 0 when
    the PD gains alone use it up.
    """
    mass = 1.0 / np.diag(np.linalg.inv(inertia))
    spread = float(np.max(np.linalg.eigvals(np.linalg.solve(inertia, np.diag(mass))).real)) if coupled else 1.0
    rate = 2.0 * fraction / (period * spread)
    return np.maximum(rate * mass - np.asarray(base_damping, dtype=float), 0.0)


def sliding_pd_gains(model, k, lam, compensator) -> tuple[np.ndarray, np.ndarray]:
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


def axis_values(position, rotation, m: int, name: str) -> np.ndarray:
    pos = np.broadcast_to(np.asarray(position, dtype=float), (3,))
    return np.concatenate([pos, np.full(m - 3, float(rotation))]) if m > 3 else pos.copy()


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
    gamma = axis_values(params["gamma"], rotation["gamma"], m, "gamma")
    return DecentralizedFuzzyCompensator(cores_x, cores_s, gamma, lower, upper)


def merged_params(name: str, params: dict, defaults: dict) -> tuple[dict, dict]:
    """Config keys over ``defaults`` (unknown keys, also under ``rotation``, refused): (params, rotation)."""
    unknown = set(params) - set(defaults)
    if unknown:
        raise ValueError(f"unknown parameter(s) {sorted(unknown)} for controller {name!r}")
    rotation = {**defaults["rotation"], **(params.get("rotation") or {})}
    unknown = set(rotation) - set(defaults["rotation"])
    if unknown:
        raise ValueError(f"unknown parameter(s) controller.rotation.{sorted(unknown)[0]} for {name!r}")
    return {**defaults, **params, "rotation": rotation}, rotation


__all__ = ["COMPENSATOR_DEFAULTS", "SLOPE_BOUNDS", "AdaptiveFuzzyRotationConf", "DecentralizedFuzzyCompensator",
           "FuzzyCompensatorConf", "ROTATION_DEFAULTS", "axis_values", "build_compensator", "loop_figure",
           "merged_params", "sampling_slope_bounds", "sliding_pd_gains", "uniform_cores"]

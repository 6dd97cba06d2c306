"""Sliding mode force/position control with boundary layer and its fuzzy variants (M99).

- ``smc``  : sat(s/φ) switching, M99 §4.1 eqs. (18)–(21).
- ``fsmc1``: one-input fuzzy switching F1(s/φ), M99 §3 eq. (14), §4.2, Table 1.
- ``fsmc2``: two-input fuzzy switching y(s_p, d) on the normalized phase plane, M99 Fig. 2, eq. (13),
  Table 2 (reconstructed, docs/controllers.md#fsmc2).

Per task axis i (decentralized, task frame, e = x − x_d):
s_i = ė_i + λ_i e_i,  ū_i = ẍ_di − λ_i ė_i + k_i y_i,  u = Ĥ_x G ū + ĥ_x + f_e,  τ = Jᵀu,
with y = −sat(s/φ), −F1(s/φ) or the fsmc2 table output (which already opposes s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fsmc_lab.core.controllers.base import TaskSpaceModel
from fsmc_lab.core.fuzzy import FuzzySystem1, FuzzySystem2
from fsmc_lab.core.schema import MISSING, defaults, param

SQRT2 = math.sqrt(2.0)


class SaturationLaw:
    """y = −sat(s/φ) (M99 eq. 20)."""

    name = "smc"
    slope_at_origin = 1.0
    #: Largest local slope |dy/d(s/φ)| anywhere: what the sampling check uses.
    max_slope = 1.0
    slope_source = "sat(s/phi)"
    #: Largest −φ ∂y/∂ė anywhere (the ė direction, what the sampled velocity loop sees): s/φ's slope here.
    max_ed_slope = 1.0

    def __call__(self, e: float, ed: float, lam: float, phi: float) -> float:
        x = (ed + lam * e) / phi
        return -1.0 if x >= 1.0 else (1.0 if x <= -1.0 else -x)

    def ed_slopes(self, e: np.ndarray, ed: np.ndarray, lam: float, phi: float) -> np.ndarray:
        """−φ ∂y/∂ė at each (e, ė): 1 inside the boundary layer, 0 outside."""
        return (np.abs((ed + lam * e) / phi) < 1.0).astype(float)


class FuzzyLaw1:
    """y = −F1(s/φ): seven-set one-input TS system (M99 Table 1, eq. 14).

    cores, outputs : array
        Input cores and output singletons (docs/controllers.md#fsmc1; defaults in
        ``conf/controller/fsmc1.yaml``).
    """

    name = "fsmc1"

    def __init__(self, cores, outputs) -> None:
        self.system = FuzzySystem1(cores, outputs)
        self.slope_at_origin = float(self.system.slope_at(0.0))
        self.max_slope = self.system.max_slope()
        self.slope_source = "F1, steepest piece"
        self.max_ed_slope = self.max_slope

    def __call__(self, e: float, ed: float, lam: float, phi: float) -> float:
        return -self.system((ed + lam * e) / phi)

    def ed_slopes(self, e: np.ndarray, ed: np.ndarray, lam: float, phi: float) -> np.ndarray:
        """−φ ∂y/∂ė at each (e, ė): F1's slope on the piece holding s/φ (0 outside the universe)."""
        return self.system.gradient_many((ed + lam * e) / phi)


class FuzzyLaw2:
    """Two-input TS switching on the normalized phase plane (M99 Fig. 2, eq. 13; docs/controllers.md#fsmc2).

    e_N = λe/φ, ė_N = ė/φ; s_p = (e_N + ė_N)/√2 ∈ [−√2, √2]; d = G_d |ė_N − e_N|/√2 ∈ [0, √2].

    cores_sp, cores_d : array
        Cores of s_p (columns) and d (rows).
    table : array (len(cores_d), len(cores_sp))
        Output singleton per rule (row = d set from Z upwards, column = s_p set from NH).
    d_gain : float
        G_d, the normalization gain of d (M99 leaves it to "a correlation process").
    """

    name = "fsmc2"

    def __init__(self, cores_sp, cores_d, table, d_gain: float = 1.0) -> None:
        self.system = FuzzySystem2(cores_sp, cores_d, table)
        self.d_gain = float(d_gain)
        self.sp_max = float(self.system.partition_x.cores[-1])
        self.d_max = float(self.system.partition_y.cores[-1])
        # dy/d(s/φ) at the origin along s (d = 0 row): s_p = (s/φ)/√2.
        cores = self.system.partition_x.cores
        i = int(np.searchsorted(cores, 0.0)) - 1
        row = self.system.table[0]
        self.slope_at_origin = float(abs(row[i + 1] - row[i]) / (cores[i + 1] - cores[i]) / SQRT2)
        # The largest slope along s over the whole table (every d row): a period-2 oscillation in ė drives d
        # up (d grows with |ė_N − e_N|), into the steeper rows, so the d = 0 row alone misjudges the loop.
        self.row_slopes = self.system.row_slopes() / SQRT2
        row_max = int(np.argmax(self.row_slopes))
        self.max_slope = float(self.row_slopes[row_max])
        self.slope_source = f"fsmc2 table row {row_max} (d = {self.system.partition_y.cores[row_max]:.2f})"
        # A change of ė moves both inputs: ∂s_p/∂ė = 1/(φ√2) and ∂d/∂ė = ±G_d/(φ√2) (the sign is the side of
        # the line ė_N = e_N). The bound over the whole table, either side: max |∂y/∂s_p| + G_d |∂y/∂d|.
        self.max_ed_slope = self.system.max_directional_slope(1.0, self.d_gain) / SQRT2

    def ed_slopes(self, e: np.ndarray, ed: np.ndarray, lam: float, phi: float) -> np.ndarray:
        """−φ ∂y/∂ė at each (e, ė), both inputs moving: −(∂y/∂s_p + G_d σ ∂y/∂d)/√2, σ = sign(ė_N − e_N)
        (on ė_N = e_N, where d has a kink, the steeper side)."""
        e_n, ed_n = lam * np.asarray(e) / phi, np.asarray(ed) / phi
        dy_sp, dy_d = self.system.gradient_many((e_n + ed_n) / SQRT2, self.d_gain * np.abs(ed_n - e_n) / SQRT2)
        side = np.sign(ed_n - e_n)
        along_s = -dy_sp / SQRT2
        across = self.d_gain * dy_d / SQRT2
        return np.where(side == 0.0, along_s + np.abs(across), along_s - side * across)

    def __call__(self, e: float, ed: float, lam: float, phi: float) -> float:
        e_n, ed_n = lam * e / phi, ed / phi
        sp = (e_n + ed_n) / SQRT2
        d = self.d_gain * abs(ed_n - e_n) / SQRT2
        # clipping to the universes happens inside the partitions
        return self.system(sp, d)


@dataclass
class SlidingModeGains:
    """Per-task-axis gains (length = task dimension).

    lam : λ_i, 1/s.   phi : boundary layer φ_i, m/s (rad/s on orientation axes).
    k : switching gain k_i, m/s² (rad/s²).   g : G_i, inverse of the estimated control gain.
    """

    lam: np.ndarray
    phi: np.ndarray
    k: np.ndarray
    g: np.ndarray

    def __post_init__(self) -> None:
        for key in ("lam", "phi", "k", "g"):
            value = np.asarray(getattr(self, key), dtype=float)
            setattr(self, key, value)
            if np.any(value <= 0) and key in ("phi", "g"):
                raise ValueError(f"controller.{key} must be > 0")
            if np.any(value < 0):
                raise ValueError(f"controller.{key} must be >= 0")


class SlidingModeController:
    """Decentralized task-space sliding mode controller (M99 §4).

    Parameters
    ----------
    model : Robot
        The controller's nominal model (perturbed copy of the plant).
    gains : SlidingModeGains
        λ, φ, k, G per task axis.
    law : SaturationLaw, FuzzyLaw1 or FuzzyLaw2
        The switching function.
    """

    stateful = False

    def __init__(self, model, gains: SlidingModeGains, law) -> None:
        self.name = law.name
        self.model = model
        self.gains = gains
        self.law = law
        self.task = TaskSpaceModel(model)
        m = model.task_dim
        for key in ("lam", "phi", "k", "g"):
            if getattr(gains, key).shape != (m,):
                raise ValueError(f"controller.{key} needs {m} values (one per task axis) for {model.name}")
        self._lam, self._phi = gains.lam.tolist(), gains.phi.tolist()
        self._k, self._g = gains.k.tolist(), gains.g.tolist()
        self.signal_names = tuple(f"s_{i}" for i in range(m)) + tuple(f"switch_{i}" for i in range(m))
        self.signals = np.zeros(2 * m)
        self._ubar = np.zeros(m)

    def reset(self) -> None:
        self.signals[:] = 0.0

    def _loop_figure(self, slope, period: float, b: float) -> np.ndarray:
        """b G (λ + slope k/φ) T per axis; ``slope`` a scalar or one value per sample and axis (n, m)."""
        g = self.gains
        return b * g.g * (g.lam + slope * g.k / g.phi) * period

    def sampling_figure(self, period: float, b: float = 1.0) -> np.ndarray:
        """K_d T per axis, K_d ≈ b G (λ + slope k/φ), slope = the law's largest local slope
        (``docs/sampling.md``): zero-order hold is stable while < 2."""
        return self._loop_figure(self.law.max_slope, period, b)

    def visited_sampling_figure(self, series: dict, period: float, b: float = 1.0) -> np.ndarray:
        """K_d T per control sample and axis (n, m) at the states the run visited: the law's local slope in
        the ė direction (:meth:`FuzzyLaw2.ed_slopes`: for fsmc2 both table inputs move with ė) in place of the
        largest one. ė is recovered from the logged s and e (ė = s − λe)."""
        g, m = self.gains, self.model.task_dim
        e = np.asarray(series["e_task"])[:, :m]
        s = np.column_stack([series["ctrl"][f"s_{i}"] for i in range(m)])
        slopes = np.column_stack([self.law.ed_slopes(e[:, i], s[:, i] - g.lam[i] * e[:, i], g.lam[i], g.phi[i])
                                  for i in range(m)])
        return self._loop_figure(slopes, period, b)

    @property
    def sampling_source(self) -> str:
        return f"{self.law.slope_source}: slope {self.law.max_slope:.2f}"

    def compiled_step(self):
        """This law on the kernels (:mod:`fsmc_lab.kernels.laws`, same signature as :meth:`step`), or None."""
        if type(self) is not SlidingModeController:  # a subclass's law is not the kernel's
            return None
        from fsmc_lab.core.controllers.sliding_mode_compiled import compiled_law

        return compiled_law(self)

    def step(self, t, q, qd, force, ref) -> np.ndarray:
        task = self.task
        task.evaluate(q, qd, ref)
        e, ed, xdd = task.e.tolist(), task.ed.tolist(), task.xdd_d.tolist()
        law, lam, phi, k, g = self.law, self._lam, self._phi, self._k, self._g
        m = len(e)
        ubar, signals = self._ubar, self.signals
        for i in range(m):
            y = law(e[i], ed[i], lam[i], phi[i])
            signals[i] = ed[i] + lam[i] * e[i]
            signals[m + i] = y
            ubar[i] = g[i] * (xdd[i] - lam[i] * ed[i] + k[i] * y)
        return task.torque(ubar, force)


def make_switching_law(kind: str, **params):
    """``smc`` → saturation, ``fsmc1`` → FuzzyLaw1(cores, outputs), ``fsmc2`` → FuzzyLaw2(...)."""
    if kind == "smc":
        return SaturationLaw()
    if kind == "fsmc1":
        return FuzzyLaw1(params["cores"], params["outputs"])
    if kind == "fsmc2":
        return FuzzyLaw2(params["cores_sp"], params["cores_d"], params["table"], params.get("d_gain", 1.0))
    raise ValueError(f"unknown sliding-mode law {kind!r}; allowed: smc, fsmc1, fsmc2")


def design_gains(plant, nominal, task, lam, phi, eta, period: float, slope: float = 1.0,
                 n_samples: int = 60) -> tuple[SlidingModeGains, dict]:
    """G and K from the plant/model mismatch along the task path (M99 eqs. 22–25; docs/controllers.md#smc).

    Along ``n_samples`` points of the desired path (q by inverse kinematics, q̇ = J⁻¹ẋ_d) it evaluates,
    in task coordinates, b = H_x⁻¹Ĥ_x and the dynamics error Δf = H_x⁻¹(ĥ_x − h_x) (plant friction
    included, so the controller's missing friction model is covered). Then (our reading of eqs. 22–25):

    - G_i = (β_min,i β_max,i)^(−1/2) with β the range of b_ii (eq. 22);
    - k_i = β_i (max|Δf_i| + Σ_{j≠i} max|(bG)_ij| max|ū_j| + η_i) + (β_i − 1) max|ū_i|,
      β_i = (β_max,i/β_min,i)^(1/2), ū_j ≈ max|ẍ_dj| (eqs. 23–25, Slotine's bound with coupling);
    - φ_i ≥ G_i β_max,i slope k_i T / (2 − λ_i T): the sampling floor of docs/controllers.md#smc.

    Returns the gains and a dict of what was found (β ranges, Δf bounds, whether φ was raised).
    """
    m = plant.task_dim
    lam = np.broadcast_to(np.asarray(lam, dtype=float), (m,)).copy()
    phi = np.broadcast_to(np.asarray(phi, dtype=float), (m,)).copy()
    eta = np.broadcast_to(np.asarray(eta, dtype=float), (m,)).copy()
    ref = task.new_reference()
    q, _ = task.initial_state(plant)
    b_diag, couplings, df_max, xdd_max = [], np.zeros((m, m)), np.zeros(m), np.zeros(m)
    helper = TaskSpaceModel(plant)
    for t in np.linspace(0.0, task.duration, n_samples):
        task.update_reference(ref, t)
        q = plant.inverse_kinematics_position(ref.position, q, target_axis=(
            ref.rotation[:, 2] if m == 5 else ref.rotation if m == 6 else None))
        helper.evaluate(q, np.zeros(plant.n), ref)
        xd_vec = np.concatenate([ref.velocity, np.zeros(m - 3)])
        qd = np.linalg.solve(helper.jac, xd_vec)
        h_true, hx_true = plant.task_dynamics(q, qd)
        h_hat, hx_hat = nominal.task_dynamics(q, qd)
        rot = np.eye(m)
        rot[:3, :3] = ref.frame
        if m == 6:
            rot[3:, 3:] = ref.frame
        b = rot.T @ np.linalg.solve(h_true, h_hat) @ rot
        delta_f = rot.T @ np.linalg.solve(h_true, hx_hat - hx_true)
        b_diag.append(np.diag(b))
        couplings = np.maximum(couplings, np.abs(b - np.diag(np.diag(b))))
        df_max = np.maximum(df_max, np.abs(delta_f))
        helper.evaluate(q, qd, ref)
        xdd_max = np.maximum(xdd_max, np.abs(helper.xdd_d))
    b_diag = np.array(b_diag)
    beta_min, beta_max = b_diag.min(axis=0), b_diag.max(axis=0)
    g = 1.0 / np.sqrt(beta_min * beta_max)
    beta = np.sqrt(beta_max / beta_min)
    coupling = (couplings * g[None, :]) @ xdd_max
    k = beta * (df_max + coupling + eta) + (beta - 1.0) * xdd_max
    phi_floor = g * beta_max * slope * k * period / (2.0 - lam * period)
    raised = phi < phi_floor
    phi = np.maximum(phi, phi_floor)
    found = {"beta_min": beta_min.tolist(), "beta_max": beta_max.tolist(), "delta_f_max": df_max.tolist(),
             "phi_raised_to_sampling_floor": raised.tolist()}
    return SlidingModeGains(lam=lam, phi=phi, k=k, g=g), found


@dataclass
class RotationGainsConf:
    """Orientation axes of 5/6-DOF robots: our choice, within the sampling limit at 2 kHz (docs/sampling.md)."""

    lam: float = param(50.0, "1/s", "> 0")
    phi: float = param(0.05, "rad/s", "> 0")
    k: float = param(50.0, "rad/s^2", ">= 0")
    g: float = param(0.5, "", "> 0")


@dataclass
class SlidingModeConf:
    """Config schema of ``smc``, ``fsmc1`` and ``fsmc2`` (``conf/controller/{smc,fsmc1,fsmc2}.yaml``).

    Per position axis (normal, tangential y, tangential z): M99 §5's printed gains. The fuzzy keys are
    None here; ``fsmc1.yaml`` and ``fsmc2.yaml`` set them (:data:`FSMC1_DEFAULT`, :data:`FSMC2_DEFAULT`).
    """

    name: str = param(MISSING, choices=("smc", "fsmc1", "fsmc2", "fsmc2_literal"))
    gains: str = param("paper", choices=("paper", "design"))
    lam: list[float] = param([50.0, 50.0, 50.0], "1/s", "> 0", length=3, per_axis=True)
    phi: list[float] = param([0.005, 0.005, 0.005], "m/s", "> 0", length=3, per_axis=True)
    k: list[float] = param([22.67, 25.21, 28.32], "m/s^2", ">= 0", length=3, per_axis=True)
    g: list[float] = param([0.485, 0.439, 0.389], "", "> 0", length=3, per_axis=True)
    eta: float = param(0.1, "m/s^2", ">= 0")
    rotation: RotationGainsConf = param(RotationGainsConf)
    # fsmc1
    cores: list[float] | None = param(None, "s/phi", order="<")
    outputs: list[float] | None = param(None)
    # fsmc2
    d_gain: float | None = param(None, "", "> 0")
    cores_sp: list[float] | None = param(None, order="<")
    cores_d: list[float] | None = param(None, "", ">= 0", order="<")
    output_sets: dict[str, float] | None = param(None)
    table: list | None = param(None)


SLIDING_MODE_DEFAULTS = defaults(SlidingModeConf)
#: M99 §5 printed gains for the three position axes (task frame: normal, then tangential).
M99_GAINS = {key: SLIDING_MODE_DEFAULTS[key] for key in ("lam", "phi", "k", "g")}
#: Orientation axes (5/6-DOF robots).
ROTATION_GAINS = defaults(RotationGainsConf)

FSMC1_DEFAULT = {"cores": [-1.0, -0.6, -0.3, 0.0, 0.3, 0.6, 1.0],
                 "outputs": [-1.0, -2 / 3, -1 / 3, 0.0, 1 / 3, 2 / 3, 1.0]}

#: Reconstruction of M99 Table 2 (``docs/controllers.md#fsmc2``): rows d = Z, S, M, P; columns s_p = NH … PH.
FSMC2_OUTPUT_SETS = {"NB": -1.0, "NM": -5 / 7, "NS": -3 / 7, "Zn": -1 / 7,
                     "Zp": 1 / 7, "PS": 3 / 7, "PM": 5 / 7, "PB": 1.0}
#: The literal reconstruction: rows M and P step from PM|NM (PB|NB) straight across s_p = 0, so their slope
#: dy/d(s/φ) is 2.5 and 3.5 and K_d T = 2.76 / 3.87 at 2 kHz with M99's gains, past the zero-order-hold limit
#: 2: the torque chatters at the Nyquist frequency (``conf/controller/fsmc2_literal.yaml``, for the record).
FSMC2_TABLE_LITERAL = [
    ["PB", "PM", "PS", "Zp", "Zn", "NS", "NM", "NB"],
    ["PB", "PB", "PM", "PS", "NS", "NM", "NB", "NB"],
    ["PB", "PB", "PB", "PM", "NM", "NB", "NB", "NB"],
    ["PB", "PB", "PB", "PB", "NB", "NB", "NB", "NB"],
]
#: The default: rows M and P cross s_p = 0 through PS|NS like row S, so no row is steeper than 1.5
#: (K_d T ≤ 1.66 at 2 kHz); the outer cells, and so the reaching behaviour far from the line, are unchanged.
FSMC2_TABLE = [
    ["PB", "PM", "PS", "Zp", "Zn", "NS", "NM", "NB"],
    ["PB", "PB", "PM", "PS", "NS", "NM", "NB", "NB"],
    ["PB", "PB", "PB", "PS", "NS", "NB", "NB", "NB"],
    ["PB", "PB", "PB", "PS", "NS", "NB", "NB", "NB"],
]
FSMC2_DEFAULT = {
    "cores_sp": np.linspace(-np.sqrt(2), np.sqrt(2), 8).tolist(),
    "cores_d": [0.0, 0.2, 0.5, float(np.sqrt(2))],
    "table": FSMC2_TABLE,
    "output_sets": FSMC2_OUTPUT_SETS,
    "d_gain": 1.0,
}

def _axis_gains(m: int, position: dict, rotation: dict) -> dict:
    gains = {}
    for key in ("lam", "phi", "k", "g"):
        pos = np.broadcast_to(np.asarray(position[key], dtype=float), (3,))
        gains[key] = np.concatenate([pos, np.full(m - 3, float(rotation[key]))])
    return gains


def resolve_table(table, output_sets) -> np.ndarray:
    """Rule table of labels (or numbers) → numeric consequents."""
    return np.array([[output_sets[c] if isinstance(c, str) else float(c) for c in row] for row in table])


def build_sliding_mode(name: str, robot, nominal, task, control_period: float,
                       params: dict) -> SlidingModeController:
    """Build ``smc``, ``fsmc1``, ``fsmc2`` or ``fsmc2_literal`` (fsmc2 with :data:`FSMC2_TABLE_LITERAL`).

    Parameters
    ----------
    gains : ``paper`` (M99 printed G, K) or ``design`` (eqs. 22–25 along ``task``'s path).
    lam, phi, k, g : per position axis (3 values or a scalar).  eta : design margin η, m/s².
    rotation : dict of lam, phi, k, g for orientation axes.
    fsmc1: cores, outputs.  fsmc2: cores_sp, cores_d, table, output_sets, d_gain.
    """
    gains_mode = params.pop("gains", SLIDING_MODE_DEFAULTS["gains"])
    position = {key: params.pop(key, M99_GAINS[key]) for key in ("lam", "phi", "k", "g")}
    rotation = {**ROTATION_GAINS, **params.pop("rotation", {})}
    eta = params.pop("eta", SLIDING_MODE_DEFAULTS["eta"])
    defaults = {"fsmc1": FSMC1_DEFAULT, "fsmc2": FSMC2_DEFAULT,
                "fsmc2_literal": {**FSMC2_DEFAULT, "table": FSMC2_TABLE_LITERAL}}.get(name, {})
    law_params = {**defaults, **params}
    unknown = set(law_params) - set(defaults)
    if unknown:
        raise ValueError(f"unknown parameter(s) {sorted(unknown)} for controller {name!r}")
    kind = "fsmc2" if name == "fsmc2_literal" else name
    if kind == "fsmc2":
        law_params["table"] = resolve_table(law_params["table"], law_params.pop("output_sets"))
    law = make_switching_law(kind, **law_params)
    m = robot.task_dim
    gains = _axis_gains(m, position, rotation)
    if gains_mode == "design":
        if task is None:
            raise ValueError("controller.gains=design needs the task (its path)")
        designed, found = design_gains(robot, nominal, task, gains["lam"], gains["phi"], eta,
                                       control_period, law.max_slope)
        controller = SlidingModeController(nominal, designed, law)
        controller.design_report = found
    elif gains_mode == "paper":
        controller = SlidingModeController(nominal, SlidingModeGains(**gains), law)
    else:
        raise ValueError(f"controller.gains must be 'paper' or 'design', got {gains_mode!r}")
    controller.name = name
    return controller

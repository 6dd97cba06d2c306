"""Fuzzy sliding mode hybrid impedance control by variable-structure model-reaching control (J §III).

``fsmhic`` (docs/controllers.md#fsmhic). Task coordinates r = [R_tᵀ(p − c); R_tᵀ ρ] in the task frame R_t = ref.frame
(axis 1 = contact normal into the surface), ρ the orientation error as a rotation vector; J_r =
blockdiag(R_tᵀ, R_tᵀ) J (the frame is constant, so J's F_t = −M_r V_t − C_r V_t is zero). Everything is
written with J's sign e = x − x_d (docs/robots.md#conventions) and diagonal gain matrices given per task axis.

- Selection S (1 = position axis, 0 = force axis), errors (J eq. 18): e = S(r − r_d), e_I = r − S r_d,
  e_f = F_r − (I − S) F_d, with F_r the **measured** contact force the tool exerts, in task coordinates
  (normal force plus friction; no moment at a point contact).
- Objective impedance (J eqs. 17–18): M_d ë_I + C_d ė_I + K_d e = −e_f.
- Dynamic compensator (J eq. 19): ż = A z + K_pz e − F2⁻¹F1 ė + K_vz ė_I + K_fz e_f, A ≤ 0, F1 diagonal,
  F2 diagonal non-singular; integrated with forward Euler over the control period.
- Switching function (J eq. 20): s_s = ė_I + F1 e + F2 z. On s_s = 0 (and ṡ_s = 0) the error obeys the
  objective impedance exactly when (J eq. 23, :func:`compensator_gains`)
  K_vz = F2⁻¹(M_d⁻¹C_d + F2AF2⁻¹), K_pz = F2⁻¹(M_d⁻¹K_d + F2AF2⁻¹F1), K_fz = F2⁻¹M_d⁻¹.
- Equivalent control (J eqs. 24–27): r̈_eq = S r̈_d − F1 ė − F2 ż, ṙ_eq = ṙ − s_s,
  τ_r = M̂_r r̈_eq + Ĉ_r ṙ_eq + Ĝ_r + F_r − D s_s; then τ = J_rᵀ(τ_r + E τ_fs + K τ_df) (J Theorem 3.1).
  In joint space (no task-space matrices formed): q̇_eq = J_r⁻¹ṙ_eq, q̈_eq = J_r⁻¹(r̈_eq − J̇_r q̇_eq),
  τ = M̂ q̈_eq + Ĉ(q, q̇) q̇_eq + ĝ (− τ̂_f(q̇) if friction is modelled) + J_pᵀ f_meas + J_rᵀ(−D s_s + …),
  which equals J_rᵀ(M̂_r r̈_eq + Ĉ_r ṙ_eq + Ĝ_r + …) with Ĉ_r = J_r⁻ᵀĈJ_r⁻¹ − M̂_r J̇_r J_r⁻¹ (J eq. 8).
  With the exact model this gives M_r ṡ_s + C_r s_s = −D s_s + E τ_fs, and V = ½ s_sᵀM_r s_s decreases
  (J eqs. 28–36; Ṁ_r − 2C_r is skew).
- Reaching law (``reaching``):
  ``fuzzy`` (J §III.C, Table 1): τ_fs,i = FS(s_s,i/σ_i, ṡ_s,i/σ̇_i), seven triangular sets NB…PB on each
  normalized input, rule table of J Table 1 (antisymmetric; NB for s_s PB, so the law *adds* +E τ_fs),
  singleton outputs, product t-norm (:class:`fsmc_lab.core.fuzzy.FuzzySystem2`: bilinear interpolation);
  ``sign`` (J eq. 30): −E sgn(s_s);
  ``saturation``: −E sat(s_s/φ) with the boundary layer φ = ``boundary_layer`` — our reading of J's comparator,
  "traditional SMC with boundary layer": the same VSMRC structure with the classical boundary-layer reaching term.
- Robust term (J Theorem 3.1): K τ_df with τ_df,i = (δ_T)_i τ_i, τ_i the reaching law's normalized output
  (τ_fs,i for fuzzy, −sgn(s_s,i) for sign, −sat(s_s,i/φ_i) for saturation),
  δ_T = ε_M |M̂_r||r̈_eq| + ε_G |Ĝ_r| + δ_0 (our reading of J eq. 31 with relative bounds ε_M, ε_G and a
  constant δ_0). Default K = 0 (docs/controllers.md#fsmhic): K > 0 changes the torque, not the impact.

Our choices where J is silent (docs/controllers.md#fsmhic, all configurable):

- ṡ_s (J claims no acceleration is needed, but the fuzzy law takes ṡ_s): backward difference of s_s
  through a first-order low-pass with time constant ``sdot_filter_time_constant`` (5 ms). A raw
  difference closes an algebraic loop through the ZOH and the fuzzy law chatters.
- Normalization: σ = ``s_normalization`` (0.02 m/s, 0.05 rad/s); σ̇_i = ``sdot_normalization_factor`` ·
  E_i / M̂_r,ii(q0) (factor 3), i.e. a few times the acceleration the reaching term alone can give.
- D = ``sliding_damping_scale`` · diag(M̂_r(q0)) (100 s⁻¹) unless ``sliding_damping`` is given; q0 is
  the task's initial pose (or the first control sample when the controller is built without a task).
- z(0) (``z_initial``): ``sliding`` sets z(0) = −F2⁻¹(ė_I(0) + F1 e(0)), so s_s(0) = 0; ``zero`` starts
  from z = 0 (the reaching phase then acts on any initial error). :meth:`reset` restores z(0).
- ``tangential_force_error``: J eq. 17 puts the whole F_r into e_f, so on the position axes the friction
  force enters the impedance and leaves a tangential error floor μ F_d / K_d (0.5 mm with the defaults);
  ``false`` zeroes e_f on the position axes.
- The reaching-time bound of J eq. (40) (:func:`reaching_time_bound`) assumes |τ_fs,i| = 1 whenever
  s_s,i ≠ 0: it holds for the ``sign`` law; the fuzzy law's ZE column gives τ_fs → 0 as s_s → 0, so its
  reaching is asymptotic and the bound does not apply.
- Singularities: cond(J) is logged every sample (signal ``cond_J``); :meth:`metrics` reports its maximum
  and flags ``near_singularity`` above ``singular_condition``. This law takes it from numpy (LAPACK's SVD);
  the kernel's one-sided Jacobi SVD starts its sweeps from the last sample's right singular vectors
  (``condition_start=tracked``, the default) or from J itself (``fresh``, as runs saved before the key did:
  ``reproduce`` reruns those so). The two agree to rounding (docs/controllers.md#fsmhic).

5-DOF robots (tilt coordinates Uᵀω): J̇_r is taken as [J̇_p; UᵀJ̇_ω] (U̇ᵀJ_ω δq̇ is second order in the
small s_s). 3-DOF: position axes only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from fsmc_lab.core.controllers.base import TaskSpaceModel, _solve
from fsmc_lab.core.fuzzy import FuzzySystem2
from fsmc_lab.core.schema import MISSING, defaults, param

REACHING_LAWS = ("fuzzy", "sign", "saturation")
Z_INITIAL = ("sliding", "zero")
CONDITION_STARTS = ("tracked", "fresh")

#: J Table 1 as printed: rows ṡ_s = PB … NB (top to bottom), columns s_s = PB … NB (left to right).
JAFARI_TABLE = [
    ["NB", "NB", "NB", "ZE", "ZE", "ZE", "ZE"],
    ["NB", "NB", "NB", "ZE", "ZE", "ZE", "PS"],
    ["NB", "NB", "NM", "ZE", "ZE", "PS", "PM"],
    ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"],
    ["NM", "NS", "ZE", "ZE", "PM", "PB", "PB"],
    ["NS", "ZE", "ZE", "ZE", "PB", "PB", "PB"],
    ["ZE", "ZE", "ZE", "ZE", "PB", "PB", "PB"],
]
JAFARI_OUTPUT_SETS = {"NB": -1.0, "NM": -2 / 3, "NS": -1 / 3, "ZE": 0.0, "PS": 1 / 3, "PM": 2 / 3, "PB": 1.0}

#: Per-axis lists: a scalar, the robot's task dimension, or the 6-DOF list (of which the first m are used).
AXES = ("task_dim", 6)


@dataclass
class FsmhicConf:
    """Config schema of ``fsmhic`` (``conf/controller/fsmhic.yaml``). Per task axis defaults for the 6-DOF
    task vector (normal, two tangential, three rotations), docs/controllers.md#fsmhic."""

    name: str = param(MISSING, choices=("fsmhic",))
    reaching: str = param("fuzzy", choices=REACHING_LAWS)
    selection: list[float] = param([0.0, 1.0, 1.0, 1.0, 1.0, 1.0], "1 = position axis", "[0, 1]",
                                   length=AXES, per_axis=True)
    desired_inertia: list[float] = param([1.0] * 6, "kg (kg m^2)", "> 0", length=AXES, per_axis=True)
    desired_damping: list[float] = param([150.0, 126.5, 126.5, 60.0, 60.0, 60.0], "N s/m (N m s/rad)", ">= 0",
                                         length=AXES, per_axis=True)
    desired_stiffness: list[float] = param([0.0, 4000.0, 4000.0, 900.0, 900.0, 900.0], "N/m (N m/rad)", ">= 0",
                                           length=AXES, per_axis=True)
    compensator_a: float = param(-1.0, "1/s", "<= 0")
    f1: float = param(20.0, "1/s", "> 0")
    f2: float = param(1.0, "", "> 0")
    reaching_gain: list[float] = param([20.0, 20.0, 20.0, 2.0, 2.0, 2.0], "N (N m)", ">= 0",
                                       length=AXES, per_axis=True)
    sliding_damping: list[float] | None = param(None, "N s/m (N m s/rad)", ">= 0", length=AXES, per_axis=True)
    sliding_damping_scale: float = param(100.0, "1/s", "> 0")
    s_normalization: list[float] = param([0.02, 0.02, 0.02, 0.05, 0.05, 0.05], "m/s (rad/s)", "> 0",
                                         length=AXES, per_axis=True)
    boundary_layer: list[float] = param([0.02, 0.02, 0.02, 0.05, 0.05, 0.05], "m/s (rad/s)", "> 0",
                                        length=AXES, per_axis=True)
    sdot_normalization_factor: float = param(3.0, "", "> 0")
    sdot_filter_time_constant: float = param(0.005, "s", ">= 0")
    z_initial: str = param("sliding", choices=Z_INITIAL)
    tangential_force_error: bool = param(True)
    robust_gain: float = param(0.0, "", ">= 0")
    robust_inertia_error: float = param(0.3, "", ">= 0")
    robust_gravity_error: float = param(0.3, "", ">= 0")
    robust_bound: list[float] = param([0.0] * 6, "N (N m)", ">= 0", length=AXES, per_axis=True)
    singular_condition: float = param(100.0, "", ">= 1")
    condition_start: str = param("tracked", choices=CONDITION_STARTS)
    cores: list[float] = param([-1.0, -2 / 3, -1 / 3, 0.0, 1 / 3, 2 / 3, 1.0], order="<")
    output_sets: dict[str, float] = param(JAFARI_OUTPUT_SETS)
    table: list = param(JAFARI_TABLE)


FSMHIC_DEFAULTS = defaults(FsmhicConf)


def per_axis(value, m: int, key: str) -> np.ndarray:
    """A per-axis gain for an m-dimensional task vector from a scalar, m values, or the 6-DOF list.

    The 6-DOF list is (normal, tangential, tangential, rot, rot, rot): m = 3 keeps the first three,
    m = 5 the first five (two tilt axes).
    """
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full(m, float(arr))
    if arr.shape == (m,):
        return arr.copy()
    if arr.shape == (6,) and m in (3, 5):
        return arr[:m].copy()
    raise ValueError(f"controller.{key} needs 1, {m} or 6 values, got {len(arr)}")


def _as_matrix(value, m: int, key: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 2:
        if arr.shape != (m, m):
            raise ValueError(f"controller.{key} must be {m}x{m}")
        return arr.copy()
    return np.diag(per_axis(value, m, key))


def compensator_gains(inertia, damping, stiffness, a, f1, f2) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(K_vz, K_pz, K_fz) of J eq. (23) for matrices M_d, C_d, K_d, A, F1, F2 (any A; F2, M_d invertible).

    K_vz = F2⁻¹(M_d⁻¹C_d + F2AF2⁻¹), K_pz = F2⁻¹(M_d⁻¹K_d + F2AF2⁻¹F1), K_fz = F2⁻¹M_d⁻¹.
    """
    f2_inv = np.linalg.inv(f2)
    md_inv = np.linalg.inv(inertia)
    f2af2 = f2 @ a @ f2_inv
    return (f2_inv @ (md_inv @ damping + f2af2), f2_inv @ (md_inv @ stiffness + f2af2 @ f1), f2_inv @ md_inv)


def reaching_time_bound(inertia_r: np.ndarray, sliding_damping: np.ndarray, reaching_gain: np.ndarray,
                        s0: np.ndarray) -> float:
    """Upper bound t_max on the reaching time of the **sign** law (J eqs. 34–40).

    With V = ½ sᵀM_r s, k_min‖s‖² ≤ 2V ≤ k_max‖s‖² and an exact model, V̇ ≤ −λ_min(D)‖s‖² − E_min‖s‖₁ ≤
    −c3 V − c4 √V with c3 = 2λ_min(D)/k_max, c4 = E_min √(2/k_max); so √V reaches 0 before
    t_max = (2/c3) ln(1 + c3 √V0 / c4). ``inertia_r`` is M_r (task coordinates), ``sliding_damping`` D,
    ``reaching_gain`` the E_i, ``s0`` = s_s(0).
    """
    eig = np.linalg.eigvalsh(0.5 * (inertia_r + inertia_r.T))
    k_max = float(eig[-1])
    lam_d = float(np.min(np.linalg.eigvalsh(0.5 * (sliding_damping + sliding_damping.T))))
    e_min = float(np.min(reaching_gain))
    v0 = 0.5 * float(s0 @ inertia_r @ s0)
    c3 = 2.0 * lam_d / k_max
    c4 = e_min * math.sqrt(2.0 / k_max)
    return (2.0 / c3) * math.log1p(c3 * math.sqrt(v0) / c4)


def reaching_time(t: np.ndarray, s: np.ndarray, s_normalization: np.ndarray) -> float | None:
    """The reaching time t_r of J §III.D on a run: the first time by which every component of s_s that started
    more than its σ off the surface has crossed (or touched) zero. None when no component started that far off
    (nothing to reach), or when one never crosses (reaching only asymptotic, as the fuzzy law's ZE cells make
    it without a disturbance). ``s`` is (samples, m), ``t`` its sample times."""
    off = np.nonzero(np.abs(s[0]) > s_normalization)[0]
    if not len(off):
        return None
    times = []
    for i in off:
        crossed = np.nonzero(np.sign(s[:, i]) != np.sign(s[0, i]))[0]
        if not len(crossed):
            return None
        times.append(float(t[crossed[0]] - t[0]))
    return max(times)


def resolve_jafari_table(table, output_sets) -> np.ndarray:
    """J Table 1 (rows ṡ_s PB→NB, columns s_s PB→NB, labels or numbers) → FuzzySystem2 order.

    FuzzySystem2 wants increasing cores: rows ṡ_s NB→PB, columns s_s NB→PB, so both axes are reversed.
    """
    numeric = np.array([[output_sets[c] if isinstance(c, str) else float(c) for c in row] for row in table])
    return numeric[::-1, ::-1].copy()


@dataclass
class VsmrcGains:
    """Constant gains of ``fsmhic`` for an m-dimensional task vector (matrices are m×m).

    selection : (m,) S diagonal, 1 = position axis, 0 = force axis.
    inertia, damping, stiffness : M_d (kg, kg m²), C_d (N s/m, N m s/rad), K_d (N/m, N m/rad).
    a, f1, f2 : compensator A (1/s, ≤ 0), F1 (1/s), F2 (non-singular).
    reaching_gain : (m,) E, N (N m on rotation axes).
    s_normalization : (m,) σ of s_s, m/s (rad/s).
    sdot_filter_time_constant : low-pass of the ṡ_s estimate, s.
    """

    selection: np.ndarray
    inertia: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    a: np.ndarray
    f1: np.ndarray
    f2: np.ndarray
    reaching_gain: np.ndarray
    s_normalization: np.ndarray
    sdot_filter_time_constant: float

    def __post_init__(self) -> None:
        if not np.all(np.isin(self.selection, (0.0, 1.0))):
            raise ValueError("controller.selection entries must be 0 (force axis) or 1 (position axis)")
        if np.any(np.linalg.eigvalsh(0.5 * (self.a + self.a.T)) > 1e-12):
            raise ValueError("controller.compensator_a must be negative semi-definite (J eq. 19)")
        if abs(np.linalg.det(self.f2)) < 1e-12 or abs(np.linalg.det(self.inertia)) < 1e-12:
            raise ValueError("controller.f2 and controller.desired_inertia must be non-singular")
        if np.any(self.reaching_gain < 0) or np.any(self.s_normalization <= 0):
            raise ValueError("controller.reaching_gain must be >= 0 and controller.s_normalization > 0")
        if self.sdot_filter_time_constant < 0:
            raise ValueError("controller.sdot_filter_time_constant must be >= 0")
        self.kvz, self.kpz, self.kfz = compensator_gains(self.inertia, self.damping, self.stiffness,
                                                         self.a, self.f1, self.f2)
        self.f2_inv = np.linalg.inv(self.f2)
        self.f2_inv_f1 = self.f2_inv @ self.f1


class FsmhicController:
    """J's fuzzy sliding mode hybrid impedance controller (VSMRC), see the module docstring.

    Parameters
    ----------
    model : Robot
        The controller's nominal model.
    gains : VsmrcGains
        Impedance, compensator and reaching gains.
    control_period : float
        T, s (the compensator is integrated and ṡ_s differenced over it).
    reaching : str
        ``fuzzy`` (J Table 1), ``sign`` or ``saturation``.
    fuzzy : FuzzySystem2
        The 7×7 reaching-law system on (s_s/σ, ṡ_s/σ̇).
    sliding_damping : (m,) or None
        D diagonal; None = ``sliding_damping_scale`` · diag(M̂_r(q0)).
    sliding_damping_scale : float
        1/s.
    sdot_normalization_factor : float
        σ̇_i = factor · E_i / M̂_r,ii(q0).
    z_initial : str
        ``sliding`` or ``zero``.
    tangential_force_error : bool
        Keep the measured (friction) force in e_f on position axes (J eq. 17).
    robust_gain : float
        K of the robust term; robust_inertia_error, robust_gravity_error, robust_bound : its δ_T.
    boundary_layer : (m,) or None
        φ of the ``saturation`` law, m/s (rad/s); None = s_normalization (the fuzzy law's slope E/σ at s_s = 0).
    singular_condition : float
        cond(J) above which :meth:`metrics` flags ``near_singularity``.
    condition_start : str
        Where the compiled law's Jacobi SVD for cond(J) starts: ``tracked`` (the last sample's right singular
        vectors) or ``fresh`` (J itself); this Python law uses numpy's either way.
    q_initial : (n,) or None
        Pose at which D and σ̇ are evaluated (the task's q0); None = the first control sample.
    frame : (3, 3) or None
        Task frame at q_initial.
    """

    stateful = True

    def __init__(self, model, gains: VsmrcGains, control_period: float, reaching: str, fuzzy: FuzzySystem2,
                 sliding_damping=None, sliding_damping_scale: float = 100.0,
                 sdot_normalization_factor: float = 3.0, z_initial: str = "sliding",
                 tangential_force_error: bool = True, robust_gain: float = 0.0,
                 robust_inertia_error: float = 0.3, robust_gravity_error: float = 0.3, robust_bound=None,
                 singular_condition: float = 100.0, q_initial=None, frame=None, boundary_layer=None,
                 condition_start: str = "tracked") -> None:
        if reaching not in REACHING_LAWS:
            raise ValueError(f"controller.reaching must be one of {', '.join(REACHING_LAWS)}, got {reaching!r}")
        if z_initial not in Z_INITIAL:
            raise ValueError(f"controller.z_initial must be one of {', '.join(Z_INITIAL)}, got {z_initial!r}")
        if not control_period > 0:
            raise ValueError("control period must be > 0")
        if sliding_damping_scale <= 0 or sdot_normalization_factor <= 0 or robust_gain < 0:
            raise ValueError("controller.sliding_damping_scale and sdot_normalization_factor must be > 0, "
                             "robust_gain >= 0")
        self.name = "fsmhic"
        self.model = model
        self.gains = gains
        self.period = float(control_period)
        self.reaching = reaching
        self.fuzzy = fuzzy
        self.task = TaskSpaceModel(model)
        m = self.m = model.task_dim
        self.sliding_damping_scale = float(sliding_damping_scale)
        self.sdot_normalization_factor = float(sdot_normalization_factor)
        self.z_initial = z_initial
        self.tangential_force_error = bool(tangential_force_error)
        self.robust_gain = float(robust_gain)
        self.robust_inertia_error = float(robust_inertia_error)
        self.robust_gravity_error = float(robust_gravity_error)
        self.robust_bound = np.zeros(m) if robust_bound is None else per_axis(robust_bound, m, "robust_bound")
        self.singular_condition = float(singular_condition)
        if condition_start not in CONDITION_STARTS:
            raise ValueError(f"controller.condition_start must be one of {', '.join(CONDITION_STARTS)}, "
                             f"got {condition_start!r}")
        self.condition_start = condition_start
        self.boundary_layer = (gains.s_normalization.copy() if boundary_layer is None
                               else per_axis(boundary_layer, m, "boundary_layer"))
        if np.any(self.boundary_layer <= 0):
            raise ValueError("controller.boundary_layer must be > 0 on every axis")
        self._given_damping = None if sliding_damping is None else per_axis(sliding_damping, m, "sliding_damping")
        self.sliding_damping = None
        self.sdot_normalization = None
        self.selection = gains.selection
        self.force_axes = 1.0 - gains.selection
        self._position_axes = gains.selection.astype(bool)
        self.signal_names = (tuple(f"s_{i}" for i in range(m)) + tuple(f"reach_{i}" for i in range(m))
                             + tuple(f"z_{i}" for i in range(m)) + ("cond_J",))
        self.signals = np.zeros(3 * m + 1)
        self.z = np.zeros(m)
        self.s_prev = np.zeros(m)
        self.sdot = np.zeros(m)
        self.started = False
        self._fixed_scales = False
        if q_initial is not None:
            self.set_model_scales(np.asarray(q_initial, dtype=float), np.eye(3) if frame is None else frame)
            self._fixed_scales = True
        alpha = self.period / (gains.sdot_filter_time_constant + self.period)
        self.alpha = alpha
        self._frame6 = np.eye(m)

    # ------------------------------------------------------------------ model-dependent gains
    def task_inertia(self, q: np.ndarray, frame: np.ndarray) -> np.ndarray:
        """M̂_r(q) = J_r⁻ᵀ M̂ J_r⁻¹ in task coordinates (J eq. 8)."""
        model = self.model
        _, _, jac, _, _ = model.task_kinematics(q, np.zeros(model.n))
        rot = self._task_rotation(frame)
        jac_r_inv = np.linalg.inv(rot @ jac)
        return jac_r_inv.T @ model.mass_matrix(q) @ jac_r_inv

    def _task_rotation(self, frame: np.ndarray) -> np.ndarray:
        """T with r = T x: blockdiag(R_tᵀ, R_tᵀ) (6 DOF), blockdiag(R_tᵀ, I) (5 DOF), R_tᵀ (3 DOF)."""
        m = self.m
        rot = np.eye(m)
        rot[:3, :3] = frame.T
        if m == 6:
            rot[3:, 3:] = frame.T
        return rot

    def set_model_scales(self, q: np.ndarray, frame: np.ndarray) -> None:
        inertia_r = self.task_inertia(q, frame)
        diag = np.diag(inertia_r).copy()
        self.frame0 = np.array(frame, dtype=float)
        self.inertia_r0 = inertia_r
        self.sliding_damping = (self._given_damping if self._given_damping is not None
                                else self.sliding_damping_scale * diag)
        if np.any(self.sliding_damping <= 0):
            raise ValueError("controller.sliding_damping must be > 0 on every axis")
        self.sdot_normalization = self.sdot_normalization_factor * np.maximum(self.gains.reaching_gain, 1e-12) / diag

    def sampling_figure(self, period: float, b: float = 1.0) -> np.ndarray:
        """ω T per task axis for the fastest loop the law closes (a ZOH loop is stable while < 2).

        Per axis: the objective impedance, max(C_d/M_d, √(K_d/M_d)); and, once D is known (the task's q0),
        the coupled velocity loop of the sliding variable, the spectral radius of
        M̂_r⁻¹(D + M̂_r(M_d⁻¹C_d + A) + diag(E/w)) at q0 (E/w = the reaching term's slope along s_s at the
        origin: w = σ for the fuzzy law, whose normalized slope there is 1, w = φ for the saturation law; the sign
        law is a relay that switches at the sample rate anyway, so its term is left out). The coupled loop is not per axis: every entry is raised to it. 0.7–0.8 at 1 kHz
        with the docs/controllers.md#fsmhic gains; the plant's joint friction (not in this estimate) moves the real
        margin (``reports/jafari.md``).
        """
        g = self.gains
        md = np.diag(g.inertia)
        rates = np.maximum(np.diag(g.damping) / md, np.sqrt(np.maximum(np.diag(g.stiffness), 0.0) / md))
        if self.sliding_damping is not None:
            # The reaching term's slope at s_s = 0: E/σ (fuzzy), E/φ (saturation), none (sign, a relay).
            width = {"fuzzy": g.s_normalization, "saturation": self.boundary_layer}.get(self.reaching)
            slope = np.zeros(self.m) if width is None else g.reaching_gain / width
            inertia_r = self.inertia_r0
            velocity = (np.diag(self.sliding_damping) + inertia_r @ (np.linalg.solve(g.inertia, g.damping) + g.a)
                        + np.diag(slope))
            radius = float(np.max(np.abs(np.linalg.eigvals(np.linalg.solve(inertia_r, velocity)))))
            rates = np.maximum(rates, radius)
        return b * rates * period

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Back to z(0) (set from the first sample when ``z_initial = sliding``) and a zero ṡ_s estimate."""
        self.z[:] = 0.0
        self.s_prev[:] = 0.0
        self.sdot[:] = 0.0
        self.signals[:] = 0.0
        self.started = False
        if not self._fixed_scales:
            self.sliding_damping = None

    # ------------------------------------------------------------------ the law
    def compiled_step(self):
        """This law on the kernels (:mod:`fsmc_lab.kernels.fsmhic`, same signature as :meth:`step`), or None."""
        if type(self) is not FsmhicController:  # a subclass's law is not the kernel's
            return None
        from fsmc_lab.core.controllers.fsmhic_compiled import compiled_law

        return compiled_law(self)

    def step(self, t, q, qd, force, ref) -> np.ndarray:
        task, g, m = self.task, self.gains, self.m
        task.evaluate(q, qd, ref)
        frame = ref.frame
        if self.sliding_damping is None:
            self.set_model_scales(q, frame)
        sel, force_axes = self.selection, self.force_axes
        # Task-coordinate velocity ṙ, and ṙ_d = ṙ − (ṙ − ṙ_d).
        xdot = task.velocity
        rdot = np.empty(m)
        rdot[:3] = frame.T @ xdot[:3]
        if m == 6:
            rdot[3:] = frame.T @ xdot[3:]
        elif m == 5:
            rdot[3:] = xdot[3:]
        e = sel * task.e
        ed = sel * task.ed
        ed_i = force_axes * rdot + sel * task.ed          # ė_I = ṙ − S ṙ_d
        f_r = np.zeros(m)
        f_r[:3] = frame.T @ force                         # F_r: measured force the tool exerts
        f_d = np.zeros(m)
        f_d[0] = ref.force
        e_f = f_r - force_axes * f_d
        if not self.tangential_force_error:
            e_f[self._position_axes] = 0.0
        if not self.started:
            if self.z_initial == "sliding":
                self.z = -g.f2_inv @ (ed_i + g.f1 @ e)
            else:
                self.z = np.zeros(m)
        z = self.z
        s = ed_i + g.f1 @ e + g.f2 @ z                    # J eq. (20)
        zdot = g.a @ z + g.kpz @ e - g.f2_inv_f1 @ ed + g.kvz @ ed_i + g.kfz @ e_f   # J eq. (19)
        # ṡ_s: backward difference through a first-order low-pass (docs/controllers.md#fsmhic).
        if self.started:
            raw = (s - self.s_prev) * (1.0 / self.period)
            self.sdot += self.alpha * (raw - self.sdot)
        self.s_prev = s
        rdd_eq = sel * task.xdd_d - g.f1 @ ed - g.f2 @ zdot
        # Reaching law.
        if self.reaching == "fuzzy":
            fz, sn, sdn = self.fuzzy, g.s_normalization, self.sdot_normalization
            law = np.array([fz(s[i] / sn[i], self.sdot[i] / sdn[i]) for i in range(m)])
        elif self.reaching == "saturation":
            law = -np.minimum(np.maximum(s / self.boundary_layer, -1.0), 1.0)
        else:
            law = -np.sign(s)
        extra = -self.sliding_damping * s + g.reaching_gain * law
        # Joint-space form of M̂_r r̈_eq + Ĉ_r ṙ_eq + Ĝ_r (see the module docstring).
        model = self.model
        pm, pd = model.model, model.data
        jac = task.jac
        delta_qd = _solve(jac, task.to_task_vector(s))    # q̇ − q̇_eq = J_r⁻¹ s_s
        pin.computeJointJacobiansTimeVariation(pm, pd, q, qd)
        pin.updateFramePlacement(pm, pd, model.tool_frame)
        djac6 = pin.getFrameJacobianTimeVariation(pm, pd, model.tool_frame, pin.LOCAL_WORLD_ALIGNED)
        if m == 3:
            djac = djac6[:3]
        elif m == 5:
            djac = np.vstack([djac6[:3], task.rotation[:, :2].T @ djac6[3:]])
        else:
            djac = djac6
        coriolis = pin.computeCoriolisMatrix(pm, pd, q, qd).copy()
        qdd_eq = _solve(jac, task.to_task_vector(rdd_eq) - task.bias + djac @ delta_qd)
        tau = pin.rnea(pm, pd, q, qd, qdd_eq) - coriolis @ delta_qd
        if model.friction_modelled:
            tau = tau - model.friction_torque(qd)
        if self.robust_gain > 0.0:
            extra = extra + self.robust_gain * self._robust_bound(q, jac, frame, rdd_eq) * law
        tau = tau + jac[:3].T @ force + jac.T @ task.to_task_vector(extra)
        # Compensator state, forward Euler over the control period.
        self.z = z + self.period * zdot
        self.started = True
        sig = self.signals
        sig[:m] = s
        sig[m:2 * m] = g.reaching_gain * law
        sig[2 * m:3 * m] = z
        sig[3 * m] = np.linalg.cond(jac)
        return tau

    def _robust_bound(self, q, jac, frame, rdd_eq) -> np.ndarray:
        """δ_T = ε_M |M̂_r||r̈_eq| + ε_G |Ĝ_r| + δ_0 (our reading of J eq. 31)."""
        model = self.model
        rot = self._task_rotation(frame)
        jac_r_inv = np.linalg.inv(rot @ jac)
        inertia_r = jac_r_inv.T @ model.mass_matrix(q) @ jac_r_inv
        gravity_r = jac_r_inv.T @ model.gravity(q)
        return (self.robust_inertia_error * np.abs(inertia_r) @ np.abs(rdd_eq)
                + self.robust_gravity_error * np.abs(gravity_r) + self.robust_bound)

    def metrics(self, series: dict) -> dict:
        cond = series["ctrl"].get("cond_J")
        if cond is None or not len(cond):
            return {}
        worst = float(np.max(cond))
        s = np.column_stack([series["ctrl"][f"s_{i}"] for i in range(self.m)])
        out = {"jacobian_condition_max": worst, "near_singularity": bool(worst > self.singular_condition),
               "sliding_variable_rms": float(np.sqrt(np.mean(np.sum(s**2, axis=1))))}
        # J eq. (40) against the run: the bound needs E > 0 on every axis and a start off the surface.
        g = self.gains
        t_r = reaching_time(np.asarray(series["t"]), s, g.s_normalization)
        off = bool(np.any(np.abs(s[0]) > g.s_normalization))
        bound = (reaching_time_bound(self.inertia_r0, np.diag(self.sliding_damping), g.reaching_gain, s[0])
                 if off and np.min(g.reaching_gain) > 0.0 else None)
        out.update({"reaching_time": t_r, "reaching_time_bound": bound,
                    "reaching_time_over_bound": t_r / bound if t_r is not None and bound else None})
        t = np.asarray(series["t"])
        touching = np.nonzero(np.asarray(series["f_n"]) > 0.0)[0]
        t_imp = float(t[touching[0]] - t[0]) if len(touching) else None
        out["reaching_time_over_impact_time"] = t_r / t_imp if t_r is not None and t_imp else None
        if "f_meas" in series and "e_task" in series:
            out.update(self.impedance_residual(series, s))
        return out

    def impedance_residual(self, series: dict, s: np.ndarray, settle: float = 0.2) -> dict:
        """J eq. (18) on the run: the residual M_d ë_I + C_d ė_I + K_d e + e_f (N) of the objective impedance
        on the translational axes, from the logged motion and the measured force.

        ė_I = s_s − F1 e − F2 z (J eq. 20, from the logged s_s, z and e = S e_task), ë_I by central
        differences, e_f = R_tᵀf_meas − (I − S)F_d (J eq. 17). ``impedance_residual_rms_after_impact``: RMS of the
        residual's norm over the samples on the surface (every |s_s,i| ≤ σ_i) from ``settle`` after the first
        contact; ``impedance_on_surface_share``: the share of those samples that are on the surface. With the
        compensator gains of eq. (23) the residual equals M_d(ṡ_s − F2AF2⁻¹s_s): it is zero exactly where the
        law holds s_s = 0.
        """
        g, m = self.gains, self.m
        t = np.asarray(series["t"], dtype=float)
        nan = {"impedance_residual_rms_after_impact": None, "impedance_on_surface_share": None}
        touching = np.nonzero(np.asarray(series["f_n"]) > 0.0)[0]
        if len(t) < 3 or not len(touching) or getattr(self, "frame0", None) is None:
            return nan
        z = np.column_stack([series["ctrl"][f"z_{i}"] for i in range(m)])
        e = np.asarray(series["e_task"])[:, :m] * self.selection
        ed_i = s - e @ g.f1.T - z @ g.f2.T
        edd_i = np.gradient(ed_i, t, axis=0)
        e_f = np.zeros_like(s)
        e_f[:, :3] = np.asarray(series["f_meas"]) @ self.frame0  # R_tᵀ f per sample
        e_f[:, 0] -= self.force_axes[0] * np.asarray(series["f_d"])
        if not self.tangential_force_error:
            e_f[:, self._position_axes] = 0.0
        residual = (edd_i @ g.inertia.T + ed_i @ g.damping.T + e @ g.stiffness.T + e_f)[:, :3]
        after = t >= t[touching[0]] + settle
        on = after & np.all(np.abs(s[:, :3]) <= g.s_normalization[:3], axis=1)
        if not on.any():
            return {**nan, "impedance_on_surface_share": 0.0}
        rms = float(np.sqrt(np.mean(np.sum(residual[on] ** 2, axis=1))))
        return {"impedance_residual_rms_after_impact": rms,
                "impedance_on_surface_share": float(np.count_nonzero(on) / max(np.count_nonzero(after), 1))}


def build_fsmhic(name: str, robot, nominal, task, control_period: float, params: dict) -> FsmhicController:
    """Build ``fsmhic`` from its config keys (schema :class:`FsmhicConf`, ``conf/controller/fsmhic.yaml``).

    Per-axis keys take a scalar, m values or the 6-DOF list (normal, 2 tangential, 3 rotations).
    With a task, D and σ̇ are evaluated at the task's initial pose.
    """
    unknown = set(params) - set(FSMHIC_DEFAULTS)
    if unknown:
        raise ValueError(f"unknown parameter(s) {sorted(unknown)} for controller {name!r}")
    p = {**FSMHIC_DEFAULTS, **params}
    m = nominal.task_dim
    selection = per_axis(p["selection"], m, "selection")
    gains = VsmrcGains(
        selection=selection,
        inertia=_as_matrix(p["desired_inertia"], m, "desired_inertia"),
        damping=_as_matrix(p["desired_damping"], m, "desired_damping"),
        stiffness=_as_matrix(p["desired_stiffness"], m, "desired_stiffness"),
        a=_as_matrix(p["compensator_a"], m, "compensator_a"),
        f1=_as_matrix(p["f1"], m, "f1"),
        f2=_as_matrix(p["f2"], m, "f2"),
        reaching_gain=per_axis(p["reaching_gain"], m, "reaching_gain"),
        s_normalization=per_axis(p["s_normalization"], m, "s_normalization"),
        sdot_filter_time_constant=float(p["sdot_filter_time_constant"]),
    )
    table = resolve_jafari_table(p["table"], p["output_sets"])
    cores = p["cores"]
    fuzzy = FuzzySystem2(cores, cores, table)
    q0 = frame = None
    if task is not None:
        q0, _ = task.initial_state(robot)
        frame = task.new_reference().frame
    return FsmhicController(
        nominal, gains, control_period, p["reaching"], fuzzy, sliding_damping=p["sliding_damping"],
        sliding_damping_scale=p["sliding_damping_scale"], sdot_normalization_factor=p["sdot_normalization_factor"],
        z_initial=p["z_initial"], tangential_force_error=p["tangential_force_error"],
        robust_gain=p["robust_gain"], robust_inertia_error=p["robust_inertia_error"],
        robust_gravity_error=p["robust_gravity_error"], robust_bound=p["robust_bound"],
        singular_condition=p["singular_condition"], q_initial=q0, frame=frame, boundary_layer=p["boundary_layer"],
        condition_start=p["condition_start"])

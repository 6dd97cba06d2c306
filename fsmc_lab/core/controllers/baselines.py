"""Baseline force/position controllers practitioners use today (docs/controllers.md#baselines): ``hybrid_pi`` and
``impedance``.

Both are written in the task frame R_t = ref.frame (axis 1 = contact normal into the surface) with the
project's error e = x − x_d (:class:`~fsmc_lab.core.controllers.base.TaskSpaceModel`: position, then tilt or
rotation-vector orientation errors), command a task-space force/moment F and apply

    τ = J_rᵀ F + ĝ(q)

with ĝ the controller's nominal gravity: no inertia, Coriolis or friction model, which is what makes them
baselines (a model-free PD/PI law plus gravity compensation). They run on every task: 3-DOF robots have
only the position axes, 5-DOF robots two tilt axes, 6-DOF robots three rotation axes.

- ``hybrid_pi`` — Raibert & Craig (1981) hybrid position/force control. Position axes (S = 1): PD,
  F_i = −K_p,i e_i − K_v,i ė_i. Force axis (S = 0, the normal): PI on the measured normal force f_m with
  the desired force as feedforward and active damping (without it the loop on a 10⁴ N/m surface is
  barely damped), F_1 = f_d + K_fp (f_d − f_m) + K_fi ∫(f_d − f_m) dt − K_fv ė_1; the integral is clamped
  to ±``integral_limit`` N (anti-windup) and integrated with forward Euler. Stateful (the integral).
- ``impedance`` — Hogan (1985) impedance control in its common stiffness/damping form about an
  equilibrium x_0: F = K(x_0 − x) − B ė. On the force axis the equilibrium lies behind the surface so
  that the spring presses with f_d (docs/controllers.md#baselines): with the task's implicit-force target
  x_d = x_s + (f_d/k̂_e) n1 (surface + environment deflection), ``equilibrium: series`` (default) puts
  x_0 = x_d + (f_d/K_n) n1, i.e. f_d (1/k̂_e + 1/K_n) behind the surface, so at rest the tool is at x_d
  and presses with exactly f_d when k̂_e = k_e (the two springs in series); ``equilibrium: literal`` uses
  x_0 = x_d, f_d/k̂_e behind the surface, which presses with only f_d K_n/(K_n + k_e). Stateless.

Neither law knows where the surface is beyond the task's nominal point, nor uses the model's inertia:
their free-space approach and impact are whatever their gains make of them (no impact shaping).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fsmc_lab.core.controllers.base import TaskSpaceModel
from fsmc_lab.core.controllers.fsmhic import AXES, per_axis
from fsmc_lab.core.schema import MISSING, defaults, param

EQUILIBRIA = ("series", "literal")

#: Per task axis (normal, 2 tangential, 3 rotations) defaults; our choice (no paper gives any): position
#: stiffness 2·10⁴ N/m (Coulomb joint friction of up to ~45 N at the tool then costs ≲ 2 mm), damping
#: near critical for the 5–25 kg task inertia of the PUMA, well inside the 1 kHz sampling limit.
@dataclass
class HybridPiConf:
    """Config schema of ``hybrid_pi`` (``conf/controller/hybrid_pi.yaml``)."""

    name: str = param(MISSING, choices=("hybrid_pi",))
    selection: list[float] = param([0.0, 1.0, 1.0, 1.0, 1.0, 1.0], "1 = position axis", "[0, 1]",
                                   length=AXES, per_axis=True)
    stiffness: list[float] = param([0.0, 20000.0, 20000.0, 300.0, 300.0, 300.0], "N/m (N m/rad)", ">= 0",
                                   length=AXES, per_axis=True)
    damping: list[float] = param([0.0, 800.0, 800.0, 12.0, 12.0, 12.0], "N s/m (N m s/rad)", ">= 0",
                                 length=AXES, per_axis=True)
    force_proportional: float = param(2.0, "", ">= 0")
    force_integral: float = param(50.0, "1/s", ">= 0")
    force_damping: float = param(600.0, "N s/m", ">= 0")
    integral_limit: float = param(50.0, "N", ">= 0")


@dataclass
class ImpedanceConf:
    """Config schema of ``impedance`` (``conf/controller/impedance.yaml``)."""

    name: str = param(MISSING, choices=("impedance",))
    stiffness: list[float] = param([1000.0, 20000.0, 20000.0, 300.0, 300.0, 300.0], "N/m (N m/rad)", "> 0",
                                   length=AXES, per_axis=True)
    damping: list[float] = param([400.0, 800.0, 800.0, 12.0, 12.0, 12.0], "N s/m (N m s/rad)", ">= 0",
                                 length=AXES, per_axis=True)
    equilibrium: str = param("series", choices=EQUILIBRIA)


HYBRID_PI_DEFAULTS = defaults(HybridPiConf)
IMPEDANCE_DEFAULTS = defaults(ImpedanceConf)


class _GravityCompensatedTaskLaw:
    """Shared part: task-frame errors from the nominal model and τ = J_rᵀF + ĝ(q)."""

    def __init__(self, model) -> None:
        self.model = model
        self.task = TaskSpaceModel(model)
        self.m = model.task_dim

    def _torque(self, q: np.ndarray, wrench_task: np.ndarray) -> np.ndarray:
        return self.task.jac.T @ self.task.to_task_vector(wrench_task) + self.model.gravity(q)

    def compiled_step(self):
        """This law on the kernels (:mod:`fsmc_lab.kernels.baselines`, same signature as ``step``), or None."""
        if type(self) not in (HybridPIController, ImpedanceController):  # a subclass's law is not the kernel's
            return None
        from fsmc_lab.core.controllers.baselines_compiled import compiled_baseline

        return compiled_baseline(self)


class HybridPIController(_GravityCompensatedTaskLaw):
    """Raibert–Craig hybrid control: PD on position axes, PI (+ feedforward, damping) on the force axis.

    Parameters
    ----------
    model : Robot
        Nominal model (gravity and kinematics only).
    selection : (m,)
        1 = position axis, 0 = force axis (only axis 1, the normal, can be a force axis).
    stiffness, damping : (m,)
        K_p (N/m, N m/rad) and K_v (N s/m, N m s/rad) of the position axes.
    force_proportional : float
        K_fp (dimensionless).
    force_integral : float
        K_fi, 1/s.
    force_damping : float
        K_fv, N s/m.
    integral_limit : float
        Clamp of K_fi ∫(f_d − f_m) dt, N.
    control_period : float
        s.
    """

    name = "hybrid_pi"
    stateful = True

    def __init__(self, model, selection, stiffness, damping, force_proportional: float, force_integral: float,
                 force_damping: float, integral_limit: float, control_period: float) -> None:
        super().__init__(model)
        m = self.m
        self.selection = per_axis(selection, m, "selection")
        if not np.all(np.isin(self.selection, (0.0, 1.0))) or np.any(self.selection[1:] == 0):
            raise ValueError("controller.selection: 0 (force) is allowed on the normal axis only, 1 elsewhere")
        self.kp = per_axis(stiffness, m, "stiffness")
        self.kv = per_axis(damping, m, "damping")
        if np.any(self.kp < 0) or np.any(self.kv < 0) or min(force_proportional, force_integral, force_damping) < 0:
            raise ValueError("controller gains must be >= 0")
        if not integral_limit > 0 or not control_period > 0:
            raise ValueError("controller.integral_limit and the control period must be > 0")
        self.kfp, self.kfi, self.kfv = float(force_proportional), float(force_integral), float(force_damping)
        self.integral_limit = float(integral_limit)
        self.period = float(control_period)
        self.force_axis = self.selection[0] == 0.0
        self.signal_names = ("force_integral", "force_command")
        self.signals = np.zeros(2)
        # The state K_fi ∫(f_d − f_m) dt, N: an array so that the compiled law (compiled_step) steps it in place.
        self.integral_state = np.zeros(1)

    @property
    def integral(self) -> float:
        """K_fi ∫(f_d − f_m) dt, N (clamped to ±integral_limit)."""
        return float(self.integral_state[0])

    @integral.setter
    def integral(self, value: float) -> None:
        self.integral_state[0] = value

    def reset(self) -> None:
        self.integral = 0.0
        self.signals[:] = 0.0

    def step(self, t, q, qd, force, ref) -> np.ndarray:
        task = self.task
        task.evaluate(q, qd, ref)
        wrench = -(self.kp * task.e + self.kv * task.ed) * self.selection
        if self.force_axis:
            f_m = float(ref.frame[:, 0] @ force)
            error = ref.force - f_m
            integral = self.integral
            command = ref.force + self.kfp * error + integral - self.kfv * task.ed[0]
            wrench[0] = command
            self.integral = float(np.clip(integral + self.kfi * error * self.period,
                                          -self.integral_limit, self.integral_limit))
            self.signals[:] = (integral, command)
        return self._torque(q, wrench)


class ImpedanceController(_GravityCompensatedTaskLaw):
    """Hogan impedance control, F = K(x_0 − x) − B ė, with the equilibrium behind the surface (module doc).

    Parameters
    ----------
    model : Robot
        Nominal model (gravity and kinematics only).
    stiffness, damping : (m,)
        K (N/m, N m/rad) and B (N s/m, N m s/rad) per task axis; K_n = stiffness[0] > 0.
    equilibrium : str
        ``series`` or ``literal`` (module doc).
    """

    name = "impedance"
    stateful = False

    def __init__(self, model, stiffness, damping, equilibrium: str = "series") -> None:
        super().__init__(model)
        m = self.m
        self.k = per_axis(stiffness, m, "stiffness")
        self.b = per_axis(damping, m, "damping")
        if np.any(self.k < 0) or np.any(self.b < 0) or not self.k[0] > 0:
            raise ValueError("controller.stiffness and damping must be >= 0, with a normal stiffness > 0")
        if equilibrium not in EQUILIBRIA:
            raise ValueError(f"controller.equilibrium must be one of {', '.join(EQUILIBRIA)}, got {equilibrium!r}")
        self.equilibrium = equilibrium
        self.signal_names = ("normal_force_command",)
        self.signals = np.zeros(1)

    def reset(self) -> None:
        self.signals[:] = 0.0

    def step(self, t, q, qd, force, ref) -> np.ndarray:
        task = self.task
        task.evaluate(q, qd, ref)
        wrench = -(self.k * task.e + self.b * task.ed)
        if self.equilibrium == "series":
            wrench[0] += ref.force  # = K_n (f_d / K_n): the spring's preload
        self.signals[0] = wrench[0]
        return self._torque(q, wrench)


def _merge(name: str, defaults: dict, params: dict) -> dict:
    unknown = set(params) - set(defaults)
    if unknown:
        raise ValueError(f"unknown parameter(s) {sorted(unknown)} for controller {name!r}")
    return {**defaults, **params}


def build_baseline(name: str, robot, nominal, task, control_period: float, params: dict):
    """Build ``hybrid_pi`` or ``impedance`` from its config keys (defaults in this module and
    ``conf/controller/{hybrid_pi,impedance}.yaml``). Per-axis keys take a scalar, m values or the 6-DOF list.
    """
    if name == "hybrid_pi":
        p = _merge(name, HYBRID_PI_DEFAULTS, params)
        return HybridPIController(nominal, p["selection"], p["stiffness"], p["damping"], p["force_proportional"],
                                  p["force_integral"], p["force_damping"], p["integral_limit"], control_period)
    if name == "impedance":
        p = _merge(name, IMPEDANCE_DEFAULTS, params)
        return ImpedanceController(nominal, p["stiffness"], p["damping"], p["equilibrium"])
    raise ValueError(f"unknown baseline {name!r}; allowed: hybrid_pi, impedance")

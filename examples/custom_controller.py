"""A new controller in one file: ``pd_force``, task-space PD with force feedforward (docs/extending.md).

The law, in the task frame with the project's error e = x − x_d (docs/controllers.md#common-form):

    F = f_d n1 − K_p e − K_d ė,   τ = Jᵀ F + ĝ(q) − τ̂_f(q̇),

with ĝ and τ̂_f the gravity and joint friction of the controller's nominal model (τ̂_f = 0 unless the
uncertainty says the model has the friction, e.g. ``exact``; docs/uncertainty.md#friction).

On the force axis x_d is the task's implicit-force target x_s + f_d/k̂_e (docs/tasks.md#implicit-force-control),
so at rest the spring K_p,1 and the surface k_e share the deflection and the tool presses exactly f_d when
k̂_e = k_e. It has no inertia model, like the baselines (docs/controllers.md#baselines).

What a controller module holds, and what this file shows:

1. its config schema, a dataclass whose fields carry type, default, unit and range (``fsmc_lab.core.schema.param``);
2. the law: a class with constant gains, explicit state, ``reset()`` and ``step()``;
3. its builder ``build(name, robot, nominal, task, control_period, params)``, taking the defaults from (1);
4. registration under its name in the controller registry (a module inside the package does this in
   ``fsmc_lab/core/controllers/__init__.py``; this file does it in :func:`register`).

Its YAML option file is ``examples/conf/controller/pd_force.yaml``, its test ``tests/test_examples.py``.

    python examples/custom_controller.py [--duration 1.0]
"""

import argparse
import os
from dataclasses import dataclass

import numpy as np

from fsmc_lab.core.controllers import BUILDERS, SCHEMAS, make_controller
from fsmc_lab.core.controllers.base import TaskSpaceModel
from fsmc_lab.core.controllers.fsmhic import per_axis
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.schema import MISSING, defaults, param
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty

#: Per-axis lists: the robot's task dimension, or the 6-DOF list (normal, 2 tangential, 3 rotations).
AXES = ("task_dim", 6)


# 1. The schema: every key once, with its unit and allowed range; the builder's defaults come from here.
@dataclass
class PdForceConf:
    """Config schema of ``pd_force`` (``examples/conf/controller/pd_force.yaml``)."""

    name: str = param(MISSING, choices=("pd_force",))
    stiffness: list[float] = param([2000.0, 20000.0, 20000.0, 300.0, 300.0, 300.0], "N/m (N m/rad)", ">= 0",
                                   length=AXES, per_axis=True)
    damping: list[float] = param([300.0, 800.0, 800.0, 12.0, 12.0, 12.0], "N s/m (N m s/rad)", ">= 0",
                                 length=AXES, per_axis=True)
    gravity_compensation: bool = param(True)


PD_FORCE_DEFAULTS = defaults(PdForceConf)


# 2. The law: constant gains apart from the (here empty) state; signals for the log.
class PdForceController:
    """F = f_d n1 − K_p e − K_d ė in the task frame, τ = Jᵀ F (+ ĝ) − τ̂_f.

    Parameters
    ----------
    model : Robot
        The controller's nominal model (kinematics and gravity).
    stiffness, damping : (m,)
        K_p (N/m, N m/rad) and K_d (N s/m, N m s/rad) per task axis.
    gravity_compensation : bool
        Add ĝ(q) of the nominal model.
    """

    name = "pd_force"
    stateful = False  # no integrator: the law may also run at every RK4 stage (docs/sampling.md)

    def __init__(self, model, stiffness, damping, gravity_compensation: bool) -> None:
        self.model = model
        self.task = TaskSpaceModel(model)
        self.kp = np.asarray(stiffness, dtype=float)
        self.kd = np.asarray(damping, dtype=float)
        if self.kp.shape != (model.task_dim,) or self.kd.shape != (model.task_dim,):
            raise ValueError(f"controller.stiffness and controller.damping need {model.task_dim} values")
        self.gravity_compensation = bool(gravity_compensation)
        self.signal_names = ("normal_force_command",)
        self.signals = np.zeros(1)

    def reset(self) -> None:
        self.signals[:] = 0.0

    def step(self, t, q, qd, force, ref) -> np.ndarray:
        task = self.task
        task.evaluate(q, qd, ref)  # e, ė in task coordinates (axis 0 = the contact normal)
        wrench = -(self.kp * task.e + self.kd * task.ed)
        wrench[0] += ref.force
        self.signals[0] = wrench[0]
        tau = task.jac.T @ task.to_task_vector(wrench) - self.model.friction_torque(qd)  # zero if not modelled
        return tau + self.model.gravity(q) if self.gravity_compensation else tau


# 3. The builder: config keys over the schema's defaults, unknown keys refused.
def build_pd_force(name: str, robot, nominal, task, control_period: float, params: dict) -> PdForceController:
    """Build ``pd_force`` from its config keys (:class:`PdForceConf`)."""
    unknown = set(params) - set(PD_FORCE_DEFAULTS)
    if unknown:
        raise ValueError(f"unknown parameter(s) {sorted(unknown)} for controller {name!r}")
    p = {**PD_FORCE_DEFAULTS, **params}
    m = nominal.task_dim
    return PdForceController(nominal, per_axis(p["stiffness"], m, "stiffness"),
                             per_axis(p["damping"], m, "damping"), p["gravity_compensation"])


# 4. Registration: name → builder and name → schema.
def register() -> None:
    BUILDERS["pd_force"] = build_pd_force
    SCHEMAS["pd_force"] = PdForceConf


def main(duration: float = 1.0) -> dict:
    register()
    robot = load_robot("puma560_3link")
    task = make_task("plane", radius=0.0)  # press 10 N, hold the start point
    uncertainty = make_uncertainty("exact")  # the model has the joint friction, so the law cancels it
    sim = SimConfig(dt=0.5e-3, control_period=0.5e-3, duration=duration)
    controller = make_controller("pd_force", robot, uncertainty, task=task, control_period=sim.control_period)
    result = simulate(robot, task, controller, uncertainty, sim)
    f_n = result.timeseries["f_n"].to_numpy()
    print(f"pd_force on the plane task, {duration:g} s: final normal force {f_n[-1]:.3f} N "
          f"(f_d = {task.force_peak:g} N), force error RMS {result.metrics['force_error_rms']:.3f} N, "
          f"peak torque {result.metrics['peak_torque']:.1f} N·m")
    return {"metrics": result.metrics, "final_force": float(f_n[-1])}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=float(os.environ.get("FSMC_EXAMPLE_DURATION", 1.0)),
                        help="simulated time, s")
    main(parser.parse_args().duration)

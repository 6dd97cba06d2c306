"""The ``hybrid_pi`` and ``impedance`` baselines on the kernels of :mod:`fsmc_lab.kernels.baselines`."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from fsmc_lab.core.controllers.task_space import CompiledTaskSpace
from fsmc_lab.kernels.baselines import (
    DAMPING,
    HYBRID_PI,
    IMPEDANCE,
    PERIOD,
    ROWS,
    SELECTION,
    SETTINGS,
    SIGNALS,
    STATE,
    STIFFNESS,
    baseline_pose,
    baseline_position,
    baseline_sample,
)
from fsmc_lab.kernels.run import BASELINE


def pack_baseline(controller) -> np.ndarray:
    """The gains and settings of a HybridPIController or ImpedanceController in one array (rows above)."""
    if controller.name not in ("hybrid_pi", "impedance"):
        raise TypeError(f"no baseline kernel for {type(controller).__name__}")
    m = controller.m
    packed = np.zeros((ROWS, max(m, 6)))
    if controller.name == "hybrid_pi":
        packed[STIFFNESS, :m], packed[DAMPING, :m], packed[SELECTION, :m] = (
            controller.kp, controller.kv, controller.selection)
        packed[SETTINGS, :6] = (HYBRID_PI, float(controller.force_axis), controller.kfp, controller.kfi,
                                controller.kfv, controller.integral_limit)
        packed[PERIOD, 0] = controller.period
        packed[STATE, 0] = controller.integral
    else:
        packed[STIFFNESS, :m], packed[DAMPING, :m] = controller.k, controller.b
        packed[SETTINGS, :2] = IMPEDANCE, float(controller.equilibrium == "series")
    return packed


class CompiledBaseline:
    """The per-sample law of ``hybrid_pi`` or ``impedance`` on the kernels (:meth:`step` has the controller's
    signature). The controller's ``signals``, ``task.e`` and (hybrid_pi) ``_integral`` are rebound to views of
    this law's arrays, so the log, ``controller.integral`` and ``reset()`` see the kernel's values."""

    def __init__(self, controller) -> None:
        self.law = pack_baseline(controller)
        self.task = CompiledTaskSpace(controller.model)
        self.model, self.data = controller.model.model, controller.model.data
        width = len(controller.signals)
        self.law[SIGNALS, :width] = controller.signals
        controller.signals = self.law[SIGNALS, :width]
        if controller.name == "hybrid_pi":
            controller.integral_state = self.law[STATE, :1]
        controller.task.e = self.task.e
        self.step = self._step_pose if self.task.pose else self._step_position
        self.signal_count = width
        if self.task.dynamics == "compiled":
            self.step = self._step_compiled

    def loop_arrays(self) -> dict | None:
        """What the run kernel (:mod:`fsmc_lab.kernels.run`) reads of this law, or None on Pinocchio's dynamics."""
        if self.task.dynamics != "compiled":
            return None
        return {"kind": BASELINE, "law": self.law, "ts": self.task.state, "model": self.task.packed,
                "scratch": self.task.scratch, "signal_row": SIGNALS, "signal_count": self.signal_count}

    def _step_compiled(self, t, q, qd, force, ref) -> np.ndarray:
        """The whole sample in one kernel call (g(q) and the kinematics on the dynamics kernels)."""
        task = self.task
        tau = np.empty(task.n)
        baseline_sample(self.law, task.state, task.packed, task.scratch, q, qd, task.position, task.rotation,
                        ref.position, ref.velocity, ref.acceleration, ref.frame, ref.rotation, ref.angular_velocity,
                        force, ref.force, tau)
        return tau

    def _step_position(self, t, q, qd, force, ref) -> np.ndarray:
        task = self.task
        jac6 = task.jacobian(q)
        tau = pin.computeGeneralizedGravity(self.model, self.data, q)
        baseline_position(self.law, task.state, jac6, qd, task.position, ref.position, ref.velocity,
                          ref.acceleration, ref.frame, force, ref.force, tau)
        return tau

    def _step_pose(self, t, q, qd, force, ref) -> np.ndarray:
        task = self.task
        jac6 = task.jacobian(q)
        tau = pin.computeGeneralizedGravity(self.model, self.data, q)
        baseline_pose(self.law, task.state, jac6, qd, task.position, task.rotation, ref.position, ref.velocity,
                      ref.acceleration, ref.frame, ref.rotation, ref.angular_velocity, force, ref.force, tau)
        return tau


def compiled_baseline(controller):
    """The compiled per-sample law of a baseline, or None when it has none (it then runs in Python)."""
    try:
        return CompiledBaseline(controller).step
    except (TypeError, ValueError):
        return None

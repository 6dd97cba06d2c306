"""A :class:`~fsmc_lab.core.controllers.sliding_mode.SlidingModeController` on the kernels of
:mod:`fsmc_lab.kernels.laws`: its gains and fuzzy tables packed into one array, and the per-sample law."""

from __future__ import annotations

import numpy as np

from fsmc_lab.core.controllers.task_space import CompiledTaskSpace
from fsmc_lab.kernels.laws import (
    CORES_X,
    CORES_Y,
    FSMC1,
    FSMC2,
    LAM,
    PHI,
    SETTINGS,
    SIGNALS,
    SMC,
    TABLE,
    G,
    K,
    sliding_mode_pose,
    sliding_mode_position,
    sliding_mode_sample,
)
from fsmc_lab.kernels.run import SLIDING_MODE
from fsmc_lab.kernels.task_space import task_torque


def pack_sliding_mode(controller) -> np.ndarray:
    """The gains, law kind and fuzzy tables of a SlidingModeController in one array (rows above).
    Raises TypeError for a switching law without a kernel."""
    law, gains, m = controller.law, controller.gains, controller.model.task_dim
    kernel = getattr(law, "name", None)  # the laws of sliding_mode.py name themselves
    cores_x, cores_y, table = np.zeros(0), np.zeros(0), np.zeros((0, 0))
    if kernel == "smc":
        kind, d_gain = SMC, 0.0
    elif kernel == "fsmc1":
        kind, d_gain = FSMC1, 0.0
        cores_x, table = law.system.partition.cores, np.asarray(law.system.outputs)[None, :]
    elif kernel == "fsmc2":
        kind, d_gain = FSMC2, law.d_gain
        cores_x, cores_y = law.system.partition_x.cores, law.system.partition_y.cores
        table = np.asarray(law.system.table)
    else:
        raise TypeError(f"no law kernel for {type(law).__name__}")
    width = max(2 * m, len(cores_x), len(cores_y))
    packed = np.zeros((TABLE + max(table.shape[0], 1), width))
    packed[LAM, :m], packed[PHI, :m], packed[K, :m], packed[G, :m] = gains.lam, gains.phi, gains.k, gains.g
    packed[SETTINGS, :4] = kind, d_gain, len(cores_x), len(cores_y)
    packed[CORES_X, :len(cores_x)], packed[CORES_Y, :len(cores_y)] = cores_x, cores_y
    packed[TABLE:TABLE + table.shape[0], :table.shape[1]] = table
    return packed


class CompiledSlidingMode:
    """The per-sample law of a :class:`~fsmc_lab.core.controllers.sliding_mode.SlidingModeController` on the kernels.

    :meth:`step` has the controller's signature. The controller's ``signals`` and ``task.e`` are rebound to
    views of this law's arrays, so the log reads them as it reads the Python law's.
    """

    def __init__(self, controller) -> None:
        self.law = pack_sliding_mode(controller)
        self.task = CompiledTaskSpace(controller.model)
        m = self.task.m
        controller.signals = self.law[SIGNALS, :2 * m]  # s_0..s_m−1, switch_0..switch_m−1 (a view)
        controller.task.e = self.task.e
        self.step = self._step_pose if self.task.pose else self._step_position
        if self.task.dynamics == "compiled":
            self.step = self._step_compiled

    def loop_arrays(self) -> dict | None:
        """What the run kernel (:mod:`fsmc_lab.kernels.run`) reads of this law, or None on Pinocchio's dynamics."""
        if self.task.dynamics != "compiled":
            return None
        return {"kind": SLIDING_MODE, "law": self.law, "ts": self.task.state, "model": self.task.packed,
                "scratch": self.task.scratch, "signal_row": SIGNALS, "signal_count": 2 * self.task.m}

    def _step_compiled(self, t, q, qd, force, ref) -> np.ndarray:
        """The whole sample in one kernel call (the nominal model on the dynamics kernels)."""
        task = self.task
        tau = np.empty(task.n)
        sliding_mode_sample(self.law, task.state, task.packed, task.scratch, q, qd, task.position, task.rotation,
                            task.acc6, ref.position, ref.velocity, ref.acceleration, ref.frame, ref.rotation,
                            ref.angular_velocity, ref.angular_acceleration, force, tau)
        return tau

    def _step_position(self, t, q, qd, force, ref) -> np.ndarray:
        task = self.task
        jac6, acc6 = task.kinematics(q, qd)
        sliding_mode_position(self.law, task.state, jac6, acc6, qd, task.position, ref.position, ref.velocity,
                              ref.acceleration, ref.frame)
        tau = task.inverse_dynamics(q, qd)
        task_torque(tau, task.state, force)
        return tau

    def _step_pose(self, t, q, qd, force, ref) -> np.ndarray:
        task = self.task
        jac6, acc6 = task.kinematics(q, qd)
        sliding_mode_pose(self.law, task.state, jac6, acc6, qd, task.position, task.rotation, ref.position,
                          ref.velocity, ref.acceleration, ref.frame, ref.rotation, ref.angular_velocity,
                          ref.angular_acceleration)
        tau = task.inverse_dynamics(q, qd)
        task_torque(tau, task.state, force)
        return tau


def compiled_law(controller):
    """The compiled per-sample law of ``controller``, or None when it has no kernel (it then runs in Python):
    a switching law other than smc/fsmc1/fsmc2, or a robot whose task Jacobian is not square with task_dim 3, 5
    or 6. The controller's own class is checked by the caller
    (:meth:`~fsmc_lab.core.controllers.sliding_mode.SlidingModeController.compiled_step`)."""
    try:
        return CompiledSlidingMode(controller).step
    except (TypeError, ValueError):
        return None

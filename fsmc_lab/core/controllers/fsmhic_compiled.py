"""The ``fsmhic`` controller on the kernels of :mod:`fsmc_lab.kernels.fsmhic`: its gains packed and the per-sample
law."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from fsmc_lab.core.controllers.task_space import CompiledTaskSpace
from fsmc_lab.kernels import dynamics as kd
from fsmc_lab.kernels.fsmhic import (
    BOUND,
    BOUNDARY_LAYER,
    COND,
    CONDITION,
    DAMPING,
    F1,
    F2,
    F2_INV,
    F2_INV_F1,
    FLAGS,
    FORCE_AXES,
    GAIN_ROWS,
    KFZ,
    KPZ,
    KVZ,
    MASS,
    MATRICES,
    REACHING_CODES,
    REACHING_GAIN,
    ROBUST,
    S_PREV,
    SDOT,
    SEL,
    SETTINGS,
    SIGMA,
    SIGMA_DOT,
    TIMING,
    A,
    S,
    Z,
    coriolis_delta,
    law_rows,
    vsmrc_command,
    vsmrc_torque,
)
from fsmc_lab.kernels.run import FSMHIC
from fsmc_lab.kernels.task_space import JOINT_ACC


def pack_gains(controller) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(gains, matrices, fuzzy) of an :class:`~fsmc_lab.core.controllers.fsmhic.FsmhicController`: the rows
    named above, the eight m×m matrices, and the reaching system's cores (row 0) above its table."""
    g, m = controller.gains, controller.m
    gains = np.zeros((GAIN_ROWS, m))
    gains[SEL], gains[FORCE_AXES] = controller.selection, controller.force_axes
    gains[SIGMA], gains[REACHING_GAIN], gains[BOUND] = g.s_normalization, g.reaching_gain, controller.robust_bound
    gains[SETTINGS, :3] = (REACHING_CODES[controller.reaching],
                           float(controller.z_initial == "sliding"), float(controller.tangential_force_error))
    gains[TIMING, :2] = controller.period, controller.alpha
    gains[ROBUST, :3] = (controller.robust_gain, controller.robust_inertia_error, controller.robust_gravity_error)
    gains[BOUNDARY_LAYER] = controller.boundary_layer
    gains[CONDITION, 0] = float(controller.condition_start == "tracked")
    matrices = np.zeros((MATRICES, m, m))
    matrices[A], matrices[F1], matrices[F2] = g.a, g.f1, g.f2
    matrices[KPZ], matrices[KVZ], matrices[KFZ] = g.kpz, g.kvz, g.kfz
    matrices[F2_INV], matrices[F2_INV_F1] = g.f2_inv, g.f2_inv_f1
    system = controller.fuzzy
    cores_x, cores_y = system.partition_x.cores, system.partition_y.cores
    if not np.array_equal(cores_x, cores_y):
        raise ValueError("the fsmhic kernel packs one set of cores for both inputs")
    fuzzy = np.vstack([cores_x[None, :], np.asarray(system.table, dtype=float)])
    return gains, matrices, fuzzy


class CompiledFsmhic:
    """The per-sample law of a :class:`~fsmc_lab.core.controllers.fsmhic.FsmhicController` on the kernels.

    :meth:`step` has the controller's signature. The controller's state arrays (``z``, ``_s_prev``,
    ``_sdot``), ``signals`` and ``task.e`` are rebound to views of this law's packed arrays, so
    :meth:`~fsmc_lab.core.controllers.fsmhic.FsmhicController.reset`, the log and the metrics read and write them
    as they do the Python law's. D and σ̇ are read from the controller at its first sample (it sets them
    there when it was built without a task).
    """

    def __init__(self, controller) -> None:
        model = controller.model
        self.controller = controller
        self.task_space = CompiledTaskSpace(model)  # raises ValueError for an unsupported robot
        self.model, self.data, self.frame = model.model, model.data, model.tool_frame
        self.nominal = model
        m = self.m = controller.m
        self.ts = self.task_space.state
        self.gains, self.matrices, self.fuzzy = pack_gains(controller)
        self.law = np.zeros((law_rows(m), m))
        self.robust = controller.robust_gain > 0.0
        law = self.law
        law[Z], law[S_PREV], law[SDOT] = controller.z, controller.s_prev, controller.sdot
        law[S:COND + 1].reshape(-1)[:3 * m + 1] = controller.signals
        law[FLAGS, 0] = float(controller.started)
        controller.z, controller.s_prev, controller.sdot = law[Z], law[S_PREV], law[SDOT]
        controller.signals = law[S:COND + 1].reshape(-1)[:3 * m + 1]  # s, E τ_fs, z, cond J (a view)
        controller.task.e = self.task_space.e
        self.position, self.rotation = self.task_space.position, self.task_space.rotation

    def loop_arrays(self) -> dict | None:
        """What the run kernel (:mod:`fsmc_lab.kernels.run`) reads of this law, or None on Pinocchio's dynamics.
        The compiled loop takes Ĉ(q, q̇)(q̇ − q̇_eq), J̇ and rnea from the dynamics kernels (:meth:`step` takes
        them from Pinocchio: equal to rounding)."""
        space = self.task_space
        if space.dynamics != "compiled":
            return None
        without_gravity = space.packed.copy()
        without_gravity[space.n, kd.GRAVITY:kd.GRAVITY + 3] = 0.0
        return {"kind": FSMHIC, "law": self.law, "ts": self.ts, "model": space.packed, "scratch": space.scratch,
                "signal_row": S, "signal_count": 3 * self.m + 1, "gains": self.gains, "matrices": self.matrices,
                "fuzzy": self.fuzzy, "djac": np.zeros((6, space.n)), "model_without_gravity": without_gravity,
                "before": self._before_loop, "after": self._after_loop}

    def _before_loop(self, ref, q) -> None:
        if not self.controller.started:
            self._first_sample(q, ref)

    def _after_loop(self, samples: int) -> None:
        if samples:
            self.controller.started = True

    def _first_sample(self, q, ref) -> None:
        controller = self.controller
        if controller.sliding_damping is None:
            controller.set_model_scales(np.array(q), ref.frame)
        self.gains[DAMPING], self.gains[SIGMA_DOT] = controller.sliding_damping, controller.sdot_normalization
        self.law[FLAGS, 0] = 0.0

    def step(self, t, q, qd, force, ref) -> np.ndarray:
        controller = self.controller
        if not controller.started:
            self._first_sample(q, ref)
        model, data, frame, world = self.model, self.data, self.frame, pin.LOCAL_WORLD_ALIGNED
        # Ĉ(q, q̇); it also fills the joint placements, Jacobians and their time variation the frame calls read.
        coriolis = pin.computeCoriolisMatrix(model, data, q, qd)
        pin.updateFramePlacement(model, data, frame)
        jac6 = pin.getFrameJacobian(model, data, frame, world)
        djac6 = pin.getFrameJacobianTimeVariation(model, data, frame, world)
        law = self.law
        if self.robust:
            m = self.m
            law[MASS:MASS + m] = self.nominal.mass_matrix(q)
            law[MASS + m] = self.nominal.gravity(q)
        vsmrc_command(self.ts, law, self.gains, self.matrices, self.fuzzy, jac6, djac6, qd,
                      self.position, self.rotation, ref.position, ref.velocity, ref.acceleration, ref.frame,
                      ref.rotation, ref.angular_velocity, ref.angular_acceleration, force, ref.force)
        coriolis_delta(law, coriolis)
        tau = pin.rnea(model, data, q, qd, self.ts[JOINT_ACC])
        vsmrc_torque(tau, self.ts, law, force)
        controller.started = True
        return tau


def compiled_law(controller):
    """The compiled per-sample law of an fsmhic controller, or None when its robot has no task-space kernel
    (task dimension not 3, 5 or 6, or J not square): it then runs in Python."""
    try:
        return CompiledFsmhic(controller).step
    except ValueError:
        return None

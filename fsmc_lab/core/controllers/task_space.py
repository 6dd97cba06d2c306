"""Pinocchio's side of the task-space kernels (:mod:`fsmc_lab.kernels.task_space`): the packed state of one nominal
model and the per-sample calls every compiled task-space law shares."""

from __future__ import annotations

import contextlib
import contextvars

import numpy as np
import pinocchio as pin

from fsmc_lab.core.plant import DYNAMICS, pack_friction, pack_model
from fsmc_lab.kernels import dynamics as kd
from fsmc_lab.kernels.task_space import (
    COMMAND,
    ED,
    FRICTION,
    JOINT_ACC,
    TASK_DIMS,
    XDD_D,
    E,
    evaluate_pose,
    evaluate_position,
    joint_acceleration,
    state_rows,
    task_torque,
)

#: The nominal model's dynamics for the compiled laws built in this context (``sim.dynamics``: ``compiled``,
#: the kernels of :mod:`fsmc_lab.kernels.dynamics`; ``pinocchio``, Pinocchio's calls, as before that option).
_DYNAMICS = contextvars.ContextVar("fsmc_lab_law_dynamics", default="compiled")


@contextlib.contextmanager
def law_dynamics(dynamics: str):
    """Compiled laws built inside the block (``controller.compiled_step()``) use ``dynamics`` for their
    nominal model's kinematics and inverse dynamics (:func:`fsmc_lab.core.sim.simulate` follows
    ``sim.dynamics``)."""
    if dynamics not in DYNAMICS:
        raise ValueError(f"sim.dynamics must be one of {', '.join(DYNAMICS)}, got {dynamics!r}")
    token = _DYNAMICS.set(dynamics)
    try:
        yield
    finally:
        _DYNAMICS.reset(token)


class CompiledTaskSpace:
    """Pinocchio's side of the task-space kernels for one nominal model (a
    :class:`~fsmc_lab.core.robots.robot.Robot`, n = m ∈ {3, 5, 6}): the packed state ``state`` (rows of this
    module), views of the tool pose that Pinocchio rewrites in place, and the per-sample calls.

    ``e``, ``ed``, ``xdd_d`` and ``command`` are views of rows of ``state`` (what the log reads as
    ``controller.task.e``). Raises ValueError for a robot whose task Jacobian is not square or whose task
    dimension is not 3, 5 or 6.

    ``dynamics`` (default: the :func:`law_dynamics` of the context) is ``compiled`` — the kinematics, J̇q̇ and
    rnea are the kernels of :mod:`fsmc_lab.kernels.dynamics` on the nominal model packed from Pinocchio, one
    call each, writing the tool pose into the same ``data.oMf`` views — or ``pinocchio``, Pinocchio's calls.
    """

    def __init__(self, robot, dynamics: str | None = None) -> None:
        m, n = robot.task_dim, robot.n
        if m not in TASK_DIMS or n != m:
            raise ValueError(f"no task-space kernel for task_dim={m} with {n} joints")
        self.m, self.n, self.pose = m, n, m != 3
        self.model, self.data, self.frame = robot.model, robot.data, robot.tool_frame
        self.state = np.zeros((state_rows(m), n))
        self.state[FRICTION:FRICTION + 4] = pack_friction(robot)
        self.e, self.ed, self.xdd_d = self.state[E], self.state[ED], self.state[XDD_D]
        self.command, self.joint_acc = self.state[COMMAND], self.state[JOINT_ACC]
        self._zeros = np.zeros(robot.model.nv)
        # Views into data.oMf: Pinocchio writes the tool pose there at every computeFrameJacobian.
        pin.computeFrameJacobian(self.model, self.data, np.zeros(robot.model.nq), self.frame, pin.LOCAL_WORLD_ALIGNED)
        placement = self.data.oMf[self.frame]
        self.position, self.rotation = placement.translation, placement.rotation
        self.dynamics = _DYNAMICS.get() if dynamics is None else dynamics
        if self.dynamics not in DYNAMICS:
            raise ValueError(f"sim.dynamics must be one of {', '.join(DYNAMICS)}, got {self.dynamics!r}")
        if self.dynamics == "compiled":
            self.packed = pack_model(robot.model, self.frame)
            self.scratch = np.zeros(kd.scratch_size(n))
            self.jac6, self.acc6 = kd.jacobian_of(self.scratch, n), np.zeros(6)
            self.kinematics, self.jacobian = self._kinematics_compiled, self._jacobian_compiled
            self.inverse_dynamics = self._inverse_dynamics_compiled

    def _kinematics_compiled(self, q, qd):
        kd.frame_kinematics(self.packed, self.scratch, q, qd, self.position, self.rotation, self.acc6)
        return self.jac6, self.acc6

    def _jacobian_compiled(self, q):
        kd.frame_kinematics(self.packed, self.scratch, q, self._zeros[:0], self.position, self.rotation,
                            self.acc6)
        return self.jac6

    def _inverse_dynamics_compiled(self, q, qd) -> np.ndarray:
        tau = np.empty(self.n)
        kd.rnea(self.packed, self.scratch, q, qd, self.joint_acc, tau)
        return tau

    def kinematics(self, q, qd):
        """(J6, [J̇q̇]_6) at (q, q̇): the 6×n world-aligned frame Jacobian and the frame's classical
        acceleration at q̈ = 0 (linear, angular); ``position`` and ``rotation`` then hold the tool pose.
        With the compiled dynamics both arrays are this object's, rewritten at the next call."""
        model, data, frame = self.model, self.data, self.frame
        pin.forwardKinematics(model, data, q, qd, self._zeros)
        jac6 = pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
        return jac6, pin.getFrameClassicalAcceleration(model, data, frame, pin.LOCAL_WORLD_ALIGNED).vector

    def jacobian(self, q):
        """J6 alone (no velocities: for laws that need neither J̇q̇ nor the model's dynamics)."""
        return pin.computeFrameJacobian(self.model, self.data, q, self.frame, pin.LOCAL_WORLD_ALIGNED)

    def evaluate(self, q, qd, ref) -> None:
        """TaskSpaceModel.evaluate in one kernel call (laws that fuse their own arithmetic call
        :func:`evaluate_position` / :func:`evaluate_pose` inside their kernel instead)."""
        jac6, acc6 = self.kinematics(q, qd)
        if self.pose:
            evaluate_pose(self.state, jac6, acc6, qd, self.position, self.rotation, ref.position, ref.velocity,
                          ref.acceleration, ref.frame, ref.rotation, ref.angular_velocity, ref.angular_acceleration)
        else:
            evaluate_position(self.state, jac6, acc6, qd, self.position, ref.position, ref.velocity,
                              ref.acceleration, ref.frame)

    def inverse_dynamics(self, q, qd) -> np.ndarray:
        """rnea(q, q̇, ``joint_acc``) of the nominal model (a new array)."""
        return pin.rnea(self.model, self.data, q, qd, self.joint_acc)

    def torque(self, q, qd, force) -> np.ndarray:
        """TaskSpaceModel.torque of the command in ``command`` (after :meth:`evaluate`): solve, rnea, τ̂_f, J_pᵀf."""
        joint_acceleration(self.state)
        tau = self.inverse_dynamics(q, qd)
        task_torque(tau, self.state, force)
        return tau

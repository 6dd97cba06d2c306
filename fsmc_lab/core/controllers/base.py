"""The controller protocol and the task-space model every task-space controller shares
(docs/controllers.md#common-form).

A controller is a small class with constant gains and explicit state: ``reset()`` returns the state to
its initial value and ``step(t, q, qd, force, ref)`` is called once per control period (zero-order
hold) with the measured force the tool exerts (world axes, from the force sensor) and the task's
:class:`~fsmc_lab.core.tasks.base.Reference`. It returns the joint torque. ``signal_names`` / ``signals``
expose its internals (sliding variables, fuzzy outputs, estimates) for logging without allocation.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import pinocchio as pin

try:  # numpy's own gufunc behind linalg.solve, without its per-call Python checks (~4x faster at n ≤ 6)
    from numpy.linalg._umath_linalg import solve1 as _solve
except ImportError:  # pragma: no cover - other numpy layouts
    _solve = np.linalg.solve


class Controller(Protocol):
    name: str
    #: True when ``step`` integrates internal state (cannot be evaluated at every RK4 stage).
    stateful: bool
    signal_names: tuple[str, ...]
    signals: np.ndarray

    def reset(self) -> None: ...

    def step(self, t: float, q: np.ndarray, qd: np.ndarray, force: np.ndarray, ref) -> np.ndarray: ...


class TaskSpaceModel:
    """The controller's nominal model in task coordinates (docs/controllers.md#common-form).

    Task coordinates: the position part in the task frame R_t = ref.frame (axis 1 = contact normal),
    the orientation part as tilt rates Uᵀω (5 DOF) or R_tᵀω (6 DOF). Error convention e = x − x_d
    (M99, J). Ṙ_t is neglected (the task frame is constant on plane tasks, slow on the ellipse).

    After :meth:`evaluate`, ``e``, ``ed``, ``xdd_d`` hold the error, its rate and the desired
    acceleration in task coordinates, and :meth:`torque` maps a task acceleration command to τ:

        τ = M̂ J⁻¹ (T a − J̇q̇) + ĥ + J_pᵀ f_e,  ĥ = Ĉq̇ + ĝ (− τ̂_f if friction is modelled),

    which equals Jᵀ(Ĥ_x T a + ĥ_x + f_e) without forming Ĥ_x.
    """

    def __init__(self, model) -> None:
        self.model = model
        self.m = model.task_dim
        self.e = np.zeros(self.m)
        self.ed = np.zeros(self.m)
        self.xdd_d = np.zeros(self.m)
        self.velocity = np.zeros(self.m)
        self._frame = np.eye(3)

    def evaluate(self, q: np.ndarray, qd: np.ndarray, ref) -> None:
        """Kinematics of the nominal model at (q, q̇) and the task-frame errors against ``ref``."""
        model = self.model
        p, rotation, jac, bias, xdot = model.task_kinematics(q, qd)
        self.q, self.qd = q, qd
        self.jac, self.bias, self.velocity, self.position, self.rotation = jac, bias, xdot, p, rotation
        frame = ref.frame
        self._frame = frame
        to_task = frame.T
        if self.m == 3:
            self.e = to_task @ (p - ref.position)
            self.ed = to_task @ (xdot - ref.velocity)
            self.xdd_d = to_task @ ref.acceleration
            return
        self.e[:3] = to_task @ (p - ref.position)
        self.ed[:3] = to_task @ (xdot[:3] - ref.velocity)
        self.xdd_d[:3] = to_task @ ref.acceleration
        if self.m == 5:
            tilt = rotation[:, :2].T
            axis, axis_d = rotation[:, 2], ref.rotation[:, 2]
            self.e[3:] = tilt @ np.cross(axis_d, axis)
            self.ed[3:] = xdot[3:] - tilt @ ref.angular_velocity
            self.xdd_d[3:] = tilt @ ref.angular_acceleration
        elif self.m == 6:
            self.e[3:] = frame.T @ pin.log3(rotation @ ref.rotation.T)
            self.ed[3:] = frame.T @ (xdot[3:] - ref.angular_velocity)
            self.xdd_d[3:] = frame.T @ ref.angular_acceleration

    def to_task_vector(self, a: np.ndarray) -> np.ndarray:
        """Task coordinates (task frame) → the robot's task vector (world axes)."""
        if self.m == 3:
            return self._frame @ a
        out = np.empty(self.m)
        out[:3] = self._frame @ a[:3]
        out[3:] = a[3:] if self.m == 5 else self._frame @ a[3:]
        return out

    def torque(self, accel_task: np.ndarray, force: np.ndarray) -> np.ndarray:
        """τ for the task acceleration command ``accel_task`` (task coordinates) and measured force."""
        model, q, qd = self.model, self.q, self.qd
        a = self.to_task_vector(accel_task) - self.bias
        joint_acc = _solve(self.jac, a)
        tau = pin.rnea(model.model, model.data, q, qd, joint_acc)
        if model.friction_modelled:
            tau = tau - model.friction_torque(qd)
        # J_pᵀ f_e: the force the tool exerts, compensated (M99 eq. 1 carries −f_e).
        return tau + self.jac[:3].T @ force

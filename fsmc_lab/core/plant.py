"""The plant on the kernels (:mod:`fsmc_lab.kernels.plant`): the robot's friction and the contact surface packed into
the arrays the kernels read, the Pinocchio model packed for the dynamics kernels (:func:`pack_model`), and
:class:`FastPlant`, the RK4 step of :class:`fsmc_lab.core.sim.Plant` in one compiled call."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from fsmc_lab.kernels import dynamics as kd
from fsmc_lab.kernels.contact import (
    ELLIPTIC_CYLINDER,
    GEOMETRY,
    KIND,
    PLANE,
    STIFFNESS,
    SURFACE_WIDTH,
)
from fsmc_lab.kernels.friction import (
    COULOMB_EVEN,
    COULOMB_ODD,
    INV_WIDTH,
    VISCOUS,
)
from fsmc_lab.kernels.plant import (
    AMPLITUDE,
    DEPTH,
    DISTURBANCE,
    DISTURBANCE_SHAPE,
    F_N,
    FORCE,
    HAS_DISTURBANCE,
    OMEGA,
    PHASES,
    POSITION,
    Q_STAGE,
    QD,
    QD_STAGE,
    ROWS,
    SCALARS,
    TOTAL,
    Q,
    contact_torque_sum,
    held_torque_sum,
    plant_contact,
    rk4_advance,
    rk4_stage,
    stage_contact,
)


def pack_friction(robot) -> np.ndarray:
    """The friction coefficients of a :class:`~fsmc_lab.core.robots.robot.Robot` (zeros when not modelled)."""
    packed = np.zeros((4, robot.n))
    if robot.friction_modelled:
        packed[VISCOUS], packed[COULOMB_ODD], packed[COULOMB_EVEN] = (
            robot.viscous_link, robot.coulomb_odd, robot.coulomb_even)
        packed[INV_WIDTH] = 1.0 / robot.coulomb_smoothing if robot.coulomb_smoothing > 0.0 else 0.0
    return packed


def pack_surface(contact) -> np.ndarray:
    """A :class:`fsmc_lab.core.contact.ContactModel` as the float array the kernels read."""
    from fsmc_lab.core.contact import EllipticCylinder, Plane

    packed = np.zeros(SURFACE_WIDTH)
    packed[STIFFNESS:GEOMETRY] = (contact.stiffness, contact.damping, contact.friction_coefficient,
                                  contact.friction_smoothing)
    surface = contact.surface
    if isinstance(surface, Plane):
        packed[KIND] = PLANE
        packed[GEOMETRY:GEOMETRY + 4] = (*surface.normal, surface.offset)
    elif isinstance(surface, EllipticCylinder):
        packed[KIND] = ELLIPTIC_CYLINDER
        packed[GEOMETRY:] = (surface.center[0], surface.center[1], surface.a, surface.b, surface.cos_angle,
                             surface.sin_angle, surface.z_range[0], surface.z_range[1])
    else:
        raise TypeError(f"no contact kernel for surface {type(surface).__name__}")
    return packed


#: ``sim.dynamics`` values of the fast plant (:data:`fsmc_lab.core.sim.DYNAMICS`): the dynamics kernels in one
#: compiled call per step, or Pinocchio's ``computeFrameJacobian`` and ``aba`` called from Python between the
#: kernels (how runs made before ``sim.dynamics`` existed ran, bit for bit).
DYNAMICS = ("compiled", "pinocchio")


#: Pinocchio's revolute joints and their axes (a revolute joint with any other axis: RevoluteUnaligned).
_REVOLUTE_AXES = {"JointModelRX": (1.0, 0.0, 0.0), "JointModelRY": (0.0, 1.0, 0.0), "JointModelRZ": (0.0, 0.0, 1.0)}


def pack_model(model, frame: int) -> np.ndarray:
    """A Pinocchio model of a serial chain of revolute joints and its tool frame ``frame`` as the array the
    dynamics kernels read (:mod:`fsmc_lab.kernels.dynamics`): per joint its placement, axis, spatial inertia
    and armature, read from the model; a last row with the frame's placement and joint and the gravity.

    Raises ValueError for a model these kernels do not cover (a joint that is not a 1-DOF revolute one, a
    branch, a frame on the universe)."""
    n = model.nv
    if model.nq != n or model.njoints != n + 1:
        raise ValueError(f"the dynamics kernels need one 1-DOF joint per velocity, got nq={model.nq}, nv={n}")
    packed = np.zeros((n + 1, kd.MODEL_WIDTH))
    for i in range(1, n + 1):
        joint = model.joints[i]
        name = joint.shortname()
        if name in _REVOLUTE_AXES:
            axis = np.array(_REVOLUTE_AXES[name])
        elif name == "JointModelRevoluteUnaligned":
            axis = np.asarray(joint.extract().axis, dtype=float)
        else:
            raise ValueError(f"the dynamics kernels cover revolute joints only, joint {i} is {name}")
        if model.parents[i] != i - 1:
            raise ValueError(f"the dynamics kernels cover serial chains only: joint {i}'s parent is "
                             f"{model.parents[i]}")
        row = packed[i - 1]
        placement = model.jointPlacements[i]
        row[kd.ROT:kd.ROT + 9] = placement.rotation.ravel()
        row[kd.TRANS:kd.TRANS + 3] = placement.translation
        row[kd.AXIS:kd.AXIS + 3] = axis
        row[kd.INERTIA:kd.INERTIA + 36] = model.inertias[i].matrix().ravel()
        row[kd.ARMATURE] = model.armature[i - 1]
    tool = model.frames[frame]
    if tool.parentJoint < 1:
        raise ValueError("the dynamics kernels need a tool frame on a joint, not on the universe")
    last = packed[n]
    last[kd.FRAME_ROT:kd.FRAME_ROT + 9] = tool.placement.rotation.ravel()
    last[kd.FRAME_TRANS:kd.FRAME_TRANS + 3] = tool.placement.translation
    last[kd.FRAME_JOINT] = tool.parentJoint - 1
    last[kd.GRAVITY:kd.GRAVITY + 3] = model.gravity.linear
    return packed


class FastPlant:
    """:class:`fsmc_lab.core.sim.Plant` on the kernels: the same interface for a control sample
    (:meth:`contact`, ``position``, ``force``, ``normal_force``, ``depth``) and one RK4 step per
    :meth:`advance`, a single compiled call (:func:`fsmc_lab.kernels.plant.rk4_advance`) that also leaves the
    contact of the new state evaluated. The state lives in the work array: ``q`` and ``qd`` are views,
    updated in place. The dynamics are :mod:`fsmc_lab.kernels.dynamics` on the robot's Pinocchio model
    (:func:`pack_model`); Pinocchio itself is not called per step.
    """

    def __init__(self, robot, contact, uncertainty, dynamics: str = "compiled") -> None:
        if dynamics not in DYNAMICS:
            raise ValueError(f"sim.dynamics must be one of {', '.join(DYNAMICS)}, got {dynamics!r}")
        self.robot, self.uncertainty, self.dynamics = robot, uncertainty, dynamics
        self.n = robot.n
        if self.n < 3:
            raise ValueError("the fast plant needs at least 3 joints")
        self.model = pack_model(robot.model, robot.tool_frame)
        self.scratch = np.zeros(kd.scratch_size(self.n))
        self.surface = pack_surface(contact)
        self.friction = pack_friction(robot)
        self.work = w = np.zeros((ROWS, self.n))
        self.has_disturbance = uncertainty.disturbance_amplitude != 0.0
        w[SCALARS, HAS_DISTURBANCE] = float(self.has_disturbance)
        if self.has_disturbance:
            w[DISTURBANCE_SHAPE, AMPLITUDE] = uncertainty.disturbance_amplitude
            w[DISTURBANCE_SHAPE, OMEGA] = 2 * math.pi * uncertainty.disturbance_frequency
            w[PHASES] = uncertainty.disturbance_phases[: self.n]
        self.q, self.qd = w[Q], w[QD]
        self._position = w[POSITION, :3]
        self.jacobian = kd.jacobian_of(self.scratch, self.n)  # 6×n, world-aligned, of the last contact
        if dynamics == "pinocchio":
            self._pin = (robot.model, robot.data, robot.tool_frame)
            # A view into data.oMf: Pinocchio writes the tool point there at every computeFrameJacobian.
            pin.computeFrameJacobian(robot.model, robot.data, np.zeros(self.n), robot.tool_frame,
                                     pin.LOCAL_WORLD_ALIGNED)
            self._position = robot.data.oMf[robot.tool_frame].translation
        self.contact()

    def set_state(self, q: np.ndarray, qd: np.ndarray) -> None:
        self.work[Q], self.work[QD] = q, qd
        self.work[Q_STAGE], self.work[QD_STAGE] = q, qd
        self.contact()

    def contact(self, q=None, qd=None) -> None:
        """Tool point, Jacobian and contact force at the current state (``q``/``qd`` are the plant's own views;
        the arguments are accepted for :class:`~fsmc_lab.core.sim.Plant`'s interface). :meth:`set_state` and
        :meth:`advance` leave it evaluated already."""
        if self.dynamics == "compiled":
            plant_contact(self.work, self.scratch, self.model, self.surface)
            return
        model, data, frame = self._pin
        self.jacobian = pin.computeFrameJacobian(model, data, self.work[Q_STAGE], frame, pin.LOCAL_WORLD_ALIGNED)
        stage_contact(self.work, self.jacobian, self._position, self.surface)

    @property
    def position(self) -> np.ndarray:
        return self._position

    @property
    def normal_force(self) -> float:
        return float(self.work[SCALARS, F_N])

    @property
    def depth(self) -> float:
        return float(self.work[SCALARS, DEPTH])

    @property
    def force(self) -> np.ndarray | None:
        """F_env (None out of contact, as :meth:`fsmc_lab.core.contact.ContactModel.force`)."""
        return self.work[FORCE, :3].copy() if self.work[SCALARS, F_N] > 0.0 else None

    def advance(self, t: float, tau: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray, float]:
        """One RK4 step under the held torque ``tau`` from the current state (its contact evaluated); leaves the
        new state's contact evaluated.

        Returns (q, q̇, max |q̇|) — the state views and the speed (NaN when not finite)."""
        if self.dynamics == "compiled":
            speed = rk4_advance(self.work, self.scratch, self.model, self.surface, self.friction, tau, t, dt)
            return self.q, self.qd, speed
        speed = self._advance_pinocchio(t, tau, dt)
        if math.isfinite(speed):
            self.contact()
        return self.q, self.qd, speed

    def _advance_pinocchio(self, t: float, tau: np.ndarray, dt: float) -> float:
        """The step with Pinocchio's Jacobian and aba between the kernels (``sim.dynamics=pinocchio``)."""
        (model, data, frame), work, world = self._pin, self.work, pin.LOCAL_WORLD_ALIGNED
        q_stage, qd_stage, total = work[Q_STAGE], work[QD_STAGE], work[TOTAL]
        position, surface, friction = self._position, self.surface, self.friction
        half = 0.5 * dt
        if self.has_disturbance:
            work[DISTURBANCE] = self.uncertainty.torque_disturbance(t, self.n)
        held_torque_sum(work, self.jacobian, tau, friction)
        rk4_stage(work, pin.aba(model, data, q_stage, qd_stage, total), 0, dt)
        speed = 0.0
        for stage, t_stage in ((1, t + half), (2, t + half), (3, t + dt)):
            jac = pin.computeFrameJacobian(model, data, q_stage, frame, world)
            if self.has_disturbance:
                work[DISTURBANCE] = self.uncertainty.torque_disturbance(t_stage, self.n)
            contact_torque_sum(work, jac, position, surface, friction)
            speed = rk4_stage(work, pin.aba(model, data, q_stage, qd_stage, total), stage, dt)
        return speed

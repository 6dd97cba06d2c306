"""Robot: a Pinocchio model/data pair with joint friction, a tool point and task-space kinematics.

Task vectors (docs/robots.md#task-vectors):

- 3 DOF: x = tool-point position p (world), J = J_p.
- 5 DOF: position plus the two tilt rates of the tool axis a, defined by velocity: w⊥ = Uᵀω with
  U = [x_tool, y_tool] (orthonormal, perpendicular to a = z_tool), J = [J_p; Uᵀ J_ω]. No angle chart is
  used, so there is no singularity at "tool straight down". Orientation error: e_m = Uᵀ(a × a_d).
- 6 DOF: position plus angular velocity, J = [J_p; J_ω]; orientation error is a rotation vector.

J̇q̇ is the classical acceleration of the tool point (and angular acceleration, projected on U for 5 DOF)
at q̈ = 0, all in world axes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from fsmc_lab.core.robots.puma560 import (
    PUMA560_LINKS,
    PUMA560_TORQUE_LIMITS,
    WRIST_OFFSET,
    DHLink,
    build_model,
    dh_fixed_transform,
)


@dataclass(frozen=True)
class RobotSpec:
    """What is needed to (re)build a robot: used for the controller's perturbed copy.

    name : str
        Registered robot name.
    n_links : int
        Number of PUMA links.
    task_dim : int
        Dimension of the task vector (3, 5 or 6).
    tool_length : float
        Tool point distance along the last DH z axis, m (the 3-link arm's tool point is the wrist centre).
    lump_wrist : bool
        3-link only: wrist links as a point mass at the wrist centre.
    coulomb_smoothing : float
        ω_ε of the smooth Coulomb sign tanh(q̇/ω_ε), rad/s; 0 = exact sign.
    friction : bool
        Whether the plant has joint friction (False: a frictionless plant, HF96's assumption).
    torque_limits : tuple or None
        Peak joint torques the actuators can give, N m, for joints 1, 2, … (values beyond the robot's
        joints are ignored); the plant saturates the commanded torque at ±these. None = no limits.
    """

    name: str
    n_links: int
    task_dim: int
    tool_length: float = 0.0
    lump_wrist: bool = False
    coulomb_smoothing: float = 0.01
    friction: bool = True
    torque_limits: tuple[float, ...] | None = PUMA560_TORQUE_LIMITS
    links: tuple[DHLink, ...] = field(default=PUMA560_LINKS, repr=False)


class Robot:
    """A PUMA 560 subset with friction and task-space kinematics.

    The Pinocchio ``model`` is constant; ``data`` is scratch space. The methods that take ``q``/``qd``
    recompute what they need (no hidden dependence on the order of calls), except the ``*_cached``
    helpers that reuse the kinematics of the last :meth:`update_kinematics` call.

    Parameters
    ----------
    spec : RobotSpec
        Geometry and options.
    inertia_scale : array, optional
        Per-link factor on mass and inertia (controller's nominal model, docs/uncertainty.md#mass-and-inertia).
    friction_modelled : bool
        Whether :meth:`friction_torque` returns the PUMA friction (plant, or a controller that models it)
        or zero.

    Examples
    --------
    >>> robot = load_robot("puma560_3link")
    >>> robot.model.nq, robot.task_dim
    (3, 3)
    """

    def __init__(self, spec: RobotSpec, inertia_scale: np.ndarray | None = None,
                 friction_modelled: bool = True) -> None:
        self.spec = spec
        self.name = spec.name
        self.inertia_scale = None if inertia_scale is None else np.asarray(inertia_scale, dtype=float)
        self.model = build_model(spec.n_links, inertia_scale=self.inertia_scale,
                                 lump_wrist=spec.lump_wrist, links=spec.links)
        self.data = self.model.createData()
        self.n = self.model.nv
        self.task_dim = spec.task_dim
        self.friction_modelled = friction_modelled
        links = spec.links[: self.n]
        self._gear_abs = np.array([abs(link.gear_ratio) for link in links])
        self.viscous_link = np.array([link.viscous for link in links]) * self._gear_abs**2
        coulomb_pos = np.array([link.coulomb_pos for link in links]) * self._gear_abs
        coulomb_neg = np.array([link.coulomb_neg for link in links]) * self._gear_abs
        # Tc(σ) = Tc+ σ for σ > 0 and −Tc− σ for σ < 0 equals a σ + b |σ| (one branch-free expression).
        self.coulomb_odd = 0.5 * (coulomb_pos - coulomb_neg)
        self.coulomb_even = 0.5 * (coulomb_pos + coulomb_neg)
        self.coulomb_smoothing = float(spec.coulomb_smoothing)
        self._friction_coefficients = (self.viscous_link.tolist(), self.coulomb_odd.tolist(),
                                       self.coulomb_even.tolist())
        self.q_lower = self.model.lowerPositionLimit.copy()
        self.q_upper = self.model.upperPositionLimit.copy()
        self.tool_frame = self._add_tool_frame()
        self._zeros = np.zeros(self.n)
        self.torque_limits = None
        if spec.torque_limits is not None:
            limits = np.asarray(spec.torque_limits, dtype=float).ravel()
            if len(limits) < self.n or not np.all(limits[: self.n] > 0) or not np.all(np.isfinite(limits)):
                raise ValueError(f"robot.torque_limits needs {self.n} positive values (N m, joints 1-{self.n}) "
                                 f"for {spec.name}, got {list(spec.torque_limits)}")
            self.torque_limits = limits[: self.n].copy()

    # ------------------------------------------------------------------ construction
    def _add_tool_frame(self) -> int:
        last_joint = self.n
        last = self.spec.links[self.n - 1]
        offset = WRIST_OFFSET if self.n == 3 else self.spec.tool_length
        placement = dh_fixed_transform(last) * pin.SE3(np.eye(3), np.array([0.0, 0.0, offset]))
        parent_frame = self.model.addJointFrame(last_joint, -1)
        frame = pin.Frame("tool", last_joint, parent_frame, placement, pin.FrameType.OP_FRAME)
        tool = self.model.addFrame(frame)
        self.data = self.model.createData()
        return tool

    def perturbed(self, inertia_scale: np.ndarray, friction_modelled: bool = False) -> Robot:
        """A copy with link masses and inertias scaled (the controller's nominal model,
        docs/uncertainty.md#mass-and-inertia)."""
        # a model of a frictionless plant has no friction to model
        return Robot(self.spec, inertia_scale=inertia_scale, friction_modelled=friction_modelled and self.spec.friction)

    # ------------------------------------------------------------------ joint space
    def friction_torque(self, qd: np.ndarray) -> np.ndarray:
        """Link-side joint friction torque τ_f(q̇) = −|G|(B|G|q̇ + Tc(q̇)) (docs/robots.md#joint-friction).

        It opposes motion: inverse dynamics with friction is ``rnea(q, qd, qdd) - friction_torque(qd)``.
        Coulomb uses tanh(q̇/ω_ε) (exact sign when ω_ε = 0). Zero when friction is not modelled.
        """
        if not self.friction_modelled:
            return self._zeros.copy()
        # Scalar loop: for n ≤ 6 joints it is ~2x faster than the equivalent numpy expression, and this
        # runs at every RK4 stage.
        inv_width = 1.0 / self.coulomb_smoothing if self.coulomb_smoothing > 0.0 else 0.0
        out = []
        for v, viscous, odd, even in zip(qd.tolist(), self._friction_coefficients[0],
                                         self._friction_coefficients[1], self._friction_coefficients[2], strict=True):
            sgn = math.tanh(v * inv_width) if inv_width else (v > 0.0) - (v < 0.0)
            out.append(-(viscous * v + odd * sgn + even * abs(sgn)))
        return np.array(out)

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """M(q) including rotor inertia (armature), symmetrized (crba fills the upper triangle)."""
        upper = pin.crba(self.model, self.data, q)
        return np.triu(upper) + np.triu(upper, 1).T

    def nonlinear_effects(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """C(q, q̇)q̇ + g(q) (no friction)."""
        return pin.nonLinearEffects(self.model, self.data, q, qd).copy()

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """g(q)."""
        return pin.computeGeneralizedGravity(self.model, self.data, q).copy()

    def rnea(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """M q̈ + C q̇ + g (rotor inertia included, friction not)."""
        return pin.rnea(self.model, self.data, q, qd, qdd).copy()

    def inverse_dynamics(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """Torque that produces q̈ against gravity, inertia and joint friction."""
        return self.rnea(q, qd, qdd) - self.friction_torque(qd)

    def forward_dynamics(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """q̈ from the joint torque ``tau`` (friction and contact are the caller's: add them to tau)."""
        return pin.aba(self.model, self.data, q, qd, tau).copy()

    # ------------------------------------------------------------------ kinematics
    def update_kinematics(self, q: np.ndarray, qd: np.ndarray | None = None) -> None:
        """Forward kinematics (position, velocity at q̈ = 0) and frame placements."""
        if qd is None:
            pin.forwardKinematics(self.model, self.data, q)
        else:
            pin.forwardKinematics(self.model, self.data, q, qd, self._zeros)
        pin.updateFramePlacement(self.model, self.data, self.tool_frame)

    def tool_pose(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Tool point position (3,) and rotation (3, 3) in world axes."""
        self.update_kinematics(q)
        placement = self.data.oMf[self.tool_frame]
        return placement.translation.copy(), placement.rotation.copy()

    def frame_jacobian_cached(self, q: np.ndarray) -> np.ndarray:
        """6×n Jacobian [J_p; J_ω] of the tool, world-aligned (needs :meth:`update_kinematics`)."""
        pin.computeJointJacobians(self.model, self.data, q)
        return pin.getFrameJacobian(self.model, self.data, self.tool_frame, pin.LOCAL_WORLD_ALIGNED)

    def frame_jacobian(self, q: np.ndarray) -> np.ndarray:
        """6×n world-aligned tool Jacobian."""
        return pin.computeFrameJacobian(self.model, self.data, q, self.tool_frame, pin.LOCAL_WORLD_ALIGNED)

    def point_jacobian(self, q: np.ndarray) -> np.ndarray:
        """3×n translational Jacobian of the tool point (world axes)."""
        return self.frame_jacobian(q)[:3]

    def task_kinematics(self, q: np.ndarray, qd: np.ndarray):
        """Everything a task-space controller needs at (q, q̇), in world axes.

        Returns
        -------
        p : (3,) tool position; R : (3, 3) tool rotation;
        J : (m, n) task Jacobian; Jdot_qd : (m,) task acceleration at q̈ = 0; xdot : (m,) task velocity.
        """
        model, data, frame = self.model, self.data, self.tool_frame
        pin.forwardKinematics(model, data, q, qd, self._zeros)
        jac6 = pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
        placement = data.oMf[frame]
        # Copies: the views into data.oMf would change under the caller at the next kinematics call.
        p, rotation = placement.translation.copy(), placement.rotation.copy()
        acc = pin.getFrameClassicalAcceleration(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
        if self.task_dim == 3:
            jac, bias = jac6[:3], acc.linear
        elif self.task_dim == 5:
            tilt = rotation[:, :2].T
            jac = np.vstack([jac6[:3], tilt @ jac6[3:]])
            bias = np.concatenate([acc.linear, tilt @ acc.angular])
        else:
            jac, bias = jac6, np.concatenate([acc.linear, acc.angular])
        return p, rotation, jac, bias, jac @ qd

    def task_dynamics(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """H_x = J⁻ᵀ M J⁻¹ and h_x = J⁻ᵀ h − H_x J̇q̇ with h = C q̇ + g − τ_f (docs/controllers.md#common-form)."""
        _, _, jac, bias, _ = self.task_kinematics(q, qd)
        jac_inv = np.linalg.inv(jac)
        h_x_joint = self.nonlinear_effects(q, qd) - self.friction_torque(qd)
        inertia_x = jac_inv.T @ self.mass_matrix(q) @ jac_inv
        return inertia_x, jac_inv.T @ h_x_joint - inertia_x @ bias

    def inverse_kinematics_position(self, target: np.ndarray, q_guess: np.ndarray,
                                    target_axis: np.ndarray | None = None,
                                    tol: float = 1e-12, max_iter: int = 200) -> np.ndarray:
        """Damped Newton IK for the tool position (and tool axis for 5 DOF / full rotation for 6 DOF).

        ``target_axis`` is the desired tool z axis (5 DOF) or a 3×3 rotation (6 DOF).
        Raises ``ValueError`` when it does not converge.
        """
        q = np.array(q_guess, dtype=float)
        for _ in range(max_iter):
            p, rotation = self.tool_pose(q)
            jac6 = self.frame_jacobian(q)
            err = [target - p]
            rows = [jac6[:3]]
            if self.task_dim == 5 and target_axis is not None:
                a = rotation[:, 2]
                err.append(rotation[:, :2].T @ np.cross(a, target_axis))
                rows.append(rotation[:, :2].T @ jac6[3:])
            elif self.task_dim == 6 and target_axis is not None:
                err.append(rotation @ pin.log3(rotation.T @ target_axis))
                rows.append(jac6[3:])
            e = np.concatenate(err)
            if np.linalg.norm(e) < tol:
                return q
            jac = np.vstack(rows)
            q = q + np.linalg.lstsq(jac, e, rcond=None)[0]
        raise ValueError(f"inverse kinematics did not converge for target {target}")


ROBOTS: dict[str, RobotSpec] = {
    "puma560_3link": RobotSpec("puma560_3link", n_links=3, task_dim=3),
    "arm5dof": RobotSpec("arm5dof", n_links=5, task_dim=5, tool_length=0.15),
    "puma560": RobotSpec("puma560", n_links=6, task_dim=6, tool_length=0.10),
}


def load_robot(name: str, **params) -> Robot:
    """Build a registered robot (the plant: friction modelled, exact inertia).

    Parameters
    ----------
    name : str
        ``puma560_3link``, ``arm5dof`` or ``puma560``.
    **params
        Overrides of :class:`RobotSpec` fields: ``tool_length`` (m), ``lump_wrist`` (3-link),
        ``coulomb_smoothing`` (rad/s), ``friction`` (False: a frictionless plant), ``torque_limits`` (N m per
        joint, or None for none).
    """
    if name not in ROBOTS:
        raise ValueError(f"unknown robot {name!r}; allowed: {', '.join(ROBOTS)}")
    base = ROBOTS[name]
    unknown = set(params) - {"tool_length", "lump_wrist", "coulomb_smoothing", "friction", "torque_limits"}
    if unknown:
        raise ValueError(f"unknown robot parameter(s) {sorted(unknown)} for {name!r}")
    fields = {**base.__dict__, **params}
    if fields["torque_limits"] is not None:
        fields["torque_limits"] = tuple(float(v) for v in fields["torque_limits"])
    return Robot(RobotSpec(**fields), friction_modelled=bool(fields["friction"]))

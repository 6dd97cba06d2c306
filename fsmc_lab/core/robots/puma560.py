"""PUMA 560 parameters and Pinocchio model building from standard DH.

Parameters are those of Corke & Armstrong-Hélouvry (ICRA 1994) as shipped in the Robotics Toolbox for
Python 1.5.0 (``rtb.models.DH.Puma560``); see docs/robots.md#puma-560-parameters for the table and
docs/robots.md#building-the-model for the mapping steps used here.

Examples
--------
>>> from fsmc_lab.core.robots.puma560 import build_model
>>> model = build_model(3)
>>> model.nq
3
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin


@dataclass(frozen=True)
class DHLink:
    """One standard-DH link: A = Rz(q) Tz(d) Tx(a) Rx(alpha), with its inertial and motor data.

    d, a : float
        DH offsets, m.
    alpha : float
        DH twist, rad.
    mass : float
        Link mass, kg.
    com : tuple
        Centre of mass in DH frame j, m.
    inertia_diag : tuple
        Principal moments (Ixx, Iyy, Izz) about the COM in the axes of DH frame j, kg m².
    motor_inertia : float
        Rotor inertia Jm, kg m² (motor side).
    gear_ratio : float
        G (signed); the link-side rotor inertia is Jm G².
    viscous : float
        Motor-side viscous friction B, N m s/rad.
    coulomb_pos, coulomb_neg : float
        Motor-side Coulomb friction Tc+ (q̇ > 0) and Tc− (q̇ < 0, negative), N m.
    limits_deg : tuple
        Joint limits, degrees.
    """

    d: float
    a: float
    alpha: float
    mass: float
    com: tuple[float, float, float]
    inertia_diag: tuple[float, float, float]
    motor_inertia: float
    gear_ratio: float
    viscous: float
    coulomb_pos: float
    coulomb_neg: float
    limits_deg: tuple[float, float]


PI_2 = np.pi / 2

#: The parameter table of docs/robots.md#puma-560-parameters (all products of inertia are zero).
PUMA560_LINKS: tuple[DHLink, ...] = (
    DHLink(0.67183, 0.0, PI_2, 0.0, (0.0, 0.0, 0.0), (0.0, 0.35, 0.0),
           2e-4, -62.6111, 1.48e-3, 0.395, -0.435, (-160.0, 160.0)),
    DHLink(0.0, 0.4318, 0.0, 17.4, (-0.3638, 0.006, 0.2275), (0.13, 0.524, 0.539),
           2e-4, 107.815, 8.17e-4, 0.126, -0.071, (-45.0, 225.0)),
    DHLink(0.15005, 0.0203, -PI_2, 4.8, (-0.0203, -0.0141, 0.070), (0.066, 0.086, 0.0125),
           2e-4, -53.7063, 1.38e-3, 0.132, -0.105, (-225.0, 45.0)),
    DHLink(0.4318, 0.0, PI_2, 0.82, (0.0, 0.019, 0.0), (1.8e-3, 1.3e-3, 1.8e-3),
           3.3e-5, 76.0364, 7.12e-5, 0.0112, -0.0169, (-110.0, 170.0)),
    DHLink(0.0, 0.0, -PI_2, 0.34, (0.0, 0.0, 0.0), (3e-4, 4e-4, 3e-4),
           3.3e-5, 71.923, 8.26e-5, 0.00926, -0.0145, (-100.0, 100.0)),
    DHLink(0.0, 0.0, 0.0, 0.09, (0.0, 0.0, 0.032), (1.5e-4, 1.5e-4, 4e-5),
           3.3e-5, 76.686, 3.67e-5, 0.00396, -0.0105, (-266.0, 266.0)),
)

#: Peak joint torques of the PUMA 560, link side, N m, joints 1-6: the actuator limits the plant applies
#: (``robot.torque_limits``). Source, honestly: these six numbers are the ones used with Corke's PUMA model
#: throughout the control and time-optimal-trajectory literature and in open-source PUMA models, which
#: attribute them to Armstrong, Khatib & Burdick, "The explicit dynamic model and inertial parameters of the
#: PUMA 560 arm", Proc. IEEE ICRA 1986 (Table 7, maximum torque) or to NASA CR-192756. We did not read
#: either primary source and the Robotics Toolbox for Python 1.5.0 ``Puma560`` carries no torque limits:
#: treat them as the commonly quoted figures, not as a verified Unimation specification.
PUMA560_TORQUE_LIMITS: tuple[float, ...] = (97.6, 186.4, 89.4, 24.2, 20.1, 21.3)

#: Distance from DH frame 3 to the wrist centre along z3 (d4), m.
WRIST_OFFSET = PUMA560_LINKS[3].d


def dh_fixed_transform(link: DHLink) -> pin.SE3:
    """X_j = Tz(d) Tx(a) Rx(alpha): DH frame j expressed in joint j's frame (docs/robots.md#building-the-model)."""
    ca, sa = np.cos(link.alpha), np.sin(link.alpha)
    rotation = np.array([[1.0, 0.0, 0.0], [0.0, ca, -sa], [0.0, sa, ca]])
    return pin.SE3(rotation, np.array([link.a, 0.0, link.d]))


def build_model(
    n_links: int,
    *,
    inertia_scale: np.ndarray | None = None,
    lump_wrist: bool = False,
    links: tuple[DHLink, ...] = PUMA560_LINKS,
) -> pin.Model:
    """Build the Pinocchio model of the first ``n_links`` PUMA 560 links.

    Parameters
    ----------
    n_links : int
        3, 5 or 6 (any 1..6 works).
    inertia_scale : array, optional
        Per-link factor on mass and inertia tensor (the controller's perturbed copy,
        docs/uncertainty.md#mass-and-inertia); rotor inertia is never scaled. One value per built link (``n_links``) or
        per table link; links without a value (the lumped wrist when only ``n_links`` are given) keep factor 1. Default:
        all ones.
    lump_wrist : bool
        Add the mass of the links beyond ``n_links`` as a point mass at the wrist centre (only meaningful
        for ``n_links == 3``; docs/robots.md#puma560_3link).
    links : tuple of DHLink
        Parameter table.
    """
    scale = np.ones(len(links))
    if inertia_scale is not None:
        given = np.asarray(inertia_scale, dtype=float).ravel()
        if len(given) not in (n_links, len(links)):
            raise ValueError(f"inertia_scale needs {n_links} or {len(links)} values, got {len(given)}")
        scale[: len(given)] = given
    model = pin.Model()
    model.name = f"puma560_{n_links}link"
    parent, placement = 0, pin.SE3.Identity()
    armature = np.zeros(n_links)
    for j, link in enumerate(links[:n_links]):
        joint_id = model.addJoint(parent, pin.JointModelRZ(), placement, f"joint{j + 1}")
        lo, hi = np.deg2rad(link.limits_deg)
        model.lowerPositionLimit[j], model.upperPositionLimit[j] = lo, hi
        fixed = dh_fixed_transform(link)
        # docs/robots.md#building-the-model: COM and inertia are given in DH frame j; move them into the joint frame.
        com = fixed.rotation @ np.asarray(link.com) + fixed.translation
        inertia = fixed.rotation @ np.diag(link.inertia_diag) @ fixed.rotation.T
        model.appendBodyToJoint(
            joint_id, pin.Inertia(scale[j] * link.mass, com, scale[j] * inertia), pin.SE3.Identity()
        )
        armature[j] = link.motor_inertia * link.gear_ratio**2
        parent, placement = joint_id, fixed
    if lump_wrist and n_links == 3:
        wrist_mass = sum(link.mass * scale[j] for j, link in enumerate(links) if j >= 3)
        wrist_point = placement.act(np.array([0.0, 0.0, WRIST_OFFSET]))
        model.appendBodyToJoint(parent, pin.Inertia(wrist_mass, wrist_point, np.zeros((3, 3))),
                                pin.SE3.Identity())
    model.armature = armature
    return model

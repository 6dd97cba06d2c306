"""What every task gives the simulator and the controllers (docs/tasks.md).

A task owns the true environment (the plant's contact model), the desired signals, the initial state
and its defaults (robot, integrator step, controller rate, duration). Controllers see only the
:class:`Reference` it fills once per control sample: the task frame R = [n1 n2 n3], the desired tool
position x_pd with its first two derivatives, the desired normal force f_d with ḟ_d, the desired tool
orientation, and what the controller is told about the environment (k̂_e, the nominal surface point).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fsmc_lab.core.schema import MISSING, param

#: Keys of a task's config that its core class does not take: the option, its robot, the sim's steps.
CONFIG_ONLY_KEYS = ("name", "robot", "dt", "control_period")


@dataclass
class TaskConf:
    """Config keys every task has (``conf/task/*.yaml``); each task module extends it with its own. The task's
    core class takes its fields from its schema (:func:`~fsmc_lab.core.schema.core_fields`), all but
    :data:`CONFIG_ONLY_KEYS`."""

    name: str = param(MISSING)
    robot: str = param(MISSING)          # the task's default robot (conf/robot/task_default.yaml)
    dt: float = param(0.0005, "s", "> 0")
    control_period: float = param(0.0005, "s", "> 0")
    duration: float = param(3.0, "s", "> 0")
    ke: float = param(10_000.0, "N/m", "> 0")
    be: float = param(0.0, "N s/m", ">= 0")
    ke_nominal: float | None = param(None, "N/m", "> 0")


class Reference:
    """Desired signals at one control sample, updated in place (no per-sample allocation).

    Attributes
    ----------
    frame : (3, 3) task frame [n1 n2 n3] in world axes; n1 = contact normal into the surface.
    position, velocity, acceleration : (3,) desired tool point x_pd, ẋ_pd, ẍ_pd (world), m.
    force, force_rate : desired normal force f_d (N) and ḟ_d (N/s).
    rotation : (3, 3) desired tool rotation (its z column is the desired tool axis).
    angular_velocity, angular_acceleration : (3,) desired ω, ω̇ (world), rad/s, rad/s².
    ke_nominal : the controller's stiffness k̂_e, N/m.
    surface_point : (3,) a point of the nominal undeformed surface (world).
    lap, phase : lap index (0-based) and phase in [0, 1) of the periodic path.
    """

    def __init__(self) -> None:
        self.frame = np.eye(3)
        self.position = np.zeros(3)
        self.velocity = np.zeros(3)
        self.acceleration = np.zeros(3)
        self.force = 0.0
        self.force_rate = 0.0
        self.rotation = np.eye(3)
        self.angular_velocity = np.zeros(3)
        self.angular_acceleration = np.zeros(3)
        self.ke_nominal = 1.0
        self.surface_point = np.zeros(3)
        self.lap = 0
        self.phase = 0.0


def told_stiffness(ke: float, ke_nominal: float | None, uncertainty=None) -> float:
    """The k̂_e a controller is told: the task's nominal value (the truth when None) times the
    uncertainty's ``ke_scale`` (docs/uncertainty.md#stiffness-and-surface)."""
    ke_hat = ke if ke_nominal is None else ke_nominal
    return ke_hat * (uncertainty.ke_scale if uncertainty is not None else 1.0)


def told_surface_offset(uncertainty=None) -> float:
    """The error of the nominal surface location along n1 the controller is told, m
    (docs/uncertainty.md#stiffness-and-surface)."""
    return uncertainty.surface_offset if uncertainty is not None else 0.0


def cycloid(tau: float) -> tuple[float, float, float]:
    """Cycloidal rest-to-rest profile s(τ) = τ − sin(2πτ)/2π on [0, 1] and its τ-derivatives."""
    if tau <= 0.0:
        return 0.0, 0.0, 0.0
    if tau >= 1.0:
        return 1.0, 0.0, 0.0
    w = 2.0 * math.pi
    return tau - math.sin(w * tau) / w, 1.0 - math.cos(w * tau), w * math.sin(w * tau)


def force_ramp_hold_release(t: float, peak: float, rise: float, release_start: float,
                            release: float) -> tuple[float, float, float]:
    """f_d, ḟ_d, f̈_d for 0 → peak (cycloid over [0, rise]), hold, peak → 0 over [release_start, +release]."""
    if t < rise:
        s, ds, dds = cycloid(t / rise)
        return peak * s, peak * ds / rise, peak * dds / rise**2
    if t < release_start:
        return peak, 0.0, 0.0
    s, ds, dds = cycloid((t - release_start) / release)
    return peak * (1.0 - s), -peak * ds / release, -peak * dds / release**2

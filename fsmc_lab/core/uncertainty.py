"""Uncertainty: how the controller's model and sensors differ from the plant (docs/uncertainty.md).

The plant always uses the true parameters. This module draws, from one recorded seed, the controller's
per-link mass/inertia factors, the force-sensor noise stream and the joint torque disturbance phases.
Draw order is fixed (inertia factors for all six PUMA links first), so the same seed gives the same
perturbation pattern on every robot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from fsmc_lab.core.contact import ForceSensor

N_PUMA_LINKS = 6


@dataclass
class Uncertainty:
    """Plant/controller mismatch.

    name : str
        Preset name (for the record).
    scale : float
        Amplitude of the relative mass/inertia error: factor (1 + scale·ε) per link (M99: 0.3).
    pattern : str
        ``random`` (ε uniform in [−1, 1] from ``seed``) or ``fixed`` (ε = ``fixed_pattern``).
    fixed_pattern : list of float
        ε per link for ``pattern = fixed`` (six values; default all +1).
    seed : int
        Seed of every random draw of the run.
    friction_modelled : bool
        Whether the controller's model includes the joint friction (the plant always has it).
    ke_scale : float
        Controller's stiffness estimate k̂_e = ke_scale · k_e.
    surface_offset : float
        Error of the controller's nominal surface location along n1, m.
    sensor_noise : float
        Force-sensor white noise σ per axis, N.
    sensor_bias : list of float
        Force-sensor bias (3), N.
    sensor_delay : int
        Force-sensor delay, control samples.
    sensor_filter : float
        Force-sensor first-order filter time constant, s.
    disturbance_amplitude : float
        Joint torque disturbance amplitude, N m (sinusoids with seeded phases).
    disturbance_frequency : float
        Its frequency, Hz.
    """

    name: str = "none"
    scale: float = 0.0
    pattern: str = "random"
    fixed_pattern: list = field(default_factory=lambda: [1.0] * N_PUMA_LINKS)
    seed: int = 0
    friction_modelled: bool = False
    ke_scale: float = 1.0
    surface_offset: float = 0.0
    sensor_noise: float = 0.0
    sensor_bias: list = field(default_factory=lambda: [0.0, 0.0, 0.0])
    sensor_delay: int = 0
    sensor_filter: float = 0.0
    disturbance_amplitude: float = 0.0
    disturbance_frequency: float = 1.0

    def __post_init__(self) -> None:
        if self.pattern not in ("random", "fixed"):
            raise ValueError(f"uncertainty.pattern must be 'random' or 'fixed', got {self.pattern!r}")
        if not 0.0 <= self.scale < 1.0:
            raise ValueError(f"uncertainty.scale must be in [0, 1), got {self.scale}")
        if self.ke_scale <= 0:
            raise ValueError("uncertainty.ke_scale must be > 0")
        if len(self.fixed_pattern) != N_PUMA_LINKS:
            raise ValueError("uncertainty.fixed_pattern needs one value per PUMA link (6)")
        seeds = np.random.SeedSequence(self.seed).spawn(3)
        self._rng_model, self._rng_sensor, self._rng_disturbance = (np.random.default_rng(s) for s in seeds)
        if self.pattern == "random":
            self.epsilon = self._rng_model.uniform(-1.0, 1.0, N_PUMA_LINKS)
        else:
            self.epsilon = np.asarray(self.fixed_pattern, dtype=float)
        self.disturbance_phases = self._rng_disturbance.uniform(0.0, 2 * math.pi, N_PUMA_LINKS)

    def inertia_scale(self, n_links: int) -> np.ndarray:
        """Controller-model factor on each link's mass and inertia tensor."""
        return 1.0 + self.scale * self.epsilon[:n_links]

    def force_sensor(self) -> ForceSensor:
        return ForceSensor(self.sensor_noise, self.sensor_bias, self.sensor_delay, self.sensor_filter,
                           rng=self._rng_sensor)

    def torque_disturbance(self, t: float, n: int) -> np.ndarray | None:
        """Joint torque disturbance at time t (None when there is none)."""
        if self.disturbance_amplitude == 0.0:
            return None
        omega = 2 * math.pi * self.disturbance_frequency
        return self.disturbance_amplitude * np.sin(omega * t + self.disturbance_phases[:n])

    def record(self) -> dict:
        """What was drawn, for the run's provenance."""
        return {"seed": self.seed, "epsilon": self.epsilon.tolist(),
                "disturbance_phases": self.disturbance_phases.tolist()}


PRESETS: dict[str, dict] = {
    "none": {},
    "mass30": {"scale": 0.3},
    "exact": {"friction_modelled": True},
    "stiffness": {"ke_scale": 0.5},
    "surface": {"surface_offset": 0.005},
    "sensor": {"sensor_noise": 0.1},
    "disturbance": {"disturbance_amplitude": 1.0},
}


def make_uncertainty(preset: str = "none", **overrides) -> Uncertainty:
    """An :class:`Uncertainty` from a preset name plus field overrides."""
    if preset not in PRESETS:
        raise ValueError(f"unknown uncertainty {preset!r}; allowed: {', '.join(PRESETS)}")
    return Uncertainty(name=preset, **{**PRESETS[preset], **overrides})

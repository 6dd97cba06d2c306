"""Controllers (SPEC §6): one module per family, one small protocol (:mod:`.base`).

:func:`make_controller` builds the controller's nominal model from the plant and the uncertainty
(perturbed masses and inertias, friction modelled or not) and then the controller on it.
"""

from __future__ import annotations

import numpy as np

from fsmc_lab.controllers.base import Controller, TaskSpaceModel
from fsmc_lab.controllers.sliding_mode import (
    SlidingModeController,
    SlidingModeGains,
    design_gains,
    make_switching_law,
)

#: M99 §5 printed gains for the three position axes (task frame: normal, then tangential).
M99_GAINS = {
    "lam": [50.0, 50.0, 50.0],
    "phi": [0.005, 0.005, 0.005],
    "k": [22.67, 25.21, 28.32],
    "g": [0.485, 0.439, 0.389],
}
#: Orientation axes (5/6-DOF robots): our choice, within the sampling limit at 2 kHz (SPEC §6).
ROTATION_GAINS = {"lam": 50.0, "phi": 0.05, "k": 50.0, "g": 0.5}

FSMC1_DEFAULT = {"cores": [-1.0, -0.6, -0.3, 0.0, 0.3, 0.6, 1.0],
                 "outputs": [-1.0, -2 / 3, -1 / 3, 0.0, 1 / 3, 2 / 3, 1.0]}

#: SPEC §6.3 reconstruction of M99 Table 2: rows d = Z, S, M, P; columns s_p = NH … PH.
FSMC2_OUTPUT_SETS = {"NB": -1.0, "NM": -5 / 7, "NS": -3 / 7, "Zn": -1 / 7,
                     "Zp": 1 / 7, "PS": 3 / 7, "PM": 5 / 7, "PB": 1.0}
FSMC2_TABLE = [
    ["PB", "PM", "PS", "Zp", "Zn", "NS", "NM", "NB"],
    ["PB", "PB", "PM", "PS", "NS", "NM", "NB", "NB"],
    ["PB", "PB", "PB", "PM", "NM", "NB", "NB", "NB"],
    ["PB", "PB", "PB", "PB", "NB", "NB", "NB", "NB"],
]
FSMC2_DEFAULT = {
    "cores_sp": np.linspace(-np.sqrt(2), np.sqrt(2), 8).tolist(),
    "cores_d": [0.0, 0.2, 0.5, float(np.sqrt(2))],
    "table": FSMC2_TABLE,
    "output_sets": FSMC2_OUTPUT_SETS,
    "d_gain": 1.0,
}

CONTROLLERS = ("smc", "fsmc1", "fsmc2")


def _axis_gains(m: int, position: dict, rotation: dict) -> dict:
    gains = {}
    for key in ("lam", "phi", "k", "g"):
        pos = np.broadcast_to(np.asarray(position[key], dtype=float), (3,))
        gains[key] = np.concatenate([pos, np.full(m - 3, float(rotation[key]))])
    return gains


def resolve_table(table, output_sets) -> np.ndarray:
    """Rule table of labels (or numbers) → numeric consequents."""
    return np.array([[output_sets[c] if isinstance(c, str) else float(c) for c in row] for row in table])


def nominal_model(robot, uncertainty):
    """The controller's copy of the plant (SPEC §5)."""
    return robot.perturbed(uncertainty.inertia_scale(robot.n),
                           friction_modelled=uncertainty.friction_modelled)


def make_controller(name: str, robot, uncertainty, task=None, control_period: float = 0.5e-3,
                    **params) -> Controller:
    """Build controller ``name`` on the nominal model derived from ``robot`` and ``uncertainty``.

    Parameters (sliding-mode family)
    --------------------------------
    gains : ``paper`` (M99 printed G, K) or ``design`` (eqs. 22–25 along ``task``'s path).
    lam, phi, k, g : per position axis (3 values or a scalar).  eta : design margin η, m/s².
    rotation : dict of lam, phi, k, g for orientation axes.
    fsmc1: cores, outputs.  fsmc2: cores_sp, cores_d, table, output_sets, d_gain.
    """
    nominal = nominal_model(robot, uncertainty)
    if name not in CONTROLLERS:
        raise ValueError(f"unknown controller {name!r}; allowed: {', '.join(CONTROLLERS)}")
    params = dict(params)
    gains_mode = params.pop("gains", "paper")
    position = {key: params.pop(key, M99_GAINS[key]) for key in ("lam", "phi", "k", "g")}
    rotation = {**ROTATION_GAINS, **params.pop("rotation", {})}
    eta = params.pop("eta", 0.1)
    defaults = {"fsmc1": FSMC1_DEFAULT, "fsmc2": FSMC2_DEFAULT}.get(name, {})
    law_params = {**defaults, **params}
    unknown = set(law_params) - set(defaults)
    if unknown:
        raise ValueError(f"unknown parameter(s) {sorted(unknown)} for controller {name!r}")
    if name == "fsmc2":
        law_params["table"] = resolve_table(law_params["table"], law_params.pop("output_sets"))
    law = make_switching_law(name, **law_params)
    m = robot.task_dim
    gains = _axis_gains(m, position, rotation)
    if gains_mode == "design":
        if task is None:
            raise ValueError("controller.gains=design needs the task (its path)")
        designed, found = design_gains(robot, nominal, task, gains["lam"], gains["phi"], eta,
                                       control_period, law.slope_at_origin)
        controller = SlidingModeController(nominal, designed, law)
        controller.design_report = found
        return controller
    if gains_mode != "paper":
        raise ValueError(f"controller.gains must be 'paper' or 'design', got {gains_mode!r}")
    return SlidingModeController(nominal, SlidingModeGains(**gains), law)


__all__ = ["CONTROLLERS", "Controller", "SlidingModeController", "SlidingModeGains", "TaskSpaceModel",
           "make_controller", "nominal_model"]

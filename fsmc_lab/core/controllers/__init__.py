"""Controllers (docs/controllers.md#common-form): one module per family, one small protocol (:mod:`.base`).

:func:`make_controller` builds the controller's nominal model from the plant and the uncertainty
(perturbed masses and inertias, friction modelled or not) and then the controller on it, through the
registry :data:`BUILDERS` (name → ``builder(name, plant, nominal, task, control_period, params)``).
"""

from __future__ import annotations

from fsmc_lab.core.controllers.afcf import AfcfConf, build_afcf
from fsmc_lab.core.controllers.afhc import AfhcConf, build_afhc
from fsmc_lab.core.controllers.base import Controller, TaskSpaceModel
from fsmc_lab.core.controllers.baselines import HybridPiConf, ImpedanceConf, build_baseline
from fsmc_lab.core.controllers.fsmhic import FsmhicConf, build_fsmhic
from fsmc_lab.core.controllers.sliding_mode import (
    SlidingModeConf,
    SlidingModeController,
    SlidingModeGains,
    build_sliding_mode,
)

BUILDERS = {
    "smc": build_sliding_mode,
    "fsmc1": build_sliding_mode,
    "fsmc2": build_sliding_mode,
    "fsmc2_literal": build_sliding_mode,
    "afhc": build_afhc,
}
BUILDERS["fsmhic"] = build_fsmhic
BUILDERS["hybrid_pi"] = BUILDERS["impedance"] = build_baseline
BUILDERS["afcf"] = build_afcf

CONTROLLERS = tuple(BUILDERS)

#: Controller name → its config schema, a dataclass declared next to the builder (:mod:`fsmc_lab.core.schema`);
#: ``fsmc_lab.config.build`` stores each in Hydra's ConfigStore as ``schema_name(cls)``, the name that
#: ``conf/controller/NAME.yaml`` lists first in its defaults.
SCHEMAS = {"smc": SlidingModeConf, "fsmc1": SlidingModeConf, "fsmc2": SlidingModeConf,
           "fsmc2_literal": SlidingModeConf, "afhc": AfhcConf,
           "afcf": AfcfConf, "fsmhic": FsmhicConf, "hybrid_pi": HybridPiConf, "impedance": ImpedanceConf}


def nominal_model(robot, uncertainty):
    """The controller's copy of the plant (docs/uncertainty.md#mass-and-inertia)."""
    return robot.perturbed(uncertainty.inertia_scale(robot.n),
                           friction_modelled=uncertainty.friction_modelled)


def make_controller(name: str, robot, uncertainty, task=None, control_period: float = 0.5e-3,
                    **params) -> Controller:
    """Build controller ``name`` on the nominal model derived from ``robot`` (the plant) and ``uncertainty``.

    ``params`` are the controller's config keys (see each builder's docstring).
    """
    if name not in BUILDERS:
        raise ValueError(f"unknown controller {name!r}; allowed: {', '.join(BUILDERS)}")
    nominal = nominal_model(robot, uncertainty)
    return BUILDERS[name](name, robot, nominal, task, control_period, dict(params))


__all__ = ["BUILDERS", "CONTROLLERS", "SCHEMAS", "Controller", "SlidingModeController", "SlidingModeGains",
           "TaskSpaceModel", "make_controller", "nominal_model"]

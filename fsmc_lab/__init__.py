"""fsmc-lab: force/position control of robot manipulators with fuzzy sliding mode and adaptive fuzzy
control — the simulation core (robots, contact, tasks, controllers, RK4 simulator, metrics).

>>> from fsmc_lab import simulate, SimConfig
"""

__version__ = "0.1.0"
__all__ = ["Result", "SimConfig", "simulate", "__version__"]


def __getattr__(name: str):
    # The simulator (numpy, pandas, Pinocchio) loads on first use, not with the package: `fsmc-lab --help`
    # imports fsmc_lab.cli.commands, and so this file, without needing any of it.
    if name in ("Result", "SimConfig", "simulate"):
        from fsmc_lab.core import sim

        return getattr(sim, name)
    raise AttributeError(f"module 'fsmc_lab' has no attribute {name!r}")

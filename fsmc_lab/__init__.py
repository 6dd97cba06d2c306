"""fsmc-lab: force/position control of robot manipulators with fuzzy sliding mode and adaptive fuzzy
control — the simulation core (robots, contact, tasks, controllers, RK4 simulator, metrics).

>>> from fsmc_lab import simulate, SimConfig
"""

from fsmc_lab.sim import Result, SimConfig, simulate

__version__ = "0.1.0"
__all__ = ["Result", "SimConfig", "simulate", "__version__"]

"""The simulation core — robots, contact, tasks, fuzzy systems, controllers, uncertainty, the RK4 simulator
and the metrics. It may import numpy, Pinocchio, pandas, :mod:`fsmc_lab.kernels` and
:mod:`fsmc_lab.locations`; never Hydra, typer, rerun or an outer layer, and it reads or writes no file."""

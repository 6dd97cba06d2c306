"""Configs to core objects: Hydra's structured configs and their checks (:mod:`~fsmc_lab.config.build`). It
may import :mod:`fsmc_lab.core` and the libraries of configuration (Hydra, OmegaConf), nothing above."""

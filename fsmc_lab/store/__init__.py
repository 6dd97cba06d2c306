"""The run store — a run directory's files (provenance, results, recording), the catalog of runs, their tags
and their differences. It may import :mod:`fsmc_lab.config` and :mod:`fsmc_lab.core`, nothing above."""

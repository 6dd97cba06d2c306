"""The command line (:mod:`~fsmc_lab.cli.commands`) and the rerun viewer it opens: the top layer, it may
import every other layer."""

"""``python -m fsmc_lab.cli``: the ``fsmc-lab`` program."""

from fsmc_lab.cli.process import entry

entry()

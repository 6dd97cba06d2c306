"""The wheel carries the top-level ``conf/`` and ``experiments/`` inside the package, as ``fsmc_lab/conf/`` and
``fsmc_lab/conf/experiment/`` (where :mod:`fsmc_lab.locations` looks first). Everything else is in
pyproject.toml."""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent


class BuildWithConfigs(build_py):
    def run(self):
        super().run()
        if self.editable_mode:  # an editable install reads conf/ and experiments/ in place
            return
        target = Path(self.build_lib) / "fsmc_lab" / "conf"
        shutil.rmtree(target, ignore_errors=True)
        shutil.copytree(ROOT / "conf", target, symlinks=False,
                        ignore=shutil.ignore_patterns("experiment", "__pycache__"))
        shutil.copytree(ROOT / "experiments", target / "experiment", ignore=shutil.ignore_patterns("__pycache__"))


setup(cmdclass={"build_py": BuildWithConfigs})

"""Where the project's files are: the config tree, the experiments, the checkout's root (standard library only;
every layer may import it).

A source checkout keeps ``conf/`` and ``experiments/`` at its top level, beside ``fsmc_lab/``; the wheel carries
both inside the package, as ``conf/`` and ``experiments/`` (``setup.py``). In the
checkout ``conf/experiment`` is a link to ``../experiments``, so Hydra finds the experiment group in both.
"""

from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
#: The checkout's root (holds pyproject.toml, reports/, multirun/); for a wheel, the site-packages directory.
PROJECT_ROOT = PACKAGE_DIR.parent

if (PACKAGE_DIR / "conf").is_dir():  # an installed wheel
    CONF_DIR = PACKAGE_DIR / "conf"
    EXPERIMENTS_DIR = CONF_DIR / "experiment"
else:  # a source checkout (editable install)
    CONF_DIR = PROJECT_ROOT / "conf"
    EXPERIMENTS_DIR = PROJECT_ROOT / "experiments"

GAINS_DIR = CONF_DIR / "gains"
REPORTS_DIR = PROJECT_ROOT / "reports"

"""Compiled kernels of the fast backend (numba, ``@njit(cache=True)``): the hot path of :func:`fsmc_lab.core.sim.simulate`.

Everything the RK4 loop does per stage and per control sample that is not a Pinocchio call, one module per
topic, each kernel beside the name of the readable Python it reproduces (the reference, run by
``sim.backend=python``):

- :mod:`~fsmc_lab.kernels.contact`: penetration and penalty force with Coulomb friction of every surface
  (plane, rotated plane, elliptic cylinder with its closest point) — :mod:`fsmc_lab.core.contact`;
- :mod:`~fsmc_lab.kernels.friction`: joint friction — :meth:`fsmc_lab.core.robots.robot.Robot.friction_torque`;
- :mod:`~fsmc_lab.kernels.dynamics`: ABA, RNEA, CRBA, the tool Jacobian and its classical acceleration of a
  serial revolute chain — ``pinocchio.aba``, ``rnea``, ``crba``, ``computeFrameJacobian``,
  ``getFrameClassicalAcceleration``;
- :mod:`~fsmc_lab.kernels.plant`: torque sum, RK4 stage arithmetic and the whole RK4 step of the plant in one
  call — :class:`fsmc_lab.core.sim.Plant`, :func:`fsmc_lab.core.sim.rk4_step`;
- :mod:`~fsmc_lab.kernels.task_space`: the nominal model's task coordinates (position, tilt, rotation vector)
  and torque map every task-space law shares — :class:`fsmc_lab.core.controllers.base.TaskSpaceModel`;
- :mod:`~fsmc_lab.kernels.laws`: the sliding-mode family's law per sample (smc, fsmc1, fsmc2) on every robot —
  :mod:`fsmc_lab.core.controllers.sliding_mode`, :mod:`fsmc_lab.core.fuzzy`;
- :mod:`~fsmc_lab.kernels.baselines`: the ``hybrid_pi`` and ``impedance`` laws per sample —
  :mod:`fsmc_lab.core.controllers.baselines`;
- :mod:`~fsmc_lab.kernels.adaptive`: the decentralized adaptive fuzzy compensator and the afhc / afcf laws per
  sample — :mod:`fsmc_lab.core.controllers.fuzzy_compensator`, :mod:`fsmc_lab.core.controllers.afhc`,
  :mod:`fsmc_lab.core.controllers.afcf`;
- :mod:`~fsmc_lab.kernels.references`: every task's reference per sample (plane, circle, tilted plane, the
  ellipse's contour tracking) — the tasks' ``update_reference`` (:mod:`fsmc_lab.core.tasks`).

Importing this package imports numba (≈ 0.2 s), so the simulator imports it only when the fast backend runs.
The compiled code is cached per CPU in a user cache directory, never in the checkout: ``NUMBA_CACHE_DIR``
if set, else ``$XDG_CACHE_HOME/fsmc-lab/numba`` (``~/.cache/fsmc-lab/numba``). It is set here, before
numba is imported. Inside it the kernels are filed under the hash of this package's sources
(:class:`SourceHashLocator`), not under their path as numba files them: a second checkout, a wheel install or
a CI clone of the same sources loads what the first one compiled, and a change to any kernel file (whose
kernels the others inline) compiles them all again. ``fsmc-lab warmup`` (:func:`fsmc_lab.core.warmup.run_all`) fills it once.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import sys
from pathlib import Path

KERNELS_DIR = Path(__file__).resolve().parent


def cache_dir() -> Path:
    """Where numba keeps the compiled kernels (``NUMBA_CACHE_DIR``, else the user cache directory)."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "fsmc-lab" / "numba"


# Before numba's first import: it reads NUMBA_CACHE_DIR once.
os.environ.setdefault("NUMBA_CACHE_DIR", str(cache_dir()))


@contextlib.contextmanager
def _scipy_blas_absent():
    """numba's SciPy BLAS probe answered "absent" while the block runs.

    ``numba.np.arraymath`` runs ``import scipy.linalg.cython_blas`` when it is first imported, to offer
    ``np.dot`` and ``np.linalg`` in compiled code: with SciPy installed (optuna needs it) that imports
    scipy.linalg, ≈ 0.14 s. No kernel here calls BLAS or ``np.linalg`` in compiled code (the solves and
    eigenvalues are hand loops), so compilation runs without it; SciPy stays importable afterwards.
    """
    name = "scipy.linalg.cython_blas"
    if name in sys.modules or "numba.np.arraymath" in sys.modules:
        yield
        return
    sys.modules[name] = None  # type: ignore[assignment]  # an import of it raises ImportError
    try:
        yield
    finally:
        del sys.modules[name]


def _load_cached_kernels_without_registries() -> None:
    """Load cached kernels without first installing numba's implementation registries.

    numba refreshes its typing and target contexts before it loads a cached overload: that imports every
    implementation module (array math, linalg, random, unicode, …) and installs ≈ 2 300 registrations, ≈ 0.2 s
    of every fast run's start, all of it needed only to *compile*. Rebuilding cached machine code needs the
    code generator and the runtime (NRT), not the registries, so a cache load initializes the runtime only;
    a compilation (a cache miss) still refreshes both contexts itself (``numba.core.compiler.compile_extra``),
    with the BLAS probe skipped. numba is pinned to 0.68 (``pyproject.toml``) for these two internals;
    ``tests/test_kernels.py`` checks that a run loads its kernels this way and matches the Python backend.
    """
    from numba.core import caching, cpu
    from numba.core.runtime import rtsys

    def load_overload(self, sig, target_context):
        rtsys.initialize(target_context)
        with self._guard_against_spurious_io_errors():
            return self._load_overload(sig, target_context)

    install_registries = cpu.CPUContext.load_additional_registries

    def load_additional_registries(self):
        with _scipy_blas_absent():
            install_registries(self)

    caching.Cache.load_overload = load_overload
    cpu.CPUContext.load_additional_registries = load_additional_registries


_load_cached_kernels_without_registries()


def sources_hash() -> str:
    """sha256 of every kernel source file (names and contents) of this package, hex."""
    digest = hashlib.sha256()
    for path in sorted(KERNELS_DIR.glob("*.py")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def _install_source_hash_locator() -> None:
    """Put :class:`SourceHashLocator` first among numba's cache locators (for this package's kernels only)."""
    from numba.core import caching

    class SourceHashLocator(caching.UserProvidedCacheLocator):
        """numba's user-directory locator with the directory named by :func:`sources_hash` instead of by the
        source directory's path; numba still checks each file's content (its source stamp) and the CPU."""

        def __init__(self, py_func, py_file):
            super().__init__(py_func, py_file)
            self._cache_path = os.path.join(caching.config.CACHE_DIR, f"kernels-{_SOURCES_HASH[:20]}")

        @classmethod
        def from_function(cls, py_func, py_file):
            if Path(py_file).resolve().parent != KERNELS_DIR:
                return None
            return super().from_function(py_func, py_file)

    if not any(c.__name__ == "SourceHashLocator" for c in caching.CacheImpl._locator_classes):
        caching.CacheImpl._locator_classes.insert(0, SourceHashLocator)


_SOURCES_HASH = sources_hash()
_install_source_hash_locator()

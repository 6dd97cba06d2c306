"""What ``fsmc-lab warmup`` prepares once per installed version: the compiled kernels (:mod:`fsmc_lab.core.warmup`) and
the package's bytecode."""

from __future__ import annotations


def write_bytecode() -> bool:
    """Byte-compile fsmc-lab and its Hydra plugins where their ``__pycache__`` lacks a current file.

    Returns whether every file compiled (False where the installation is read-only: Python then compiles in
    memory, as before)."""
    import compileall

    from fsmc_lab.locations import PACKAGE_DIR, PROJECT_ROOT

    folders = [PACKAGE_DIR, *(p for p in (PROJECT_ROOT / "hydra_plugins").glob("fsmc_lab_*") if p.is_dir())]
    try:
        return all(compileall.compile_dir(str(folder), quiet=2) for folder in folders)
    except OSError:  # pragma: no cover - a read-only installation
        return False


def kernels_cached() -> bool:
    """Whether compiled kernels of these sources are cached (else the first run compiles them, ≈ 1 min): numba's
    directory of :func:`fsmc_lab.kernels.sources_hash` (the locator's name for it) holds an index."""
    import os
    from pathlib import Path

    from fsmc_lab import kernels

    folder = Path(os.environ.get("NUMBA_CACHE_DIR") or kernels.cache_dir()) / f"kernels-{kernels.sources_hash()[:20]}"
    return folder.is_dir() and any(folder.glob("*.nbi"))

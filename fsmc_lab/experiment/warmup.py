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

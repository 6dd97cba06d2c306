"""Run directories: provenance, results, and the rule that ``metrics.json`` is written last.

Besides Hydra's ``.hydra/``, a run directory holds ``run.json`` (provenance, written first),
``timeseries.parquet``, ``recording.rrd`` and finally ``metrics.json``, written atomically (temporary
file + rename). A run directory without ``metrics.json`` is incomplete.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path

import numpy as np

PACKAGES = ("fsmc-lab", "numpy", "pin", "pandas", "pyarrow", "hydra-core", "omegaconf", "rerun-sdk", "typer",
            "hydra-joblib-launcher", "matplotlib")
PROJECT_ROOT = Path(__file__).resolve().parents[1]

METRICS_FILE = "metrics.json"
RUN_FILE = "run.json"
TIMESERIES_FILE = "timeseries.parquet"
RECORDING_FILE = "recording.rrd"


def git_state(root: Path = PROJECT_ROOT) -> dict:
    """Commit, dirty flag and a hash of the uncommitted diff of the project's checkout."""
    def git(*args: str) -> str:
        return subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True,
                              check=True).stdout
    try:
        commit = git("rev-parse", "HEAD").strip()
        diff = git("diff", "HEAD")
        status = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.CalledProcessError):
        return {"commit": None, "dirty": None, "diff_sha256": None}
    return {"commit": commit, "dirty": bool(status.strip()),
            "diff_sha256": hashlib.sha256(diff.encode()).hexdigest() if diff else None}


def package_versions() -> dict:
    versions = {}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def provenance(seed: int, overrides: list[str], extra: dict | None = None) -> dict:
    """Everything needed to say where a result came from."""
    command = os.environ.get("FSMC_LAB_COMMAND")
    return {
        "git": git_state(),
        "python": sys.version,
        "packages": package_versions(),
        "platform": platform.platform(),
        "machine": platform.machine(),
        "seed": seed,
        "overrides": list(overrides),
        "command": json.loads(command) if command else sys.argv,
        "started": datetime.now(timezone.utc).isoformat(),
        **(extra or {}),
    }


def _clean(value):
    """JSON-safe: numpy scalars/arrays to Python, NaN/inf to None."""
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, np.ndarray):
        return _clean(value.tolist())
    if isinstance(value, (np.floating, float)):
        value = float(value)
        return value if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    return value


def write_json_atomic(path: Path, data: dict) -> None:
    """Write JSON to a temporary file in the same directory, fsync, then rename over ``path``."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as handle:
            json.dump(_clean(data), handle, indent=2, sort_keys=True)
            handle.write("\n")
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, 0o644)  # mkstemp makes it private; run files are meant to be shared
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_run_start(run_dir: Path, info: dict) -> None:
    write_json_atomic(Path(run_dir) / RUN_FILE, info)


def write_results(run_dir: Path, result, *, recording=None) -> dict:
    """Time series, recording (``recording(path)`` callback, optional), then metrics.json last."""
    run_dir = Path(run_dir)
    result.timeseries.to_parquet(run_dir / TIMESERIES_FILE, index=False)
    if recording is not None:
        recording(run_dir / RECORDING_FILE)
    metrics = {**result.metrics, "status": result.status, "diverged_at": result.diverged_at,
               "reason": result.reason, "warnings": list(result.warnings)}
    write_json_atomic(run_dir / METRICS_FILE, metrics)
    return metrics


def is_complete(run_dir: Path) -> bool:
    return (Path(run_dir) / METRICS_FILE).is_file()


def read_metrics(run_dir: Path) -> dict:
    return json.loads((Path(run_dir) / METRICS_FILE).read_text())

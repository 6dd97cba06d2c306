"""Run directories: provenance, results, and the rule that ``metrics.json`` is written last.

Besides Hydra's ``.hydra/``, a run directory holds ``run.json`` (provenance, written first) with
``packages.txt`` (every installed distribution, ``name==version``) and, when the checkout has
uncommitted changes, ``diff.patch`` (``git diff HEAD --binary``: ``git apply`` on the recorded commit
gives back the code that ran), then ``timeseries.parquet``, ``recording.rrd`` and finally
``metrics.json``, written atomically (temporary file + rename). A run directory without
``metrics.json`` is incomplete.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import math
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from collections.abc import Mapping
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path

import numpy as np

from fsmc_lab.locations import PROJECT_ROOT  # noqa: E402

METRICS_FILE = "metrics.json"
RUN_FILE = "run.json"
TIMESERIES_FILE = "timeseries.parquet"
#: A Monte Carlo run's table, one row per draw (``draws`` > 1; :func:`fsmc_lab.core.metrics.draw_table`).
DRAWS_FILE = "draws.parquet"
RECORDING_FILE = "recording.rrd"
DIFF_FILE = "diff.patch"
PACKAGES_FILE = "packages.txt"
#: Most untracked file names recorded in run.json (they are not in diff.patch).
MAX_UNTRACKED = 200


def _git(root: Path, *args: str) -> bytes:
    return subprocess.run(["git", "-C", str(root), *args], capture_output=True, check=True).stdout


def git_diff(root: Path = PROJECT_ROOT) -> bytes | None:
    """The uncommitted changes to tracked files (``git diff HEAD --binary``); None outside a checkout."""
    try:
        return _git(root, "diff", "HEAD", "--binary")
    except (OSError, subprocess.CalledProcessError):
        return None


def git_state(root: Path = PROJECT_ROOT) -> dict:
    """Commit, dirty flag, hash of the uncommitted diff and the untracked files of the project's checkout."""
    return git_snapshot(root)[0]


def git_snapshot(root: Path = PROJECT_ROOT) -> tuple[dict, bytes | None]:
    """:func:`git_state` and the diff it hashed (``git diff HEAD --binary``; None outside a checkout)."""
    try:
        commit = _git(root, "rev-parse", "HEAD").decode().strip()
        diff = _git(root, "diff", "HEAD", "--binary")
        status = _git(root, "status", "--porcelain", "--untracked-files=normal").decode(errors="replace")
    except (OSError, subprocess.CalledProcessError):
        return {"commit": None, "dirty": None, "diff_sha256": None, "untracked": []}, None
    lines = status.splitlines()
    untracked = [line[3:] for line in lines if line.startswith("?? ")]
    return {"commit": commit, "dirty": any(not line.startswith("?? ") for line in lines),
            "diff_sha256": hashlib.sha256(diff).hexdigest() if diff else None,
            "untracked": untracked[:MAX_UNTRACKED]}, diff


def _canonical(name: str) -> str:
    """PEP 503 normalized distribution name (``Hydra_Core`` → ``hydra-core``)."""
    return re.sub(r"[-_.]+", "-", name).lower()


def environment_packages() -> dict[str, str]:
    """Every distribution importlib.metadata finds, ``{canonical name: version}``, sorted by name.

    Name and version come from the ``NAME-VERSION.dist-info`` directory name where it has both (a
    directory listing: under a millisecond for ~150 packages, against ~50 ms for parsing every
    METADATA file); otherwise from the metadata. The first of two same-named distributions wins, as
    for imports.
    """
    found: dict[str, str] = {}
    for dist in metadata.distributions():
        path = getattr(dist, "_path", None)
        match = re.fullmatch(r"(.+?)-([^-]+)\.dist-info", path.name) if isinstance(path, Path) else None
        name, version = match.groups() if match else (dist.metadata["Name"], dist.version)
        if name:
            found.setdefault(_canonical(name), version)
    return dict(sorted(found.items()))


def package_versions(packages: dict[str, str] | None = None) -> dict:
    """Versions of fsmc-lab and of the requirements it declares (extras included), from ``packages``."""
    packages = environment_packages() if packages is None else packages
    names = ["fsmc-lab"]
    try:
        for requirement in metadata.requires("fsmc-lab") or []:
            names.append(_canonical(re.match(r"[A-Za-z0-9][A-Za-z0-9._-]*", requirement).group(0)))
    except metadata.PackageNotFoundError:
        pass
    return {name: packages.get(name) for name in dict.fromkeys(names)}


def packages_text(packages: dict[str, str]) -> str:
    """``name==version`` lines (pip's requirements format)."""
    return "".join(f"{name}=={version}\n" for name, version in packages.items())


def read_packages_text(text: str) -> dict[str, str]:
    name_versions = (line.split("==", 1) for line in text.splitlines() if "==" in line)
    return {name.strip(): version.strip() for name, version in name_versions}


def blas_kernel() -> dict:
    """The BLAS numpy calls and the CPU kernel it picked (threadpoolctl if installed, else numpy's build
    config): small matrix products round differently from one kernel to another, so a run is bit for bit
    reproducible on the same kernel."""
    try:
        from threadpoolctl import threadpool_info
    except ImportError:
        threadpool_info = None
    if threadpool_info is not None:
        for entry in threadpool_info():
            if entry.get("user_api") == "blas":
                return {key: entry.get(key) for key in ("internal_api", "version", "architecture", "num_threads")}
    blas = np.show_config(mode="dicts").get("Build Dependencies", {}).get("blas", {})
    return {"internal_api": blas.get("name"), "version": blas.get("version"),
            "architecture": blas.get("openblas configuration"), "num_threads": None}


def _source_files(root: Path, suffixes: tuple[str, ...]):
    for folder, dirs, files in os.walk(root):  # symbolic links not followed (conf/experiment → experiments/)
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for name in sorted(files):
            if name.endswith(suffixes):
                yield Path(folder) / name


@functools.lru_cache(maxsize=1)  # once per process: a sweep's jobs (and its forked workers) share it
def package_source() -> dict:
    """fsmc-lab's version and a sha256 of its source (its ``.py`` files, the config tree and the experiments, names
    and contents): what ran, also from a wheel, where there is no git commit."""
    from fsmc_lab.locations import CONF_DIR, EXPERIMENTS_DIR

    package_dir = Path(__file__).resolve().parents[1]
    digest = hashlib.sha256()
    for root in (package_dir, CONF_DIR, EXPERIMENTS_DIR):
        if root != package_dir and root.resolve().is_relative_to(package_dir) or not root.is_dir():
            continue  # inside the package already (a wheel), or absent
        for path in _source_files(root, (".py", ".yaml")):
            digest.update(str(path.relative_to(root)).encode())
            digest.update(path.read_bytes())
    try:
        version = metadata.version("fsmc-lab")
    except metadata.PackageNotFoundError:
        version = None
    return {"version": version, "source_sha256": digest.hexdigest()}


def provenance(seed: int, overrides: list[str], extra: dict | None = None, *, git: dict | None = None,
               packages: dict[str, str] | None = None) -> dict:
    """Everything needed to say where a result came from.

    ``git`` (:func:`git_state`) and ``packages`` (:func:`environment_packages`) are taken here unless given
    (:func:`start_run` takes each once for run.json and the files beside it).
    """
    command = os.environ.get("FSMC_LAB_COMMAND")
    packages = environment_packages() if packages is None else packages
    return {
        "git": git_state() if git is None else git,
        "fsmc_lab": dict(package_source()),  # a wheel has no commit: its version and source hash say what ran
        "python": sys.version,
        "packages": package_versions(packages),
        "packages_file": PACKAGES_FILE,
        "packages_sha256": hashlib.sha256(packages_text(packages).encode()).hexdigest(),
        "platform": platform.platform(),
        "machine": platform.machine(),
        "blas": blas_kernel(),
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
    with naming_failed_writes(path):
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


@contextlib.contextmanager
def naming_failed_writes(path: Path):
    """An OSError of the block without a file name (``write()``'s, on a full disk) gets ``path`` as its name, so
    the one-line error says which file could not be written."""
    try:
        yield
    except OSError as err:
        if err.filename is not None or err.errno is None:
            raise
        raise OSError(err.errno, err.strerror, str(path)) from err


#: Written when a run is interrupted (Ctrl-C): the directory stays incomplete (no metrics.json, so resume reruns
#: it), and ``fsmc-lab runs`` lists it as ``interrupted``.
INTERRUPTED_FILE = "interrupted.json"


def mark_interrupted(run_dir: Path) -> None:
    """Record that the run in ``run_dir`` was interrupted, and when."""
    from datetime import datetime, timezone

    if Path(run_dir).is_dir():
        write_json_atomic(Path(run_dir) / INTERRUPTED_FILE,
                          {"interrupted": datetime.now(timezone.utc).isoformat(timespec="seconds")})


_TAKE = object()  # "take it here" (a diff of None means a clean checkout)


def write_run_start(run_dir: Path, info: dict, *, diff: bytes | None | object = _TAKE,
                    packages: dict[str, str] | None = None) -> None:
    """``run.json``, with ``packages.txt`` and (for a dirty checkout) ``diff.patch`` beside it.

    The diff written is the one whose hash goes to ``run.json``, so the two always agree: ``diff`` (the bytes
    ``info["git"]`` was taken with, :func:`git_snapshot`) or, when not given, the diff taken again here.
    ``packages``: the installed distributions (default: listed here).
    """
    run_dir = Path(run_dir)
    git = info.get("git") or {}
    if git.get("commit"):
        diff = git_diff() if diff is _TAKE else diff
        git["diff_sha256"] = hashlib.sha256(diff).hexdigest() if diff else None
        if diff:
            with naming_failed_writes(run_dir / DIFF_FILE):
                (run_dir / DIFF_FILE).write_bytes(diff)
            git["diff_file"] = DIFF_FILE
    packages = environment_packages() if packages is None else packages
    with naming_failed_writes(run_dir / PACKAGES_FILE):
        (run_dir / PACKAGES_FILE).write_text(packages_text(packages), encoding="utf-8")
    write_json_atomic(run_dir / RUN_FILE, info)


def start_run(run_dir: Path, seed: int, overrides: list[str], extra: dict | None = None) -> dict:
    """:func:`provenance` written by :func:`write_run_start`, with one ``git diff`` and one scan of the
    installed packages for both (the run's start). Returns what went to ``run.json``."""
    git, diff = git_snapshot()
    packages = environment_packages()
    info = provenance(seed, overrides, extra, git=git, packages=packages)
    write_run_start(run_dir, info, diff=diff, packages=packages)
    return info


@contextlib.contextmanager
def naming_the_file(path: Path):
    """An OSError without a file name (pyarrow's, rerun's) raised again naming ``path``, its errno kept; the partial
    file is removed (a directory without metrics.json is incomplete anyway, and the space is freed)."""
    try:
        yield
    except OSError as err:
        Path(path).unlink(missing_ok=True)
        if err.filename:
            raise
        code = err.errno or _errno_in(str(err))
        raise OSError(code, os.strerror(code) if code else str(err), str(path)) from err


def _errno_in(text: str) -> int | None:
    found = re.search(r"errno (\d+)", text, re.I)
    return int(found.group(1)) if found else None


def decimated(columns: Mapping[str, np.ndarray], every: int) -> dict[str, np.ndarray]:
    """Every ``every``-th row of each column, the first included (views, no copy): what a run with
    ``decimate=every`` writes to ``timeseries.parquet`` and ``recording.rrd``."""
    if every < 1 or int(every) != every:
        raise ValueError(f"decimate={every}: must be an integer >= 1")
    return dict(columns) if every == 1 else {name: values[::every] for name, values in columns.items()}


def write_results(run_dir: Path, result, *, recording=None, decimate: int = 1,
                  draws: Mapping[str, np.ndarray] | None = None) -> dict:
    """Time series, recording (``recording(path, columns)`` callback, optional), the draws' table (``draws``, a
    Monte Carlo run's: :data:`DRAWS_FILE`), then metrics.json last.

    The time series goes from the result's columns (:attr:`fsmc_lab.core.sim.Result.timeseries_columns`) through
    :func:`write_timeseries`, without pandas; a result made from a DataFrame is written by pandas. ``decimate``:
    the files keep every ``decimate``-th control sample, the first included (:func:`decimated`); the metrics
    were computed by the run on every sample. The callback gets the columns written (a DataFrame for a result
    made from one).
    """
    run_dir = Path(run_dir)
    columns = getattr(result, "timeseries_columns", None)
    with naming_the_file(run_dir / TIMESERIES_FILE):
        if columns is not None:
            written = decimated(columns, decimate)
            write_timeseries(run_dir / TIMESERIES_FILE, written)
        else:
            written = result.timeseries.iloc[::decimate].reset_index(drop=True)
            written.to_parquet(run_dir / TIMESERIES_FILE, index=False)
    if recording is not None:
        with naming_the_file(run_dir / RECORDING_FILE):
            recording(run_dir / RECORDING_FILE, written)
    del written  # views of the log: nothing of the run is held past here but the result itself
    if draws is not None:
        with naming_the_file(run_dir / DRAWS_FILE):
            write_timeseries(run_dir / DRAWS_FILE, draws)
    backends = {key: result.info[key] for key in ("law_backend", "reference_backend", "loop_backend", "dynamics")
                if key in result.info}
    if backends and (run_dir / RUN_FILE).is_file():  # which code ran the law and the reference, known now
        started = json.loads((run_dir / RUN_FILE).read_text(encoding="utf-8"))
        write_json_atomic(run_dir / RUN_FILE, {**started, **backends})
    metrics = {**result.metrics, "status": result.status, "diverged_at": result.diverged_at,
               "reason": result.reason, "warnings": list(result.warnings)}
    write_json_atomic(run_dir / METRICS_FILE, metrics)
    return metrics


#: Rows per Parquet row group: the writer copies one group's rows at a time (a column of the log is a strided
#: view, Arrow needs it contiguous), ≈ 20 MB for 40 columns, not the whole run (≈ 330 MB for 10 simulated minutes
#: at 2 kHz). A table of at most this many rows is one row group, as pandas writes it.
ROW_GROUP_ROWS = 65536


def write_timeseries(path: Path, columns: Mapping[str, np.ndarray], *, row_group_rows: int = ROW_GROUP_ROWS) -> None:
    """``timeseries.parquet`` from named 1-D numeric columns, with pyarrow alone (importing pandas costs ≈ 0.2 s),
    streamed in row groups of ``row_group_rows`` rows.

    path : Path
        The file written.
    columns : mapping of str to 1-D ndarray
        Column name to values, in table order, all of one length; integer or floating dtypes; strided views
        are fine (each row group is copied contiguous on its own).
    row_group_rows : int
        Rows per Parquet row group, and so per copy.

    Writes the table ``pandas.DataFrame(columns).to_parquet(path, index=False)`` writes: the same Arrow schema
    and ``pandas`` schema metadata (no index column, so :func:`pandas.read_parquet` gives back that DataFrame
    with a RangeIndex), NaN stored as null as pandas' conversion stores it, in row groups of ``row_group_rows``
    rows (pandas' hold 1 Mi rows); ``tests/test_timeseries_io.py`` compares the two tables. Parquet's default
    options but one: no dictionary encoding (:func:`_write_parquet`).
    """
    import pyarrow as pa

    columns = {name: np.asarray(values) for name, values in columns.items()}
    rows = None
    for name, values in columns.items():
        if values.ndim != 1 or values.dtype.kind not in "iuf" or not values.dtype.isnative:
            raise TypeError(f"timeseries column {name!r}: a 1-D array of native integers or floats is needed, "
                            f"got {values.ndim}-D {values.dtype}")
        if rows is None:
            rows = len(values)
        elif len(values) != rows:
            raise ValueError(f"timeseries column {name!r}: {len(values)} rows, the columns before it {rows}")
    rows = rows or 0
    described = [{"name": name, "field_name": name, "pandas_type": values.dtype.name,
                  "numpy_type": values.dtype.name, "metadata": None} for name, values in columns.items()]
    pandas_metadata = {"index_columns": [], "column_indexes": [], "columns": described, "attributes": {},
                       "creator": {"library": "pyarrow", "version": pa.__version__}}
    try:
        pandas_metadata["pandas_version"] = metadata.version("pandas")
    except metadata.PackageNotFoundError:  # pragma: no cover - pandas is a dependency
        pass
    schema = pa.schema([(name, pa.from_numpy_dtype(values.dtype)) for name, values in columns.items()],
                       metadata={b"pandas": json.dumps(pandas_metadata).encode()})

    def row_groups():
        for start in range(0, max(rows, 1), row_group_rows):  # an empty table is one empty group, as pandas writes
            stop = min(rows, start + row_group_rows)
            arrays = [_arrow_column(values[start:stop]) for values in columns.values()]
            yield pa.Table.from_arrays(arrays, schema=schema)

    _write_parquet(schema, row_groups(), path)
    # Arrow's allocator keeps the freed row groups' pages for reuse (≈ 60 MB after 10 simulated minutes): give them
    # back, the recording written next is then not on top of them.
    pa.default_memory_pool().release_unused()


def _arrow_column(values: np.ndarray):
    """One column's rows as an Arrow array, NaN as null (pandas' conversion), from the numpy buffer itself.

    ``pa.array(ndarray)`` consults pandas (and imports it) to recognise pandas inputs: the array is built from its
    buffers instead, with the validity bitmap pandas' conversion would make.
    """
    import pyarrow as pa

    values = np.ascontiguousarray(values)
    validity, nulls = None, 0
    if values.dtype.kind == "f":
        present = ~np.isnan(values)
        nulls = len(values) - int(np.count_nonzero(present))
        if nulls:
            validity = pa.py_buffer(np.packbits(present, bitorder="little"))
    return pa.Array.from_buffers(pa.from_numpy_dtype(values.dtype), len(values), [validity, pa.py_buffer(values)],
                                 null_count=nulls)


def _write_parquet(schema, tables, path: Path) -> None:
    """``pyarrow.parquet.ParquetWriter(path, schema, use_dictionary=False)``, one row group per table of
    ``tables``, without importing ``pyarrow.parquet``.

    That module imports ``pyarrow.fs``, which imports ``ssl``: ≈ 0.1 s of a run's start, spent linking OpenSSL
    into a process that already holds numba's LLVM. The writer underneath, given a local file, writes the same
    bytes (``tests/test_timeseries_io.py``); if this pyarrow's private writer takes other arguments, the public
    one is used. No dictionary encoding: a simulated signal seldom repeats a value, and Parquet's default tries
    a dictionary on every column before it falls back to plain pages, two thirds of the write (66 → 24 ms for a
    run of 20 000 rows and 63 columns; the file 8 % smaller).
    """
    import pyarrow as pa

    try:
        with pa.OSFile(str(path), "wb") as sink:
            try:
                from pyarrow import _parquet

                writer = _parquet.ParquetWriter(
                    sink, schema, version="2.6", use_dictionary=False, compression="snappy",
                    write_statistics=True, use_deprecated_int96_timestamps=False, writer_engine_version="V2",
                    data_page_version="1.0", use_compliant_nested_type=True, store_schema=True)
            except TypeError:  # pragma: no cover - another pyarrow's private signature
                import pyarrow.parquet as pq

                writer = pq.ParquetWriter(sink, schema, use_dictionary=False)
            for table in tables:
                writer.write_table(table, row_group_size=None)
            writer.close()
    except BaseException:
        Path(path).unlink(missing_ok=True)  # no half-written file, as write_table leaves none
        raise


def _recorded_law_backend(run_dir: Path) -> str | None:
    """The ``law_backend`` a run's ``run.json`` records (None: not recorded, or no readable run.json)."""
    try:
        return json.loads((Path(run_dir) / RUN_FILE).read_text()).get("law_backend")
    except (OSError, ValueError, AttributeError):
        return None


def read_metrics(run_dir: Path) -> dict:
    return json.loads((Path(run_dir) / METRICS_FILE).read_text())


def comparable_metrics(metrics: dict) -> dict:
    """Metrics without the wall-clock fields (the only ones allowed to differ between identical runs)."""
    from fsmc_lab.core.metrics import DRAWS_WALL_CLOCK_FIELDS

    return {k: v for k, v in metrics.items() if k not in DRAWS_WALL_CLOCK_FIELDS}


def _differs(stored, now) -> bool:
    if isinstance(stored, float) and isinstance(now, float):
        return not (stored == now or (math.isnan(stored) and math.isnan(now)))
    return stored != now


def timeseries_difference(stored, now) -> str | None:
    """None when the two DataFrames are bit-identical, else one line naming what differs."""
    if list(stored.columns) != list(now.columns):
        missing = sorted(set(stored.columns) ^ set(now.columns))
        return f"columns differ: {', '.join(missing) or 'order'}"
    if len(stored) != len(now):
        return f"length differs: stored {len(stored)} rows, now {len(now)}"
    differing = []
    for column in stored.columns:
        a, b = stored[column].to_numpy(), now[column].to_numpy()
        same = (a == b) | ((a != a) & (b != b))
        if not same.all():
            delta = float(np.nanmax(np.abs(a.astype(float) - b.astype(float))))
            differing.append(f"{column} ({int((~same).sum())} of {len(a)} samples, max |Δ| {delta:.3g})")
    if not differing:
        return None
    return f"{len(differing)} columns differ: " + "; ".join(differing[:4]) + (" …" if len(differing) > 4 else "")


def simulate_draws(cfg, first=None, progress=None) -> tuple[list, dict | None]:
    """The run of ``cfg``: one simulation, or with ``draws`` > 1 every draw as one batch
    (:func:`fsmc_lab.core.sim.simulate_batch`; only draw 0 keeps its time series). Returns (results, the draws'
    table or None); draw 0's metrics get the draws' summary (:func:`fsmc_lab.core.metrics.draw_summary`) and
    ``draws_warnings``, each warned draw's seed → its warnings.
    ``first``: draw 0's experiment, already built; ``progress``: simulate's callback, or simulate_batch's."""
    from fsmc_lab.config.build import build, build_draws, plain
    from fsmc_lab.core.metrics import draw_summary, draw_table
    from fsmc_lab.core.sim import simulate, simulate_batch

    data = plain(cfg)
    first = first or build(data)
    draws = int(data.get("draws", 1))
    if draws == 1:
        return [simulate(first.robot, first.task, first.controller, first.uncertainty, first.sim,
                         progress=progress)], None
    runs = ((e.robot, e.task, e.controller, e.uncertainty) for e in build_draws(data, first))
    start = time.perf_counter()
    results = simulate_batch(runs, first.sim, keep_timeseries=lambda i: i == 0, progress=progress)
    seed = int(data["uncertainty"]["seed"])
    table = draw_table(results, range(seed, seed + draws))
    warned = {str(s): list(r.warnings) for s, r in zip(table["seed"].tolist(), results, strict=True) if r.warnings}
    results[0].metrics.update(draw_summary(table), draws_warnings=warned,
                              draws_wall_time_s=time.perf_counter() - start)
    return results, table


def reproduce_run(run_dir: Path) -> dict:
    """Rebuild a run from its saved config (and seed), rerun it and compare with what is stored.

    Returns ``{"identical": bool, "metric_diffs": [(key, stored, now)], "timeseries_diff": str | None,
    "provenance_notes": [str]}``. Raises ``FileNotFoundError`` for an incomplete run directory. A run written with
    ``decimate=K`` is compared on the rows it kept (every K-th sample of the rerun), its metrics on all of them.
    """
    import pandas as pd
    from omegaconf import OmegaConf

    from fsmc_lab.config.build import build, register_schemas

    run_dir = Path(run_dir)
    for name in (".hydra/config.yaml", METRICS_FILE, TIMESERIES_FILE):
        if not (run_dir / name).exists():
            raise FileNotFoundError(f"{run_dir}: no {name} (incomplete run directory)")
    register_schemas()
    cfg = OmegaConf.load(run_dir / ".hydra" / "config.yaml")
    if OmegaConf.select(cfg, "sim") is not None and OmegaConf.select(cfg, "sim.backend") is None:
        cfg.sim.backend = "python"  # a run from before sim.backend existed ran the Python reference
    if OmegaConf.select(cfg, "sim") is not None and OmegaConf.select(cfg, "sim.dynamics") is None:
        # A run from before sim.dynamics existed ran its fast plant on Pinocchio's aba (bit for bit so again).
        cfg.sim.dynamics = "pinocchio"
    if OmegaConf.select(cfg, "sim") is not None and OmegaConf.select(cfg, "sim.loop") is None:
        cfg.sim.loop = "python"  # a run from before sim.loop existed ran its loop in Python (bit for bit so again)
    if OmegaConf.select(cfg, "sim") is not None and OmegaConf.select(cfg, "sim.law") is None:
        # A run from before sim.law existed ran the law its run.json records (a law gained a kernel since).
        recorded = _recorded_law_backend(run_dir)
        cfg.sim.law = recorded if recorded in ("compiled", "python") else "compiled"
    if (OmegaConf.select(cfg, "controller.name") == "fsmhic"
            and OmegaConf.select(cfg, "controller.condition_start") is None):
        cfg.controller.condition_start = "fresh"  # a run from before the key: cond(J)'s sweeps started from J
    results, draws = simulate_draws(cfg, build(cfg))
    result = results[0]
    now = json.loads(json.dumps(_clean({**result.metrics, "status": result.status,
                                         "diverged_at": result.diverged_at, "reason": result.reason,
                                         "warnings": list(result.warnings)})))
    stored = read_metrics(run_dir)
    stored_cmp, now_cmp = comparable_metrics(stored), comparable_metrics(now)
    diffs = [(key, stored_cmp.get(key), now_cmp.get(key)) for key in sorted(set(stored_cmp) | set(now_cmp))
             if _differs(stored_cmp.get(key), now_cmp.get(key))]
    every = OmegaConf.select(cfg, "decimate", default=None) or 1  # runs from before decimate kept every sample
    now_table = pd.DataFrame(decimated(result.timeseries_columns, every))
    timeseries_diff = timeseries_difference(pd.read_parquet(run_dir / TIMESERIES_FILE), now_table)
    if timeseries_diff is None and (draws is not None or (run_dir / DRAWS_FILE).exists()):
        if not (run_dir / DRAWS_FILE).exists() or draws is None:
            timeseries_diff = f"{DRAWS_FILE}: {'missing' if draws is not None else 'not made by this config'}"
        else:
            stored_draws = pd.read_parquet(run_dir / DRAWS_FILE)
            difference = timeseries_difference(stored_draws, pd.DataFrame(draws))
            timeseries_diff = f"{DRAWS_FILE}: {difference}" if difference else None
    notes = provenance_notes(run_dir)
    return {"identical": not diffs and timeseries_diff is None, "metric_diffs": diffs,
            "timeseries_diff": timeseries_diff, "provenance_notes": notes}


class DamagedRunError(ValueError):
    """A file of a run directory that is missing or cannot be read; the message names it and what is wrong."""


#: The files `fsmc-lab reproduce` needs in a run directory.
REPRODUCE_FILES = (".hydra/config.yaml", METRICS_FILE, TIMESERIES_FILE)
#: The groups every saved run config has.
CONFIG_GROUPS = ("robot", "task", "controller", "uncertainty", "sim")


def check_run_files(run_dir: Path, required: tuple[str, ...] = (), read_timeseries: bool = False) -> None:
    """Read the files of a run directory that reproduce and report rely on, before using any of them.

    run_dir : Path
        A run directory.
    required : tuple of str
        Names (relative to ``run_dir``) that must exist; the others are checked when present.
    read_timeseries : bool
        Read the whole parquet file (reproduce) rather than its footer only (report).

    Raises :class:`DamagedRunError` naming the first file that is missing, truncated, not valid JSON, YAML
    or parquet, or not of the expected shape.
    """
    run_dir = Path(run_dir)
    for name in required:
        if not (run_dir / name).exists():
            raise DamagedRunError(f"{run_dir}: no {name} (incomplete run directory)")
    for name in (METRICS_FILE, RUN_FILE):
        path = run_dir / name
        if not path.exists():
            continue
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except UnicodeDecodeError:
            raise DamagedRunError(f"{path}: not UTF-8 text (damaged file)") from None
        except json.JSONDecodeError as err:
            raise DamagedRunError(f"{path}: not valid JSON ({err.msg} at line {err.lineno} column {err.colno}; "
                                  "truncated or damaged file)") from None
        except OSError as err:
            raise DamagedRunError(f"{path}: cannot be read ({err.strerror or err})") from None
        if not isinstance(data, dict):
            raise DamagedRunError(f"{path}: a JSON {type(data).__name__}, not an object of named fields")
    config_file = run_dir / ".hydra" / "config.yaml"
    if config_file.exists():
        import yaml

        try:
            loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml when present: many runs in a report
            config = yaml.load(config_file.read_text(encoding="utf-8"), Loader=loader)  # noqa: S506 (safe loader)
        except UnicodeDecodeError:
            raise DamagedRunError(f"{config_file}: not UTF-8 text (damaged file)") from None
        except yaml.YAMLError as err:
            where = getattr(err, "problem_mark", None)
            at = f" at line {where.line + 1}" if where is not None else ""
            raise DamagedRunError(f"{config_file}: not valid YAML{at} (truncated or damaged file)") from None
        missing = [g for g in CONFIG_GROUPS if not isinstance(config, dict) or not isinstance(config.get(g), dict)]
        if missing:
            raise DamagedRunError(f"{config_file}: not a saved run config (no {', '.join(missing)} section)")
    timeseries = run_dir / TIMESERIES_FILE
    if timeseries.exists():
        import pyarrow as pa
        import pyarrow.parquet as pq

        try:
            pq.read_table(timeseries) if read_timeseries else pq.read_metadata(timeseries)
        except (pa.ArrowException, OSError) as err:
            detail = str(err).splitlines()[0] if str(err) else type(err).__name__
            raise DamagedRunError(f"{timeseries}: not a readable parquet file ({detail})") from None


def _count_lines(data: bytes | None) -> int:
    return data.count(b"\n") if data else 0


def provenance_notes(run_dir: Path, *, root: Path = PROJECT_ROOT, max_packages: int = 8) -> list[str]:
    """How the code and the environment of today differ from those of the run, one line each.

    Compares the commit, the uncommitted diff (the run's ``diff.patch`` against ``git diff HEAD`` now)
    and every installed package (the run's ``packages.txt`` against :func:`environment_packages`; for a
    run without it, the versions in ``run.json``). Empty when nothing differs.
    """
    run_dir = Path(run_dir)
    try:
        run_info = json.loads((run_dir / RUN_FILE).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return [f"{run_dir}: no readable {RUN_FILE}: code and package versions of the run unknown"]
    notes = []
    then_git, now_git = run_info.get("git") or {}, git_state(root)
    if then_git.get("commit") != now_git.get("commit"):
        notes.append(f"code commit differs: run {then_git.get('commit')}, now {now_git.get('commit')}")
    if then_git.get("diff_sha256") != now_git.get("diff_sha256"):
        patch = run_dir / DIFF_FILE
        then_diff = patch.read_bytes() if patch.is_file() else None
        now_diff = git_diff(root)
        restore = (f"; `git checkout {str(then_git.get('commit'))[:10]} && git apply {patch}` restores the "
                   "run's code" if then_diff else "")
        if then_diff:
            then = f"run {_count_lines(then_diff)} diff lines ({patch})"
        elif then_git.get("diff_sha256"):
            then = f"run diff sha256 {then_git['diff_sha256'][:12]} (no {DIFF_FILE} saved)"
        else:
            then = "run none"
        notes.append(f"uncommitted changes differ: {then}, now {_count_lines(now_diff)} diff lines{restore}")
    packages_file = run_dir / PACKAGES_FILE
    if packages_file.is_file():
        then_pk, now_pk = read_packages_text(packages_file.read_text(encoding="utf-8")), environment_packages()
    else:
        then_pk = {_canonical(k): v for k, v in (run_info.get("packages") or {}).items()}
        now_all = environment_packages()
        now_pk = {name: now_all.get(name) for name in then_pk}
    changed = [f"{n} {then_pk[n]} -> {now_pk[n]}" for n in sorted(set(then_pk) & set(now_pk))
               if then_pk[n] != now_pk[n]]
    added = [f"{n} {now_pk[n]}" for n in sorted(set(now_pk) - set(then_pk)) if now_pk[n] is not None]
    removed = [f"{n} {then_pk[n]}" for n in sorted(set(then_pk) - set(now_pk)) if then_pk[n] is not None]
    for label, items in (("packages changed", changed), ("packages installed since", added),
                         ("packages no longer installed", removed)):
        if items:
            more = f" and {len(items) - max_packages} more" if len(items) > max_packages else ""
            notes.append(f"{label}: {', '.join(items[:max_packages])}{more}")
    return notes

"""Export runs and sweeps to MLflow, so they can be browsed and compared in ``mlflow ui``.

Optional (``pip install -e ".[mlflow]"``); nothing else in fsmc-lab imports this module or MLflow.

Each run directory becomes one MLflow run: its composed config as params (flattened keys such as
``controller.lam``; lists as JSON), every numeric metric (a list-valued metric such as
``peak_torque_per_joint`` as one value per step), its tags (fsmc-lab tags, status, commit, overrides, run
directory; a ``note`` tag becomes the run's MLflow description) and its provenance files as artifacts.
A sweep directory (Hydra's ``multirun.yaml``) becomes a parent run holding the sweep's report and its
plots (``report.md`` and ``report_plots/``, written by ``fsmc-lab report`` when absent), with one nested
run per job. The MLflow experiment is ``--experiment``, else the runs' ``+experiment``, else
``fsmc-lab``. A run directory already exported to that experiment (tag ``fsmc_lab.run_dir``) is
skipped, so exporting again adds only new runs.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Iterable, Sequence
from datetime import datetime
from pathlib import Path

from fsmc_lab.store.catalog import Run, find_run_dirs, flatten, read_run, user_overrides

#: Used when neither --tracking-uri nor MLFLOW_TRACKING_URI is given (the file store is deprecated).
DEFAULT_TRACKING_URI = "sqlite:///mlflow.db"
DEFAULT_EXPERIMENT = "fsmc-lab"
#: Files of a run directory logged as artifacts when present.
RUN_ARTIFACTS = ("run.json", "metrics.json", "tags.json", "diff.patch", "packages.txt", ".hydra/config.yaml",
                 ".hydra/overrides.yaml")
#: MLflow limits: params per log_batch call and the length of a param value.
PARAMS_PER_BATCH = 100
MAX_PARAM_LENGTH = 6000
RUN_DIR_TAG = "fsmc_lab.run_dir"


class ExportError(RuntimeError):
    """MLflow missing or refusing the export (one line)."""


def _mlflow():
    try:
        import mlflow
    except ImportError:
        raise ExportError("mlflow is not installed; install it with pip install -e \".[mlflow]\" "
                          "(or pip install mlflow)") from None
    return mlflow


def tracking_uri(uri: str | None) -> str:
    return uri or os.environ.get("MLFLOW_TRACKING_URI") or DEFAULT_TRACKING_URI


def _param_value(value) -> str:
    text = json.dumps(value) if isinstance(value, (list, dict, bool)) or value is None else str(value)
    return text if len(text) <= MAX_PARAM_LENGTH else text[: MAX_PARAM_LENGTH - 1] + "…"


def run_params(run: Run) -> dict[str, str]:
    """The composed config, flattened, as MLflow params (strings)."""
    return {key: _param_value(value) for key, value in flatten(run.load_config()).items()}


def run_metrics(run: Run) -> list[tuple[str, float, int]]:
    """(key, value, step) of every finite numeric metric; a list-valued metric gives one step per entry."""
    out = []
    for key, value in run.metrics.items():
        values = value if isinstance(value, list) else [value]
        for step, item in enumerate(values):
            if isinstance(item, (int, float)) and not isinstance(item, bool) and item == item \
                    and abs(item) != float("inf"):
                out.append((key, float(item), step))
    return out


def run_tags(run: Run, label: str) -> dict[str, str]:
    tags = {f"fsmc_lab.tag.{k}": v for k, v in run.tags.items()}
    tags.update({
        RUN_DIR_TAG: str(run.run_dir.resolve()), "fsmc_lab.status": run.status,
        "fsmc_lab.overrides": " ".join(user_overrides(run.overrides)) or "(defaults)",
        "mlflow.runName": label,
    })
    if run.reason:
        tags["fsmc_lab.reason"] = str(run.reason)
    if run.commit:
        tags["mlflow.source.git.commit"] = run.commit
        tags["fsmc_lab.dirty"] = str(bool(run.dirty)).lower()
    if "note" in run.tags:
        tags["mlflow.note.content"] = run.tags["note"]
    return tags


def _millis(iso: str | None) -> int | None:
    if not iso:
        return None
    try:
        return int(datetime.fromisoformat(iso).timestamp() * 1000)
    except ValueError:
        return None


def artifact_root(uri: str) -> str | None:
    """Beside a sqlite store, ``mlartifacts/`` (MLflow's own default, ``./mlruns``, is the working directory)."""
    if uri.startswith("sqlite:///"):
        return (Path(uri[len("sqlite:///"):]).resolve().parent / "mlartifacts").as_uri()
    return None


def _experiment_id(client, name: str, uri: str) -> str:
    experiment = client.get_experiment_by_name(name)
    if experiment:
        return experiment.experiment_id
    root = artifact_root(uri)
    return client.create_experiment(name, artifact_location=f"{root}/{name}" if root else None)


def _exported(client, experiment_id: str, run_dir: Path) -> str | None:
    path = str(run_dir.resolve()).replace("'", "\\'")
    found = client.search_runs([experiment_id], filter_string=f"tags.`{RUN_DIR_TAG}` = '{path}'", max_results=1)
    return found[0].info.run_id if found else None


def _log_run(client, experiment_id: str, run: Run, label: str, parent_id: str | None = None) -> str:
    from mlflow.entities import Metric, Param

    tags = run_tags(run, label)
    if parent_id:
        tags["mlflow.parentRunId"] = parent_id
    created = client.create_run(experiment_id, start_time=_millis(run.started), tags=tags, run_name=label)
    run_id = created.info.run_id
    params = [Param(k, v) for k, v in run_params(run).items()]
    for i in range(0, len(params), PARAMS_PER_BATCH):
        client.log_batch(run_id, params=params[i:i + PARAMS_PER_BATCH])
    timestamp = _millis(run.started) or 0
    metrics = [Metric(key, value, timestamp, step) for key, value, step in run_metrics(run)]
    for i in range(0, len(metrics), 1000):
        client.log_batch(run_id, metrics=metrics[i:i + 1000])
    for name in RUN_ARTIFACTS:
        path = run.run_dir / name
        if path.is_file():
            client.log_artifact(run_id, str(path), artifact_path=str(Path("run") / Path(name).parent))
    wall = run.metrics.get("wall_time_s")
    end = timestamp + int(wall * 1000) if timestamp and isinstance(wall, (int, float)) else None
    client.set_terminated(run_id, status="FINISHED" if run.status in ("ok", "diverged") else "FAILED",
                          end_time=end)
    return run_id


def _report(sweep_dir: Path, workdir: Path) -> tuple[Path | None, Path | None]:
    """(report.md, its plots directory) of a sweep: the one written by ``fsmc-lab report``, else a new one."""
    existing = sweep_dir / "report.md"
    if existing.is_file():
        plots = sweep_dir / "report_plots"
        return existing, plots if plots.is_dir() else None
    from fsmc_lab.report import write_report

    target = workdir / "report.md"
    try:
        written = Path(write_report([sweep_dir], target))
    except (FileNotFoundError, ValueError):
        return None, None
    plots = written.parent / f"{written.stem}_plots"
    return written, plots if plots.is_dir() else None


def _groups(paths: Sequence[Path]) -> list[tuple[Path | None, list[Path]]]:
    """(sweep directory or None, its run directories) for every path."""
    groups = []
    for path in map(Path, paths):
        sweeps = sorted({p.parent for p in path.rglob("multirun.yaml")}) if path.is_dir() else []
        if (path / "multirun.yaml").is_file():
            sweeps = [path]
        covered: set[Path] = set()
        for sweep in sweeps:
            runs = find_run_dirs([sweep])
            groups.append((sweep, runs))
            covered.update(runs)
        rest = [r for r in find_run_dirs([path]) if r not in covered]
        if rest:
            groups.append((None, rest))
    return groups


def export(paths: Iterable[str | os.PathLike], *, uri: str | None = None, experiment: str | None = None,
           echo=print) -> list[tuple[Path, str, bool]]:
    """Export every run beneath ``paths``; returns (run directory, MLflow run id, newly exported)."""
    mlflow = _mlflow()
    from mlflow.tracking import MlflowClient

    paths = [Path(p) for p in paths]
    for path in paths:
        if not path.exists():
            raise FileNotFoundError(f"no such run or sweep directory: {path}")
    client = MlflowClient(tracking_uri=tracking_uri(uri))
    mlflow.set_tracking_uri(tracking_uri(uri))
    done: list[tuple[Path, str, bool]] = []
    for sweep_dir, run_dirs in _groups(paths):
        runs = [read_run(d) for d in run_dirs]
        names = {str(r.load_config().get("experiment")) for r in runs if r.load_config().get("experiment")}
        name = experiment or (names.pop() if len(names) == 1 else DEFAULT_EXPERIMENT)
        experiment_id = _experiment_id(client, name, tracking_uri(uri))
        parent_id = None
        if sweep_dir is not None:
            parent_id = _exported(client, experiment_id, sweep_dir)
            if parent_id is None:
                parent_id = _log_sweep(client, experiment_id, sweep_dir, runs)
        new = old = 0
        for run in runs:
            existing = _exported(client, experiment_id, run.run_dir)
            if existing:
                done.append((run.run_dir, existing, False))
                old += 1
                continue
            label = " ".join(user_overrides(run.overrides)) or run.run_dir.name
            if sweep_dir is not None:
                label = f"{run.run_dir.name}: {label}"
            done.append((run.run_dir, _log_run(client, experiment_id, run, label, parent_id), True))
            new += 1
        echo(f"{sweep_dir or 'runs'}: {new} run(s) exported, {old} already there; MLflow experiment {name!r}")
    return done


def _log_sweep(client, experiment_id: str, sweep_dir: Path, runs: list[Run]) -> str:
    tags = {RUN_DIR_TAG: str(sweep_dir.resolve()), "mlflow.runName": f"sweep {sweep_dir.name}",
            "fsmc_lab.kind": "sweep", "fsmc_lab.jobs": str(len(runs))}
    commits = {r.commit for r in runs if r.commit}
    if len(commits) == 1:
        tags["mlflow.source.git.commit"] = commits.pop()
    starts = [m for m in (_millis(r.started) for r in runs) if m]
    created = client.create_run(experiment_id, start_time=min(starts) if starts else None, tags=tags,
                                run_name=tags["mlflow.runName"])
    run_id = created.info.run_id
    with tempfile.TemporaryDirectory(prefix="fsmc-lab-mlflow-") as tmp:
        report, plots = _report(sweep_dir, Path(tmp))
        if report is not None:
            client.log_artifact(run_id, str(report), artifact_path="report")
        if plots is not None:
            client.log_artifacts(run_id, str(plots), artifact_path=f"report/{plots.name}")
    if (sweep_dir / "multirun.yaml").is_file():
        client.log_artifact(run_id, str(sweep_dir / "multirun.yaml"), artifact_path="sweep")
    client.set_terminated(run_id, status="FINISHED")
    return run_id

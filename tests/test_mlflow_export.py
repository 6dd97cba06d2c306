"""``fsmc-lab export mlflow`` against a local sqlite store: params, metrics, tags and the report's plots.

A real two-job sweep (0.1 s of simulated time, no recordings) is exported twice; what MLflow holds is
read back with its own client and compared with the run directories' files.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

mlflow = pytest.importorskip("mlflow", reason="mlflow is not installed (optional extra): pip install -e '.[mlflow]'")

pytestmark = pytest.mark.slow

BIN = Path(sys.executable).parent


def fsmc_lab(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    script = BIN / "fsmc-lab"
    command = [str(script)] if script.is_file() else [sys.executable, "-m", "fsmc_lab.cli"]
    env = {**os.environ, "PYTHONIOENCODING": "utf-8"}
    env.pop("MLFLOW_TRACKING_URI", None)
    done = subprocess.run([*command, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=600,
                          stdin=subprocess.DEVNULL)
    assert done.returncode == 0, done.stderr
    return done


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    work = tmp_path_factory.mktemp("mlflow")
    sweep = work / "multirun" / "m99"
    fsmc_lab("run", "-m", "controller=smc,fsmc2", "sim.duration=0.1", "record=false", "tags=[baseline]",
             f"hydra.sweep.dir={sweep}", cwd=work)
    fsmc_lab("tag", str(sweep / "1"), "note=fsmc2 against smc", cwd=work)
    uri = f"sqlite:///{work / 'mlflow.db'}"
    first = fsmc_lab("export", "mlflow", str(sweep), "--tracking-uri", uri, cwd=work)
    second = fsmc_lab("export", "mlflow", str(sweep), "--tracking-uri", uri, cwd=work)
    client = mlflow.tracking.MlflowClient(tracking_uri=uri)
    (experiment,) = [e for e in client.search_experiments() if e.name == "fsmc-lab"]
    runs = client.search_runs([experiment.experiment_id])
    return work, sweep, client, runs, first, second


def _by_dir(runs) -> dict[str, object]:
    return {r.data.tags["fsmc_lab.run_dir"]: r for r in runs}


def test_each_job_and_the_sweep_become_runs_once(exported):
    work, sweep, _, runs, first, second = exported
    by_dir = _by_dir(runs)
    assert set(by_dir) == {str(sweep.resolve()), str((sweep / "0").resolve()), str((sweep / "1").resolve())}
    assert "2 run(s) exported, 0 already there" in first.stdout
    assert "0 run(s) exported, 2 already there" in second.stdout  # a second export adds nothing
    parent = by_dir[str(sweep.resolve())].info.run_id
    for job in ("0", "1"):
        assert by_dir[str((sweep / job).resolve())].data.tags["mlflow.parentRunId"] == parent
    assert not (work / "mlruns").exists()  # artifacts beside the store, not in the working directory


def test_metrics_equal_the_run_directories(exported):
    _, sweep, client, runs, _, _ = exported
    by_dir = _by_dir(runs)
    for job in ("0", "1"):
        stored = json.loads((sweep / job / "metrics.json").read_text())
        logged = by_dir[str((sweep / job).resolve())].data.metrics
        for key in ("force_sse", "force_error_rms", "chattering_index", "tangential_error_rms"):
            assert math.isclose(logged[key], stored[key], rel_tol=1e-12), key
        history = client.get_metric_history(by_dir[str((sweep / job).resolve())].info.run_id,
                                             "peak_torque_per_joint")
        assert [m.value for m in sorted(history, key=lambda m: m.step)] == pytest.approx(
            stored["peak_torque_per_joint"], rel=1e-12)
    smc, fsmc2 = (by_dir[str((sweep / j).resolve())].data.metrics["force_sse"] for j in ("0", "1"))
    assert smc != fsmc2


def test_params_tags_and_note(exported):
    _, sweep, _, runs, _, _ = exported
    by_dir = _by_dir(runs)
    job0, job1 = (by_dir[str((sweep / j).resolve())] for j in ("0", "1"))
    assert job0.data.params["controller.name"] == "smc" and job1.data.params["controller.name"] == "fsmc2"
    assert job0.data.params["sim.duration"] == "0.1"
    saved = yaml.safe_load((sweep / "0" / ".hydra" / "config.yaml").read_text())
    assert json.loads(job0.data.params["controller.lam"]) == saved["controller"]["lam"]  # lists as JSON
    assert job0.data.tags["fsmc_lab.tag.baseline"] == "" and job0.data.tags["fsmc_lab.status"] == "ok"
    assert job1.data.tags["mlflow.note.content"] == "fsmc2 against smc"
    info = json.loads((sweep / "0" / "run.json").read_text())
    assert job0.data.tags["mlflow.source.git.commit"] == info["git"]["commit"]


def test_sweep_run_holds_the_report_and_its_plots(exported):
    _, sweep, client, runs, _, _ = exported
    parent = _by_dir(runs)[str(sweep.resolve())]
    listed = [a.path for a in client.list_artifacts(parent.info.run_id, "report")]
    assert "report/report.md" in listed
    (plots_dir,) = [p for p in listed if p.endswith("_plots")]
    plots = [a.path for a in client.list_artifacts(parent.info.run_id, plots_dir)]
    assert plots and all(p.endswith(".png") for p in plots)
    job_files = [a.path for a in client.list_artifacts(_by_dir(runs)[str((sweep / "0").resolve())].info.run_id, "run")]
    assert "run/metrics.json" in job_files and "run/run.json" in job_files

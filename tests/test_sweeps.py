"""Reproducibility you can check and sweeps that survive interruption: `fsmc-lab reproduce` catches
tampering, a killed sweep leaves complete runs complete and the rest incomplete, `fsmc-lab resume`
re-launches only the incomplete jobs and they come out identical to an uninterrupted sweep."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from fsmc_lab.experiment.sweeps import basic_sweep_jobs
from fsmc_lab.store.runs import comparable_metrics

CLI = [sys.executable, "-m", "fsmc_lab.cli"]


def fsmc_lab(*args: str, **kwargs) -> subprocess.CompletedProcess:
    return subprocess.run([*CLI, *args], capture_output=True, text=True, timeout=300, **kwargs)


@pytest.fixture(scope="module")
def fresh_run(tmp_path_factory) -> Path:
    run_dir = tmp_path_factory.mktemp("reproduce") / "run"
    result = fsmc_lab("run", "controller=fsmc2", "sim.duration=0.2", "record=false", f"hydra.run.dir={run_dir}")
    assert result.returncode == 0, result.stderr
    return run_dir


def test_reproduce_a_fresh_run_is_identical(fresh_run):
    result = fsmc_lab("reproduce", str(fresh_run))
    assert result.returncode == 0, result.stdout + result.stderr
    assert "identical" in result.stdout


def test_reproduce_catches_a_tampered_metric(fresh_run, tmp_path):
    tampered = tmp_path / "run"
    subprocess.run(["cp", "-r", str(fresh_run), str(tampered)], check=True)
    metrics = json.loads((tampered / "metrics.json").read_text())
    metrics["force_sse"] += 1e-9
    (tampered / "metrics.json").write_text(json.dumps(metrics))
    result = fsmc_lab("reproduce", str(tampered))
    assert result.returncode == 1
    assert "metric force_sse" in result.stdout


def test_reproduce_catches_a_tampered_time_series(fresh_run, tmp_path):
    tampered = tmp_path / "run"
    subprocess.run(["cp", "-r", str(fresh_run), str(tampered)], check=True)
    frame = pd.read_parquet(tampered / "timeseries.parquet")
    frame.loc[100, "f_n"] = frame.loc[100, "f_n"] + 1e-12
    frame.to_parquet(tampered / "timeseries.parquet", index=False)
    result = fsmc_lab("reproduce", str(tampered))
    assert result.returncode == 1
    assert "f_n (1 of" in result.stdout


def test_basic_sweep_job_order_matches_hydra_numbering(tmp_path):
    sweep = tmp_path / "sweep"
    result = fsmc_lab("run", "-m", "controller=smc,fsmc2", "uncertainty.seed=0,1", "sim.duration=0.05",
                      "record=false", f"hydra.sweep.dir={sweep}")
    assert result.returncode == 0, result.stderr
    jobs = basic_sweep_jobs({}, ["controller=smc,fsmc2", "uncertainty.seed=0,1", "sim.duration=0.05",
                                 "record=false", f"hydra.sweep.dir={sweep}"])
    for index, job in enumerate(jobs):
        saved = (sweep / str(index) / ".hydra" / "overrides.yaml").read_text()
        assert all(item in saved for item in job[:2])


def _metrics(run_dir: Path) -> dict:
    return comparable_metrics(json.loads((run_dir / "metrics.json").read_text()))


def test_killed_sweep_resumes_only_incomplete_jobs_identically(tmp_path):
    sweep = tmp_path / "sweep"
    overrides = ["controller=smc,fsmc1,fsmc2,smc", "uncertainty.seed=0,1,2,3", "sim.duration=0.6",
                 "record=false"]
    proc = subprocess.Popen([*CLI, "run", "-m", *overrides, f"hydra.sweep.dir={sweep}"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 240
    while time.time() < deadline and not (sweep / "1" / "metrics.json").exists():
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    n_jobs = 16
    done = [i for i in range(n_jobs) if (sweep / str(i) / "metrics.json").exists()]
    assert 2 <= len(done) < n_jobs, done
    for i in done:  # every metrics.json there is whole
        assert json.loads((sweep / str(i) / "metrics.json").read_text())["status"] == "ok"
    before = {i: _metrics(sweep / str(i)) for i in done}

    listing = fsmc_lab("resume", str(sweep))
    assert listing.returncode == 0, listing.stdout + listing.stderr
    assert f"{len(done)} of {n_jobs} jobs complete; relaunching {n_jobs - len(done)}" in listing.stdout
    assert all((sweep / str(i) / "metrics.json").exists() for i in range(n_jobs))
    for i in done:  # finished jobs were not rerun
        assert _metrics(sweep / str(i)) == before[i]

    reference = tmp_path / "reference"
    result = fsmc_lab("run", "-m", *overrides, f"hydra.sweep.dir={reference}")
    assert result.returncode == 0
    for i in range(n_jobs):
        assert _metrics(sweep / str(i)) == _metrics(reference / str(i)), i
    again = fsmc_lab("resume", str(sweep))
    assert "relaunching 0" in again.stdout


def test_submitit_local_launcher_runs_a_two_job_sweep_like_the_basic_launcher(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    common = ["controller=smc,fsmc2", "sim.duration=0.1", "record=false"]
    submitit = fsmc_lab("run", "-m", *common, "hydra/launcher=submitit_local", "hydra.launcher.timeout_min=5",
                        f"hydra.sweep.dir={tmp_path / 'submitit'}")
    assert submitit.returncode == 0, submitit.stderr
    basic = fsmc_lab("run", "-m", *common, f"hydra.sweep.dir={tmp_path / 'basic'}")
    assert basic.returncode == 0, basic.stderr
    for i in range(2):
        assert _metrics(tmp_path / "submitit" / str(i)) == _metrics(tmp_path / "basic" / str(i))

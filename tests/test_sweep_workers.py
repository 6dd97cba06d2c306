"""Where the joblib launcher's workers are loky's (``FSMC_LAB_WORKERS=spawn``, macOS), they start while `fsmc-lab
run -m` validates, and the launcher reuses them."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

import fsmc_lab.experiment.sweeps as sweeps


@pytest.mark.parametrize("overrides", [
    ["controller=smc,fsmc2"],  # the basic launcher: jobs in the main process
    ["controller=smc,fsmc2", "hydra/launcher=joblib", "hydra.launcher.n_jobs=1"],  # joblib runs them in-process
    ["controller=smc,fsmc2", "hydra/launcher=joblib", "hydra.launcher.n_jobs=two"],  # validation refuses it
    ["controller=smc,fsmc2", "hydra/launcher=joblib", "hydra.launcher.max_nbytes=1M"],  # another executor
])
def test_no_early_workers_when_the_launcher_would_not_reuse_them(overrides, monkeypatch):
    monkeypatch.setattr(sweeps, "_WARMING", [])
    sweeps.start_workers(overrides)
    assert sweeps._WARMING == []


@pytest.mark.slow
def test_the_sweep_runs_on_the_workers_started_before_validation(tmp_path):
    script = f"""
import json
from joblib.externals.loky import reusable_executor as loky
import fsmc_lab.experiment.sweeps as sweeps
from fsmc_lab.cli.commands import app
sweeps.start_workers(["hydra/launcher=joblib", "hydra.launcher.n_jobs=2"])
sweeps.wait_for_workers()
early = sorted(loky._executor._processes)
code = app(["run", "-m", "controller=smc,fsmc2,fsmc1", "sim.duration=0.05", "record=false", "hydra/launcher=joblib",
            "hydra.launcher.n_jobs=2", "hydra.sweep.dir={tmp_path}/sweep"], prog_name="fsmc-lab", standalone_mode=False)
print(json.dumps([code, early, sorted(loky._executor._processes)]))
"""
    env = {**os.environ, "FSMC_LAB_WORKERS": "spawn"}  # loky's workers (the Linux default forks them instead)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300, env=env)
    assert proc.returncode == 0, proc.stderr
    code, early, used = json.loads(proc.stdout.strip().splitlines()[-1])
    assert code in (0, None) and len(early) == 2 and used == early
    for job in range(3):
        assert json.loads((tmp_path / "sweep" / str(job) / "metrics.json").read_text())["status"] == "ok"


def test_a_worker_keeps_its_plugin_registry_and_takes_every_other_singleton_from_the_job(monkeypatch):
    from hydra.core.config_store import ConfigStore
    from hydra.core.plugins import Plugins
    from hydra.core.singleton import Singleton

    monkeypatch.setattr(Singleton, "set_state", Singleton.set_state)  # restored after the test
    monkeypatch.setattr(Singleton, "_instances", dict(Singleton._instances))
    Plugins.instance()
    sweeps.keep_worker_plugins()
    sweeps.keep_worker_plugins()  # idempotent: one wrapper
    plugins = Plugins.instance()
    for _ in range(2):  # two jobs' states, as the joblib launcher hands them to a worker
        state = Singleton.get_state()
        assert Plugins not in state["instances"]
        Singleton.set_state(state)
        assert Plugins.instance() is plugins
        assert ConfigStore.instance() is state["instances"][ConfigStore]
    assert "hydra_plugins.fsmc_lab_sweeper.validated_sweeper.ValidatedSweeper" in plugins.class_name_to_class


def test_the_outcome_callback_unpickled_keeps_the_plugins():
    import pickle

    from hydra.core.singleton import Singleton

    before = Singleton.__dict__["set_state"]
    try:
        pickle.loads(pickle.dumps(sweeps.SweepOutcome()))
        assert getattr(Singleton.set_state, "keeps_plugins", False)
    finally:
        Singleton.set_state = before

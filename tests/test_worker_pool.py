"""A joblib sweep's workers are forked from its main process after the validation (fsmc_lab.experiment.workers).

The subprocess cases wrap ``fsmc_lab.experiment.job.run_job`` in the main process before the sweep: a forked worker runs
the wrapper (it is a copy of that process), a loky worker (spawned: a fresh interpreter) runs the original.
The wrapper writes the job's pid and parent pid, and can make one job's worker die.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from fsmc_lab.experiment import workers as worker_pool

#: The CLI in a subprocess with ``run_job`` wrapped (see the module docstring); prints the main pid last.
DRIVER = """
import json, os, sys, threading, time
import fsmc_lab.cli.process as cli
import fsmc_lab.experiment.job as job
original = job.run_job
def run_job(cfg):
    with open(os.environ["PIDS_FILE"], "a") as out:
        out.write(f"{os.getpid()} {os.getppid()}\\n")
    flag = os.environ.get("DIE_FLAG")
    if flag and os.path.exists(flag):
        os.remove(flag)
        os._exit(7)  # this job's worker dies
    return original(cfg)
job.run_job = run_job
if os.environ.get("EXTRA_THREAD"):
    threading.Thread(target=time.sleep, args=(600,), daemon=True, name="user-thread").start()
print(json.dumps({"main": os.getpid()}), flush=True)
cli.main()
"""

SWEEP = ["run", "-m", "controller=smc,fsmc1,fsmc2", "sim.duration=0.05", "record=false", "hydra/launcher=joblib",
         "hydra.launcher.n_jobs=2"]


def drive(tmp_path: Path, *args: str, **env: str) -> tuple[subprocess.CompletedProcess, int, list[tuple[int, int]]]:
    """(process, main pid, [(pid, parent pid) of each job run by the wrapper])."""
    pids = tmp_path / "pids.txt"
    environ = {k: v for k, v in os.environ.items() if k not in ("HYDRA_FULL_ERROR", "FSMC_LAB_WORKERS")}
    proc = subprocess.run([sys.executable, "-c", DRIVER, *args], cwd=tmp_path, capture_output=True, text=True,
                          timeout=300, stdin=subprocess.DEVNULL,
                          env={**environ, "PIDS_FILE": str(pids), **env})
    main = json.loads(proc.stdout.splitlines()[0])["main"]
    jobs = [tuple(map(int, line.split())) for line in pids.read_text().splitlines()] if pids.exists() else []
    return proc, main, jobs


def statuses(sweep: Path) -> list[str | None]:
    out = []
    for job in sorted((p for p in sweep.iterdir() if p.name.isdigit()), key=lambda p: int(p.name)):
        metrics = job / "metrics.json"
        out.append(json.loads(metrics.read_text())["status"] if metrics.exists() else None)
    return out


@pytest.mark.slow
def test_a_joblib_sweep_runs_on_two_workers_forked_from_the_main_process(tmp_path):
    proc, main, jobs = drive(tmp_path, *SWEEP, f"hydra.sweep.dir={tmp_path / 'sweep'}")
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert len(jobs) == 3 and {parent for _, parent in jobs} == {main}  # the wrapper ran: copies of main
    assert len({pid for pid, _ in jobs}) == 2 and main not in {pid for pid, _ in jobs}
    assert statuses(tmp_path / "sweep") == ["ok"] * 3


@pytest.mark.slow
@pytest.mark.parametrize("env", [{"FSMC_LAB_WORKERS": "spawn"}, {"EXTRA_THREAD": "1"}],
                         ids=["asked-for-spawn", "another-thread-runs"])
def test_loky_runs_the_jobs_when_spawn_is_asked_for_or_a_fork_would_be_unsafe(tmp_path, env):
    proc, _, jobs = drive(tmp_path, *SWEEP, f"hydra.sweep.dir={tmp_path / 'sweep'}", **env)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert jobs == []  # loky's workers import cli afresh: the main process's wrapper never ran
    assert statuses(tmp_path / "sweep") == ["ok"] * 3


@pytest.mark.slow
def test_a_worker_that_dies_stops_the_sweep_with_one_error_line_and_resume_finishes_it(tmp_path):
    flag = tmp_path / "die"
    flag.write_text("")
    sweep = tmp_path / "sweep"
    proc, _, jobs = drive(tmp_path, *SWEEP, f"hydra.sweep.dir={sweep}", DIE_FLAG=str(flag))
    assert proc.returncode == 1
    errors = [line for line in proc.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 1 and "worker process of the sweep died" in errors[0] and str(sweep) in errors[0]
    assert "Traceback" not in proc.stderr
    assert not flag.exists() and jobs  # one job's worker died
    assert None in statuses(sweep)  # the jobs left: no metrics.json
    resumed = subprocess.run([sys.executable, "-m", "fsmc_lab.cli", "resume", str(sweep)], cwd=tmp_path,
                             capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL)
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    assert statuses(sweep) == ["ok"] * 3


def test_the_worker_count_comes_from_the_joblib_launcher_settings_it_can_honour():
    from joblib import cpu_count

    worker_count = worker_pool.worker_count
    assert worker_count(["controller=smc,fsmc1"]) is None  # the basic launcher
    assert worker_count(["hydra/launcher=joblib"]) == cpu_count()  # n_jobs=-1: every CPU
    assert worker_count(["hydra/launcher=joblib", "hydra.launcher.n_jobs=3", "hydra.launcher.verbose=1"]) == 3
    assert worker_count(["hydra/launcher=joblib", "hydra.launcher.n_jobs=-2"]) == cpu_count() - 1
    assert worker_count(["hydra/launcher=joblib", "hydra.launcher.n_jobs=two"]) is None  # validation says why
    assert worker_count(["hydra/launcher=joblib", "hydra.launcher.max_nbytes=1M"]) is None  # loky's setting


def test_a_fork_is_unsafe_while_another_thread_runs():
    stop = threading.Event()
    thread = threading.Thread(target=stop.wait, name="waiting", daemon=True)
    thread.start()
    try:
        assert "waiting" in worker_pool.why_not_fork()
        assert worker_pool.fork_workers(2) is False and worker_pool._POOL == []
    finally:
        stop.set()
        thread.join()


def test_the_environment_can_ask_for_loky_workers(monkeypatch):
    monkeypatch.setenv(worker_pool.WORKERS_ENV, "spawn")
    assert not worker_pool.fork_wanted()
    monkeypatch.setenv(worker_pool.WORKERS_ENV, "fork")
    assert worker_pool.fork_wanted() == sys.platform.startswith("linux")


def test_an_unknown_worker_start_is_refused_in_one_line(tmp_path):
    environ = {k: v for k, v in os.environ.items() if k != "HYDRA_FULL_ERROR"}
    proc = subprocess.run([sys.executable, "-m", "fsmc_lab.cli", *SWEEP, f"hydra.sweep.dir={tmp_path / 'sweep'}"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL,
                          env={**environ, worker_pool.WORKERS_ENV: "thread"})
    assert proc.returncode == 2 and proc.stderr.count("error:") == 1 and "Traceback" not in proc.stderr
    assert "FSMC_LAB_WORKERS='thread'" in proc.stderr and "fork" in proc.stderr and "spawn" in proc.stderr
    assert not (tmp_path / "sweep").exists()


@pytest.mark.slow
@pytest.mark.parametrize("to_group", [False, True], ids=["sigterm-to-main", "sigint-to-the-group"])
def test_a_stopped_sweep_ends_its_forked_workers_and_releases_its_lock(tmp_path, to_group, process_group):
    import signal
    import time

    from fsmc_lab.experiment.directories import LOCK_FILE

    sweep = tmp_path / "sweep"
    environ = {k: v for k, v in os.environ.items() if k not in ("HYDRA_FULL_ERROR", "FSMC_LAB_WORKERS")}
    proc = subprocess.Popen([sys.executable, "-m", "fsmc_lab.cli", "run", "-m", "controller=smc,fsmc2",
                             "sim.duration=1000", "record=false", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2",
                             f"hydra.sweep.dir={sweep}"], cwd=tmp_path, env=environ, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, stdin=subprocess.DEVNULL, start_new_session=True)

    try:
        deadline = time.monotonic() + 120
        while not all((sweep / str(i) / "run.json").exists() for i in range(2)):
            assert time.monotonic() < deadline and proc.poll() is None, "both jobs did not start"
            time.sleep(0.05)
        assert len(process_group.pids(proc.pid)) == 3  # the main process and its two forked workers
        if to_group:
            os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C in a terminal
        else:
            os.kill(proc.pid, signal.SIGTERM)
        proc.wait(timeout=30)
        left = process_group.left_after(proc.pid)
    finally:
        process_group.end(proc)
    assert proc.returncode == 128 + (signal.SIGINT if to_group else signal.SIGTERM)
    assert left == [] and not (sweep / LOCK_FILE).exists()
    assert not any((sweep / str(i) / "metrics.json").exists() for i in range(2))

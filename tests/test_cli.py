"""End to end: the real ``fsmc-lab`` command line in subprocesses (issue 3, experiment layer).

Every command runs with its working directory in ``tmp_path`` and explicit ``hydra.run.dir`` /
``hydra.sweep.dir`` there, with 0.2 s of simulated time, so nothing lands in the checkout. The runs that
several tests look at (the default run, the sweeps) are made once per module.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from datetime import datetime
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from fsmc_lab.core.metrics import compute_metrics
from fsmc_lab.store.recording import read_scalar_columns
from fsmc_lab.store.runs import METRICS_FILE, RECORDING_FILE, RUN_FILE, TIMESERIES_FILE

REPO = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
SHORT = "sim.duration=0.2"
#: metrics.json fields that depend on the wall clock, not on the config.
WALL_CLOCK = {"wall_time_s", "steps_per_second", "real_time_factor"}
RUN_FILES = (RUN_FILE, TIMESERIES_FILE, RECORDING_FILE, METRICS_FILE)
CONTROLLERS = ("smc", "fsmc1", "fsmc2")
DIVERGING = "controller.k=[1e6,1e6,1e6]"  # diverges on joint speed after a few steps ...
NO_LIMITS = "robot.torque_limits=null"  # ... once the actuator limits are off (they would cap the torque)
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def fsmc_lab(*args: str, cwd: Path, timeout: float = 300) -> subprocess.CompletedProcess:
    """Run the installed CLI (the ``fsmc-lab`` script of this environment) and capture its output."""
    script = BIN / "fsmc-lab"
    command = [str(script)] if script.is_file() else [sys.executable, "-m", "fsmc_lab.cli"]
    env = {k: v for k, v in os.environ.items() if k not in ("HYDRA_FULL_ERROR", "FSMC_LAB_SWEEP_JOBS")}
    env["PYTHONIOENCODING"] = "utf-8"  # rich draws its tables with box characters
    return subprocess.run([*command, *args], cwd=cwd, env=env, capture_output=True, text=True, encoding="utf-8",
                          timeout=timeout, stdin=subprocess.DEVNULL)


def rerun_binary() -> str:
    script = BIN / "rerun"
    assert script.is_file(), f"rerun binary not found beside {sys.executable}"
    return str(script)


def ok(proc: subprocess.CompletedProcess) -> subprocess.CompletedProcess:
    assert proc.returncode == 0, f"exit {proc.returncode}\nstdout:\n{proc.stdout}\nstderr:\n{proc.stderr}"
    assert "Traceback" not in proc.stderr, proc.stderr
    return proc


def metrics_of(run_dir: Path) -> dict:
    return json.loads((run_dir / METRICS_FILE).read_text())


def config_metrics(run_dir: Path) -> dict:
    """metrics.json without the wall-clock fields."""
    return {k: v for k, v in metrics_of(run_dir).items() if k not in WALL_CLOCK}


def job_dirs(sweep_dir: Path) -> list[Path]:
    return sorted((p for p in sweep_dir.iterdir() if p.is_dir() and p.name.isdigit()), key=lambda p: int(p.name))


def job_overrides(run_dir: Path) -> list[str]:
    return yaml.safe_load((run_dir / ".hydra" / "overrides.yaml").read_text())


def core_metric_names() -> set[str]:
    """Every metric the core computes (from :func:`fsmc_lab.core.metrics.compute_metrics` on a tiny series)."""
    n = 4
    series = {"t": np.arange(n) * 1e-3, "f_n": np.ones(n), "f_d": np.ones(n), "tau": np.zeros((n, 3)),
              "e_task": np.zeros((n, 3)), "depth": np.zeros(n)}
    return set(compute_metrics(series)) | {"status", "diverged_at", "simulated_time", *WALL_CLOCK}


def assert_complete(run_dir: Path) -> None:
    assert (run_dir / ".hydra").is_dir(), f"{run_dir}: no .hydra/"
    for name in ("config.yaml", "hydra.yaml", "overrides.yaml"):
        assert (run_dir / ".hydra" / name).is_file(), f"{run_dir}: no .hydra/{name}"
    for name in RUN_FILES:
        path = run_dir / name
        assert path.is_file() and path.stat().st_size > 0, f"{run_dir}: no {name}"
    assert not list(run_dir.glob(".*.tmp")), "temporary files left behind"


def assert_rrd_verified(*paths: Path) -> None:
    proc = subprocess.run([rerun_binary(), "rrd", "verify", *map(str, paths)], capture_output=True, text=True,
                          timeout=120, stdin=subprocess.DEVNULL)
    assert proc.returncode == 0, f"rerun rrd verify failed:\n{proc.stdout}\n{proc.stderr}"


# ------------------------------------------------------------------------------------ shared runs
@pytest.fixture(scope="module")
def work(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("cli")


@pytest.fixture(scope="module")
def default_run(work):
    run_dir = work / "default"
    proc = fsmc_lab("run", SHORT, f"hydra.run.dir={run_dir}", cwd=work)
    return proc, run_dir


@pytest.fixture(scope="module")
def default_run_again(work):
    run_dir = work / "default_again"
    proc = fsmc_lab("run", SHORT, f"hydra.run.dir={run_dir}", cwd=work)
    return proc, run_dir


@pytest.fixture(scope="module")
def joblib_sweep(work):
    sweep_dir = work / "sweep_joblib"
    proc = fsmc_lab("run", "-m", f"controller={','.join(CONTROLLERS)}", "hydra/launcher=joblib",
                    "hydra.launcher.n_jobs=2", SHORT, f"hydra.sweep.dir={sweep_dir}", cwd=work)
    return proc, sweep_dir


@pytest.fixture(scope="module")
def basic_sweep(work):
    sweep_dir = work / "sweep_basic"
    proc = fsmc_lab("run", "-m", f"controller={','.join(CONTROLLERS)}", SHORT, f"hydra.sweep.dir={sweep_dir}",
                    cwd=work)
    return proc, sweep_dir


@pytest.fixture(scope="module")
def marques_sweep(work):
    # uncertainty.seed pinned on the command line: one draw, so one job per controller.
    sweep_dir = work / "sweep_marques1999"
    proc = fsmc_lab("run", "-m", "+experiment=marques1999", "uncertainty.seed=0", "hydra/launcher=joblib",
                    SHORT, f"hydra.sweep.dir={sweep_dir}", cwd=work)
    return proc, sweep_dir


# ------------------------------------------------------------------------------------ one run
def test_default_run_prints_summary_and_run_dir(default_run):
    proc, run_dir = ok(default_run[0]), default_run[1]
    assert "fsmc-lab results" in proc.stdout
    assert "force SSE" in proc.stdout
    assert re.search(r"│\s*ok\s*│", proc.stdout), proc.stdout
    assert f"run directory: {run_dir}" in proc.stdout


def test_default_run_directory(default_run):
    ok(default_run[0])
    run_dir = default_run[1]
    assert_complete(run_dir)
    assert job_overrides(run_dir) == [SHORT]

    info = json.loads((run_dir / RUN_FILE).read_text())
    assert re.fullmatch(r"[0-9a-f]{40}", info["git"]["commit"] or ""), info["git"]
    assert isinstance(info["git"]["dirty"], bool)
    packages = info["packages"]
    for name in ("fsmc-lab", "numpy", "pin", "hydra-core", "rerun-sdk", "pandas"):
        assert packages.get(name), f"run.json: no version for {name}"
    assert info["seed"] == 0
    assert info["command"] == ["fsmc-lab", "run", SHORT, f"hydra.run.dir={run_dir}"]
    started = datetime.fromisoformat(info["started"])
    assert started.tzinfo is not None
    assert info["python"].split()[0] == ".".join(map(str, sys.version_info[:3]))
    assert info["platform"]

    metrics = metrics_of(run_dir)
    assert metrics["status"] == "ok"
    assert metrics["diverged_at"] is None
    missing = core_metric_names() - set(metrics)
    assert not missing, f"metrics.json lacks {sorted(missing)}"
    assert np.isfinite(metrics["force_sse"]) and metrics["force_sse"] > 0
    assert metrics["simulated_time"] == pytest.approx(0.2)


def test_default_run_recording(default_run):
    run_dir = default_run[1]
    ok(default_run[0])
    assert_rrd_verified(run_dir / RECORDING_FILE)
    frame = pd.read_parquet(run_dir / TIMESERIES_FILE)
    assert frame["t"].iloc[-1] == pytest.approx(0.2, abs=1e-3)
    columns = read_scalar_columns(run_dir / RECORDING_FILE)
    for entity, column in (("/force/normal", "f_n"), ("/force/desired", "f_d")):
        times, values = columns[entity]
        np.testing.assert_array_equal(values, frame[column].to_numpy())
        np.testing.assert_allclose(times, frame["t"].to_numpy(), rtol=0, atol=1e-9)


def test_run_fsmc2(tmp_path):
    run_dir = tmp_path / "run"
    proc = ok(fsmc_lab("run", "controller=fsmc2", SHORT, f"hydra.run.dir={run_dir}", cwd=tmp_path))
    assert f"run directory: {run_dir}" in proc.stdout
    assert_complete(run_dir)
    assert metrics_of(run_dir)["status"] == "ok"
    config = yaml.safe_load((run_dir / ".hydra" / "config.yaml").read_text())
    assert config["controller"]["name"] == "fsmc2"
    assert json.loads((run_dir / RUN_FILE).read_text())["config"]["controller"]["name"] == "fsmc2"


def test_cfg_job_prints_config_and_runs_nothing(tmp_path):
    run_dir = tmp_path / "run"
    proc = ok(fsmc_lab("run", "--cfg", "job", "controller=fsmc2", f"hydra.run.dir={run_dir}", cwd=tmp_path))
    config = yaml.safe_load(proc.stdout)
    assert config["controller"]["name"] == "fsmc2"
    assert set(config) >= {"robot", "task", "controller", "uncertainty", "sim"}
    assert "hydra" not in config
    assert "fsmc-lab results" not in proc.stdout
    assert not run_dir.exists()
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------------------------------ sweeps
def check_sweep(proc, sweep_dir: Path, n_jobs: int) -> list[Path]:
    ok(proc)
    assert (sweep_dir / "multirun.yaml").is_file()
    runs = job_dirs(sweep_dir)
    assert [p.name for p in runs] == [str(i) for i in range(n_jobs)]
    for run_dir in runs:
        assert_complete(run_dir)
    assert "fsmc-lab results" in proc.stdout
    assert f"sweep directory: {sweep_dir}" in proc.stdout
    return runs


def test_joblib_sweep(joblib_sweep):
    proc, sweep_dir = joblib_sweep
    runs = check_sweep(proc, sweep_dir, 3)
    controllers = [yaml.safe_load((r / ".hydra" / "config.yaml").read_text())["controller"]["name"] for r in runs]
    assert controllers == list(CONTROLLERS)
    for run_dir, name in zip(runs, controllers, strict=True):
        assert metrics_of(run_dir)["status"] == "ok"
        assert f"controller={name}" in job_overrides(run_dir)
    table_rows = [line for line in proc.stdout.splitlines() if re.match(r"│\s*\d+\s*│", line)]
    assert len(table_rows) == 3, proc.stdout
    assert_rrd_verified(*(r / RECORDING_FILE for r in runs))


def test_marques1999_sweep_and_report(marques_sweep, work):
    proc, sweep_dir = marques_sweep
    runs = check_sweep(proc, sweep_dir, 3)
    controllers = set()
    for run_dir in runs:
        config = yaml.safe_load((run_dir / ".hydra" / "config.yaml").read_text())
        assert config["experiment"] == "marques1999"
        assert config["robot"]["name"] == "puma560_3link"
        assert config["uncertainty"]["name"] == "mass30"
        assert metrics_of(run_dir)["status"] == "ok"
        controllers.add(config["controller"]["name"])
    assert controllers == set(CONTROLLERS)

    out = work / "r.md"
    report = ok(fsmc_lab("report", str(sweep_dir), "--out", str(out), cwd=work))
    assert str(out) in report.stdout
    text = out.read_text()
    assert text.startswith("#")
    assert "143.8" in text
    assert re.search(r"^\|.*\|$", text, flags=re.M), "no Markdown table"
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    assert images, "no plots in the report"
    for image in images:
        path = out.parent / image
        assert path.is_file(), f"{image} missing"
        assert path.read_bytes()[:8] == PNG_SIGNATURE


def test_list_shows_every_option(tmp_path):
    proc = ok(fsmc_lab("list", cwd=tmp_path))
    sections: dict[str, list[str]] = {}
    current = None
    for line in proc.stdout.splitlines():
        if line and not line.startswith(" ") and line.endswith(":"):
            current = line[:-1]
            sections[current] = []
        elif line.strip():
            assert current is not None, line
            sections[current].append(line.split()[0])
    for group in ("robot", "task", "controller", "uncertainty", "sim", "experiment"):
        expected = sorted(p.stem for p in (REPO / "conf" / group).glob("*.yaml")
                          if p.stem != "task_default")  # an alias for the task's robot, not a robot
        assert expected and sorted(sections.get(group, [])) == expected, group
    assert "marques1999" in sections["experiment"]
    # One line of description each, a whole sentence even where the file's comment wraps.
    for line in proc.stdout.splitlines():
        if line.startswith("  "):
            assert len(line.split(maxsplit=1)) == 2, f"no description: {line!r}"
            assert line.rstrip().endswith((".", ")", '"')), f"description cut mid-sentence: {line!r}"


# ------------------------------------------------------------------------------------ determinism
def test_same_config_twice_is_identical(default_run, default_run_again):
    first, second = default_run[1], default_run_again[1]
    ok(default_run[0])
    ok(default_run_again[0])
    assert config_metrics(first) == config_metrics(second)
    a = pd.read_parquet(first / TIMESERIES_FILE)
    b = pd.read_parquet(second / TIMESERIES_FILE)
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    assert a.to_numpy().tobytes() == b.to_numpy().tobytes()


def test_basic_and_joblib_launchers_agree(basic_sweep, joblib_sweep, default_run):
    basic = check_sweep(basic_sweep[0], basic_sweep[1], 3)
    joblib = job_dirs(joblib_sweep[1])
    assert len(joblib) == 3
    for a, b in zip(basic, joblib, strict=True):
        assert job_overrides(a) == job_overrides(b)
        assert config_metrics(a) == config_metrics(b), a.name
        pd.testing.assert_frame_equal(pd.read_parquet(a / TIMESERIES_FILE), pd.read_parquet(b / TIMESERIES_FILE),
                                      check_exact=True)
    # The sweep's smc job is the single default run.
    assert config_metrics(basic[0]) == config_metrics(default_run[1])


# ------------------------------------------------------------------------------------ bad input
BAD_RUNS = [
    # (arguments, substrings the error line must contain)
    (["controller=nope"], ["controller", "nope", "smc", "fsmc1", "fsmc2"]),
    (["controller=["], ["override"]),
    (["sim.nope=1"], ["sim.nope", "dt", "duration"]),
    (["sim.dt=abc"], ["sim.dt", "abc"]),
    (["sim.dt=-1"], ["sim.dt", "> 0"]),
    (["task.ke=0"], ["task.ke", "> 0"]),
    (["controller.phi=[0,1,1]"], ["controller.phi", "> 0"]),
    (["uncertainty.scale=2"], ["uncertainty.scale", "[0, 1)"]),
    (["sim.control_period=0.0007"], ["sim.control_period", "multiple", "sim.dt"]),
    (["robot=nope"], ["robot", "nope", "puma560_3link", "arm5dof"]),
    (["-m", "controller=smc,nope"], ["controller", "nope", "smc", "fsmc2"]),
    (["controller.phi=[a,1,1]"], ["controller.phi"]),  # was a TypeError traceback
]


def assert_usage_error(proc: subprocess.CompletedProcess, expected: list[str]) -> str:
    assert proc.returncode == 2, f"exit {proc.returncode}\nstdout:\n{proc.stdout}\nstderr:\n{proc.stderr}"
    assert "Traceback" not in proc.stderr + proc.stdout
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got:\n{proc.stderr}"
    line = lines[0]
    assert line.startswith("error:"), line
    for text in expected:
        assert text in line, f"{text!r} not in {line!r}"
    return line


def bad_run_argv(args: list[str], where: Path) -> list[str]:
    return ["run", *args, SHORT, f"hydra.run.dir={where / 'run'}", f"hydra.sweep.dir={where / 'sweep'}"]


@pytest.fixture(scope="module")
def bad_results(tmp_path_factory) -> dict:
    """All the bad-input commands, two at a time (each only composes configs, so they are short)."""
    root = tmp_path_factory.mktemp("bad")
    jobs = {}
    for i, (args, _) in enumerate(BAD_RUNS):
        where = root / f"run{i}"
        jobs[" ".join(args)] = (where, bad_run_argv(args, where))
    for command in ("report", "view"):
        where = root / command
        jobs[command] = (where, [command, str(where / "nope")])
    for where, _ in jobs.values():
        where.mkdir()

    def one(key):
        where, argv = jobs[key]
        return key, (fsmc_lab(*argv, cwd=where), where)

    with ThreadPoolExecutor(max_workers=2) as pool:
        return dict(pool.map(one, jobs))


@pytest.mark.parametrize(("args", "expected"), BAD_RUNS, ids=[" ".join(a) for a, _ in BAD_RUNS])
def test_bad_run_input(bad_results, args, expected):
    proc, where = bad_results[" ".join(args)]
    assert_usage_error(proc, expected)
    assert "fsmc-lab results" not in proc.stdout
    assert list(where.iterdir()) == [], "something ran"


@pytest.mark.parametrize("command", ["report", "view"])
def test_missing_path(bad_results, command):
    proc, where = bad_results[command]
    assert_usage_error(proc, [str(where / "nope"), "does not exist"])
    assert list(where.iterdir()) == []


# ------------------------------------------------------------------------------------ divergence
def test_diverged_run_writes_everything(tmp_path):
    run_dir = tmp_path / "run"
    proc = ok(fsmc_lab("run", DIVERGING, NO_LIMITS, SHORT, f"hydra.run.dir={run_dir}", cwd=tmp_path))
    assert "diverged" in proc.stdout
    assert_complete(run_dir)
    metrics = metrics_of(run_dir)
    assert metrics["status"] == "diverged"
    assert metrics["reason"]
    assert 0 < metrics["diverged_at"] < 0.2
    assert "force_sse" in metrics
    assert_rrd_verified(run_dir / RECORDING_FILE)
    frame = pd.read_parquet(run_dir / TIMESERIES_FILE)
    assert len(frame) > 0
    assert frame["t"].iloc[-1] <= metrics["diverged_at"] + 1e-12


def test_diverged_job_does_not_stop_the_sweep(tmp_path):
    sweep_dir = tmp_path / "sweep"
    proc = fsmc_lab("run", "-m", "controller.k=[1e6,1e6,1e6],[22.67,25.21,28.32]", NO_LIMITS, SHORT,
                    f"hydra.sweep.dir={sweep_dir}", cwd=tmp_path)
    runs = check_sweep(proc, sweep_dir, 2)
    assert [metrics_of(r)["status"] for r in runs] == ["diverged", "ok"]

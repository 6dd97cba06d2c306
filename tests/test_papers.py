"""`fsmc-lab reproduce-papers`: `--only` rewrites the selected papers and nothing else, each experiment is swept
once even when two papers share it, moved-aside sweeps do not pile up, and the sweeps of a suite share one set
of warm joblib workers."""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import pytest

import fsmc_lab.report.papers as papers
from fsmc_lab.experiment.directories import LOCK_FILE, DirectoryLock, moved_aside, remove_moved_aside
from fsmc_lab.report.registry import REPORTS_DIR, load_registry


# ------------------------------------------------------------------------------- moved-aside sweeps
def _old(root: Path, name: str) -> Path:
    path = root / name
    path.mkdir(parents=True)
    (path / "multirun.yaml").write_text("{}\n")
    return path


def test_moved_aside_lists_only_this_directorys_old_results_oldest_first(tmp_path):
    for name in ("exp.old-20261215T150415Z", "exp.old-20261215T150321Z", "exp.old-20261215T150321Z-1",
                 "exp_dgain.old-20261215T150000Z", "exp.old-yesterday", "exp.older-20261215T150000Z"):
        _old(tmp_path, name)
    (tmp_path / "exp.old-20261215T140000Z").write_text("a file, not a sweep")
    assert [p.name for p in moved_aside(tmp_path / "exp")] == [
        "exp.old-20261215T150321Z", "exp.old-20261215T150321Z-1", "exp.old-20261215T150415Z"]


def test_remove_moved_aside_keeps_the_newest_and_one_in_use(tmp_path):
    for stamp in ("20261215T150321Z", "20261215T150415Z", "20261215T160000Z", "20261215T170000Z"):
        _old(tmp_path, f"exp.old-{stamp}")
    other = _old(tmp_path, "exp_dgain.old-20261215T150000Z")
    lock = DirectoryLock(tmp_path / "exp.old-20261215T150321Z")  # a resume into an old sweep, still running
    lock.acquire()
    try:
        removed = remove_moved_aside(tmp_path / "exp", keep=1)
    finally:
        lock.release()
    assert [p.name for p in removed] == ["exp.old-20261215T150415Z", "exp.old-20261215T160000Z"]
    assert [p.name for p in moved_aside(tmp_path / "exp")] == ["exp.old-20261215T150321Z",
                                                              "exp.old-20261215T170000Z"]
    assert other.is_dir()  # another experiment's (its name starts with this one's)
    assert remove_moved_aside(tmp_path / "exp", keep=0) == [tmp_path / "exp.old-20261215T150321Z",
                                                           tmp_path / "exp.old-20261215T170000Z"]
    assert not (tmp_path / "exp.old-20261215T150321Z" / LOCK_FILE).exists()


def _fake_sweep(moved: list[str], code: int):
    """An `invoke` that does what `run -m --move-existing` does to the directories, and exits with ``code``."""
    def invoke(arguments: list[str]) -> int:
        moved.append(arguments)
        sweep_dir = Path(next(a for a in arguments if a.startswith("hydra.sweep.dir=")).split("=", 1)[1].strip("'"))
        if sweep_dir.exists():
            from fsmc_lab.experiment.directories import move_aside

            move_aside(sweep_dir)  # its contents: the directory stays
        sweep_dir.mkdir(exist_ok=True)
        (sweep_dir / "multirun.yaml").write_text("{}\n")
        return code
    return invoke


@pytest.mark.parametrize(("code", "left"), [(0, 0), (1, 1)])
def test_a_completed_sweep_removes_the_moved_aside_ones_a_failed_one_keeps_the_latest(tmp_path, code, left):
    sweep = tmp_path / "marques1999"
    for stamp in ("20261215T150321Z", "20261215T150415Z"):  # two earlier sessions
        _old(tmp_path, f"marques1999.old-{stamp}")
    _old(tmp_path, "marques1999")  # the last sweep
    calls: list = []
    assert papers.run_experiment("marques1999", sweep, invoke=_fake_sweep(calls, code)) == code
    assert calls[0][:4] == ["run", "-m", "--move-existing", "+experiment=marques1999"]
    kept = moved_aside(sweep)
    assert len(kept) == left
    if left:  # the previous sweep (moved aside just now), not the ones of the earlier sessions
        assert kept[0].name > "marques1999.old-20261215T150415Z"
    assert (sweep / "multirun.yaml").is_file()


# ------------------------------------------------------------------------------- selection
def test_an_experiment_two_papers_share_is_swept_once():
    registry = load_registry()
    shared = set(registry["marques1999"]["experiments"]) & set(registry["marques1999_baselines"]["experiments"])
    assert shared  # the baselines report reuses the M99 sweeps
    both = papers.selected_experiments(registry, ["marques1999", "marques1999_baselines"])
    assert len(both) == len(set(both)) == len(set(registry["marques1999"]["experiments"])
                                               | set(registry["marques1999_baselines"]["experiments"]))
    everything = papers.selected_experiments(registry, None)
    assert len(everything) == len(set(everything))
    assert set(everything) == {e for entry in registry.values() for e in entry["experiments"]}


def test_only_rewrites_the_selected_paper_and_keeps_every_other_section_as_committed(tmp_path, monkeypatch):
    """Every paper's sweeps are on this machine; `--only marques1999_baselines` writes its report and its index
    section only, and the other sections are the committed index's, byte for byte."""
    registry = load_registry()
    sweeps = tmp_path / "sweeps"
    for experiment in papers.selected_experiments(registry, None):
        (sweeps / experiment).mkdir(parents=True)
    written, swept = [], []
    monkeypatch.setattr(papers, "load_runs", lambda dirs: [Path(d).name for d in dirs])
    monkeypatch.setattr(papers, "write_report", lambda df, out, **kw: written.append(Path(out).name))
    monkeypatch.setattr(papers, "evaluate_rows", lambda df, rows: [])
    monkeypatch.setattr(papers, "paper_index",
                        lambda entry, df, results=None: ([], [f"## [{entry['title']}](new)", "", "fresh", ""]))

    def invoke(arguments):
        swept.append(arguments[3].removeprefix("+experiment="))
        return 0
    out = tmp_path / "out"
    timings: list = []
    index = papers.reproduce_papers(only=["marques1999_baselines"], sweeps_root=sweeps, out_dir=out,
                                    invoke=invoke, timings=timings)
    assert swept == registry["marques1999_baselines"]["experiments"]
    assert [row["experiment"] for row in timings] == swept
    assert written == [registry["marques1999_baselines"]["report"]]
    # (the report itself was stubbed); the verdict matrix is drawn from every section's counts
    assert sorted(p.name for p in out.iterdir()) == ["README.md", papers.MATRIX_PNG]
    text = index.read_text(encoding="utf-8")
    assert text.count("fresh") == 1
    committed = (REPORTS_DIR / "README.md").read_text(encoding="utf-8")
    for name, entry in registry.items():
        section = papers._committed_section(name, entry, REPORTS_DIR / "README.md")
        if name != "marques1999_baselines" and section:
            assert "\n".join(section).rstrip() in text
            assert "\n".join(section).rstrip() in committed
            glance = papers._committed_glance(entry, REPORTS_DIR / "README.md")  # its short table as committed too
            assert glance and "\n".join(glance).rstrip() in text


# ------------------------------------------------------------------------------- sweeps and reports at a time
def _timed_sweep(arguments: list[str]) -> int:
    """An `invoke` (module-level: the suite's processes get it by name) that makes a sweep of two job
    directories, noting when and in which process; ``+experiment=bad`` fails."""
    import time

    experiment = arguments[3].removeprefix("+experiment=")
    sweep_dir = Path(arguments[-1].split("=", 1)[1].strip("'"))
    started = time.time()
    print(f"job line of {experiment}", flush=True)  # what Hydra and the summary table print, on both streams
    for step in range(3):
        os.write(2, f"stderr line {step} of {experiment}\n".encode())
        time.sleep(0.02 if experiment == "bad" else 0.1)
    for job in ("0", "1"):
        (sweep_dir / job).mkdir(parents=True, exist_ok=True)
    (sweep_dir / "multirun.yaml").write_text("{}\n")
    (sweep_dir / "swept.json").write_text(json.dumps({"pid": os.getpid(), "start": started, "end": time.time(),
                                                      "argv": sys.argv}))
    return 1 if experiment == "bad" else 0


def _report_stub(entry, sweeps_root, reports_dir, out_dir):
    """write_paper_report's stand-in: when it started, and what it found swept."""
    import time

    started = time.time()
    found = {e: json.loads((sweeps_root / e / "swept.json").read_text()) for e in entry["experiments"]}
    (out_dir / entry["report"]).write_text(json.dumps({"start": started, "pid": os.getpid(), "found": found}))
    return [f"glance {entry['report']}"], [f"section {entry['report']}"]


def _papers(*experiment_lists):
    return [(f"p{i}", {"experiments": list(experiments), "report": f"p{i}.md"})
            for i, experiments in enumerate(experiment_lists)]


def test_each_report_starts_once_its_experiments_are_swept_two_tasks_at_a_time(tmp_path, monkeypatch):
    monkeypatch.setattr(papers, "write_paper_report", _report_stub)  # the forked processes see it too
    monkeypatch.setattr(papers, "sweep_size", {"a": 4, "b": 1, "c": 3, "d": 2}.get)
    monkeypatch.setattr(sys, "argv", ["fsmc-lab", "reproduce-papers", "--jobs", "2"])
    selected = _papers(["a", "b"], ["b", "c"], ["d"])
    lines: list[str] = []
    rows, written = papers.sweep_and_report(selected, tmp_path / "sweeps", tmp_path, tmp_path, _timed_sweep,
                                            echo=lines.append, at_once=2)
    assert [row["experiment"] for row in rows] == ["a", "b", "c", "d"]  # the papers' order, each once
    assert all(row["jobs"] == 2 and row["code"] == 0 for row in rows)
    swept = {e: json.loads((tmp_path / "sweeps" / e / "swept.json").read_text()) for e in "abcd"}
    assert len({s["pid"] for s in swept.values()}) == 2 and os.getpid() not in {s["pid"] for s in swept.values()}
    assert all(s["argv"] == ["fsmc-lab", "reproduce-papers", "--jobs", "2"] for s in swept.values())
    for name, entry in selected:
        report = json.loads((tmp_path / entry["report"]).read_text())
        assert set(report["found"]) == set(entry["experiments"])
        assert report["start"] >= max(swept[e]["end"] for e in entry["experiments"])
        assert written[name] == ([f"glance {entry['report']}"], [f"section {entry['report']}"])
    # p0 and p1 have the most runs (5 and 4): their experiments go first, largest first; p2's d last
    assert sorted(swept, key=lambda e: swept[e]["start"])[-1] == "d"
    counted = [line.split(":")[0].split(" experiment ") for line in lines if " experiment " in line]
    assert [count for count, _ in counted] == ["[1/4]", "[2/4]", "[3/4]", "[4/4]"]
    assert sorted(experiment for _, experiment in counted) == ["a", "b", "c", "d"]
    assert sum(line.startswith("report ") for line in lines) == 3
    assert "4 experiments (8 jobs) and 3 reports" in lines[-1]


def test_two_sweeps_at_once_write_their_output_to_their_own_logs(tmp_path, monkeypatch, capfd):
    """Swept two at a time, each experiment's output (stdout and stderr, down to the file descriptors) goes to
    SWEEPS/EXPERIMENT.log, whole and its own; the terminal gets the counted lines only."""
    monkeypatch.setattr(papers, "write_paper_report", _report_stub)
    monkeypatch.setattr(papers, "sweep_size", {"a": 2, "b": 1, "c": 1}.get)
    lines: list[str] = []
    papers.sweep_and_report(_papers(["a", "b"], ["c"]), tmp_path / "sweeps", tmp_path, tmp_path, _timed_sweep,
                            echo=lines.append, at_once=2)
    captured = capfd.readouterr()
    assert "line" not in captured.out + captured.err
    for experiment in "abc":
        log = (tmp_path / "sweeps" / f"{experiment}.log").read_text().splitlines()
        assert sorted(log) == sorted([f"job line of {experiment}",
                                      *(f"stderr line {i} of {experiment}" for i in range(3))]), log
    assert len([line for line in lines if " experiment " in line]) == 3


def test_a_failed_experiment_stops_new_tasks_and_is_named(tmp_path, monkeypatch):
    monkeypatch.setattr(papers, "write_paper_report", _report_stub)
    monkeypatch.setattr(papers, "sweep_size", {"bad": 9, "a": 1, "b": 1, "c": 1}.get)
    selected = _papers(["bad", "a"], ["b"], ["c"])
    lines: list[str] = []
    log = tmp_path / "sweeps" / "bad.log"
    with pytest.raises(RuntimeError, match=f"experiment bad failed with exit code 1 \\(its output: {log}\\)"):
        papers.sweep_and_report(selected, tmp_path / "sweeps", tmp_path, tmp_path, _timed_sweep, echo=lines.append,
                                at_once=2)
    assert not (tmp_path / "p0.md").exists()  # its experiment failed: no report
    failed = next(i for i, line in enumerate(lines) if "experiment bad:" in line)
    assert lines[failed].endswith("FAILED (exit code 1)")
    assert lines[failed + 1] == f"  the last lines of {log}:" and "  | stderr line 2 of bad" in lines[failed + 2:]
    # bad ran first and failed first: the task beside it (a) ends, nothing starts after the failure
    assert [e for e in ("a", "b", "c") if (tmp_path / "sweeps" / e / "swept.json").exists()] == ["a"]


@pytest.mark.slow
def test_ctrl_c_of_the_suite_ends_every_process_with_one_line(tmp_path, process_group):
    """Ctrl-C in a terminal (SIGINT to the process group) while experiments sweep two at a time: exit 130, one
    `error: interrupted` line naming where the sweeps are, no traceback, no process left, no report written."""
    import signal
    import subprocess
    import time

    sweeps, out = tmp_path / "sweeps", tmp_path / "out"
    environ = {k: v for k, v in os.environ.items() if k not in ("HYDRA_FULL_ERROR", "FSMC_LAB_WORKERS")}
    proc = subprocess.Popen([sys.executable, "-m", "fsmc_lab.cli", "reproduce-papers", "--only", "marques1999",
                             "--sweeps-dir", str(sweeps), "--out-dir", str(out)], cwd=papers.PROJECT_ROOT,
                            env=environ, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            stdin=subprocess.DEVNULL, start_new_session=True)

    try:
        deadline = time.monotonic() + 120
        while len(list(sweeps.glob("*/*/run.json"))) < 2:  # jobs of the first two experiments under way
            assert time.monotonic() < deadline and proc.poll() is None, "no job started"
            time.sleep(0.05)
        assert len(process_group.pids(proc.pid)) >= 3  # the main process and its two sweeping processes
        os.killpg(proc.pid, signal.SIGINT)
        _, stderr = proc.communicate(timeout=60)
        left = process_group.left_after(proc.pid)
    finally:
        process_group.end(proc)
    assert proc.returncode == 130, stderr[-2000:]
    assert "Traceback" not in stderr
    errors = [line for line in stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 1 and "interrupted" in errors[0] and str(sweeps) in errors[0], errors
    assert left == [] and not (out / "README.md").exists()


def test_sweep_size_counts_an_experiments_runs_from_its_file():
    assert papers.sweep_size("benchmark_plane") == 7 * 3  # controller: 7 values × draws=3
    assert papers.sweep_size("robustness") == 3 * 50  # three controllers, 50 draws each
    assert papers.sweep_size("no_such_experiment") == 1


# ------------------------------------------------------------------------------- in one process
def test_in_process_invoke_returns_the_exit_code_and_restores_argv():
    import typer

    app = typer.Typer()

    @app.command()
    def go(code: int) -> None:
        sys.argv = ["changed"]
        if code == 3:
            raise SystemExit(3)  # Hydra's way
        if code:
            raise typer.Exit(code)

    invoke = papers.in_process_invoke(app)
    argv = list(sys.argv)
    assert [invoke([str(code)]) for code in (0, 1, 3)] == [0, 1, 3]
    assert sys.argv == argv


@pytest.mark.slow
@pytest.mark.parametrize("start", ["fork", "spawn"])
def test_two_sweeps_in_one_process_share_the_joblib_workers(tmp_path, start):
    """The second experiment's sweep runs on the worker processes the first one started: forked ones kept
    across the suite's commands (reproduce_papers runs its experiments in kept_across_commands), or loky's."""
    import subprocess

    script = f"""
import json, sys
from joblib.externals.loky import reusable_executor as loky
from fsmc_lab.experiment import workers as worker_pool
from fsmc_lab.cli.commands import app
from fsmc_lab.report.papers import in_process_invoke
invoke, workers = in_process_invoke(app), []
with worker_pool.kept_across_commands():
    for k in range(2):
        code = invoke(["run", "-m", "controller=smc,fsmc2", "sim.duration=0.05", "record=false",
                       "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", "hydra.sweep.dir={tmp_path}/" + str(k)])
        assert code == 0, code
        pool = worker_pool._POOL[0] if worker_pool._POOL else None
        workers.append([pool is not None, sorted(pool._processes) if pool else sorted(loky._executor._processes)])
print(json.dumps([workers, worker_pool._POOL == []]))
"""
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300,
                          env={**os.environ, "PYTHONHASHSEED": "0", "FSMC_LAB_WORKERS": start})
    assert proc.returncode == 0, proc.stderr
    (first, second), stopped = json.loads(proc.stdout.strip().splitlines()[-1])
    assert first[0] == (start == "fork") and len(first[1]) == 2 and first == second
    assert stopped  # the forked ones end with the block
    for k in range(2):
        for job in range(2):
            assert json.loads((tmp_path / str(k) / str(job) / "metrics.json").read_text())["status"] == "ok"


@pytest.mark.slow
def test_reports_written_two_at_a_time_equal_the_ones_written_one_after_the_other(tmp_path, monkeypatch):
    """Two papers' reports from two small real sweeps: the parallel path (largest first, in joblib workers)
    writes the same files and index as the serial one."""
    import filecmp
    import subprocess

    sweeps = tmp_path / "sweeps"
    # The second paper has more runs: written first, so the index must be put back in registry order.
    for experiment, controllers in (("small_a", "fsmc1"), ("small_b", "smc,fsmc2")):
        proc = subprocess.run([sys.executable, "-m", "fsmc_lab.cli", "run", "-m", f"controller={controllers}",
                               "sim.duration=0.05", "record=false", f"hydra.sweep.dir={sweeps / experiment}"],
                              capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL)
        assert proc.returncode == 0, proc.stderr[-2000:]
    template = load_registry()["marques1999"]
    registry = {name: {**template, "title": f"Paper {name}", "report": f"{name}.md", "experiments": [experiment],
                       "notes": None}
                for name, experiment in (("first", "small_a"), ("second", "small_b"))}
    monkeypatch.setattr(papers, "load_registry", lambda: registry)
    assert papers._time_series_bytes(sweeps, registry["second"]) > papers._time_series_bytes(sweeps, registry["first"])
    for jobs in (1, 2):
        papers.reproduce_papers(run=False, sweeps_root=sweeps, reports_dir=tmp_path / "committed",
                                out_dir=tmp_path / f"out{jobs}", report_jobs=jobs)
    serial, parallel = tmp_path / "out1", tmp_path / "out2"
    assert sorted(p.name for p in serial.iterdir()) == sorted(p.name for p in parallel.iterdir())
    assert {"first.md", "second.md", "README.md"} <= {p.name for p in serial.iterdir()}
    for path in serial.rglob("*"):
        if path.is_file():
            assert filecmp.cmp(path, parallel / path.relative_to(serial), shallow=False), path
    index = (serial / "README.md").read_text()
    assert index.index("Paper first") < index.index("Paper second")  # registry order, whatever the writing order


def test_output_to_leaves_no_logging_handler_on_its_closed_log(tmp_path):
    """Hydra's job logging binds its console handler to sys.stdout as it is while the sweep runs (the log file);
    after the block the handler writes to the stdout of before, so a later warning (a report's, in the same
    process) is printed, not a logging error about a closed file."""
    import logging

    log, before = tmp_path / "x.log", sys.stdout
    logger = logging.getLogger("fsmc_lab.test_output_to")
    logger.propagate = False  # the root logger's handlers are whatever earlier tests in this process left
    with papers.output_to(log):
        handler = logging.StreamHandler(sys.stdout)
        logger.addHandler(handler)
        logger.warning("inside")
    try:
        assert handler.stream is before
        assert log.read_text() == "inside\n"
    finally:
        logger.removeHandler(handler)


def test_a_suite_process_ignores_ctrl_c_and_leaves_ending_it_to_the_main_process(capfd):
    """Ctrl-C reaches the whole process group; an idle suite process (between two tasks) would die printing a
    KeyboardInterrupt traceback. It ignores SIGINT: still alive and silent after one, the main process ends it."""
    import signal
    import time

    executor = papers.suite_processes(1)
    try:
        pid = executor.submit(os.getpid).result(timeout=60)
        os.kill(pid, signal.SIGINT)
        time.sleep(0.3)
        assert executor.submit(os.getpid).result(timeout=60) == pid
    finally:
        executor.shutdown(wait=True)
    assert "Traceback" not in capfd.readouterr().err

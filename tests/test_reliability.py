"""Reliability: run and sweep directories never mix or go stale, damaged inputs get one-line errors, sweep
workers end with their parent, and a wheel carries every data file of the package.

Directory and process cases run the real ``fsmc-lab`` in subprocesses and kill by pid; the damaged-file
cases call the typer app in-process (same code path before Hydra starts, a fraction of the time). Every
refusal must be exit 2 with exactly one ``error:`` line on stderr, naming the file or key, and no traceback.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from fsmc_lab.cli.commands import app
from fsmc_lab.experiment.directories import LOCK_FILE, DirectoryError, DirectoryLock, claim, previous_results, read_lock
from fsmc_lab.experiment.sweeps import quote_override_value
from fsmc_lab.store.runs import METRICS_FILE, RUN_FILE, TIMESERIES_FILE

REPO = Path(__file__).resolve().parents[1]
CLI = [sys.executable, "-m", "fsmc_lab.cli"]
SHORT = ["sim.duration=0.05", "record=false"]
#: A job busy for many seconds of wall time (jobs are killed long before): 60 s simulated on the Python
#: reference (≈ 16 s; the compiled loop runs it in under a second).
LONG = ["sim.duration=60", "record=false", "sim.backend=python"]


# ------------------------------------------------------------------------------------------ helpers
def fsmc_lab(*args: str, cwd: Path | None = None, timeout: float = 120) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("HYDRA_FULL_ERROR", "FSMC_LAB_RESUME_JOBS")}
    return subprocess.run([*CLI, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL)


def start(*args: str, cwd: Path) -> subprocess.Popen:
    """A CLI process in its own session (so a test can end it and everything it started)."""
    return subprocess.Popen([*CLI, *args], cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            stdin=subprocess.DEVNULL, start_new_session=True)


def wait_for(condition, timeout: float = 60, what: str = "condition") -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.05)


def end_session(proc: subprocess.Popen) -> None:
    """SIGKILL the process group a test started (by its id) and reap the leader."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.wait(timeout=30)


def refused(code: int, stderr: str, *names: str) -> str:
    """Assert a clean refusal: exit 2, one ``error:`` line naming ``names``, no traceback."""
    lines = [line for line in stderr.splitlines() if line.strip()]
    errors = [line for line in lines if line.startswith("error: ")]
    assert code == 2, f"exit {code}, stderr:\n{stderr}"
    assert "Traceback" not in stderr, stderr
    assert len(errors) == 1, stderr
    for name in names:
        assert name in errors[0], f"{name!r} not in {errors[0]!r}"
    return errors[0]


def invoke(*args: str):
    """The typer app in-process; returns (exit code, stderr)."""
    result = CliRunner().invoke(app, list(args))
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise result.exception
    return result.exit_code, result.stderr


def metrics(run_dir: Path) -> dict:
    return json.loads((run_dir / METRICS_FILE).read_text())


def saved_without(run_dir: Path, line: str) -> None:
    """Take ``line`` (a key as Hydra wrote it) out of the run's saved config, as in a run saved before the key."""
    config = run_dir / ".hydra" / "config.yaml"
    text = config.read_text()
    assert line in text
    config.write_text(text.replace(line, ""))


def saved_controller(run_dir: Path) -> str:
    import yaml

    return yaml.safe_load((run_dir / ".hydra" / "config.yaml").read_text())["controller"]["name"]


def descendants(pid: int) -> list[int]:
    """Every live process below ``pid`` (from /proc)."""
    children: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        children.setdefault(int(fields[1]), []).append(int(stat.parent.name))
    found, todo = [], [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            found.append(child)
            todo.append(child)
    return found


def alive(pid: int) -> bool:
    """Running (a zombie waiting to be reaped counts as ended)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


# ------------------------------------------------------------------------------------------ locks (units)
def test_previous_results_names_what_marks_a_run_or_a_sweep(tmp_path):
    assert previous_results(tmp_path / "absent") == []
    assert previous_results(tmp_path) == []
    (tmp_path / "notes.txt").write_text("not a run")
    (tmp_path / LOCK_FILE).write_text("{}")
    assert previous_results(tmp_path) == []
    (tmp_path / METRICS_FILE).write_text("{}")
    (tmp_path / "3" / ".hydra").mkdir(parents=True)
    assert previous_results(tmp_path) == [METRICS_FILE, "1 job directory"]


def test_a_lock_is_exclusive_and_removed_on_release(tmp_path):
    first, second = DirectoryLock(tmp_path / "d"), DirectoryLock(tmp_path / "d")
    assert first.acquire() is None
    owner = read_lock(first.path)
    assert owner["pid"] == os.getpid() and owner["host"]
    with pytest.raises(DirectoryError, match=rf"in use by pid {os.getpid()} "):
        second.acquire()
    first.release()
    assert not first.path.exists()
    assert second.acquire() is None  # free again
    second.release()


def test_a_lock_file_nobody_holds_is_stale_and_taken_over(tmp_path):
    (tmp_path / LOCK_FILE).write_text(json.dumps({"pid": 999_999_999, "host": "elsewhere", "started": "then"}))
    lock = DirectoryLock(tmp_path)
    stale = lock.acquire()
    assert stale["pid"] == 999_999_999
    assert read_lock(lock.path)["pid"] == os.getpid()
    lock.release()


def test_claim_refuses_an_earlier_run_and_moves_it_aside_when_asked(tmp_path):
    run_dir = tmp_path / "run"
    (run_dir / ".hydra").mkdir(parents=True)
    (run_dir / METRICS_FILE).write_text('{"force_sse": 1.0}')
    with pytest.raises(DirectoryError, match=r"hydra.run.dir=.*already holds a run \(\.hydra, metrics.json\)"):
        claim(run_dir, "run", key="hydra.run.dir")
    assert not (run_dir / LOCK_FILE).exists()  # a refused claim leaves no lock behind
    lock, notes = claim(run_dir, "run", move_existing=True)
    moved = [p for p in tmp_path.iterdir() if p.name.startswith("run.old-")]
    assert len(moved) == 1 and json.loads((moved[0] / METRICS_FILE).read_text()) == {"force_sse": 1.0}
    assert sorted(p.name for p in run_dir.iterdir()) == [LOCK_FILE]
    assert str(moved[0]) in notes[0]
    lock.release()


def test_claim_on_an_unwritable_place_is_a_directory_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(DirectoryError, match="cannot create the directory"):
        claim(blocker / "run", "run")


@given(st.text(alphabet=st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00$"), min_size=1))
def test_quoted_override_values_parse_back_to_the_same_text(value):
    from hydra.core.override_parser.overrides_parser import OverridesParser

    override = OverridesParser.create().parse_override(f"hydra.sweep.dir={quote_override_value(value)}")
    assert override.value() == value


@pytest.mark.slow
def test_a_lock_held_by_another_process_is_refused_then_stale_after_its_sigkill(tmp_path):
    holder = subprocess.Popen([sys.executable, "-c", "import sys, time; from fsmc_lab.experiment.directories import "
                               "DirectoryLock; DirectoryLock(sys.argv[1]).acquire(); print('held', flush=True); "
                               "time.sleep(60)", str(tmp_path)], stdout=subprocess.PIPE, text=True,
                              start_new_session=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(DirectoryError, match=rf"in use by pid {holder.pid} "):
            DirectoryLock(tmp_path).acquire()
    finally:
        end_session(holder)
    lock = DirectoryLock(tmp_path)
    assert lock.acquire()["pid"] == holder.pid  # its lock file is left; the kernel dropped the flock
    lock.release()


# ------------------------------------------------------------------------------------------ run directories
@pytest.mark.slow
def test_a_second_run_in_a_run_directory_is_refused_and_leaves_the_first_intact(tmp_path):
    run_dir = tmp_path / "run"
    first = fsmc_lab("run", "controller=smc", *SHORT, f"hydra.run.dir={run_dir}", cwd=tmp_path)
    assert first.returncode == 0, first.stderr
    assert not (run_dir / LOCK_FILE).exists()  # released at the end
    before = {p.relative_to(run_dir): p.read_bytes() for p in run_dir.rglob("*") if p.is_file()}
    second = fsmc_lab("run", "controller=fsmc2", *SHORT, f"hydra.run.dir={run_dir}", cwd=tmp_path)
    refused(second.returncode, second.stderr, f"hydra.run.dir={run_dir}", "already holds a run", "--move-existing")
    after = {p.relative_to(run_dir): p.read_bytes() for p in run_dir.rglob("*") if p.is_file()}
    assert after == before
    assert saved_controller(run_dir) == "smc"


@pytest.mark.slow
def test_a_killed_rerun_with_move_existing_never_shows_the_old_metrics_beside_its_config(tmp_path):
    run_dir = tmp_path / "run"
    assert fsmc_lab("run", "controller=smc", *SHORT, f"hydra.run.dir={run_dir}", cwd=tmp_path).returncode == 0
    old_metrics = metrics(run_dir)
    rerun = start("run", "--move-existing", "controller=fsmc2", *LONG, f"hydra.run.dir={run_dir}", cwd=tmp_path)
    try:
        wait_for(lambda: any(tmp_path.glob("run.old-*")) and (run_dir / RUN_FILE).exists(),
                 what="the old run moved aside and the rerun's run.json")
    finally:
        end_session(rerun)
    assert saved_controller(run_dir) == "fsmc2"
    assert not (run_dir / METRICS_FILE).exists()  # the killed rerun is incomplete, not the old result
    (moved,) = [p for p in tmp_path.iterdir() if p.name.startswith("run.old-")]
    assert saved_controller(moved) == "smc" and metrics(moved) == old_metrics


@pytest.mark.slow
def test_a_run_in_a_sweep_directory_is_refused(tmp_path):
    sweep = tmp_path / "sweep"
    assert fsmc_lab("run", "-m", "controller=smc", *SHORT, f"hydra.sweep.dir={sweep}", cwd=tmp_path).returncode == 0
    proc = fsmc_lab("run", *SHORT, f"hydra.run.dir={sweep}", cwd=tmp_path)
    refused(proc.returncode, proc.stderr, str(sweep), "already holds a sweep", "multirun.yaml")


@pytest.mark.slow
def test_a_new_sweep_into_a_finished_sweep_is_refused_or_moves_it_aside(tmp_path):
    sweep = tmp_path / "sweep"
    assert fsmc_lab("run", "-m", "controller=smc,fsmc1", *SHORT, f"hydra.sweep.dir={sweep}",
                    cwd=tmp_path).returncode == 0
    old = {i: metrics(sweep / str(i)) for i in range(2)}
    again = fsmc_lab("run", "-m", "controller=fsmc2", *SHORT, f"hydra.sweep.dir={sweep}", cwd=tmp_path)
    refused(again.returncode, again.stderr, f"hydra.sweep.dir={sweep}", "already holds a sweep", "2 job directories")
    assert {i: metrics(sweep / str(i)) for i in range(2)} == old
    moved = fsmc_lab("run", "-m", "--move-existing", "controller=fsmc2", *SHORT, f"hydra.sweep.dir={sweep}",
                     cwd=tmp_path)
    assert moved.returncode == 0, moved.stderr
    assert "note: moved the earlier result" in moved.stderr
    assert sorted(p.name for p in sweep.iterdir()) == ["0", "multirun.yaml"]
    assert saved_controller(sweep / "0") == "fsmc2"
    (old_dir,) = [p for p in tmp_path.iterdir() if p.name.startswith("sweep.old-")]
    assert {i: metrics(old_dir / str(i)) for i in range(2)} == old


@pytest.mark.slow
def test_a_running_sweep_locks_its_directory_and_a_stale_lock_is_taken_over(tmp_path):
    sweep = tmp_path / "sweep"
    first = start("run", "-m", "controller=smc,fsmc2", *LONG, f"hydra.sweep.dir={sweep}", cwd=tmp_path)
    try:
        wait_for(lambda: (sweep / LOCK_FILE).exists() and read_lock(sweep / LOCK_FILE).get("pid") == first.pid,
                 what="the sweep's lock")
        second = fsmc_lab("run", "-m", "controller=smc", *SHORT, f"hydra.sweep.dir={sweep}", cwd=tmp_path)
        refused(second.returncode, second.stderr, str(sweep), f"in use by pid {first.pid} on ")
        resumed = fsmc_lab("resume", str(sweep), cwd=tmp_path)
        refused(resumed.returncode, resumed.stderr, str(sweep), f"in use by pid {first.pid} on ")
        assert not (sweep / "1").exists()  # neither wrote a job
    finally:
        end_session(first)
    assert read_lock(sweep / LOCK_FILE)["pid"] == first.pid  # left behind by the SIGKILL: stale
    taken = fsmc_lab("run", "-m", "--move-existing", "controller=smc", *SHORT, f"hydra.sweep.dir={sweep}",
                     cwd=tmp_path)
    assert taken.returncode == 0, taken.stderr
    assert f"took over the stale lock of pid {first.pid} " in taken.stderr
    assert not (sweep / LOCK_FILE).exists()
    assert metrics(sweep / "0")["status"] == "ok"


@pytest.mark.slow
def test_two_sweeps_started_at_once_into_one_directory_one_is_refused(tmp_path):
    sweep = tmp_path / "sweep"
    both = [start("run", "-m", f"controller={c}", *LONG, f"hydra.sweep.dir={sweep}", cwd=tmp_path)
            for c in ("smc,fsmc1", "fsmc2,fsmc1")]
    try:
        wait_for(lambda: any(proc.poll() is not None for proc in both), what="one sweep to be refused")
        (loser,) = [proc for proc in both if proc.poll() is not None]
        (winner,) = [proc for proc in both if proc is not loser]
        refused(loser.returncode, loser.stderr.read(), str(sweep), f"in use by pid {winner.pid} ")
        wait_for(lambda: (sweep / "0" / RUN_FILE).exists(), what="the other sweep's first job")
        assert read_lock(sweep / LOCK_FILE)["pid"] == winner.pid
        assert winner.poll() is None
    finally:
        for proc in both:
            end_session(proc)


@pytest.mark.slow
def test_sigterm_of_a_sweep_removes_its_lock(tmp_path):
    sweep = tmp_path / "sweep"
    proc = start("run", "-m", "controller=smc,fsmc2", *LONG, f"hydra.sweep.dir={sweep}", cwd=tmp_path)
    try:
        wait_for(lambda: (sweep / "0" / RUN_FILE).exists(), what="the first job")
        os.kill(proc.pid, signal.SIGTERM)
        proc.wait(timeout=20)
    finally:
        end_session(proc)
    assert proc.returncode == 128 + signal.SIGTERM
    assert not (sweep / LOCK_FILE).exists()


@pytest.mark.slow
def test_joblib_workers_end_when_the_sweep_is_sigkilled(tmp_path):
    sweep = tmp_path / "sweep"
    proc = start("run", "-m", "controller=smc,fsmc2", *LONG, "hydra/launcher=joblib", "hydra.launcher.n_jobs=2",
                 f"hydra.sweep.dir={sweep}", cwd=tmp_path)
    try:
        wait_for(lambda: all((sweep / str(i) / RUN_FILE).exists() for i in range(2)), what="both jobs running")
        workers = descendants(proc.pid)
        assert len(workers) >= 2, workers  # two loky workers (and joblib's resource trackers)
        os.kill(proc.pid, signal.SIGKILL)
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline and any(alive(pid) for pid in workers):
            time.sleep(0.1)
        survivors = [pid for pid in workers if alive(pid)]
    finally:
        end_session(proc)
    for pid in survivors:  # do not leave them running even when the test fails
        os.kill(pid, signal.SIGKILL)
    assert survivors == [], f"workers still running 5 s after the sweep's SIGKILL: {survivors}"
    assert not any((sweep / str(i) / METRICS_FILE).exists() for i in range(2))


@pytest.mark.slow
def test_launcher_worker_count_zero_is_refused_before_the_sweep_directory_exists(tmp_path):
    sweep = tmp_path / "sweep"
    proc = fsmc_lab("run", "-m", "controller=smc,fsmc2", *SHORT, "hydra/launcher=joblib", "hydra.launcher.n_jobs=0",
                    f"hydra.sweep.dir={sweep}", cwd=tmp_path)
    refused(proc.returncode, proc.stderr, "hydra.launcher.n_jobs=0", "allowed")
    assert not sweep.exists()


@pytest.mark.slow
@pytest.mark.parametrize("mode,key", [([], "hydra.run.dir"), (["-m"], "hydra.sweep.dir")])
def test_an_unresolvable_output_directory_is_refused(tmp_path, mode, key):
    # Hydra only warns when a callback raises: the guard must refuse, not let the run start unguarded.
    proc = fsmc_lab("run", *mode, *SHORT, f"{key}={tmp_path}/${{oc.env:FSMC_LAB_TEST_UNSET_VARIABLE}}",
                    cwd=tmp_path)
    refused(proc.returncode, proc.stderr, key, "cannot be resolved", "FSMC_LAB_TEST_UNSET_VARIABLE")
    assert "Warning" not in proc.stderr and list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_an_unwritable_output_directory_is_refused(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    proc = fsmc_lab("run", *SHORT, f"hydra.run.dir={blocker / 'run'}", cwd=tmp_path)
    refused(proc.returncode, proc.stderr, str(blocker / "run"), "cannot create the directory")
    if os.geteuid() != 0:  # root writes through file modes
        readonly = tmp_path / "readonly"
        readonly.mkdir(mode=0o555)
        proc = fsmc_lab("run", *SHORT, f"hydra.run.dir={readonly / 'run'}", cwd=tmp_path)
        refused(proc.returncode, proc.stderr, str(readonly / "run"))


@pytest.mark.slow
def test_resume_works_on_a_sweep_path_hydra_would_not_parse_bare(tmp_path):
    sweep = tmp_path / "a b,c ünïcødé=δ it's"  # a space, a comma, non-ASCII letters, '=' and a quote
    proc = fsmc_lab("run", "-m", "controller=smc,fsmc2", *SHORT,
                    f"hydra.sweep.dir={quote_override_value(str(sweep))}", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    done = metrics(sweep / "1")
    (sweep / "1" / METRICS_FILE).unlink()
    resumed = fsmc_lab("resume", str(sweep), cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr
    assert "1 of 2 jobs complete; relaunching 1" in resumed.stdout
    again = metrics(sweep / "1")
    for key in ("force_sse", "force_error_rms", "status"):
        assert again[key] == done[key]


# ------------------------------------------------------------------------------------------ damaged inputs
@pytest.fixture(scope="module")
def good_run(tmp_path_factory) -> Path:
    run_dir = tmp_path_factory.mktemp("reliability") / "run"
    proc = fsmc_lab("run", "controller=fsmc2", "sim.duration=0.1", "record=false", f"hydra.run.dir={run_dir}")
    assert proc.returncode == 0, proc.stderr
    return run_dir


@pytest.fixture(scope="module")
def good_sweep(tmp_path_factory) -> Path:
    sweep = tmp_path_factory.mktemp("reliability") / "sweep"
    proc = fsmc_lab("run", "-m", "controller=smc,fsmc2", *SHORT, f"hydra.sweep.dir={sweep}")
    assert proc.returncode == 0, proc.stderr
    return sweep


def _truncate(path: Path) -> None:
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


#: (case, file damaged, how, what the error line names). Each is tried on a fresh copy of a good run.
RUN_DAMAGE = [
    ("truncated metrics.json", METRICS_FILE, _truncate, "not valid JSON"),
    ("metrics.json a list", METRICS_FILE, lambda p: p.write_text("[1, 2]"), "not an object"),
    ("metrics.json binary", METRICS_FILE, lambda p: p.write_bytes(b"\xff\xfe\x00garbage"), "not UTF-8"),
    ("metrics.json missing", METRICS_FILE, lambda p: p.unlink(), "incomplete run directory"),
    ("truncated parquet", TIMESERIES_FILE, _truncate, "not a readable parquet file"),
    ("parquet of garbage", TIMESERIES_FILE, lambda p: p.write_bytes(b"PAR1" + b"\x00" * 64), "parquet"),
    ("parquet missing", TIMESERIES_FILE, lambda p: p.unlink(), "incomplete run directory"),
    ("truncated run.json", RUN_FILE, _truncate, "not valid JSON"),
    ("run.json a string", RUN_FILE, lambda p: p.write_text('"run"'), "not an object"),
    ("config.yaml not YAML", ".hydra/config.yaml", lambda p: p.write_text("robot: [unclosed\n  task: {"),
     "not valid YAML"),
    ("config.yaml a list", ".hydra/config.yaml", lambda p: p.write_text("- robot\n- task\n"), "not a saved run config"),
    ("config.yaml without a controller", ".hydra/config.yaml", lambda p: _drop_section(p, "controller"),
     "no controller section"),
    ("config.yaml with a bad value", ".hydra/config.yaml", lambda p: _set_value(p, "sim", "dt", -1.0),
     "cannot rebuild the run"),
    ("config.yaml missing", ".hydra/config.yaml", lambda p: p.unlink(), "incomplete run directory"),
]


def _drop_section(path: Path, section: str) -> None:
    import yaml

    config = yaml.safe_load(path.read_text())
    config.pop(section)
    path.write_text(yaml.safe_dump(config))


def _set_value(path: Path, section: str, key: str, value) -> None:
    import yaml

    config = yaml.safe_load(path.read_text())
    config[section][key] = value
    path.write_text(yaml.safe_dump(config))


@pytest.mark.slow
@pytest.mark.parametrize("case,name,damage,expected", RUN_DAMAGE, ids=[c[0] for c in RUN_DAMAGE])
def test_reproduce_refuses_a_damaged_run_in_one_line(good_run, tmp_path, case, name, damage, expected):
    run_dir = tmp_path / "run"
    shutil.copytree(good_run, run_dir)
    damage(run_dir / name)
    code, stderr = invoke("reproduce", str(run_dir))
    refused(code, stderr, name.split("/")[-1], expected)


#: The damaged files a report reads (a missing file is an incomplete run there, and it rebuilds nothing).
REPORT_DAMAGE = [c for c in RUN_DAMAGE if "missing" not in c[0] and "bad value" not in c[0]]


@pytest.mark.slow
@pytest.mark.parametrize("case,name,damage,expected", REPORT_DAMAGE, ids=[c[0] for c in REPORT_DAMAGE])
def test_report_refuses_a_damaged_run_in_one_line(good_run, tmp_path, case, name, damage, expected):
    run_dir = tmp_path / "run"
    shutil.copytree(good_run, run_dir)
    damage(run_dir / name)
    code, stderr = invoke("report", str(run_dir), "-o", str(tmp_path / "report.md"))
    refused(code, stderr, name.split("/")[-1], expected)
    assert not (tmp_path / "report.md").exists()


@pytest.mark.slow
def test_reproduce_of_a_good_run_is_identical_and_a_real_mismatch_exits_1(good_run, tmp_path):
    code, _ = invoke("reproduce", str(good_run))
    assert code == 0
    run_dir = tmp_path / "run"
    shutil.copytree(good_run, run_dir)
    stored = metrics(run_dir)
    stored["force_sse"] *= 1.5
    (run_dir / METRICS_FILE).write_text(json.dumps(stored))
    code, _ = invoke("reproduce", str(run_dir))
    assert code == 1


def test_a_run_saved_before_sim_dynamics_existed_reproduces_on_pinocchios_dynamics(tmp_path):
    """Such a run's fast plant called Pinocchio's aba: reproduce reruns it so, bit for bit. A run of the
    compiled dynamics with the key removed is then DIFFERENT (the two agree to rounding, not to the bit), so
    the check is not vacuous."""
    codes = {}
    for dynamics in ("pinocchio", "compiled"):
        run_dir = tmp_path / dynamics
        code, stderr = invoke("run", "controller=fsmc2", "sim.duration=0.05", "record=false",
                              f"sim.dynamics={dynamics}", f"hydra.run.dir={run_dir}")
        assert code == 0, stderr
        saved_without(run_dir, f"  dynamics: {dynamics}\n")
        codes[dynamics] = invoke("reproduce", str(run_dir))[0]
    assert codes == {"pinocchio": 0, "compiled": 1}


def test_a_run_saved_before_sim_law_existed_reproduces_with_the_law_its_run_json_records(tmp_path):
    """afcf on the 3-link plane ran its law in Python before that law had a kernel: a saved config without
    ``sim.law`` reproduces with the law run.json records, bit for bit; the same run told it was compiled is
    DIFFERENT (the two agree to rounding, not to the bit), so the check is not vacuous."""
    run_dir = tmp_path / "afcf"
    code, stderr = invoke("run", "controller=afcf", "task=plane", "sim.duration=0.1", "record=false",
                          "sim.law=python", f"hydra.run.dir={run_dir}")
    assert code == 0, stderr
    saved_without(run_dir, "  law: python\n")
    run_json = run_dir / "run.json"
    assert json.loads(run_json.read_text())["law_backend"] == "python"
    assert invoke("reproduce", str(run_dir))[0] == 0
    recorded = json.loads(run_json.read_text())
    run_json.write_text(json.dumps({**recorded, "law_backend": "compiled"}))
    assert invoke("reproduce", str(run_dir))[0] == 1


def test_an_fsmhic_run_saved_before_condition_start_existed_reproduces_with_its_sweeps_started_from_j(tmp_path):
    """fsmhic's kernel took cond(J) from Jacobi sweeps started from J itself before ``condition_start``: a saved
    config without the key reproduces so (``fresh``), bit for bit; the same config with the default
    (``tracked``) is DIFFERENT, in the cond_J series only, so the check is not vacuous."""
    codes = {}
    for start in ("fresh", "tracked"):
        run_dir = tmp_path / start
        code, stderr = invoke("run", "controller=fsmhic", "task=tilted_plane", "sim.duration=0.3", "record=false",
                              f"controller.condition_start={start}", f"hydra.run.dir={run_dir}")
        assert code == 0, stderr
        saved_without(run_dir, f"  condition_start: {start}\n")
        result = CliRunner().invoke(app, ["reproduce", str(run_dir)])
        codes[start] = (result.exit_code, result.output)
    assert codes["fresh"][0] == 0, codes["fresh"][1]
    assert codes["tracked"][0] == 1 and "1 columns differ: ctrl_cond_J" in codes["tracked"][1], codes["tracked"]


@pytest.mark.slow
def test_reproduce_and_report_refuse_a_file_an_empty_directory_and_a_missing_path(good_run, tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    for command in ("reproduce", "report"):
        refused(*invoke(command, str(good_run / METRICS_FILE)), str(good_run / METRICS_FILE), "not a directory")
        refused(*invoke(command, str(empty)), str(empty), "no runs found")
        refused(*invoke(command, str(tmp_path / "absent")), str(tmp_path / "absent"), "does not exist")


@pytest.mark.slow
def test_report_out_refuses_a_directory_and_overwrites_a_file(good_run, tmp_path):
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    refused(*invoke("report", str(good_run), "-o", str(out_dir)), f"--out {out_dir}", "is a directory")
    assert list(out_dir.iterdir()) == []
    out = tmp_path / "report.md"
    out.write_text("old report")
    code, stderr = invoke("report", str(good_run), "-o", str(out))
    assert code == 0, stderr
    assert "old report" not in out.read_text() and str(good_run.name) in out.read_text()
    blocker = tmp_path / "file"
    blocker.write_text("")
    refused(*invoke("report", str(good_run), "-o", str(blocker / "report.md")), "cannot write the report")


#: (case, how multirun.yaml is damaged, what the error line says).
SWEEP_DAMAGE = [
    ("truncated multirun.yaml", _truncate, "multirun.yaml"),
    ("multirun.yaml not YAML", lambda p: p.write_text("hydra: [unclosed\n  x: {"), "damaged or not a Hydra sweep"),
    ("multirun.yaml without hydra", lambda p: p.write_text("robot: {}\n"), "damaged or not a Hydra sweep"),
    ("multirun.yaml a list", lambda p: p.write_text("- 1\n- 2\n"), "damaged or not a Hydra sweep"),
    ("multirun.yaml binary", lambda p: p.write_bytes(b"\xff\xfe\x00\x01"), "multirun.yaml"),
    ("multirun.yaml missing", lambda p: p.unlink(), "no multirun.yaml"),
]


@pytest.mark.slow
@pytest.mark.parametrize("case,damage,expected", SWEEP_DAMAGE, ids=[c[0] for c in SWEEP_DAMAGE])
def test_resume_refuses_a_damaged_sweep_config_in_one_line(good_sweep, tmp_path, case, damage, expected):
    sweep = tmp_path / "sweep"
    shutil.copytree(good_sweep, sweep)
    (sweep / "1" / METRICS_FILE).unlink()
    damage(sweep / "multirun.yaml")
    refused(*invoke("resume", str(sweep)), str(sweep), expected)
    assert not (sweep / "1" / METRICS_FILE).exists()


@pytest.mark.slow
def test_resume_reruns_a_job_whose_metrics_json_is_damaged(good_sweep, tmp_path):
    sweep = tmp_path / "sweep"
    shutil.copytree(good_sweep, sweep)
    _truncate(sweep / "0" / METRICS_FILE)
    resumed = fsmc_lab("resume", str(sweep), cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr
    assert "1 of 2 jobs complete; relaunching 1" in resumed.stdout
    assert metrics(sweep / "0")["force_sse"] == metrics(good_sweep / "0")["force_sse"]


@pytest.mark.slow
def test_resume_refuses_a_file(good_sweep):
    refused(*invoke("resume", str(good_sweep / "multirun.yaml")), "not a directory")


def test_reproduce_papers_outside_a_checkout_says_it_needs_one(tmp_path, monkeypatch):
    import fsmc_lab.store.runs

    monkeypatch.setattr(fsmc_lab.store.runs, "PROJECT_ROOT", tmp_path)  # an installed package: no pyproject.toml
    refused(*invoke("reproduce-papers", "--no-run"), "source checkout")


def test_reproduce_papers_no_run_on_a_fresh_checkout_says_to_run_first(tmp_path, monkeypatch):
    import fsmc_lab.store.runs

    (tmp_path / "pyproject.toml").write_text("")  # a checkout with no multirun/papers/ yet
    monkeypatch.setattr(fsmc_lab.store.runs, "PROJECT_ROOT", tmp_path)
    line = refused(*invoke("reproduce-papers", "--no-run"), "--no-run: no sweep", str(tmp_path / "multirun"))
    assert "without --no-run first" in line


def test_reproduce_papers_no_run_names_a_damaged_run_of_a_sweep(tmp_path, monkeypatch):
    import fsmc_lab.store.runs
    from fsmc_lab.report.registry import load_registry

    (tmp_path / "pyproject.toml").write_text("")
    monkeypatch.setattr(fsmc_lab.store.runs, "PROJECT_ROOT", tmp_path)
    for index, experiment in enumerate(load_registry()["marques1999"]["experiments"]):
        job = tmp_path / "multirun" / "papers" / experiment / "0"
        job.mkdir(parents=True)
        (job.parent / "multirun.yaml").write_text("{}\n")
        (job / METRICS_FILE).write_text('{"force_sse": 1.0' if index == 0 else '{"force_sse": 1.0}')
    refused(*invoke("reproduce-papers", "--only", "marques1999", "--no-run"), METRICS_FILE, "not valid JSON")


# ------------------------------------------------------------------------------------------ packaging
@pytest.mark.slow
def test_a_wheel_carries_every_data_file_and_plugin_of_the_package(tmp_path):
    """The top-level conf/ and experiments/ go into the wheel as fsmc_lab/conf/ and fsmc_lab/conf/experiment/
    (setup.py), beside every file of the package and its Hydra plugins."""
    src = tmp_path / "src"
    src.mkdir()
    for name in ("pyproject.toml", "setup.py", "README.md"):
        shutil.copy(REPO / name, src / name)
    for folder in ("fsmc_lab", "hydra_plugins", "conf", "experiments"):
        shutil.copytree(REPO / folder, src / folder, symlinks=True, ignore=shutil.ignore_patterns("__pycache__"))
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps",
                           "--wheel-dir", str(tmp_path / "dist"), str(src)], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr
    (wheel,) = (tmp_path / "dist").glob("fsmc_lab-*.whl")
    shipped = set(zipfile.ZipFile(wheel).namelist())
    expected = {p.relative_to(src).as_posix() for package in ("fsmc_lab", "hydra_plugins")
                for p in (src / package).rglob("*") if p.is_file()}
    expected |= {"fsmc_lab/conf/" + p.relative_to(src / "conf").as_posix() for p in (src / "conf").rglob("*")
                 if p.is_file() and "experiment" not in p.relative_to(src / "conf").parts}
    expected |= {"fsmc_lab/conf/experiment/" + p.name for p in (src / "experiments").glob("*.yaml")}
    assert {"fsmc_lab/conf/config.yaml", "fsmc_lab/conf/experiment/marques1999.yaml",
            "hydra_plugins/fsmc_lab_sweeper/validated_sweeper.py"} <= expected
    assert sorted(expected - shipped) == []

"""What a newcomer meets in the first hour: bad input refused in one line, help that names the choices, write
failures and Ctrl-C handled.

The bad inputs form one table; each is tried through the real CLI (a subprocess: exit code 2, one ``error:``
line naming the key, the value and what is allowed, nothing written) and, where the check lives below the CLI,
in-process too (fast).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from fsmc_lab.experiment.validation import MAX_JOBS, UsageError, check_run, group_options, is_hidden_option
from fsmc_lab.store import catalog

BIN = Path(sys.executable).parent


def fsmc_lab(*args: str, cwd: Path, env: dict | None = None, timeout: float = 300) -> subprocess.CompletedProcess:
    script = BIN / "fsmc-lab"
    command = [str(script)] if script.is_file() else [sys.executable, "-m", "fsmc_lab.cli"]
    return subprocess.run([*command, *args], cwd=cwd, capture_output=True, text=True, timeout=timeout,
                          env={**os.environ, "PYTHONIOENCODING": "utf-8", "COLUMNS": "200", **(env or {})},
                          stdin=subprocess.DEVNULL)


def tree(root: Path) -> dict[str, tuple[int, int]]:
    """Every file under ``root`` with its size and modification time (to show that nothing was written)."""
    return {str(p.relative_to(root)): (p.stat().st_size, p.stat().st_mtime_ns)
            for p in sorted(root.rglob("*")) if p.is_file()}


# ------------------------------------------------------------------------------------------ the table
#: (arguments, texts the one error line must hold, texts it must not hold). ``SWEEP`` stands for a finished sweep.
RUN_CASES = [
    (["controller=foo"], ["controller=foo", "unknown option", "allowed: afcf, afhc, fsmc1"], ["_schema"]),
    (["controller=fsmc"], ["controller=fsmc", "did you mean fsmc2?"], ["_schema"]),
    (["robot=foo"], ["robot=foo", "allowed: arm5dof, puma560, puma560_3link"], ["task_default", "robot_schema"]),
    (["sim.dt=-1"], ["sim.dt=-1", "> 0"], []),
    (["sim.dt=5", "sim.duration=3"], ["sim.dt=5", "longer than the run", "sim.duration=3"], ["control_period"]),
    (["sim.dt=5", "sim.control_period=5", "sim.duration=3"], ["sim.dt=5", "sim.duration=3"], []),
    (["robot=arm5dof", "task=plane"], ["robot=arm5dof", "task.robot=puma560_3link", "drop robot="], []),
    (["experiment=marques1999"], ["experiment", "+experiment="], []),
    (["hydra.run.dir=/tmp/my", "runs"], ["'runs'", "quoted"], []),
    (["controller.lam=[50,50"], ["bad override syntax", "[50,50"], []),
    (["sim.nosuchkey=1"], ["sim.nosuchkey", "unknown key", "allowed:", "duration"], []),
    (["decimate=0"], ["decimate=0", "must be >= 1 (control samples)"], []),
    (["decimate=-3"], ["decimate=-3", "must be >= 1 (control samples)"], []),
    (["decimate=1.5"], ["decimate=1.5", "must be an integer >= 1 (control samples)"], ["converted"]),
    (["uncertainty.sensor_delay=two"], ["uncertainty.sensor_delay=two", "must be an integer >= 0"], ["converted"]),
    (["controller=smc,fsmc1"], ["controller=smc,fsmc1", "add -m"], []),
    (["-m", "uncertainty.seed=range(5,0)"], ["uncertainty.seed=range(5,0)", "empty sweep", "range(0,5)"], []),
    (["-m", "uncertainty.seed=range(0,100000)"], ["100000 jobs", "--yes"], []),
    (["-m", "uncertainty.seed=range(0,100000)", "--cfg", "job"], ["--cfg", "-m"], []),
]
OTHER_CASES = [
    (["runs", "SWEEP", "--where", "nosuchkey=1"], ["nosuchkey", "unknown key", "force_sse"], []),
    (["runs", "SWEEP", "--where", "force_ss<70"], ["force_ss<70", "did you mean force_sse?"], []),
    (["runs", "SWEEP", "--where", "status=divergd"], ["divergd", "ok, diverged, failed", "did you mean diverged?"], []),
    (["runs", "SWEEP", "--where", "controller.lam=[50,50"], ["[50,50", "malformed"], []),
    (["runs", "SWEEP", "--where", "tangential_error_rms<1parsec"], ["unknown unit 'parsec'", "mm"], []),
    (["runs", "SWEEP", "--sort", "nosuchmetric"], ["--sort nosuchmetric", "unknown key"], []),
    (["runs", "SWEEP", "--format", "xml"], ["--format xml", "table, json, csv"], []),
    (["tag", "SWEEP", "--remove", "nosuchkey"], ["--remove nosuchkey", "nosuchkey"], []),
    (["report", "SWEEP", "--experiment", "nosuch"], ["--experiment nosuch", "marques1999"], []),
    (["view", "--native", "SWEEP"], ["--native", "no display", "--web"], []),
    (["resume", "SWEEP", "--launcher", "nosuch"], ["--launcher nosuch", "allowed: basic, joblib"], []),
    (["report", "nosuchdir"], ["nosuchdir", "does not exist"], []),
    (["diff", "SWEEP", "nosuchdir"], ["nosuchdir", "does not exist"], []),
]


@pytest.mark.parametrize(("overrides", "named", "hidden"),
                         [(args, named, hidden) for args, named, hidden in RUN_CASES if "--cfg" not in args],
                         ids=[" ".join(args) for args, _, _ in RUN_CASES if "--cfg" not in args])
def test_bad_run_input_is_one_line_naming_key_value_and_allowed(overrides, named, hidden):
    """In process: the check the CLI runs before anything is written."""
    multirun = overrides[0] == "-m"
    with pytest.raises(UsageError) as err:
        check_run([o for o in overrides if o != "-m"], multirun, progress=False, max_jobs=MAX_JOBS)
    message = str(err.value)
    assert "\n" not in message
    for text in named:
        assert text in message
    for text in hidden:
        assert text not in message


ALL_CASES = [(["run", *a], n, h) for a, n, h in RUN_CASES] + OTHER_CASES


@pytest.fixture(scope="module")
def sweep(tmp_path_factory) -> Path:
    """A finished two-job sweep (a real one: run.json, metrics.json, .hydra)."""
    root = tmp_path_factory.mktemp("newcomer")
    done = fsmc_lab("run", "-m", "uncertainty.seed=0,1", "sim.duration=0.05", "record=false",
                    f"hydra.sweep.dir={root / 'sweep'}", cwd=root)
    assert done.returncode == 0, done.stderr
    return root / "sweep"


@pytest.mark.slow
@pytest.mark.parametrize(("args", "named", "hidden"), ALL_CASES, ids=[" ".join(a) for a, _, _ in ALL_CASES])
def test_bad_input_through_the_cli_exits_2_with_one_line_and_writes_nothing(sweep, tmp_path, args, named, hidden):
    args = [str(sweep) if a == "SWEEP" else a for a in args]
    before, before_sweep = tree(tmp_path), tree(sweep)
    start = time.perf_counter()
    done = fsmc_lab(*args, cwd=tmp_path, env={"DISPLAY": "", "WAYLAND_DISPLAY": ""})
    elapsed = time.perf_counter() - start
    assert done.returncode == 2, (done.stdout, done.stderr)
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), done.stderr
    for text in named:
        assert text in lines[0]
    for text in hidden:
        assert text not in lines[0]
    assert tree(tmp_path) == before and tree(sweep) == before_sweep  # nothing written
    if "--cfg" in args:  # refused before the 100 000 jobs are validated
        assert elapsed < 30


def test_hidden_options_are_the_schemas_and_task_default():
    assert is_hidden_option("controller", "fsmhic_schema") and is_hidden_option("robot", "task_default")
    assert not is_hidden_option("controller", "fsmhic")
    assert group_options("robot") == ["arm5dof", "puma560", "puma560_3link"]
    assert "sim_schema" not in group_options("sim")


# ------------------------------------------------------------------------------------------ help and flags
@pytest.mark.slow
def test_run_help_lists_overrides_groups_and_hydras_flags_and_h_is_help(tmp_path):
    long, short = fsmc_lab("run", "--help", cwd=tmp_path), fsmc_lab("run", "-h", cwd=tmp_path)
    assert long.returncode == short.returncode == 0
    assert long.stdout == short.stdout
    text = long.stdout
    assert "Usage: fsmc-lab run [OPTIONS] [OVERRIDES]..." in text
    for flag in ("--cfg", "--info", "--hydra-help", "--yes", "-sc install=bash"):
        assert flag in text
    assert "controller: afcf, afhc, fsmc1" in text and "_schema" not in text and "task_default" not in text


@pytest.mark.slow
def test_version_runs_h_usage_lines_and_mlflow_extra(tmp_path):
    from importlib.metadata import version

    assert fsmc_lab("--version", cwd=tmp_path).stdout.strip() == f"fsmc-lab {version('fsmc-lab')}"
    assert fsmc_lab("run", "--version", cwd=tmp_path).stdout.startswith(f"fsmc-lab {version('fsmc-lab')} (Hydra ")
    runs = fsmc_lab("runs", "-h", cwd=tmp_path)
    assert runs.returncode == 0 and "Usage: fsmc-lab runs [OPTIONS] [PATHS]..." in runs.stdout
    report = fsmc_lab("report", "--help", cwd=tmp_path).stdout
    assert "Usage: fsmc-lab report [OPTIONS] PATHS..." in report and "{" not in report.splitlines()[1]
    assert 'pip install -e ".[mlflow]"' in fsmc_lab("export", "mlflow", "--help", cwd=tmp_path).stdout


@pytest.mark.slow
def test_run_info_and_completion_as_hydra_help_advises(tmp_path):
    info = fsmc_lab("run", "--info", "defaults", cwd=tmp_path)
    assert info.returncode == 0, info.stderr
    assert "controller/smc" in info.stdout
    script = fsmc_lab("-sc", "install=bash", cwd=tmp_path)  # what `run --hydra-help` tells one to eval
    assert script.returncode == 0 and "hydra_bash_completion" in script.stdout
    offered = fsmc_lab("-sc", "query=bash", cwd=tmp_path, env={"COMP_LINE": "fsmc-lab run controller=fsm"})
    assert offered.stdout.split() == ["controller=fsmc1", "controller=fsmc2", "controller=fsmc2_literal",
                                      "controller=fsmhic"]


def test_list_keeps_sentences_with_abbreviations_whole():
    from fsmc_lab.cli.commands import _describe
    from fsmc_lab.locations import EXPERIMENTS_DIR

    assert _describe(EXPERIMENTS_DIR / "jafari.yaml").startswith("Jafari et al. (VSMRC fuzzy sliding mode")
    assert _describe(EXPERIMENTS_DIR / "jafari.yaml").endswith(".")


def test_a_sse_period_finer_than_the_series_is_recorded_as_the_grid_used():
    """sse_sample_period=0.33 ms on the 0.5 ms control grid: the SSE is taken on every sample, and metrics.json
    says 0.5 ms (not the 0.33 ms asked for); a period that is a whole number of samples is recorded as given."""
    import numpy as np

    from fsmc_lab.core.metrics import force_sse, sse_period_used

    t = np.arange(0, 3.0 + 1e-12, 0.0005)
    f = np.sin(t)
    assert sse_period_used(t, 0.00033) == pytest.approx(0.0005, rel=1e-9)
    assert force_sse(t, f, np.zeros_like(t), 0.00033)[1] == len(t)
    assert sse_period_used(t, 0.001) == 0.001 and force_sse(t, f, np.zeros_like(t), 0.001)[1] == 3001
    assert sse_period_used(t, 0.0012) == pytest.approx(0.001, rel=1e-9)  # 2.4 samples: every 2nd


# ------------------------------------------------------------------------------------------ damaged and failing files
def test_tags_json_that_does_not_parse_is_refused_and_kept(tmp_path):
    run_dir = tmp_path / "r"
    run_dir.mkdir()
    (run_dir / "metrics.json").write_text('{"status": "ok"}')
    damaged = '{"reviewed": "yes",}\n'  # a hand edit with a trailing comma
    (run_dir / "tags.json").write_text(damaged)
    with pytest.raises(catalog.CatalogError, match=r"tags.json: cannot be read as JSON .*left as it is"):
        catalog.set_tags(run_dir, {"note": "x"})
    assert (run_dir / "tags.json").read_text() == damaged


def test_remove_of_a_tag_no_run_has_is_refused(tmp_path):
    run_dir = tmp_path / "r"
    run_dir.mkdir()
    catalog.set_tags(run_dir, {"reviewed": "yes"})
    with pytest.raises(catalog.CatalogError, match=r"--remove reviwed: .*allowed: reviewed; did you mean reviewed\?"):
        catalog.check_removable([run_dir], ["reviwed"])
    catalog.check_removable([run_dir], ["reviewed"])


def test_a_write_without_a_file_name_is_raised_naming_the_file(tmp_path):
    from fsmc_lab.store.runs import naming_the_file

    target = tmp_path / "timeseries.parquet"
    target.write_bytes(b"partial")
    with pytest.raises(OSError) as err, naming_the_file(target):
        raise OSError("Error writing bytes to file. Detail: [errno 28] No space left on device")
    assert err.value.errno == 28 and err.value.filename == str(target)
    assert not target.exists()  # the partial file is removed


@pytest.fixture
def tiny_disk(tmp_path):
    """A 2 MB tmpfs (root only), unmounted afterwards."""
    mount = tmp_path / "tiny"
    mount.mkdir()
    if os.geteuid() != 0 or subprocess.run(["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", str(mount)],
                                           capture_output=True).returncode != 0:
        pytest.skip("cannot mount a small tmpfs here (needs root)")
    yield mount
    subprocess.run(["umount", str(mount)], check=False)


@pytest.mark.slow
def test_disk_full_is_one_line_naming_the_file_and_errno_and_leaves_the_run_incomplete(tiny_disk, tmp_path):
    run_dir = tiny_disk / "r"
    done = fsmc_lab("run", "sim.duration=3", f"hydra.run.dir={run_dir}", cwd=tmp_path)
    assert done.returncode == 1
    errors = [line for line in done.stderr.splitlines() if line.strip()]
    assert len(errors) == 1, done.stderr  # no traceback, no rerun log lines
    assert errors[0].startswith(f"error: cannot write {run_dir}/") and "[Errno 28 ENOSPC]" in errors[0]
    assert "left incomplete" in errors[0]
    assert not (run_dir / "metrics.json").exists()
    assert catalog.read_run(run_dir).status == "incomplete"


@pytest.mark.slow
def test_tag_on_a_read_only_directory_is_one_line(sweep, tmp_path):
    if os.geteuid() == 0:
        ro = tmp_path / "ro"
        ro.mkdir()
        subprocess.run(["cp", "-r", str(sweep / "0"), str(ro / "0")], check=True)
        if subprocess.run(["mount", "--bind", "-o", "ro", str(ro), str(ro)], capture_output=True).returncode:
            pytest.skip("cannot bind-mount read-only here")
        try:
            done = fsmc_lab("tag", str(ro / "0"), "reviewed", cwd=tmp_path)
        finally:
            subprocess.run(["umount", str(ro)], check=False)
        assert done.returncode == 1
        lines = done.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith(f"error: cannot write {ro / '0'}") and "EROFS" in lines[0]
    else:
        pytest.skip("needs root for a read-only mount")


# ------------------------------------------------------------------------------------------ Ctrl-C
@pytest.mark.slow
def test_ctrl_c_names_the_incomplete_directory_and_runs_says_interrupted(tmp_path):
    run_dir = tmp_path / "long"
    script = BIN / "fsmc-lab"
    command = [str(script)] if script.is_file() else [sys.executable, "-m", "fsmc_lab.cli"]
    proc = subprocess.Popen([*command, "run", "sim.duration=400", "record=false", f"hydra.run.dir={run_dir}"],
                            cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            stdin=subprocess.DEVNULL,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while not (run_dir / "run.json").is_file() and time.monotonic() < deadline:  # the simulation has started
        time.sleep(0.2)
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert f"interrupted: the run directory {run_dir} is incomplete" in lines[0] and "--move-existing" in lines[0]
    assert not (run_dir / "metrics.json").exists()
    listed = json.loads(fsmc_lab("runs", str(run_dir), "--format", "json", cwd=tmp_path).stdout)
    assert listed[0]["status"] == "interrupted"


# ------------------------------------------------------------------------------------------ progress, units, provenance
def test_warmup_reports_each_case_n_of_m_before_it_runs(monkeypatch):
    from fsmc_lab.core import warmup

    monkeypatch.setattr(warmup, "CASES", (("smc", "plane"), ("fsmc1", "plane")))
    seen = []
    lines = warmup.run_all(lambda n, total, label: seen.append((n, total, label)))
    # the two cases, the fast plant on Pinocchio's aba (sim.dynamics=pinocchio), a batch of draws, then the end
    assert seen == [(0, 4, "smc on plane"), (1, 4, "fsmc1 on plane"), (2, 4, "smc on plane (Pinocchio's aba)"),
                    (3, 4, "fsmc2 on plane (a batch of draws)"), (4, 4, "done")]
    assert len(lines) == 4 and "loop compiled" in lines[0] and "loop python" in lines[2]


def test_recording_is_named_by_its_overrides(tmp_path):
    import numpy as np
    import pandas as pd

    from fsmc_lab.store.recording import RrdReader, write_recording

    path = tmp_path / "r.rrd"
    frame = pd.DataFrame({"t": np.arange(20) * 0.001, "f_n": np.ones(20)})
    write_recording(path, frame, recording_id="x", recording_name="controller=fsmc2 uncertainty.seed=1")
    names = [row.get("RecordingInfo:name") for chunk in RrdReader(path).stream().to_chunks()
             if str(chunk.entity_path) == "/__properties" for row in chunk.to_record_batch().to_pylist()]
    assert ["controller=fsmc2 uncertainty.seed=1"] in names


def test_provenance_names_the_package_version_and_a_source_hash_that_follows_the_source(monkeypatch, tmp_path):
    import hashlib
    from importlib.metadata import version

    from fsmc_lab.store import runs

    info = runs.provenance(0, [])
    assert info["fsmc_lab"]["version"] == version("fsmc-lab")
    assert len(info["fsmc_lab"]["source_sha256"]) == 64
    # The hash is over the names and contents of the files: one byte more changes it.
    package = tmp_path / "fsmc_lab" / "store"
    package.mkdir(parents=True)
    (package / "runs.py").write_text("x = 1\n")
    monkeypatch.setattr(runs, "__file__", str(package / "runs.py"))
    monkeypatch.setattr("fsmc_lab.locations.CONF_DIR", tmp_path / "none")
    monkeypatch.setattr("fsmc_lab.locations.EXPERIMENTS_DIR", tmp_path / "none")
    runs.package_source.cache_clear()
    try:
        first = runs.package_source()["source_sha256"]
        expected = hashlib.sha256(b"store/runs.py" + b"x = 1\n").hexdigest()
        assert first == expected
        (package / "runs.py").write_text("x = 2\n")
        runs.package_source.cache_clear()
        assert runs.package_source()["source_sha256"] != first
    finally:
        runs.package_source.cache_clear()


def test_diff_prints_si_units_and_four_digits_for_lists():
    from fsmc_lab.store.rundiff import diff_markdown

    text = diff_markdown({"a": "a", "b": "b", "config": [], "metrics": [
        {"metric": "tangential_error_rms", "a": 3.3e-5, "b": 3.4e-5, "delta": 1e-6},
        {"metric": "peak_torque_per_joint", "a": [13.712345678901234], "b": [13.6], "delta": [-0.112345678901234]}]})
    assert "| tangential_error_rms | m | 3.3e-05 | 3.4e-05 | 1e-06 |" in text
    assert "| peak_torque_per_joint | N·m | [13.71] | [13.6] | [-0.1123] |" in text


def test_prose_counts_come_from_the_data():
    """A one-draw sweep's report says "median of 1 draws", not the canned 5."""
    import pandas as pd

    from fsmc_lab.report.checks import fill_template

    text = "{{ force_sse @ controller=smc }} N², median of {{ count force_sse @ controller=smc }} draws"
    one = pd.DataFrame({"status": ["ok"], "controller": ["smc"], "force_sse": [94.0]})
    assert fill_template(text, one)[0] == "94 N², median of 1 draws"
    five = pd.DataFrame({"status": ["ok"] * 5 + ["diverged"], "controller": ["smc"] * 6,
                         "force_sse": [90.0, 92.0, 94.0, 96.0, 98.0, 1e9]})
    assert fill_template(text, five)[0] == "94 N², median of 5 draws"  # the diverged run counts in neither


# ------------------------------------------------------------------------------------------ the README's examples
def readme_error_examples() -> list[tuple[str, str]]:
    """(command, the error line shown after it) of every ``$ fsmc-lab ...`` in a console block of the README
    (the README's examples as :func:`test_readme.examples` reads them)."""
    from test_readme import examples

    return [(command, next(line for line in shown if line.startswith("error: "))) for command, shown in examples()
            if command.startswith("fsmc-lab ") and any(line.startswith("error: ") for line in shown)]


@pytest.mark.slow
@pytest.mark.parametrize(("command", "shown"),
                         readme_error_examples() or [pytest.param("", "", marks=pytest.mark.skip)])
def test_readme_error_examples_are_what_the_cli_prints(tmp_path, command, shown):
    import shlex

    done = fsmc_lab(*shlex.split(command)[1:], cwd=tmp_path)
    assert done.returncode == 2
    assert done.stderr.strip().splitlines() == [shown]


@pytest.mark.slow
def test_ctrl_c_in_a_sweep_names_resume_and_marks_the_started_jobs(tmp_path):
    sweep = tmp_path / "sweep"
    script = BIN / "fsmc-lab"
    command = [str(script)] if script.is_file() else [sys.executable, "-m", "fsmc_lab.cli"]
    proc = subprocess.Popen([*command, "run", "-m", "uncertainty.seed=0,1", "sim.duration=400", "record=false",
                             "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", f"hydra.sweep.dir={sweep}"],
                            cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            stdin=subprocess.DEVNULL, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while not (sweep / "0" / "run.json").is_file() and time.monotonic() < deadline:
        time.sleep(0.2)
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)  # to the main process only (a terminal's Ctrl-C reaches the workers too)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130
    assert err.strip().splitlines()[-1].startswith(f"interrupted: the sweep {sweep} is incomplete; "
                                                   f"`fsmc-lab resume {sweep}`")
    listed = json.loads(fsmc_lab("runs", str(sweep), "--format", "json", cwd=tmp_path).stdout)
    assert listed and {row["status"] for row in listed} == {"interrupted"}


def test_runs_json_is_si_with_each_metrics_unit(tmp_path):
    run_dir = tmp_path / "r"
    run_dir.mkdir()
    (run_dir / "metrics.json").write_text(json.dumps({"status": "ok", "tangential_error_rms": 3.3e-5,
                                                      "force_sse": 61.3, "force_sse_samples": 3001}))
    (row,) = json.loads(catalog.as_json(catalog.load_catalog([run_dir])))
    assert row["metrics"]["tangential_error_rms"] == 3.3e-5  # SI, as stored: not the table's mm
    assert row["units"] == {"tangential_error_rms": "m", "force_sse": "N²"}  # a count has no unit


def test_claim_rows_show_a_metric_in_its_tables_unit():
    """A claim on the path error reads in mm, as the report's tables do; the check itself compares in SI."""
    import pandas as pd

    from fsmc_lab.report.checks import evaluate_check

    df = pd.DataFrame({"status": ["ok", "ok"], "controller": ["fsmhic"] * 2, "path_error_rms": [4.0e-4, 5.041e-4]})
    result = evaluate_check(df, {"metric": "path_error_rms", "where": {"controller": "fsmhic"}, "stat": "max",
                                 "op": "<", "value": 0.001})
    assert result["text"] == "0.5041 mm (max)" and result["target"] == "< 1 mm" and result["holds"] is True


@pytest.mark.slow
def test_report_on_a_full_disk_is_one_line_and_exit_1(sweep, tiny_disk, tmp_path):
    filler = tiny_disk / "filler"
    with open(filler, "wb") as handle:  # fill the 2 MB
        try:
            handle.write(b"\0" * (4 << 20))
        except OSError:
            pass
    done = fsmc_lab("report", str(sweep), "-o", str(tiny_disk / "report.md"), cwd=tmp_path)
    errors = [line for line in done.stderr.splitlines() if line.startswith("error:")]
    assert done.returncode == 1 and len(errors) == 1, done.stderr
    assert "ENOSPC" in errors[0] and "Traceback" not in done.stderr

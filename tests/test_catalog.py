"""The run catalog (``fsmc-lab runs``, ``diff``, ``tag``) and the provenance of a run directory.

Most tests build run directories by hand (the files ``fsmc_lab.store.runs`` writes, with known values), so each
filter, sort and diff is checked against numbers chosen here; the CLI tests run the real command.
"""

from __future__ import annotations

import csv
import io
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from fsmc_lab.store import catalog, rundiff, runs

BIN = Path(sys.executable).parent
COMMIT = "0123456789abcdef0123456789abcdef01234567"


def make_run(run_dir: Path, *, controller: str = "smc", seed: int = 0, lam=(40.0, 40.0, 40.0), force_sse=50.0,
             status: str = "ok", tags=(), extra_overrides=(), started="2026-01-01T12:00:00+00:00",
             dirty=False, metrics: dict | None = None, with_run_json: bool = True) -> Path:
    run_dir.mkdir(parents=True)
    overrides = [f"controller={controller}", f"uncertainty.seed={seed}", *extra_overrides]
    (run_dir / ".hydra").mkdir()
    (run_dir / ".hydra" / "overrides.yaml").write_text("".join(f"- {o}\n" for o in overrides))
    config = {"controller": {"name": controller, "lam": list(lam), "phi": 0.01},
              "task": {"name": "plane", "ke": 10000.0}, "robot": {"name": "puma560_3link"},
              "uncertainty": {"name": "mass30", "seed": seed}, "sim": {"dt": 0.0005, "duration": 3.0},
              "record": False, "experiment": None, "tags": list(tags)}
    (run_dir / ".hydra" / "config.yaml").write_text(json.dumps(config))  # JSON is YAML
    if with_run_json:
        (run_dir / "run.json").write_text(json.dumps({
            "git": {"commit": COMMIT, "dirty": dirty, "diff_sha256": None}, "overrides": overrides,
            "started": started, "config": config}))
    if status != "incomplete":
        values = {"force_sse": force_sse, "force_error_rms": 0.15, "tangential_error_rms": 3.3e-5,
                  "chattering_index": 120.0, "wall_time_s": 0.7, "peak_torque_per_joint": [1.0, 2.0, 3.0],
                  **(metrics or {})}
        (run_dir / "metrics.json").write_text(json.dumps({
            **values, "status": status, "reason": "joint speed 511 rad/s > 30.0" if status == "diverged" else None,
            "diverged_at": 0.0015 if status == "diverged" else None, "warnings": []}))
    return run_dir


@pytest.fixture
def sweep(tmp_path) -> Path:
    """multirun/s/N: smc, fsmc1, fsmc2 × seeds 0, 1 with known force SSE; job 5 diverged."""
    root = tmp_path / "multirun" / "s"
    sse = {("smc", 0): 94.0, ("fsmc1", 0): 76.2, ("fsmc2", 0): 64.9, ("smc", 1): 95.5, ("fsmc1", 1): 77.0,
           ("fsmc2", 1): 65.3}
    for n, ((controller, seed), value) in enumerate(sse.items()):
        make_run(root / str(n), controller=controller, seed=seed, force_sse=value,
                 status="diverged" if n == 5 else "ok", tags=("baseline",) if controller == "smc" else ())
    (root / "multirun.yaml").write_text("hydra: {}\n")
    return root


def fsmc_lab(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    script = BIN / "fsmc-lab"
    command = [str(script)] if script.is_file() else [sys.executable, "-m", "fsmc_lab.cli"]
    return subprocess.run([*command, *args], cwd=cwd, capture_output=True, text=True, timeout=120,
                          env={**os.environ, "PYTHONIOENCODING": "utf-8"}, stdin=subprocess.DEVNULL)


# ------------------------------------------------------------------------------------------ finding and reading
def test_find_run_dirs_is_natural_order_and_does_not_enter_runs(tmp_path):
    for n in (10, 2, 1):
        make_run(tmp_path / "multirun" / "s" / str(n))
    make_run(tmp_path / "multirun" / "s" / "1" / "nested")  # inside a run: not a run of its own
    found = catalog.find_run_dirs([tmp_path / "multirun"])
    assert [p.name for p in found] == ["1", "2", "10"]
    with pytest.raises(FileNotFoundError, match="missing"):
        catalog.find_run_dirs([tmp_path / "missing"])


def test_read_run_gives_provenance_tags_and_metrics(tmp_path):
    run = catalog.read_run(make_run(tmp_path / "r", tags=("baseline", "v2"), dirty=True, force_sse=61.32))
    assert run.status == "ok" and run.commit == COMMIT and run.dirty is True
    assert run.started == "2026-01-01T12:00:00+00:00"
    assert run.overrides == ["controller=smc", "uncertainty.seed=0"]
    assert run.tags == {"baseline": "", "v2": ""}
    assert run.metrics["force_sse"] == 61.32 and "status" not in run.metrics


def test_run_without_run_json_or_metrics_is_incomplete_with_hydra_overrides(tmp_path):
    run = catalog.read_run(make_run(tmp_path / "r", status="incomplete", with_run_json=False,
                                    extra_overrides=["tags=[a,b]"]))
    assert run.status == "incomplete" and run.reason == "no metrics.json"
    assert run.overrides[-1] == "tags=[a,b]" and run.commit is None
    assert run.load_config()["controller"]["name"] == "smc"  # from .hydra/config.yaml


# ------------------------------------------------------------------------------------------ filters and sorting
@pytest.mark.parametrize(("where", "expected"), [
    (["controller=fsmc1"], ["1", "4"]),                       # a group means its option's name
    (["controller=fsmc1", "uncertainty.seed=1"], ["4"]),      # filters AND
    (["controller!=smc"], ["1", "2", "4", "5"]),
    (["force_sse<77"], ["1", "2", "5"]),                      # a metric
    (["force_sse>=94"], ["0", "3"]),
    (["tags=baseline"], ["0", "3"]),                          # a tag
    (["tags!=baseline"], ["1", "2", "4", "5"]),
    (["status=diverged"], ["5"]),
    (["controller.lam=[40,40,40]"], ["0", "1", "2", "3", "4", "5"]),
    (["task.ke=1e4"], ["0", "1", "2", "3", "4", "5"]),        # numbers compare as numbers
    (["tangential_error_rms<0.034mm"], ["0", "1", "2", "3", "4", "5"]),  # a unit suffix: 3.3e-5 m = 0.033 mm
    (["tangential_error_rms>0.034mm"], []),
    (["tangential_error_rms<3.4e-5"], ["0", "1", "2", "3", "4", "5"]),   # a plain number is SI
    (["tangential_error_rms=0.033mm"], ["0", "1", "2", "3", "4", "5"]),
])
def test_where_filters(sweep, where, expected):
    selected = catalog.select(catalog.load_catalog([sweep]), [catalog.parse_filter(w) for w in where])
    assert [r.run_dir.name for r in selected] == expected


def test_added_tag_is_filterable_and_overrides_nothing_else(sweep):
    catalog.set_tags(sweep / "2", {"note": "best SSE", "reviewed": "yes"})
    catalog.set_tags(sweep / "2", {}, remove=["reviewed"])
    run = catalog.read_run(sweep / "2")
    assert run.tags == {"note": "best SSE"}
    selected = catalog.select(catalog.load_catalog([sweep]), [catalog.parse_filter("note=best SSE")])
    assert [r.run_dir.name for r in selected] == ["2"]


def test_sort_by_metric_puts_missing_values_last(sweep, tmp_path):
    make_run(sweep / "6", status="incomplete")
    ordered = catalog.sort_runs(catalog.load_catalog([sweep]), "force_sse")
    assert [r.run_dir.name for r in ordered] == ["2", "5", "1", "4", "0", "3", "6"]
    descending = catalog.sort_runs(catalog.load_catalog([sweep]), "force_sse", descending=True)
    assert [r.run_dir.name for r in descending] == ["3", "0", "4", "1", "5", "2", "6"]


@pytest.mark.parametrize("text", ["foo", "=1", "force_sse<<1"])
def test_bad_filter_is_refused(text):
    with pytest.raises(catalog.CatalogError, match="--where"):
        catalog.parse_filter(text)


@pytest.mark.parametrize(("where", "named"), [
    ("nosuchkey=1", ["nosuchkey", "unknown key", "force_sse"]),
    ("force_ss<70", ["force_ss", "did you mean force_sse?"]),
    ("status=divergd", ["divergd", "ok, diverged, failed, incomplete, interrupted", "did you mean diverged?"]),
    ("controller.lam=[50,50", ["[50,50", "malformed"]),
    ("controller.missing_key=1", ["controller.missing_key", "unknown key"]),
    ("tangential_error_rms<0.035mN", ["tangential_error_rms is in m, not N"]),
    ("tangential_error_rms<0.035parsec", ["unknown unit 'parsec'", "mm"]),
    ("force_sse<lots", ["needs a number", "lots"]),
])
def test_where_that_cannot_match_is_refused_naming_what_is_known(sweep, where, named):
    with pytest.raises(catalog.CatalogError) as err:
        catalog.select(catalog.load_catalog([sweep]), [catalog.parse_filter(where)])
    message = str(err.value)
    assert "\n" not in message and message.startswith(f"--where {where}")
    for text in named:
        assert text in message


def test_sort_by_unknown_metric_is_refused_with_the_closest(sweep):
    with pytest.raises(catalog.CatalogError, match=r"--sort force_ss: unknown key .*did you mean force_sse\?"):
        catalog.sort_runs(catalog.load_catalog([sweep]), "force_ss")


# ------------------------------------------------------------------------------------------ diff
def test_diff_of_two_runs_lists_group_choice_keys_and_every_metric(tmp_path):
    a = make_run(tmp_path / "a", controller="smc", force_sse=94.0)
    b = make_run(tmp_path / "b", controller="fsmc2", lam=(40.0, 20.0, 20.0), force_sse=64.9, tags=("v2",),
                 metrics={"peak_torque_per_joint": [1.5, 2.0, 2.0]})
    diff = rundiff.diff_paths(a, b)
    config = {row["key"]: (row["a"], row["b"]) for row in diff["config"]}
    assert config == {"controller": ("smc", "fsmc2"), "controller.lam": ([40.0] * 3, [40.0, 20.0, 20.0]),
                      "tags.v2": (None, "")}
    metrics = {row["metric"]: row for row in diff["metrics"]}
    assert metrics["force_sse"]["delta"] == pytest.approx(64.9 - 94.0)
    assert metrics["chattering_index"]["delta"] == 0.0
    assert metrics["status"]["delta"] is None
    assert metrics["peak_torque_per_joint"]["delta"] == [0.5, 0.0, -1.0]  # per joint


def test_diff_of_two_sweeps_matches_jobs_on_their_overrides(sweep, tmp_path):
    other = tmp_path / "multirun" / "t"
    # Same jobs in another order, with a finer step: matched on controller and seed, not on job number.
    for n, (controller, seed) in enumerate([("fsmc2", 1), ("smc", 0), ("fsmc1", 0)]):
        make_run(other / str(n), controller=controller, seed=seed, force_sse=10.0 * (n + 1))
    (other / "multirun.yaml").write_text("hydra: {}\n")
    diff = rundiff.diff_paths(sweep, other)
    pairs = {p["job"]: (Path(p["a"]).name, Path(p["b"]).name) for p in diff["pairs"]}
    assert pairs == {"controller=smc uncertainty.seed=0": ("0", "1"),
                     "controller=fsmc1 uncertainty.seed=0": ("1", "2"),
                     "controller=fsmc2 uncertainty.seed=1": ("5", "0")}
    assert sorted(Path(p).name for p in diff["only_a"]) == ["2", "3", "4"]
    sse = {row["job"]: row["delta"] for row in diff["metrics"] if row["metric"] == "force_sse"}
    assert sse["controller=smc uncertainty.seed=0"] == pytest.approx(20.0 - 94.0)


def test_diff_of_a_run_and_a_sweep_is_refused(sweep):
    with pytest.raises(catalog.CatalogError, match="one run and"):
        rundiff.diff_paths(sweep / "0", sweep)


# ------------------------------------------------------------------------------------------ the commands
@pytest.mark.slow
def test_runs_json_shape_and_defaults_to_outputs_and_multirun(sweep, tmp_path):
    make_run(tmp_path / "outputs" / "readme-fsmc2", controller="fsmc2")
    done = fsmc_lab("runs", "--format", "json", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    rows = json.loads(done.stdout)
    assert len(rows) == 7
    for row in rows:
        assert {"run_dir", "status", "overrides", "tags", "metrics", "commit", "dirty", "started"} <= set(row)
        assert isinstance(row["overrides"], list) and isinstance(row["metrics"], dict)
    by_dir = {Path(r["run_dir"]).name: r for r in rows}
    assert by_dir["0"]["tags"] == {"baseline": ""} and by_dir["2"]["metrics"]["force_sse"] == 64.9


@pytest.mark.slow
def test_runs_table_csv_where_sort_and_tag_commands(sweep, tmp_path):
    table = fsmc_lab("runs", str(sweep), "--where", "controller=fsmc2", "--sort", "force_sse", cwd=tmp_path)
    assert table.returncode == 0, table.stderr
    lines = table.stdout.splitlines()
    assert "force SSE [N²]" in lines[0] and "tangential RMS [mm]" in lines[0] and "wall [s]" in lines[0]
    assert [line.split()[0] for line in lines[2:]] == ["multirun/s/2", "multirun/s/5"]
    assert "0.033" in lines[2]  # 3.3e-5 m shown in mm
    tagged = fsmc_lab("tag", str(sweep / "1"), "reviewed=yes", "candidate", cwd=tmp_path)
    assert tagged.returncode == 0, tagged.stderr
    rows = list(csv.DictReader(io.StringIO(fsmc_lab("runs", str(sweep), "-w", "reviewed=yes", "-f", "csv",
                                                      cwd=tmp_path).stdout)))
    assert [Path(r["run_dir"]).name for r in rows] == ["1"] and rows[0]["tags"] == "candidate reviewed=yes"
    assert float(rows[0]["force_sse"]) == 76.2


@pytest.mark.slow
@pytest.mark.parametrize(("args", "message"), [
    (["runs", "missing"], "error: no such run or sweep directory: missing"),
    (["runs", "--where", "nonsense"], "error: --where nonsense: expected KEY=VALUE"),
    (["runs", "--format", "xml"], "error: --format xml: unknown format; allowed: table, json, csv"),
    (["runs", "--where", "force_sse<abc"], "error: --where force_sse<abc: < needs a number"),
    (["diff", "missing", "other"], "error: path missing does not exist"),
    (["tag", "multirun/s/0", "bad key=1"], "error: tag 'bad key=1': expected key=value or a label"),
])
def test_bad_input_is_one_error_line(sweep, tmp_path, args, message):
    done = fsmc_lab(*args, cwd=tmp_path)
    assert done.returncode == 2
    assert done.stderr.startswith(message) and len(done.stderr.strip().splitlines()) == 1, done.stderr
    assert not (sweep / "0" / "tags.json").exists()


@pytest.mark.slow
def test_diff_command_json_and_markdown(sweep, tmp_path):
    done = fsmc_lab("diff", str(sweep / "0"), str(sweep / "2"), "--format", "json", cwd=tmp_path)
    result = json.loads(done.stdout)
    assert set(result) >= {"config", "metrics"}
    assert {"key": "controller", "a": "smc", "b": "fsmc2"} in result["config"]
    md = fsmc_lab("diff", str(sweep / "0"), str(sweep / "2"), cwd=tmp_path).stdout
    assert "| controller | smc | fsmc2 |" in md and "| force_sse | N² | 94 | 64.9 | -29.1 |" in md


def test_runs_lists_two_thousand_runs_quickly(tmp_path):
    """Reading 2000 run directories (three small files each) stays well under a second of CPU."""
    import time

    root = tmp_path / "multirun"
    template = make_run(tmp_path / "template")
    files = {name: (template / name).read_bytes() for name in ("run.json", "metrics.json")}
    for n in range(2000):
        run_dir = root / f"{n // 20:03d}" / str(n % 20)
        (run_dir / ".hydra").mkdir(parents=True)
        for name, data in files.items():
            (run_dir / name).write_bytes(data)
    start = time.process_time()
    listed = catalog.load_catalog([root])
    text = catalog.format_table(listed)
    elapsed = time.process_time() - start
    assert len(listed) == 2000 and text.count("\n") == 2002
    assert elapsed < 2.0, f"{elapsed:.2f} s of CPU for 2000 runs"


# ------------------------------------------------------------------------------------------ provenance
def _git(repo: Path, *args: str) -> str:
    return subprocess.run(["git", "-C", str(repo), *args], capture_output=True, text=True, check=True).stdout


def test_saved_diff_restores_the_uncommitted_code(tmp_path):
    repo = tmp_path / "repo"
    repo.mkdir()
    _git(repo, "init", "-q")
    _git(repo, "config", "user.email", "t@example.org")
    _git(repo, "config", "user.name", "t")
    (repo / "law.py").write_text("K = 1.0\n")
    (repo / "table.bin").write_bytes(bytes(range(256)))
    _git(repo, "add", "law.py", "table.bin")
    _git(repo, "commit", "-q", "-m", "base")
    (repo / "law.py").write_text("K = 2.5  # tuned\n")
    (repo / "table.bin").write_bytes(bytes(reversed(range(256))))
    (repo / "scratch.py").write_text("x = 1\n")
    state = runs.git_state(repo)
    patch = runs.git_diff(repo)
    assert state["dirty"] is True and state["untracked"] == ["scratch.py"]
    assert state["diff_sha256"] == __import__("hashlib").sha256(patch).hexdigest()
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "-q", str(repo), str(clone)], check=True)
    (tmp_path / "diff.patch").write_bytes(patch)
    _git(clone, "apply", str(tmp_path / "diff.patch"))
    assert (clone / "law.py").read_text() == "K = 2.5  # tuned\n"
    assert (clone / "table.bin").read_bytes() == bytes(reversed(range(256)))


def test_package_list_is_the_whole_environment():
    packages = runs.environment_packages()
    from importlib import metadata

    assert len(packages) == len({runs._canonical(d.metadata["Name"]) for d in metadata.distributions()})
    for name in ("numpy", "pin", "hydra-core", "rerun-sdk", "fsmc-lab"):
        assert packages[name] == metadata.version(name), name
    declared = runs.package_versions(packages)
    assert declared["numpy"] == packages["numpy"] and "fsmc-lab" in declared
    assert runs.read_packages_text(runs.packages_text(packages)) == packages


def test_write_run_start_saves_packages_and_the_diff_it_hashes(tmp_path):
    info = runs.provenance(0, ["controller=smc"])
    runs.write_run_start(tmp_path, info)
    stored = json.loads((tmp_path / "run.json").read_text())
    listed = runs.read_packages_text((tmp_path / "packages.txt").read_text())
    assert listed == runs.environment_packages()
    assert stored["packages_sha256"] == __import__("hashlib").sha256(
        (tmp_path / "packages.txt").read_bytes()).hexdigest()
    if stored["git"]["diff_sha256"]:
        assert __import__("hashlib").sha256((tmp_path / "diff.patch").read_bytes()).hexdigest() == \
            stored["git"]["diff_sha256"]
    else:
        assert not (tmp_path / "diff.patch").exists()


def test_reproduce_notes_name_a_changed_commit_diff_and_packages(tmp_path):
    now = runs.environment_packages()
    then = {**now, "numpy": "1.0.0", "long-gone": "0.1"}
    del then["pin"]
    (tmp_path / "packages.txt").write_text(runs.packages_text(then))
    (tmp_path / "diff.patch").write_bytes(b"--- a/x\n+++ b/x\n@@ -1 +1 @@\n-a\n+b\n")
    (tmp_path / "run.json").write_text(json.dumps({"git": {"commit": "f" * 40, "dirty": True,
                                                           "diff_sha256": "e" * 64}}))
    notes = runs.provenance_notes(tmp_path)
    text = "\n".join(notes)
    assert f"code commit differs: run {'f' * 40}" in text
    assert "uncommitted changes differ: run 5 diff lines" in text and "git apply" in text
    lines = {note.split(":", 1)[0]: note.split(":", 1)[1] for note in notes}
    # Item by item: another process may install a package while the test runs.
    assert f"numpy 1.0.0 -> {now['numpy']}" in lines["packages changed"]
    assert f"pin {now['pin']}" in lines["packages installed since"]
    assert "long-gone 0.1" in lines["packages no longer installed"]


def test_load_runs_has_provenance_and_tag_columns(sweep):
    from fsmc_lab.report import load_runs

    catalog.set_tags(sweep / "2", {"note": "best SSE"})
    df = load_runs([sweep]).set_index("run_dir")
    assert {"started", "commit", "dirty", "tags"} <= set(df.columns)
    assert (df["commit"] == COMMIT).all() and not df["dirty"].any()
    assert df.loc[str(sweep / "0"), "tags"] == {"baseline": ""}
    assert df.loc[str(sweep / "2"), "tags"] == {"note": "best SSE"}
    assert "tags" not in df.attrs["override_keys"] and df.attrs["varying"] == ["controller", "uncertainty.seed"]


# ------------------------------------------------------------------------------------------ start-up and summary
HEAVY = ("pandas", "pinocchio", "pyarrow", "rerun", "numba", "hydra", "omegaconf", "numpy", "matplotlib")


def test_cli_and_catalog_import_no_simulation_stack():
    """`fsmc-lab --help`, `list` and `runs` import neither Hydra nor the simulation stack."""
    code = ("import sys, fsmc_lab.cli.commands, fsmc_lab.store.catalog; "
            f"print(sorted(m for m in {HEAVY!r} if m in sys.modules))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True)
    assert done.stdout.strip() == "[]", done.stdout


@pytest.mark.slow
def test_run_without_recording_does_not_import_rerun(tmp_path):
    code = ("import sys; from fsmc_lab.cli.process import main; sys.argv = ['fsmc-lab', 'run', 'sim.duration=0.05', "
            f"'record=false', 'hydra.run.dir={tmp_path / 'r'}']\n"
            "try:\n    main()\nexcept SystemExit:\n    pass\n"
            "print('RERUN', 'rerun' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert "RERUN False" in done.stdout, done.stdout + done.stderr
    assert (tmp_path / "r" / "metrics.json").is_file() and not (tmp_path / "r" / "recording.rrd").exists()


def test_summary_keeps_units_and_failed_rows_have_no_none(tmp_path, monkeypatch):
    import rich.console

    from fsmc_lab.experiment import progress

    console = rich.console.Console(file=io.StringIO(), width=300)
    monkeypatch.setattr(rich.console, "Console", lambda *args, **kwargs: console)
    progress.print_summary([
        (tmp_path / "0", ["tags=[a,b]"], {"status": "ok", "force_sse": 64.9, "tangential_error_rms": 3.3e-5}),
        (tmp_path / "1", [], {"status": "failed", "reason": "ValueError: bad gain", "diverged_at": None}),
        (tmp_path / "2", [], {"status": "diverged", "reason": "joint speed 511 rad/s > 30.0", "diverged_at": 0.0015}),
        (tmp_path / "3", [], None)])
    text = console.file.getvalue()
    for header in ("force SSE [N²]", "force RMS [N]", "tangential RMS [mm]", "chattering [N·m/s]", "wall [s]"):
        assert header in text, header
    assert "tags=[a,b]" in text and "0.033" in text  # markup escaped; 3.3e-5 m in mm
    assert "failed (ValueError: bad gain)" in text and "None" not in text
    assert "diverged (joint speed 511 rad/s > 30.0 at 0.0015 s)" in text and "incomplete" in text

"""Start-up of a single ``fsmc-lab run`` (issue 12, item 4): the config composed once, the same run directory.

A run without ``-m`` is composed once (:class:`fsmc_lab.experiment.launch.SingleRun`), validated on that config
(:func:`fsmc_lab.experiment.validation.check_composed`) and launched with it; these tests check it against Hydra's own
``@hydra.main`` route (:func:`fsmc_lab.experiment.launch.hydra_entry`, which composes it twice more) on the same command.
Timings are in ``benchmarks/bench_startup.py``, not here.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from fsmc_lab.experiment.validation import UsageError, check_composed, check_run
from fsmc_lab.store import runs

SHORT = ("record=false", "sim.duration=0.02")

#: Runs the CLI in a fresh process: the compositions counted, the modules imported, the route taken.
DRIVER = r"""
import json, os, sys
from hydra._internal.config_loader_impl import ConfigLoaderImpl

calls = []
original = ConfigLoaderImpl.load_configuration
def counted(self, *args, **kwargs):
    calls.append(1)
    return original(self, *args, **kwargs)
ConfigLoaderImpl.load_configuration = counted

from fsmc_lab.cli import process as cli
from fsmc_lab.experiment import launch
route, arguments = sys.argv[1], sys.argv[2:]
code = 0
if route == "cli":
    sys.argv = ["fsmc-lab", "run", *arguments]
    try:
        cli.main()
    except SystemExit as err:
        code = err.code or 0
else:  # Hydra's own route for the same command, as `fsmc-lab run` took it before SingleRun
    overrides = [*arguments, *launch.sweeper_override(arguments)]
    overrides, n_jobs = launch.check_jobs(overrides, False)
    os.environ["FSMC_LAB_SWEEP_JOBS"] = str(n_jobs)
    os.environ["FSMC_LAB_COMMAND"] = json.dumps(["fsmc-lab", "run", *arguments])
    launch.set_directory_policy(move_existing=False, resume_jobs=None)
    sys.argv = ["fsmc-lab", *overrides]
    launch.hydra_entry()
print(json.dumps({"composes": len(calls), "code": code, "rerun": "rerun" in sys.modules,
                  "numba": "numba" in sys.modules}))
"""


def drive(route: str, *arguments: str, cwd: Path) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("HYDRA_FULL_ERROR", "FSMC_LAB_SWEEP_JOBS")}
    proc = subprocess.run([sys.executable, "-c", DRIVER, route, *arguments], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=300, stdin=subprocess.DEVNULL)
    assert proc.returncode == 0, proc.stderr
    return {**json.loads(proc.stdout.strip().splitlines()[-1]), "stderr": proc.stderr}


def files_under(directory: Path) -> set[str]:
    return {str(p.relative_to(directory)) for p in directory.rglob("*")}


@pytest.fixture(scope="module")
def both_routes(tmp_path_factory):
    """The same short run through SingleRun (`fsmc-lab run`) and through Hydra's ``@hydra.main``."""
    root = tmp_path_factory.mktemp("routes")
    single = drive("cli", *SHORT, f"hydra.run.dir={root / 'single' / 'run'}", cwd=root)
    hydra = drive("hydra", *SHORT, f"hydra.run.dir={root / 'hydra' / 'run'}", cwd=root)
    return root, single, hydra


def test_a_single_run_composes_its_config_once(both_routes):
    _, single, hydra = both_routes
    assert single["code"] == 0, single["stderr"]
    assert single["composes"] == 1
    assert hydra["composes"] > 1  # 4 when this was written: the validation's two, Hydra.get_mode's, Hydra.run's


def test_a_single_run_writes_the_files_hydra_main_writes(both_routes):
    root, _, _ = both_routes
    single, hydra = root / "single" / "run", root / "hydra" / "run"
    assert files_under(single) == files_under(hydra)
    assert {".hydra/config.yaml", ".hydra/hydra.yaml", ".hydra/overrides.yaml", runs.RUN_FILE, runs.METRICS_FILE,
            runs.TIMESERIES_FILE, runs.PACKAGES_FILE} <= files_under(single)
    for name in ("config.yaml", "overrides.yaml", "hydra.yaml"):  # equal but for the directory's own name
        text = (single / ".hydra" / name).read_text().replace(str(root / "single"), "DIR")
        assert text == (hydra / ".hydra" / name).read_text().replace(str(root / "hydra"), "DIR"), name


def test_a_single_run_records_what_hydra_main_records(both_routes):
    root, _, _ = both_routes
    single, hydra = (json.loads((root / route / "run" / runs.RUN_FILE).read_text()) for route in ("single", "hydra"))
    assert single["overrides"] == hydra["overrides"] == list(SHORT)  # the job's (Hydra's own are in hydra.yaml)
    assert single["job"] == hydra["job"] and single["config"] == hydra["config"]
    assert single["backend"] == hydra["backend"] and single["seed"] == hydra["seed"]
    metrics = [runs.comparable_metrics(runs.read_metrics(root / route / "run")) for route in ("single", "hydra")]
    assert metrics[0] == metrics[1]


def test_a_run_without_recording_does_not_import_rerun(both_routes):
    _, single, _ = both_routes
    assert single["rerun"] is False and single["numba"] is True  # the default backend is the compiled one


def test_a_python_backend_run_does_not_import_numba(tmp_path):
    run = drive("cli", *SHORT, "sim.backend=python", f"hydra.run.dir={tmp_path / 'run'}", cwd=tmp_path)
    assert run["code"] == 0 and run["composes"] == 1 and run["numba"] is False and run["rerun"] is False
    assert json.loads((tmp_path / "run" / runs.RUN_FILE).read_text())["backend"] == "python"


def test_the_directory_guard_still_refuses_a_directory_holding_a_run(both_routes):
    root, _, _ = both_routes
    proc = subprocess.run([sys.executable, "-m", "fsmc_lab.cli", "run", *SHORT,
                           f"hydra.run.dir={root / 'single' / 'run'}"], cwd=root, capture_output=True, text=True,
                          timeout=300, stdin=subprocess.DEVNULL)
    assert proc.returncode == 2
    assert proc.stderr.startswith("error: hydra.run.dir=") and "already holds a run" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr


# --------------------------------------------------------------------------- check_composed, in this process
class Composer:
    """The CLI's composition (:meth:`fsmc_lab.experiment.launch.SingleRun.compose`), counted."""

    def __init__(self) -> None:
        from fsmc_lab.experiment.launch import SingleRun

        self.single, self.calls = SingleRun(), []

    def __call__(self, overrides: list[str]):
        self.calls.append(list(overrides))
        return self.single.compose(overrides)


@pytest.fixture
def composer():
    from hydra.core.global_hydra import GlobalHydra

    yield Composer()
    GlobalHydra.instance().clear()


def test_check_composed_validates_the_config_it_composed_once(composer):
    overrides, cfg = check_composed(["controller=fsmc2", "sim.duration=0.1"], composer)
    assert overrides == ["controller=fsmc2", "sim.duration=0.1"] and len(composer.calls) == 1
    assert cfg.controller.name == "fsmc2" and cfg.sim.duration == 0.1 and cfg.hydra.mode.name == "RUN"


def test_check_composed_broadcasts_a_per_axis_scalar_and_composes_the_broadcast_job(composer):
    overrides, cfg = check_composed(["controller.lam=40"], composer)
    assert overrides == ["controller.lam=[40,40,40]"] and list(cfg.controller.lam) == [40.0, 40.0, 40.0]
    assert composer.calls[-1] == overrides


@pytest.mark.parametrize("overrides", [["controller.lam=-1"], ["task.radius=-0.01"], ["controller=nope"],
                                       ["sim.control_period=0.00075"], ["controller=afhc"],
                                       ["sim.nope=1"], ["controller.k=1,2"]])
def test_check_composed_refuses_bad_input_with_the_line_check_run_gives(composer, overrides):
    with pytest.raises(UsageError) as expected:
        check_run(overrides, False, progress=False)
    with pytest.raises(UsageError) as got:
        check_composed(overrides, composer)
    assert str(got.value) == str(expected.value)
    assert "\n" not in str(got.value)


# --------------------------------------------------------------------------- runs.start_run
def test_start_run_takes_the_diff_and_the_package_list_once(tmp_path, monkeypatch):
    git_calls, scans = [], []
    real_git, real_packages = runs._git, runs.environment_packages
    monkeypatch.setattr(runs, "_git", lambda root, *args: git_calls.append(args[0]) or real_git(root, *args))
    monkeypatch.setattr(runs, "environment_packages", lambda: scans.append(1) or real_packages())
    info = runs.start_run(tmp_path, 7, ["controller=smc"], {"backend": "fast"})
    assert git_calls.count("diff") <= 1 and len(scans) == 1
    stored = json.loads((tmp_path / runs.RUN_FILE).read_text())
    assert stored["seed"] == 7 and stored["backend"] == "fast" and stored["git"] == info["git"]
    assert runs.read_packages_text((tmp_path / runs.PACKAGES_FILE).read_text()) == real_packages()
    patch = tmp_path / runs.DIFF_FILE
    if stored["git"]["commit"] and stored["git"]["diff_sha256"]:  # the diff written is the one hashed
        import hashlib

        assert hashlib.sha256(patch.read_bytes()).hexdigest() == stored["git"]["diff_sha256"]
    else:
        assert not patch.exists()


# --------------------------------------------------------------------------- the program's exit
EXIT_DRIVER = r"""
import atexit, os, sys
from pathlib import Path

marks = Path(sys.argv[1])

class Teardown:
    def __del__(self, write=os.write, fd=os.open(marks / "teardown", os.O_WRONLY | os.O_CREAT)):
        write(fd, b"torn down")  # when the interpreter clears this module at exit (bound early: builtins go first)

KEPT = Teardown()
atexit.register(lambda: (marks / "atexit").write_text("ran"))
from fsmc_lab.cli import process as cli
sys.argv = ["fsmc-lab", "run", *sys.argv[2:]]
cli.entry()
"""


@pytest.mark.parametrize("case,code", [("ok", 0), ("refused", 2)])
def test_the_program_ends_a_single_run_without_teardown_after_its_exit_handlers(tmp_path, case, code):
    run_dir = tmp_path / "run"
    if case == "refused":  # the directory guard refuses a directory holding a run: exit 2 from inside Hydra
        (run_dir / ".hydra").mkdir(parents=True)
    proc = subprocess.run([sys.executable, "-c", EXIT_DRIVER, str(tmp_path), *SHORT,
                           f"hydra.run.dir={run_dir}"], cwd=tmp_path, capture_output=True, text=True, timeout=300,
                          stdin=subprocess.DEVNULL)
    assert proc.returncode == code, proc.stderr
    assert (tmp_path / "atexit").read_text() == "ran"  # the exit handlers ran (the lock's release among them)
    assert (tmp_path / "teardown").read_text() == ""  # the interpreter's teardown did not
    assert not (run_dir / ".fsmc-lab.lock").exists()
    if code == 0:
        assert "run directory:" in proc.stdout and (run_dir / runs.METRICS_FILE).is_file()
    else:
        assert proc.stderr.startswith("error: hydra.run.dir=") and not (run_dir / runs.METRICS_FILE).exists()


def test_main_returns_to_an_in_process_caller_after_a_single_run(both_routes):
    # the routes' driver calls cli.main() and prints after it: it got there
    _, single, _ = both_routes
    assert single["code"] == 0 and single["composes"] == 1


def test_run_json_records_the_law_and_reference_backends_that_ran(tmp_path):
    """run.json is written first with the configured backend; the results add which code ran the law and the
    reference (the fast backend falls back to Python for a law or a task without a kernel)."""
    from types import SimpleNamespace

    import numpy as np

    runs.start_run(tmp_path, 0, [], {"backend": "fast"})
    result = SimpleNamespace(timeseries_columns={"t": np.arange(3.0)}, metrics={"force_sse": 1.0}, status="ok",
                             diverged_at=None, reason=None, warnings=[],
                             info={"backend": "fast", "law_backend": "python", "reference_backend": "compiled"})
    runs.write_results(tmp_path, result)
    stored = json.loads((tmp_path / runs.RUN_FILE).read_text())
    assert (stored["backend"], stored["law_backend"], stored["reference_backend"]) == ("fast", "python", "compiled")
    assert json.loads((tmp_path / runs.METRICS_FILE).read_text())["status"] == "ok"

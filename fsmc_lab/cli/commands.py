"""``fsmc-lab``: the command line (typer), forwarding runs and sweeps to a ``@hydra.main`` entry point.

``fsmc-lab run [-m] OVERRIDES...`` sets ``sys.argv`` and calls :func:`hydra_entry`, so every Hydra
feature works (launchers, ``--cfg job``, ``hydra.run.dir=...``). Before anything runs, every job of the
run or sweep is composed and validated: bad input is a one-line error with exit code 2. A single run (no
``-m``, no Hydra flag) is composed once and launched with the config it was validated on (:class:`SingleRun`).
"""

from __future__ import annotations

import json
import os
import re
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import typer

# Hydra, OmegaConf and the simulation stack (pandas, Pinocchio, pyarrow, rerun) are imported inside the
# commands that need them: `fsmc-lab --help`, `list` and `runs` start in a fraction of a second.
if TYPE_CHECKING:
    from omegaconf import DictConfig

# One BLAS thread (before numpy's first import; an explicit setting wins): the controllers' matrices are at
# most 6 x 6, where OpenBLAS never splits the work, but its idle threads spin on the free core (≈ 0.1 s of
# CPU per run) and a sweep's workers would share the cores with them. Results are bit-identical.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

#: The config tree ships inside the package (a wheel install runs from any directory).
from fsmc_lab.locations import CONF_DIR, EXPERIMENTS_DIR  # noqa: E402
GROUPS = ("robot", "task", "controller", "uncertainty", "sim", "experiment")
#: Hydra flags that take a value (not overrides).
HYDRA_VALUE_FLAGS = {"--cfg", "-c", "--package", "-p", "--config-path", "-cp", "--config-name", "-cn",
                     "--config-dir", "-cd", "--experimental-rerun", "--info", "-i"}
#: Hydra's shell-completion flag: `run --shell-completion install=bash` prints the completion script.
SHELL_COMPLETION_FLAGS = {"--shell-completion", "-sc"}

app = typer.Typer(add_completion=True, no_args_is_help=True, pretty_exceptions_enable=False,
                  help="fsmc-lab: force/position control of robot manipulators with fuzzy sliding mode "
                       "and adaptive fuzzy control — runs, sweeps, recordings and reports.")

_LAST_RUN: dict = {}


def fail(message: str, code: int = 2) -> None:
    """One-line error on stderr, no traceback."""
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


# --------------------------------------------------------------------------- validation
def split_arguments(args: list[str]) -> tuple[list[str], list[str]]:
    """(overrides, hydra flags) from the raw arguments after ``run``."""
    overrides, flags = [], []
    it = iter(args)
    for arg in it:
        if arg.startswith("-"):
            flags.append(arg)
            if arg in HYDRA_VALUE_FLAGS and "=" not in arg:
                value = next(it, None)
                if value is not None:
                    flags.append(value)
        else:
            overrides.append(arg)
    return overrides, flags


def check_jobs(overrides: list[str], multirun: bool) -> tuple[list[str], int]:
    """Compose and validate every job (:func:`fsmc_lab.experiment.validation.check_run`): the overrides for Hydra and
    the number of jobs. Exits 2 with one line on bad input."""
    from fsmc_lab.experiment.validation import UsageError, check_run

    try:
        return check_run(overrides, multirun)
    except UsageError as err:
        fail(str(err))


# --------------------------------------------------------------------------- the Hydra job
def run_job(cfg: DictConfig) -> dict:
    """Build, simulate, write the run directory. A diverged or failed run is a result, never a crash."""
    from hydra.core.hydra_config import HydraConfig
    from omegaconf import OmegaConf

    from fsmc_lab.store import runs
    from fsmc_lab.config.build import build
    from fsmc_lab.experiment.progress import ProgressBar, print_summary
    from fsmc_lab.core.sim import simulate

    hc = HydraConfig.get()
    run_dir = Path(hc.runtime.output_dir)
    overrides = list(hc.overrides.task)
    multirun = hc.mode.name == "MULTIRUN"
    experiment = build(cfg)
    runs.start_run(run_dir, cfg.uncertainty.seed, overrides,
        {"experiment": cfg.experiment,
         "backend": cfg.sim.backend,
         "job": {"num": OmegaConf.select(hc, "job.num", default=None), "name": hc.job.name},
         "uncertainty_draw": experiment.uncertainty.record(),
         "config": OmegaConf.to_container(cfg, resolve=True)})
    # The bar is transient: on a pipe or a file rich draws nothing, so it is not built there (rich.progress's
    # import is ≈ 0.03 s of a short run).
    progress = ProgressBar(cfg.sim.duration) if not multirun and sys.stdout.isatty() else None
    try:
        result = simulate(experiment.robot, experiment.task, experiment.controller, experiment.uncertainty,
                          experiment.sim, progress=progress.update if progress else None)
    finally:
        if progress:
            progress.close()
    recording = None
    if cfg.record:
        recording = _recording_writer(experiment, result, overrides)
    metrics = runs.write_results(run_dir, result, recording=recording)
    _LAST_RUN.update({"run_dir": str(run_dir), "metrics": metrics})
    if not multirun:
        for warning in result.warnings:
            typer.echo(f"warning: {warning}", err=True)
        print_summary([(run_dir, overrides, metrics)])
        # As the user gave it: relative (the default outputs/DATE/TIME, hydra.run.dir=outputs/NAME) or absolute.
        configured = str(OmegaConf.to_container(hc.run, resolve=False).get("dir", ""))
        relative = not Path(configured).is_absolute() and run_dir.is_relative_to(Path.cwd())
        typer.echo(f"run directory: {run_dir.relative_to(Path.cwd()) if relative else run_dir}")
    return metrics


def _recording_writer(experiment, result, overrides):
    from fsmc_lab.experiment.progress import describe_overrides
    from fsmc_lab.store.recording import new_recording_id, write_recording

    recording_id = new_recording_id(describe_overrides(overrides))

    def write(path: Path) -> None:
        write_recording(path, result.timeseries, recording_id=recording_id, robot=experiment.robot,
                        surface=getattr(experiment.task, "surface", None),
                        extra_paths=getattr(experiment.task, "recording_paths", lambda: None)())
    return write


def _set_directory_policy(*, move_existing: bool, resume_jobs: str | None) -> None:
    """Tell :class:`fsmc_lab.experiment.directories.DirectoryGuard` (same process) what to do with an existing
    run or sweep directory, and the launcher's workers which process is the main one."""
    from fsmc_lab.experiment.directories import MOVE_EXISTING_ENV, RESUME_ENV

    os.environ[MOVE_EXISTING_ENV] = "1" if move_existing else "0"
    if resume_jobs is None:
        os.environ.pop(RESUME_ENV, None)
    else:
        os.environ[RESUME_ENV] = resume_jobs
    from fsmc_lab.experiment.workers import MAIN_PID_ENV

    os.environ[MAIN_PID_ENV] = str(os.getpid())


def _forked_worker_count(overrides: list[str]) -> int | None:
    """How many workers to fork for the joblib launcher (:mod:`fsmc_lab.experiment.workers`), or None (loky's, or
    another launcher). Exits 2 on a ``FSMC_LAB_WORKERS`` that is neither ``fork`` nor ``spawn``."""
    from fsmc_lab.experiment import workers as worker_pool

    start = os.environ.get(worker_pool.WORKERS_ENV, "fork")
    if start not in ("fork", "spawn"):
        fail(f"environment variable {worker_pool.WORKERS_ENV}={start!r}: expected fork (the default on Linux) "
             "or spawn (loky's workers)")
    return worker_pool.worker_count(overrides) if worker_pool.fork_wanted() else None


def _launch_sweep(workers: int | None) -> None:
    """:func:`hydra_entry` for a sweep (or any Hydra command but a single run), with the sweep's long-lived objects
    out of the garbage collector's way (:func:`fsmc_lab.experiment.sweeps.objects_frozen`) and, for ``workers``, the joblib
    launcher's workers forked from this process first (:func:`fsmc_lab.experiment.workers.fork_workers`; where a fork is
    not safe now, loky starts its own, as without fsmc-lab). The caller ends them (:func:`_stop_workers`)."""
    from fsmc_lab.experiment.sweeps import objects_frozen

    with objects_frozen():
        if workers:
            from fsmc_lab.experiment import workers as worker_pool
            from fsmc_lab.experiment.sweeps import share_job_arguments

            share_job_arguments()  # the jobs' shared arguments go as one cloudpickle (the pool's pickler is pickle's)
            worker_pool.use_forked_workers()
            worker_pool.fork_workers(workers)
        hydra_entry()


def _stop_workers() -> None:
    if "fsmc_lab.experiment.workers" in sys.modules:
        sys.modules["fsmc_lab.experiment.workers"].end_of_command()


def _release_directories() -> None:
    if "fsmc_lab.experiment.directories" in sys.modules:
        sys.modules["fsmc_lab.experiment.directories"].release_all()


def hydra_entry() -> None:
    """Hand ``sys.argv`` to Hydra (``@hydra.main``, applied here so that importing the CLI stays light):
    Hydra composes the config, launches the job(s) and calls :func:`hydra_job` for each."""
    import hydra

    from fsmc_lab.config.build import register_schemas

    register_schemas()
    hydra.main(config_path=str(CONF_DIR), config_name="config", version_base="1.3")(hydra_job)()


class SingleRun:
    """One ``fsmc-lab run`` without ``-m``: what :func:`hydra_entry` does for it, with the config composed once.

    Hydra's ``@hydra.main`` composes a run's config twice (``Hydra.get_mode``, then ``Hydra.run``) after the
    CLI has composed it to validate it. Here :meth:`compose` composes it once, as ``Hydra.run`` does (the
    same search path, task name and overrides, ``hydra.mode=RUN`` added as Hydra adds it), the CLI validates
    that config, and :meth:`launch` runs it with the rest of ``Hydra.run``: the callbacks of
    ``conf/config.yaml`` (the directory guard), ``hydra.core.utils.run_job`` (run directory, ``.hydra/``,
    logging) and :func:`hydra_job`. Sweeps and Hydra's flags (``--cfg``, ``-cn`` …) go through
    :func:`hydra_entry`.
    """

    def __init__(self) -> None:
        self.hydra = None
        self.overrides: list[str] = []

    def compose(self, overrides: list[str]) -> DictConfig:
        """The run's config, hydra node included (Hydra's errors are raised as they are)."""
        from hydra import version
        from hydra._internal.hydra import Hydra
        from hydra._internal.utils import (
            create_automatic_config_search_path,
            detect_calling_file_or_module_from_task_function,
            detect_task_name,
        )
        from hydra.core.global_hydra import GlobalHydra
        from hydra.types import RunMode

        from fsmc_lab.config.build import register_schemas

        version.setbase("1.3")  # as hydra_entry's @hydra.main(version_base="1.3")
        register_schemas()
        calling_file, calling_module = detect_calling_file_or_module_from_task_function(hydra_job)
        GlobalHydra.instance().clear()
        self.hydra = Hydra.create_main_hydra2(
            task_name=detect_task_name(calling_file, calling_module),
            config_search_path=create_automatic_config_search_path(calling_file, calling_module, str(CONF_DIR)))
        self.overrides = [*overrides, "hydra.mode=RUN"]
        return self.hydra.compose_config("config", list(self.overrides), run_mode=RunMode.RUN,
                                         with_log_configuration=True)

    def launch(self, cfg: DictConfig) -> None:
        """``Hydra.run`` on the composed ``cfg`` (Hydra's error reporting around it, as ``@hydra.main`` has)."""
        from hydra._internal.callbacks import Callbacks
        from hydra._internal.utils import run_and_report
        from hydra.core.global_hydra import GlobalHydra
        from hydra.core.utils import run_job as hydra_run_job
        from hydra.types import HydraContext

        def run() -> None:
            callbacks = Callbacks(cfg)
            callbacks.on_run_start(config=cfg, config_name="config")
            ret = hydra_run_job(hydra_context=HydraContext(config_loader=self.hydra.config_loader, callbacks=callbacks),
                                task_function=hydra_job, config=cfg, job_dir_key="hydra.run.dir",
                                job_subdir_key=None, configure_logging=True)
            callbacks.on_run_end(config=cfg, config_name="config", job_return=ret)
            _ = ret.return_value  # raises the job's exception, as Hydra.run does

        try:
            run_and_report(run)
        finally:
            GlobalHydra.instance().clear()


def check_single(overrides: list[str], single: SingleRun) -> tuple[list[str], DictConfig]:
    """Compose (once) and validate a run's one job (:func:`fsmc_lab.experiment.validation.check_composed`): the overrides
    and the config to launch. Exits 2 with one line on bad input."""
    from fsmc_lab.experiment.validation import UsageError, check_composed

    try:
        return check_composed(overrides, single.compose)
    except UsageError as err:
        fail(str(err))


def hydra_job(cfg: DictConfig) -> float | None:
    """One job. Errors become ``status: failed`` in metrics.json so a sweep goes on.

    A tuning job (config key ``objective``, ``+experiment=tune_*``) simulates every tuning draw and returns
    the objective (:func:`fsmc_lab.experiment.tuning.run_objective`): the value Hydra's Optuna sweeper minimizes.
    """
    from hydra.core.hydra_config import HydraConfig

    from fsmc_lab.store import runs
    from fsmc_lab.config.build import ConfigError
    from fsmc_lab.experiment.workers import exit_with_parent

    exit_with_parent()
    tuning = cfg.get("objective") is not None
    try:
        if tuning:
            from fsmc_lab.config.build import plain
            from fsmc_lab.experiment.tuning import run_objective

            return run_objective(plain(cfg), Path(HydraConfig.get().runtime.output_dir))
        run_job(cfg)
    except Exception as err:  # noqa: BLE001 — a failed job is recorded, never a crash of the sweep
        run_dir = Path(HydraConfig.get().runtime.output_dir)
        message = str(err).splitlines()[0] if str(err) else type(err).__name__
        if not isinstance(err, ConfigError):
            message = f"{type(err).__name__}: {message}"
        runs.write_json_atomic(run_dir / runs.METRICS_FILE, {"status": "failed", "reason": message})
        _LAST_RUN.update({"run_dir": str(run_dir), "failed": message})
        typer.echo(f"error: {message} (run directory {run_dir})", err=True)
        if tuning:  # the sweeper needs a value: a trial that cannot run scores as a failed draw
            return float(cfg.objective.failed)
    return None


# --------------------------------------------------------------------------- commands
@app.command(context_settings={"allow_extra_args": True, "ignore_unknown_options": True})
def run(ctx: typer.Context,
        multirun: bool = typer.Option(False, "--multirun", "-m", help="Sweep: run every combination "
                                      "of comma-separated override values through Hydra's launcher."),
        move_existing: bool = typer.Option(False, "--move-existing", help="If the run (sweep) directory "
                                           "already holds a run or sweep, move it aside to DIR.old-<time> "
                                           "first (default: refuse, exit 2).")) -> None:
    """Run one experiment (or a sweep with -m). OVERRIDES are Hydra overrides, e.g. controller=fsmc2.

    Examples: `fsmc-lab run controller=fsmc2`; `fsmc-lab run -m controller=smc,fsmc1,fsmc2
    hydra/launcher=joblib`; `fsmc-lab run -m +experiment=marques1999`; `fsmc-lab run --cfg job`.
    """
    overrides, flags = split_arguments(list(ctx.args))
    overrides = [*overrides, *sweeper_override(overrides)]
    # One run, no Hydra flag: composed once, validated, and launched with that config (SingleRun).
    single = SingleRun() if not multirun and not flags and not any(
        o.lstrip("+~").startswith("hydra.mode") for o in overrides) else None
    cfg = None
    workers = None  # forked from this process once the jobs are validated (fsmc_lab.experiment.workers)
    if single is not None:
        overrides, cfg = check_single(overrides, single)
        os.environ["FSMC_LAB_SWEEP_JOBS"] = "1"
    elif not {"--config-name", "-cn", *SHELL_COMPLETION_FLAGS} & set(flags):
        if multirun:
            from fsmc_lab.experiment import compose_cache
            from fsmc_lab.experiment.sweeps import share_job_arguments, start_workers

            workers = _forked_worker_count(overrides)
            if workers is None:
                start_workers(overrides)  # loky's workers import while the jobs are validated
            compose_cache.install()  # the validation and Hydra compose each structure once
            share_job_arguments()
        overrides, n_jobs = check_jobs(overrides, multirun)
        os.environ["FSMC_LAB_SWEEP_JOBS"] = str(n_jobs)
    os.environ["FSMC_LAB_COMMAND"] = json.dumps(["fsmc-lab", *sys.argv[1:]])
    _set_directory_policy(move_existing=move_existing, resume_jobs=None)
    sys.argv = ["fsmc-lab", *(["--multirun"] if multirun else []), *flags, *overrides]
    _LAST_RUN.clear()
    try:
        if single is not None:
            _LAST_RUN["single"] = True
            single.launch(cfg)
        else:
            _launch_sweep(workers)
    except ValueError as err:  # Hydra's own argument checks (e.g. --cfg with -m)
        fail(str(err).splitlines()[0])
    finally:
        _stop_workers()
        _release_directories()
    if not multirun and _LAST_RUN.get("failed"):
        raise typer.Exit(1)
    if multirun:
        from fsmc_lab.experiment.sweeps import failure_message

        if failure_message():
            fail(failure_message(), 1)


def sweeper_override(overrides: list[str]) -> list[str]:
    """``hydra/sweeper=fsmc_validated`` unless the command line or the ``+experiment=NAME`` file picks a sweeper.

    ``fsmc_validated`` is Hydra's basic sweeper without its serial re-composition of every job (this CLI has
    validated them all). It is chosen here, not in config.yaml, because a sweeper override in the primary
    config outranks the one in an experiment it includes (the tuning experiments' ``optuna``)."""
    import yaml

    if any(o.lstrip("+").startswith("hydra/sweeper=") for o in overrides):
        return []
    for override in overrides:
        key, _, name = override.lstrip("+").partition("=")
        path = EXPERIMENTS_DIR / f"{name}.yaml"
        if key != "experiment" or not path.is_file():
            continue
        try:
            defaults = (yaml.safe_load(path.read_text(encoding="utf-8")) or {}).get("defaults") or []
        except (OSError, yaml.YAMLError):
            return []  # composition then names the problem
        if any(isinstance(entry, dict) and "override /hydra/sweeper" in entry for entry in defaults):
            return []
    return ["hydra/sweeper=fsmc_validated"]


#: Options of a group that are not choices of their own (``robot=task_default`` is the task's robot).
ALIAS_OPTIONS = {"robot": {"task_default"}}


def _describe(path: Path) -> str:
    """The first sentence of an option file's header comment, joined across its comment lines."""
    words: list[str] = []
    for line in path.read_text(encoding="utf-8").splitlines():
        line = line.strip()
        if "@package" in line:
            continue
        comment = line.startswith("#")
        body = line[1:] if comment else ""
        if not comment or not body.strip() or body.startswith("  "):  # code, blank, or an indented example
            if words:
                break
            continue
        words += body.split()
    text = " ".join(words)
    # A sentence ends at ". " before a capital letter or an opening parenthesis ("Fig. 3" does not end one).
    return re.split(r"(?<=[.!?])\s+(?=[A-Z(])", text, maxsplit=1)[0]


@app.command()
def warmup() -> None:
    """Compile the fast backend's kernels once (or load them): they are cached per CPU in a user cache directory.

    Also writes the package's bytecode (``__pycache__``) where it is missing: an editable install has none until
    a run writes it, and none ever where ``PYTHONDONTWRITEBYTECODE`` is set, so that every start would compile
    fsmc-lab's modules again (≈ 0.06 s of a run). Python checks each file against its source, so a stale one is
    never used.
    """
    import time

    from fsmc_lab import kernels

    start = time.perf_counter()
    written = write_bytecode()
    compiled = kernels.warmup()
    typer.echo(f"kernels ready in {time.perf_counter() - start:.1f} s ({'; '.join(compiled)}); "
               f"cache: {kernels.cache_dir()}; bytecode {'written' if written else 'present or not writable'}")


def write_bytecode() -> bool:
    """Byte-compile fsmc-lab and its Hydra plugins where their ``__pycache__`` lacks a current file.

    Returns whether every file compiled (False where the installation is read-only: Python then compiles in
    memory, as before)."""
    import compileall

    from fsmc_lab.store.runs import PROJECT_ROOT

    folders = [Path(__file__).parent, *(p for p in (PROJECT_ROOT / "hydra_plugins").glob("fsmc_lab_*") if p.is_dir())]
    try:
        return all(compileall.compile_dir(str(folder), quiet=2) for folder in folders)
    except OSError:  # pragma: no cover - a read-only installation
        return False


@app.command("list")
def list_options() -> None:
    """The robots, tasks, controllers, uncertainties and experiments available, one line each."""
    for group in GROUPS:
        folder = EXPERIMENTS_DIR if group == "experiment" else CONF_DIR / group
        paths = [p for p in sorted(folder.glob("*.yaml")) if p.stem not in ALIAS_OPTIONS.get(group, ())]
        width = max((len(p.stem) for p in paths), default=0)
        typer.echo(f"{group}:")
        for path in paths:
            typer.echo(f"  {path.stem:<{width}}  {_describe(path)}")


@app.command()
def report(paths: list[Path] = typer.Argument(..., help="Run or sweep directories."),
           out: Path | None = typer.Option(None, "--out", "-o", help="Markdown file to write, overwritten "
                                           "if it exists; its plots go to <name>_plots/ beside it (default: "
                                           "report.md in the first directory). A directory is refused."),
           experiment: str | None = typer.Option(None, help="Published figures to compare with "
                                                 "(default: from the runs' +experiment)."),
           title: str | None = typer.Option(None, help="Report title."),
           notes: Path | None = typer.Option(None, help="Markdown file appended under 'Notes'.")) -> None:
    """Tabulate force SSE and the other metrics of runs into a Markdown report with plots."""
    from fsmc_lab.report import find_run_dirs, write_report
    from fsmc_lab.store.runs import DamagedRunError, check_run_files

    for run_dir in _find_runs(paths, find_run_dirs):
        try:
            check_run_files(run_dir)
        except DamagedRunError as err:
            fail(str(err))
    notes_text = None
    if notes is not None:
        try:
            notes_text = notes.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as err:
            fail(f"--notes {notes}: cannot be read as text ({getattr(err, 'strerror', None) or err})")
    target = out or (paths[0] / "report.md")
    if target.is_dir():
        fail(f"--out {target}: is a directory; give the Markdown file to write, e.g. {target / 'report.md'} "
             "(an existing file is overwritten)")
    try:
        written = write_report(paths, target, title=title, experiment=experiment, notes=notes_text)
    except (FileNotFoundError, ValueError) as err:
        fail(str(err).splitlines()[0])
    except OSError as err:
        fail(f"cannot write the report {target}: {err.strerror or err}"
             + (f" ({err.filename})" if err.filename and str(err.filename) != str(target) else ""))
    typer.echo(f"report: {written}")


@app.command()
def view(paths: list[Path] = typer.Argument(..., help="Run or sweep directories, or .rrd files."),
         web: bool = typer.Option(None, "--web/--native", help="Force the web or the native viewer."),
         web_port: int | None = typer.Option(None, "--web-port", help="HTTP port of the web viewer page on "
                                             "127.0.0.1 (default 9090, or a free port if taken)."),
         grpc_port: int | None = typer.Option(None, "--grpc-port", help="gRPC port that streams the recordings "
                                              "to the page (default 9876, or a free port if taken).")) -> None:
    """Open the recordings of runs or whole sweeps in the rerun viewer (offline).

    With a display, the native viewer; without one (or with --web), the web viewer served on 127.0.0.1,
    its URL printed. Ctrl-C stops it.
    """
    from fsmc_lab.cli.viewer import PortError, choose_ports
    from fsmc_lab.cli.viewer import view as open_viewer

    for path in paths:
        if not path.exists():
            fail(f"path {path} does not exist")
    try:
        if web is not False:
            choose_ports(web_port, grpc_port)  # bad ports are refused before anything starts
        code = open_viewer(list(paths), web=web, port=grpc_port, web_port=web_port)
    except (FileNotFoundError, PortError, RuntimeError) as err:
        fail(str(err).splitlines()[0])
    raise typer.Exit(code or 0)


@app.command()
def resume(sweep_dir: Path = typer.Argument(..., help="A sweep directory (holds multirun.yaml)."),
           launcher: str | None = typer.Option(None, help="Hydra launcher (default: the sweep's own).")) -> None:
    """Re-launch only the jobs of a sweep without a complete metrics.json, with the sweep's overrides."""
    import yaml
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    from fsmc_lab.experiment.directories import DirectoryError, DirectoryLock, describe_owner
    from fsmc_lab.experiment.sweeps import quote_override_value, sweep_state

    if not sweep_dir.exists():
        fail(f"path {sweep_dir} does not exist")
    if not sweep_dir.is_dir():
        fail(f"{sweep_dir}: not a directory (give a sweep directory, the one holding multirun.yaml)")
    try:
        state = sweep_state(sweep_dir)
    except FileNotFoundError as err:
        fail(str(err))
    except (yaml.YAMLError, UnicodeDecodeError, OmegaConfBaseException, HydraException, AttributeError,
            KeyError, TypeError, ValueError) as err:
        detail = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
        fail(f"{sweep_dir / 'multirun.yaml'}: damaged or not a Hydra sweep config ({detail})")
    probe = DirectoryLock(sweep_dir)  # a sweep still running there (or no write access): say so first
    try:
        stale = probe.acquire()
    except DirectoryError as err:
        fail(str(err))
    finally:
        probe.release()
    if stale is not None:
        typer.echo(f"note: the sweep that held {sweep_dir} ({describe_owner(stale)}) is no longer running", err=True)
    todo = [(i, job) for i, (job, done) in enumerate(zip(state["jobs"], state["complete"], strict=True)) if not done]
    typer.echo(f"{sweep_dir}: {len(state['jobs']) - len(todo)} of {len(state['jobs'])} jobs complete; "
               f"relaunching {len(todo)}")
    if not todo:
        raise typer.Exit(0)
    _set_directory_policy(move_existing=False, resume_jobs=json.dumps(todo))
    os.environ["FSMC_LAB_SWEEP_JOBS"] = str(len(todo))
    os.environ["FSMC_LAB_COMMAND"] = json.dumps(["fsmc-lab", *sys.argv[1:]])
    base = [a for a in state["arguments"] if not a.startswith(("hydra.sweep.dir=", "hydra/launcher="))]
    # Quoted: a path with a space, a comma, '=' or non-ASCII letters is not a bare value in Hydra's grammar.
    sys.argv = ["fsmc-lab", "--multirun", *base, f"hydra.sweep.dir={quote_override_value(str(sweep_dir))}",
                f"hydra/launcher={launcher or state['launcher']}", "hydra/sweeper=fsmc_resume"]
    workers = _forked_worker_count(sys.argv[2:])
    try:
        _launch_sweep(workers)
    finally:
        _stop_workers()
        _release_directories()
    from fsmc_lab.experiment.sweeps import failure_message

    if failure_message():  # the sweep as a whole, earlier jobs included
        fail(failure_message(), 1)


def _find_runs(paths: list[Path], find_run_dirs) -> list[Path]:
    """The run directories at or under ``paths``; exits 2 naming a path that is missing, not a directory,
    or holds no run."""
    for path in paths:
        if not path.exists():
            fail(f"path {path} does not exist")
        if not path.is_dir():
            fail(f"{path}: not a directory (give run or sweep directories)")
    run_dirs = []
    for path in paths:
        try:
            found = find_run_dirs([path])
        except (FileNotFoundError, OSError) as err:
            fail(str(err).splitlines()[0])
        if not found:
            fail(f"{path}: no runs found (no directory with .hydra/, metrics.json or run.json at or under it)")
        run_dirs += [d for d in found if d not in run_dirs]
    return run_dirs


@app.command()
def reproduce(paths: list[Path] = typer.Argument(..., help="Run directories (or sweeps) to rerun.")) -> None:
    """Rerun runs from their saved config and seed; compare metrics.json and the time series bit for bit.

    Exit 0 when every run is identical, 1 with a readable diff otherwise.
    """
    from omegaconf.errors import OmegaConfBaseException

    from fsmc_lab.config.build import ConfigError
    from fsmc_lab.report import find_run_dirs
    from fsmc_lab.store.runs import REPRODUCE_FILES, DamagedRunError, check_run_files, reproduce_run

    run_dirs = _find_runs(paths, find_run_dirs)
    for run_dir in run_dirs:  # every file read before anything is rerun
        try:
            check_run_files(run_dir, required=REPRODUCE_FILES, read_timeseries=True)
        except DamagedRunError as err:
            fail(str(err))
    all_identical = True
    for run_dir in run_dirs:
        try:
            outcome = reproduce_run(run_dir)
        except (FileNotFoundError, DamagedRunError) as err:
            fail(str(err).splitlines()[0])
        except (ConfigError, OmegaConfBaseException, AttributeError, KeyError, TypeError, ValueError) as err:
            detail = str(err).splitlines()[0] if str(err) else type(err).__name__
            fail(f"{run_dir / '.hydra' / 'config.yaml'}: cannot rebuild the run from it ({detail})")
        for note in outcome["provenance_notes"]:
            typer.echo(f"  warning: {note}")
        if outcome["identical"]:
            typer.echo(f"identical: {run_dir}")
            continue
        all_identical = False
        typer.echo(f"DIFFERENT: {run_dir}")
        for key, stored, now in outcome["metric_diffs"]:
            typer.echo(f"  metric {key}: stored {stored!r}, now {now!r}")
        if outcome["timeseries_diff"]:
            typer.echo(f"  timeseries: {outcome['timeseries_diff']}")
    raise typer.Exit(0 if all_identical else 1)


@app.command("reproduce-papers")
def reproduce_papers_command(
        only: list[str] | None = typer.Option(None, "--only", help="Paper key(s): file stems of reports/papers/."),
        launcher: str = typer.Option("joblib", help="Hydra launcher for the sweeps."),
        no_run: bool = typer.Option(False, "--no-run", help="Rewrite reports from existing sweeps only."),
        sweeps_dir: Path | None = typer.Option(None, "--sweeps-dir", help="Where the sweeps go, one directory "
                                               "per experiment (default: multirun/papers/)."),
        out_dir: Path | None = typer.Option(None, "--out-dir", help="Where the reports and the index are written "
                                            "(default: reports/, the committed ones).")) -> None:
    """Run every paper's experiments and regenerate every report in reports/ and the index reports/README.md."""
    from fsmc_lab.report.papers import in_process_invoke, load_registry, reproduce_papers
    from fsmc_lab.report.registry import REGISTRY_DIR
    from fsmc_lab.store.runs import PROJECT_ROOT

    if not (PROJECT_ROOT / "pyproject.toml").is_file() or not REGISTRY_DIR.is_dir():
        fail(f"reproduce-papers works in a source checkout of fsmc-lab (it sweeps into multirun/papers/ and "
             f"rewrites reports/, which are not installed with the package; no {REGISTRY_DIR}): clone the "
             "repository and run it there after `pip install -e .`")
    try:
        registry = load_registry()
    except (FileNotFoundError, ValueError) as err:  # RegistryError: a registry file breaks its format
        fail(str(err))
    for name in only or []:
        if name not in registry:
            fail(f"--only {name}: unknown paper; allowed: {', '.join(registry)}")
    sweeps_root = sweeps_dir.resolve() if sweeps_dir else PROJECT_ROOT / "multirun" / "papers"
    if no_run:
        missing = [sweeps_root / experiment for name, entry in registry.items() if not only or name in only
                   for experiment in entry["experiments"] if not (sweeps_root / experiment / "multirun.yaml").is_file()]
        if missing:
            fail(f"--no-run: no sweep {missing[0]} ({len(missing)} of the selected papers' sweeps are missing; a "
                 "fresh checkout has none): run `fsmc-lab reproduce-papers` without --no-run first")
        from fsmc_lab.report import find_run_dirs
        from fsmc_lab.store.runs import DamagedRunError, check_run_files

        for name, entry in registry.items():
            if only and name not in only:
                continue
            for run_dir in _find_runs([sweeps_root / experiment for experiment in entry["experiments"]],
                                      find_run_dirs):
                try:
                    check_run_files(run_dir)
                except DamagedRunError as err:
                    fail(str(err))
    try:
        index = reproduce_papers(only=only, launcher=launcher, run=not no_run, sweeps_root=sweeps_root,
                                 out_dir=out_dir.resolve() if out_dir else None, invoke=in_process_invoke(app),
                                 echo=lambda line: typer.echo(line, err=True))
    except RuntimeError as err:  # an experiment's sweep failed (its own errors were printed above)
        fail(str(err).splitlines()[0], code=1)
    except (FileNotFoundError, ValueError) as err:
        fail(str(err).splitlines()[0])
    except OSError as err:
        fail(f"cannot write {err.filename or 'the reports'}: {err.strerror or err}")
    typer.echo(f"index: {index}")


# --------------------------------------------------------------------------- finding and comparing runs
FORMATS = {"runs": ("table", "json", "csv"), "diff": ("md", "json")}


def _check_format(command: str, value: str) -> None:
    if value not in FORMATS[command]:
        fail(f"--format {value}: unknown format; allowed: {', '.join(FORMATS[command])}")


@app.command("runs")
def runs_command(
        paths: list[Path] | None = typer.Argument(None, help="Run or sweep directories, or any parent of them "
                                                 "(default: outputs/ and multirun/ here)."),
        where: list[str] | None = typer.Option(None, "--where", "-w", help="KEY=VALUE (or !=, <, <=, >, >=) on "
                                               "a config key (controller=fsmc1 is the controller's name), a tag "
                                               "(tags=baseline, note=...), a metric or status; repeat to AND."),
        sort: str | None = typer.Option(None, "--sort", "-s", help="Metric, config key or field to sort by "
                                        "(ascending; runs without it last)."),
        descending: bool = typer.Option(False, "--desc", help="Sort descending."),
        limit: int | None = typer.Option(None, "--limit", "-n", min=1, help="Show the first N runs only."),
        output_format: str = typer.Option("table", "--format", "-f", help="table, json or csv.")) -> None:
    """Every run under PATHS, one row each: status, start, commit, overrides, tags, main metrics.

    Examples: `fsmc-lab runs`; `fsmc-lab runs multirun --where controller=fsmc2 --sort force_sse`;
    `fsmc-lab runs --where tags=baseline --format json`.
    """
    from fsmc_lab.store import catalog

    _check_format("runs", output_format)
    try:
        filters = [catalog.parse_filter(text) for text in where or []]
        if paths:
            roots = list(paths)
        else:
            roots = [Path(name) for name in catalog.DEFAULT_ROOTS if Path(name).is_dir()]
        runs = catalog.select(catalog.load_catalog(roots), filters)
        if sort:
            runs = catalog.sort_runs(runs, sort, descending=descending)
    except (FileNotFoundError, catalog.CatalogError) as err:
        fail(str(err))
    runs = runs[:limit] if limit else runs
    if output_format == "json":
        typer.echo(catalog.as_json(runs))
    elif output_format == "csv":
        typer.echo(catalog.as_csv(runs), nl=False)
    elif runs:
        typer.echo(catalog.format_table(runs), nl=False)
    else:
        typer.echo("no runs" + (f" matching {' '.join(where)}" if where else "") + " under "
                   + (", ".join(map(str, paths)) if paths else "outputs/ or multirun/"), err=True)


@app.command("diff")
def diff_command(run_a: Path = typer.Argument(..., help="A run (or a sweep) directory."),
                 run_b: Path = typer.Argument(..., help="Another run (or sweep) directory."),
                 output_format: str = typer.Option("md", "--format", "-f", help="md or json.")) -> None:
    """The config keys that differ between two runs, and every metric with delta = b − a.

    Two sweeps are compared job by job, matched on the overrides that vary within them.
    """
    from fsmc_lab.store import catalog
    from fsmc_lab.store import rundiff

    _check_format("diff", output_format)
    for path in (run_a, run_b):
        if not path.exists():
            fail(f"path {path} does not exist")
    try:
        result = rundiff.diff_paths(run_a, run_b)
    except (FileNotFoundError, catalog.CatalogError) as err:
        fail(str(err))
    if output_format == "json":
        typer.echo(json.dumps(catalog.json_safe(result), indent=2, default=str))
    else:
        typer.echo(rundiff.diff_markdown(result), nl=False)


@app.command("tag")
def tag_command(path: Path = typer.Argument(..., help="A run directory, or a sweep (tags every run in it)."),
                tags: list[str] | None = typer.Argument(None, help="key=value, or a bare label; "
                                                        "a note is note=\"text\"."),
                remove: list[str] | None = typer.Option(None, "--remove", "-r", help="Tag key to remove.")) -> None:
    """Tag runs after the fact (stored in tags.json in each run directory; `runs` shows and filters them)."""
    from fsmc_lab.store import catalog

    if not path.exists():
        fail(f"path {path} does not exist")
    try:
        parsed = dict(catalog.parse_tag(text) for text in tags or [])
        run_dirs = catalog.find_run_dirs([path])
    except (FileNotFoundError, catalog.CatalogError) as err:
        fail(str(err))
    if not parsed and not remove:
        for run_dir in run_dirs:
            typer.echo(f"{run_dir}: {catalog.describe_tags(catalog.read_run(run_dir).tags) or '(no tags)'}")
        return
    if not run_dirs:
        fail(f"{path}: no run directory here or below")
    for run_dir in run_dirs:
        catalog.set_tags(run_dir, parsed, remove or [])
        typer.echo(f"{run_dir}: {catalog.describe_tags(catalog.read_run(run_dir).tags) or '(no tags)'}")


export_app = typer.Typer(no_args_is_help=True, help="Export runs to other tools (MLflow).")
app.add_typer(export_app, name="export")


@export_app.command("mlflow")
def export_mlflow_command(
        paths: list[Path] = typer.Argument(..., help="Run or sweep directories, or any parent of them."),
        tracking_uri: str | None = typer.Option(None, "--tracking-uri", help="MLflow tracking URI (default: "
                                                "$MLFLOW_TRACKING_URI, else sqlite:///mlflow.db here)."),
        experiment: str | None = typer.Option(None, "--experiment", help="MLflow experiment (default: the runs' "
                                              "+experiment, else fsmc-lab).")) -> None:
    """Log each run's config (params), metrics, tags and files, and each sweep's report plots, to MLflow.

    Needs the optional extra: pip install -e ".[mlflow]". Browse with `mlflow ui --backend-store-uri URI`.
    """
    from fsmc_lab.report.mlflow_export import ExportError, export
    from fsmc_lab.report.mlflow_export import tracking_uri as resolve_uri

    for path in paths:
        if not path.exists():
            fail(f"path {path} does not exist")
    try:
        done = export(paths, uri=tracking_uri, experiment=experiment, echo=typer.echo)
    except (ExportError, FileNotFoundError) as err:
        fail(str(err).splitlines()[0])
    uri = resolve_uri(tracking_uri)
    typer.echo(f"{len(done)} run(s) in {uri}; browse them with: mlflow ui --backend-store-uri {uri}")


def complete_command_line(arguments: list[str]) -> None:
    """``fsmc-lab -sc query=bash``, as the script of ``run --shell-completion install=bash`` calls it.

    Hydra's completion script asks the program for the words that can follow ``$COMP_LINE``: the
    command names for the first word; after ``run``, Hydra's own answer (config groups, options and
    keys) for the line without ``run``; nothing otherwise (the shell then completes file names).
    """
    line = os.environ.get("COMP_LINE", "")
    words = line.split()
    completing_command = len(words) == 1 or (len(words) == 2 and not line.endswith(" "))
    if completing_command:
        prefix = words[1] if len(words) == 2 else ""
        names = sorted(command.name or command.callback.__name__ for command in app.registered_commands)
        typer.echo(" ".join(name for name in names if name.startswith(prefix)))
        return
    if len(words) < 2 or words[1] != "run":
        typer.echo("")
        return
    os.environ["COMP_LINE"] = " ".join([words[0], *words[2:]]) + (" " if line.endswith(" ") else "")
    sys.argv = ["fsmc-lab", "--shell-completion", *arguments]
    hydra_entry()


def exit_without_teardown(code: int | str | None) -> None:
    """End the process as ``sys.exit(code)`` would, without the interpreter's teardown of every module.

    After a single run that teardown (freeing numba's typing and LLVM objects, pandas', Hydra's one by one) costs
    ≈ 0.3 s of CPU, as much as the simulation. Everything the process promised at exit still happens: the atexit
    handlers run (the directory lock's release, ``logging.shutdown`` flushing ``fsmc-lab.log``, the weakref
    finalizers), then stdout and stderr are flushed. Falls back to ``sys.exit`` while another non-daemon thread
    runs (the interpreter would wait for it).
    """
    import atexit
    import threading

    if any(thread.is_alive() and not thread.daemon for thread in threading.enumerate()
           if thread is not threading.main_thread()):
        sys.exit(code)
    if code is not None and not isinstance(code, int):  # sys.exit("message"): the message, exit status 1
        print(code, file=sys.stderr)
        code = 1
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe: nothing more can be written to it
            pass
    os._exit(code or 0)


def main() -> None:
    if len(sys.argv) > 1 and sys.argv[1] in SHELL_COMPLETION_FLAGS:
        complete_command_line(sys.argv[2:])
        return
    app()


def entry() -> None:
    """The ``fsmc-lab`` program (console script, ``python -m fsmc_lab.cli.commands``): :func:`main`, and after a single
    run the process ends without the interpreter's teardown (:func:`exit_without_teardown`), after any other
    command without its final garbage collections. In-process callers use :func:`main`, which returns."""
    try:
        main()
    except SystemExit as err:  # typer ends every command with one
        if _LAST_RUN.get("single"):  # a single run, nothing in the background: no need to tear it all down
            exit_without_teardown(err.code)
        # Any other command tears down as usual, but its garbage collections at exit skip every object alive
        # now (≈ 0.3 s of CPU after a sweep run in this process, which holds numba's and Hydra's objects).
        import gc

        gc.freeze()
        raise


if __name__ == "__main__":
    entry()

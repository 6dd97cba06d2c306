"""Launching a validated run or sweep through Hydra: ``@hydra.main`` for sweeps and Hydra's flags
(:func:`hydra_entry`), the single run composed once (:class:`SingleRun`), the workers and directory policy around
them. Bad input raises :class:`~fsmc_lab.experiment.validation.UsageError` (the CLI prints it in one line)."""

from __future__ import annotations

import json
import os
import sys
from typing import TYPE_CHECKING

from fsmc_lab.experiment.job import LAST_RUN, hydra_job
from fsmc_lab.locations import CONF_DIR, EXPERIMENTS_DIR

if TYPE_CHECKING:
    from omegaconf import DictConfig


def check_jobs(overrides: list[str], multirun: bool, *, yes: bool = False) -> tuple[list[str], int]:
    """Compose and validate every job (:func:`fsmc_lab.experiment.validation.check_run`): the overrides for Hydra and
    the number of jobs (more than :data:`~fsmc_lab.experiment.validation.MAX_JOBS` only with ``yes``). Raises
    UsageError (one line) on bad input."""
    from fsmc_lab.experiment.validation import MAX_JOBS, check_run

    return check_run(overrides, multirun, max_jobs=None if yes else MAX_JOBS)


#: Hydra's flags that do something other than run (Hydra refuses them with -m, after composing every job).
INFO_FLAGS = {"--cfg", "-c", "--info", "-i", "--hydra-help", "--help", "-h", "--shell-completion", "-sc"}


def check_flags(flags: list[str], multirun: bool) -> None:
    """Refuse, before any job is validated, the flag combinations Hydra refuses only after composing them."""
    from fsmc_lab.experiment.validation import UsageError

    shown = [f.split("=")[0] for f in flags if f.split("=")[0] in INFO_FLAGS]
    if multirun and shown:
        raise UsageError(f"{shown[0]}: cannot be combined with -m (Hydra prints one config, not a sweep's); "
                         f"allowed: drop -m to see the first job's ({shown[0]} job with the same overrides)")


def launcher_options() -> list[str]:
    """The Hydra launchers installed (``hydra/launcher=NAME``: basic, joblib, submitit_local, …)."""
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    from fsmc_lab.config.build import register_schemas

    register_schemas()
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
            return sorted(GlobalHydra.instance().config_loader().get_group_options("hydra/launcher"))
    finally:
        GlobalHydra.instance().clear()


def check_launcher_name(name: str) -> None:
    """Refuse a launcher that is not installed (Hydra would say so in eleven lines, after writing nothing)."""
    from fsmc_lab.experiment.validation import UsageError
    from fsmc_lab.store.catalog import closest

    options = launcher_options()
    if name not in options:
        raise UsageError(f"--launcher {name}: unknown launcher; allowed: {', '.join(options)}"
                         + closest(name, options))


def set_directory_policy(*, move_existing: bool, resume_jobs: str | None) -> None:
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


def forked_worker_count(overrides: list[str]) -> int | None:
    """How many workers to fork for the joblib launcher (:mod:`fsmc_lab.experiment.workers`), or None (loky's, or
    another launcher). Raises UsageError on a ``FSMC_LAB_WORKERS`` that is neither ``fork`` nor ``spawn``."""
    from fsmc_lab.experiment import workers as worker_pool
    from fsmc_lab.experiment.validation import UsageError

    start = os.environ.get(worker_pool.WORKERS_ENV, "fork")
    if start not in ("fork", "spawn"):
        raise UsageError(f"environment variable {worker_pool.WORKERS_ENV}={start!r}: expected fork (the default on "
                         "Linux) or spawn (loky's workers)")
    return worker_pool.worker_count(overrides) if worker_pool.fork_wanted() else None


def launch_sweep(workers: int | None) -> None:
    """:func:`hydra_entry` for a sweep (or any Hydra command but a single run), with the sweep's long-lived objects
    out of the garbage collector's way (:func:`fsmc_lab.experiment.sweeps.objects_frozen`) and, for ``workers``, the joblib
    launcher's workers forked from this process first (:func:`fsmc_lab.experiment.workers.fork_workers`; where a fork is
    not safe now, loky starts its own, as without fsmc-lab). The caller ends them (:func:`stop_workers`)."""
    from fsmc_lab.experiment.sweeps import objects_frozen

    with objects_frozen():
        if workers:
            from fsmc_lab.experiment import workers as worker_pool
            from fsmc_lab.experiment.sweeps import share_job_arguments

            share_job_arguments()  # the jobs' shared arguments go as one cloudpickle (the pool's pickler is pickle's)
            worker_pool.use_forked_workers()
            worker_pool.fork_workers(workers)
        hydra_entry()


def stop_workers() -> None:
    if "fsmc_lab.experiment.workers" in sys.modules:
        sys.modules["fsmc_lab.experiment.workers"].end_of_command()


def release_directories() -> None:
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
        from hydra.core.global_hydra import GlobalHydra
        from hydra.types import RunMode

        from fsmc_lab.config.build import register_schemas
        from fsmc_lab.experiment.hydra_private import (
            Hydra,
            create_automatic_config_search_path,
            detect_calling_file_or_module_from_task_function,
            detect_task_name,
        )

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
        from hydra.core.global_hydra import GlobalHydra
        from hydra.core.utils import run_job as hydra_run_job
        from hydra.types import HydraContext

        from fsmc_lab.experiment.hydra_private import Callbacks, run_and_report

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


def interrupted_message(multirun: bool) -> str:
    """The one line after Ctrl-C: which directory is left incomplete and how to reuse it."""
    from fsmc_lab.experiment.directories import held_directories

    held = held_directories()
    if multirun and held:
        from fsmc_lab.store.runs import METRICS_FILE, RUN_FILE, mark_interrupted

        for job_dir in held[0].iterdir():  # the jobs that had started (the workers may be gone without a word)
            if (job_dir / RUN_FILE).is_file() and not (job_dir / METRICS_FILE).exists():
                try:
                    mark_interrupted(job_dir)
                except OSError:
                    pass
        return (f"interrupted: the sweep {held[0]} is incomplete; `fsmc-lab resume {held[0]}` runs the jobs "
                "left, or run the sweep again with --move-existing to move it aside")
    directory = held[0] if held else LAST_RUN.get("run_dir")
    if directory is None:
        return "interrupted before the run started; nothing written"
    return (f"interrupted: the run directory {directory} is incomplete (`fsmc-lab runs` lists it as interrupted); "
            "to run into it again, pass --move-existing (the partial run is moved aside)")


def run_experiment(overrides: list[str], flags: list[str], *, multirun: bool, move_existing: bool,
                   shell_completion: bool = False, yes: bool = False) -> tuple[int, str | None]:
    """``fsmc-lab run``: validate every job, then launch the run (composed once, :class:`SingleRun`) or the sweep
    (:func:`launch_sweep`) with ``sys.argv`` set for Hydra. Returns (exit code, the sweep's failure line or None);
    raises UsageError (exit 2, nothing written) on bad input."""
    from fsmc_lab.experiment.job import LAST_RUN

    check_flags(flags, multirun)
    overrides = [*overrides, *sweeper_override(overrides)]
    # One run, no Hydra flag: composed once, validated, and launched with that config (SingleRun).
    single = SingleRun() if not multirun and not flags and not any(
        o.lstrip("+~").startswith("hydra.mode") for o in overrides) else None
    cfg = None
    workers = None  # forked from this process once the jobs are validated (fsmc_lab.experiment.workers)
    if single is not None:
        from fsmc_lab.experiment.validation import check_composed

        overrides, cfg = check_composed(overrides, single.compose)  # composed once, validated on that config
        os.environ["FSMC_LAB_SWEEP_JOBS"] = "1"
    elif not {"--config-name", "-cn"} & set(flags) and not shell_completion:
        if multirun:
            from fsmc_lab.experiment import compose_cache
            from fsmc_lab.experiment.sweeps import share_job_arguments, start_workers

            workers = forked_worker_count(overrides)
            if workers is None:
                start_workers(overrides)  # loky's workers import while the jobs are validated
            compose_cache.install()  # the validation and Hydra compose each structure once
            share_job_arguments()
        overrides, n_jobs = check_jobs(overrides, multirun, yes=yes)
        os.environ["FSMC_LAB_SWEEP_JOBS"] = str(n_jobs)
    os.environ["FSMC_LAB_COMMAND"] = json.dumps(["fsmc-lab", *sys.argv[1:]])
    set_directory_policy(move_existing=move_existing, resume_jobs=None)
    # The overrides before the flags: an optional flag value (``--info [WHAT]``) never takes an override.
    sys.argv = ["fsmc-lab", *(["--multirun"] if multirun else []), *overrides, *flags]
    LAST_RUN.clear()
    try:
        if single is not None:
            LAST_RUN["single"] = True
            single.launch(cfg)
        else:
            launch_sweep(workers)
    except ValueError as err:  # Hydra's own argument checks (e.g. --cfg with -m)
        from fsmc_lab.experiment.validation import UsageError

        raise UsageError(str(err).splitlines()[0]) from None
    except KeyboardInterrupt:
        return 130, interrupted_message(multirun)
    finally:
        stop_workers()
        release_directories()
    if not multirun and LAST_RUN.get("failed"):
        return 1, None
    if multirun:
        from fsmc_lab.experiment.sweeps import failure_message

        if failure_message():
            return 1, failure_message()
    return 0, None

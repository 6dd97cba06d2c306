"""Sweep bookkeeping: the jobs a Hydra basic sweep consists of, and which of them are incomplete.

``fsmc-lab resume SWEEP_DIR`` re-launches only the jobs without a complete ``metrics.json``, with the
sweep's own overrides, launcher and job numbers (through the ``fsmc_resume`` sweeper plugin in
``hydra_plugins/fsmc_lab_sweeper``).
"""

from __future__ import annotations

import json
import re
from collections import OrderedDict
from contextlib import contextmanager
from itertools import product
from pathlib import Path

from hydra.experimental.callback import Callback
from omegaconf import OmegaConf

from fsmc_lab.store.runs import METRICS_FILE


def basic_sweep_jobs(sweep_params: dict, arguments: list[str]) -> list[list[str]]:
    """Job override lists in the order Hydra's BasicSweeper numbers them (hydra 1.3 ``split_arguments``):
    config sweep params first, then command-line overrides; a repeated key keeps its first position.

    An ``interval(a, b)`` (Hydra's Optuna sweeper samples inside it; the basic sweeper refuses it) gives its
    two ends, so validating these jobs checks both bounds of the search."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.core.override_parser.types import IntervalSweep

    lines = [f"{k}={v}" for k, v in sweep_params.items()] + list(arguments)
    final: OrderedDict[str, list[str]] = OrderedDict()
    for override in OverridesParser.create().parse_overrides(lines):
        key = override.get_key_element()
        if isinstance(override.value(), IntervalSweep):
            interval = override.value()
            final[key] = [f"{key}={v}" for v in (interval.start, interval.end)]
        elif override.is_sweep_override():
            final[key] = [f"{key}={v}" for v in override.sweep_string_iterator()]
        else:
            final[key] = [f"{key}={override.get_value_element_as_str()}"]
    return [list(combo) for combo in product(*final.values())]


def _readable_metrics(path: Path) -> bool:
    """A job is complete when its metrics.json is there and whole (a damaged one is rerun by resume)."""
    try:
        return isinstance(json.loads(path.read_text(encoding="utf-8")), dict)
    except (OSError, ValueError):
        return False


def sweep_state(sweep_dir: Path) -> dict:
    """The sweep's jobs and their completeness, from ``multirun.yaml`` and the job directories."""
    sweep_dir = Path(sweep_dir)
    config_file = sweep_dir / "multirun.yaml"
    if not config_file.is_file():
        raise FileNotFoundError(f"{sweep_dir}: no multirun.yaml (not a Hydra sweep directory)")
    config = OmegaConf.load(config_file)
    hydra_cfg = config.hydra
    arguments = list(hydra_cfg.overrides.task)
    params_node = hydra_cfg.sweeper.get("params")
    params = OmegaConf.to_container(params_node, resolve=False) if params_node else {}
    jobs = basic_sweep_jobs(params, arguments)
    complete = [_readable_metrics(sweep_dir / str(i) / METRICS_FILE) for i in range(len(jobs))]
    choices = OmegaConf.to_container(hydra_cfg.runtime.choices, resolve=False)
    return {"jobs": jobs, "complete": complete, "arguments": arguments,
            "launcher": choices.get("hydra/launcher", "basic")}


def quote_override_value(value: str) -> str:
    """``value`` as a single-quoted string of Hydra's override grammar: quotes escaped, and the backslashes
    before a quote or at the end doubled (Hydra keeps every other backslash as it is)."""
    body = re.sub(r"(\\*)('|$)", lambda m: m.group(1) * 2 + ("\\'" if m.group(2) else ""), value)
    return "'" + body + "'"


@contextmanager
def objects_frozen():
    """Python's garbage collector leaves the objects alive at the start of the block alone until its end.

    A sweep's process holds Hydra's, OmegaConf's, Pinocchio's and numba's objects (a few hundred thousand),
    which each full collection during a job would traverse again; a forked worker keeps them frozen (its
    collections would otherwise touch, and copy, the memory it shares with the main process). Objects made
    inside the block are collected as usual; at its end the frozen ones are collectable again.
    """
    import gc

    gc.collect(1)  # the young garbage only: a full collection in a long-lived process (the paper suite's, which
    gc.freeze()    # also writes reports) costs ≈ 0.2 s a sweep; the older garbage is freed after the block
    try:
        yield
    finally:
        gc.unfreeze()


#: The outcome of the last sweep this process ran (set by :class:`SweepOutcome` in the main process).
LAST_SWEEP: dict = {}


def failed_jobs(sweep_dir: Path) -> tuple[int, list[str]]:
    """(number of jobs, job directories that failed or left no ``metrics.json``); diverged is a result."""
    import json

    jobs = sorted((p for p in Path(sweep_dir).iterdir() if p.is_dir() and p.name.isdigit()),
                  key=lambda p: int(p.name))
    failed = []
    for job in jobs:
        try:
            status = json.loads((job / METRICS_FILE).read_text()).get("status")
        except (OSError, ValueError):
            status = None
        if status not in ("ok", "diverged"):
            failed.append(job.name)
    return len(jobs), failed


def failure_message() -> str | None:
    """One line for a sweep with failed jobs (None when every job ended ok or diverged)."""
    if not LAST_SWEEP.get("failed"):
        return None
    failed = LAST_SWEEP["failed"]
    shown = ", ".join(failed[:10]) + (", …" if len(failed) > 10 else "")
    return (f"{len(failed)} of {LAST_SWEEP['total']} jobs failed (jobs {shown} in {LAST_SWEEP['dir']}; "
            f"the reason is in each metrics.json)")


_WARMING: list = []


def start_workers(overrides: list[str]) -> None:
    """Start the joblib launcher's (loky's) workers now, in the background, and have them import what jobs need:
    where they are not forked from the main process (:mod:`fsmc_lab.experiment.workers`), as on macOS.

    A sweep's main process spends a second or two validating every job and starting Hydra before the
    launcher starts its workers, and each worker then spends about as long importing fsmc-lab, Hydra,
    Pinocchio, numba and pandas before its first job. Started here, before the validation, the workers
    import while the main process validates. They are loky's reusable executor, the one the launcher's
    ``joblib.Parallel`` then finds and reuses: this is done only for ``hydra/launcher=joblib`` with at most
    the :data:`~fsmc_lab.experiment.workers.PARALLEL_KEYS` of ``hydra.launcher`` set on the command line (other
    settings would make joblib start new workers), and not for one worker (joblib runs those jobs in the
    main process). :func:`wait_for_workers` joins it.
    """
    import threading

    from fsmc_lab.experiment.workers import warm_worker, worker_count

    workers = None if _WARMING else worker_count(overrides)
    if workers is None or workers < 2:
        return

    def warm() -> None:
        import os

        from hydra_plugins.hydra_joblib_launcher.config import JobLibLauncherConf
        from joblib import Parallel, delayed

        conf = JobLibLauncherConf()  # the launcher's own defaults, for the same executor
        parallel = Parallel(n_jobs=workers, backend="loky", prefer=conf.prefer, timeout=conf.timeout,
                            pre_dispatch=conf.pre_dispatch, batch_size=1, temp_folder=conf.temp_folder,
                            max_nbytes=conf.max_nbytes, mmap_mode=conf.mmap_mode)
        threading.Thread(target=_stop_unclaimed_workers_at_exit, daemon=True).start()
        if _EXITING:  # the command ended (a refusal) before this thread got here
            return
        try:
            # The first call of a worker: loky measures the worker's memory after it, and restarts a worker
            # that grows 300 MB past that (a "leak"); the imports must come first.
            parallel(delayed(warm_worker)(os.getpid()) for _ in range(workers))
        except Exception:  # noqa: BLE001 — an early start that fails only loses its head start
            pass

    threading._register_atexit(_stop_unclaimed_workers)  # noqa: SLF001 — before the workers exist
    thread = threading.Thread(target=warm, name="fsmc-lab-start-workers", daemon=True)
    thread.start()
    _WARMING.append(thread)


def wait_for_workers() -> None:
    """Join :func:`start_workers` (the launcher then reuses its workers; one ``Parallel`` at a time)."""
    while _WARMING:
        _WARMING.pop().join()


def _stop_unclaimed_workers_at_exit(timeout_s: float = 30.0) -> None:
    """Register :func:`_stop_unclaimed_workers` as soon as loky has registered its own exit hook (at its
    first task): threading's exit hooks run last registered first, so ours runs before loky waits."""
    import threading
    import time

    from joblib.externals.loky import process_executor

    deadline = time.monotonic() + timeout_s
    while not any(getattr(hook, "func", hook) is process_executor._python_exit  # noqa: SLF001 (partials)
                  for hook in threading._threading_atexits):  # noqa: SLF001
        if time.monotonic() > deadline:
            return
        time.sleep(0.01)
    try:
        threading._register_atexit(_stop_unclaimed_workers)  # noqa: SLF001
    except RuntimeError:  # the interpreter is already shutting down
        pass


_EXITING: list = []


def _stop_unclaimed_workers() -> None:
    """At exit, before loky waits for its workers: kill those no sweep took (bad input refused, exit 2),
    instead of waiting for their imports to end; a start not begun yet does not begin."""
    _EXITING.append(True)
    if not _WARMING:
        return
    from joblib.externals.loky import reusable_executor

    executor = reusable_executor._executor  # noqa: SLF001
    if executor is not None:
        executor.shutdown(wait=False, kill_workers=True)


def keep_worker_plugins() -> None:
    """In a launcher's worker process: keep one Hydra ``Plugins`` registry for all the jobs it runs.

    Hydra's joblib launcher hands each job the main process's singletons without the plugin registry, and
    ``Singleton.set_state`` rebuilds it by scanning every installed Hydra plugin again: about 40 ms of each
    job's CPU, 10 % of a short job. The main process of a sweep run in-process (basic launcher, one
    joblib worker) builds it once; with this, so does each worker: the first job's scan is kept and set
    back after each job's state. The installed plugins do not change while a sweep runs. Idempotent.
    """
    from hydra.core.singleton import Singleton

    if getattr(Singleton.set_state, "keeps_plugins", False):
        return
    set_state = Singleton.set_state

    def set_state_keeping_plugins(state) -> None:
        from copy import deepcopy

        from hydra.core.plugins import Plugins
        from omegaconf.basecontainer import BaseContainer

        plugins = Singleton._instances.get(Plugins)  # noqa: SLF001
        if plugins is None or Plugins in state["instances"]:
            set_state(state)
            return
        Singleton._instances = {**state["instances"], Plugins: plugins}  # noqa: SLF001
        BaseContainer._resolvers = deepcopy(state["omegaconf_resolvers"])  # noqa: SLF001 — as set_state does

    set_state_keeping_plugins.keeps_plugins = True
    Singleton.set_state = staticmethod(set_state_keeping_plugins)


class SharedArguments:
    """The arguments every job of one joblib launch shares, pickled once in the main process.

    Hydra's joblib launcher hands each job the Hydra context (with the config loader and its repository), the
    sweep's config, the task function and the singletons' state: ≈ 110 kB that loky pickles again for every
    job (≈ 10 ms of the main process's CPU, which competes with the two workers) and each worker unpickles
    again (≈ 6 ms). Here they are pickled once per launch; a worker unpickles them once (:func:`_received`)
    and runs its later jobs of the launch on the same objects, as a sweep run in the main process (basic
    launcher, one joblib worker) runs all its jobs on the main process's objects. With them go the main
    process's compositions (:mod:`fsmc_lab.experiment.compose_cache`: the validation composed every structure of
    the sweep), so that a worker composes none again (≈ 0.1 s each, for each worker, in each launch).
    """

    def __init__(self, values: tuple) -> None:
        import uuid

        self.values = values
        self.token = uuid.uuid4().hex
        self._payload: bytes | None = None

    def __reduce__(self):
        if self._payload is None:
            import cloudpickle  # loky's pickler: OmegaConf's resolvers in the singletons' state are closures

            from fsmc_lab.experiment import compose_cache

            self._payload = cloudpickle.dumps((self.values, compose_cache.snapshot()))
        return _received, (self.token, self._payload)


_RECEIVED: dict[str, tuple] = {}


def _received(token: str, payload: bytes) -> tuple:
    """In a worker: the shared arguments of launch ``token``, unpickled at its first job (one launch kept), and
    the main process's compositions put in this process's cache (unpickling the arguments emptied it:
    :meth:`SweepOutcome.__setstate__`)."""
    if token not in _RECEIVED:
        import pickle

        from fsmc_lab.experiment import compose_cache

        _RECEIVED.clear()
        values, compositions = pickle.loads(payload)  # noqa: S301 — our own main process's bytes
        compose_cache.seed(compositions)
        _RECEIVED[token] = values
    return _RECEIVED[token]


def execute_shared_job(idx: int, overrides, shared) -> object:
    """Hydra's ``execute_job`` with the shared arguments unpacked (a tuple in a worker, the object in-process).

    From a worker, the job's ``JobReturn`` goes back without its ``hydra_cfg``: nothing in the main process reads
    it (the sweepers read the return values and statuses), and pickling it costs ≈ 30 ms of the worker's CPU per
    job, because Hydra's plugin scan loads the launcher's config class a second time, so the pickler can only
    send that class by value.
    """
    from fsmc_lab.experiment.hydra_private import joblib_launcher_core

    execute_job = joblib_launcher_core.execute_job

    if isinstance(shared, SharedArguments):  # joblib ran the job in this process: nothing is pickled
        return execute_job(idx, overrides, *shared.values)
    returned = execute_job(idx, overrides, *shared)
    returned.hydra_cfg = None
    return returned


def share_job_arguments() -> None:
    """Have Hydra's joblib launcher send each launch's shared job arguments once (:class:`SharedArguments`).

    The launcher builds each job as ``delayed(execute_job)(idx, overrides, hydra_context, config,
    task_function, singleton_state)``; its module's ``delayed`` is replaced by one that wraps the last four
    (the same objects for every job of a launch) in one :class:`SharedArguments`. joblib still schedules every
    job. Idempotent; a no-op when the joblib launcher is not installed.
    """
    try:
        from fsmc_lab.experiment.hydra_private import joblib_launcher_core as _core
    except ImportError:  # pragma: no cover - hydra-joblib-launcher is a dependency
        return
    if getattr(_core.delayed, "shares_arguments", False):
        return
    from joblib import delayed

    last: list = []  # (the shared values, their SharedArguments): the launch in progress

    def delayed_sharing(function):
        if function is not _core.execute_job:
            return delayed(function)

        def bind(idx, overrides, *values):
            if not last or any(a is not b for a, b in zip(last[0][0], values, strict=True)):
                last[:] = [(values, SharedArguments(values))]
            return delayed(execute_shared_job)(idx, overrides, last[0][1])
        return bind

    delayed_sharing.shares_arguments = True
    _core.delayed = delayed_sharing


class SweepOutcome(Callback):
    """Hydra callback (main process): records which jobs of the sweep failed, for the exit code, and lets
    the workers :func:`start_workers` started finish their imports before the launcher takes them.

    Launchers pickle the callbacks with every job: unpickled in a worker, before the job's Hydra state is
    set, it calls :func:`keep_worker_plugins` there."""

    def __getstate__(self) -> dict:
        return {"pickled": True}  # not empty: pickle calls __setstate__ only with a state

    def __setstate__(self, state: dict) -> None:
        from fsmc_lab.experiment import compose_cache

        keep_worker_plugins()
        compose_cache.install()

    def on_multirun_start(self, config, **kwargs) -> None:
        wait_for_workers()

    def on_multirun_end(self, config, **kwargs) -> None:
        sweep_dir = Path(config.hydra.sweep.dir)
        total, failed = failed_jobs(sweep_dir) if sweep_dir.is_dir() else (0, [])
        LAST_SWEEP.clear()
        LAST_SWEEP.update({"dir": str(sweep_dir), "total": total, "failed": failed})

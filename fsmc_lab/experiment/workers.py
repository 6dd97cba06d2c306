"""A sweep's workers forked from its main process, for Hydra's joblib launcher.

The joblib launcher runs a sweep's jobs on loky's workers: fresh interpreters (spawned) that import
fsmc-lab, Hydra, Pinocchio and numba and load the kernels before their first job, ≈ 0.65 s of CPU each,
which a short sweep on two cores cannot hide. On Linux, ``fsmc-lab run -m`` forks the workers from its
main process instead, once every job is validated (:func:`fork_workers`): they start in a few milliseconds
with all of it loaded, and with the compositions the validation made. joblib still schedules the jobs — a
joblib backend (:class:`ForkedWorkersBackend`) over the standard library's process pool with the fork
start method — and Hydra's launcher still launches them; each command stops its workers at its end.

A fork is safe only from a process running one thread (another thread may hold a lock the child would then
wait for forever): it is made from the main thread before the sweep starts any thread (its progress bar's
poller starts with the sweep), and not at all — loky's workers as before — when another thread runs, when
rerun is loaded (its threads are native), or with ``FSMC_LAB_WORKERS=spawn`` in the environment.

What every worker of a sweep does, forked or loky's, is here too: :func:`warm_worker` (imports and kernel
loads ahead of the first job) and :func:`exit_with_parent` (a worker ends with the sweep's main process).
"""

from __future__ import annotations

import os
import sys
from contextlib import contextmanager
from functools import cache

#: ``fork`` (default on Linux) or ``spawn`` (loky's workers, the joblib launcher's own).
WORKERS_ENV = "FSMC_LAB_WORKERS"
#: Settings of the joblib launcher the forked workers honour (other ``hydra.launcher.*`` keys: loky's).
PARALLEL_KEYS = {"n_jobs", "verbose", "pre_dispatch", "batch_size"}

#: The pid of the CLI process that launched a sweep (inherited by the launcher's worker processes).
MAIN_PID_ENV = "FSMC_LAB_MAIN_PID"

_POOL: list = []  # the command's process pool (at most one)
_KEPT: list = []  # inside kept_across_commands()
_PARENT_WATCH: list = []  # this worker's exit_with_parent thread


#: Modules every job of a sweep imports (the CLI's job, the builders, the simulator and its kernels, the
#: run files): imported by :func:`warm_worker` in each worker ahead of its first job.
WORKER_MODULES = ("hydra_plugins.hydra_joblib_launcher._core", "fsmc_lab.experiment.job", "fsmc_lab.config.build",
                  "fsmc_lab.core.sim", "fsmc_lab.kernels", "fsmc_lab.store.runs", "fsmc_lab.experiment.progress",
                  "fsmc_lab.experiment.directories", "fsmc_lab.experiment.compose_cache", "pyarrow._parquet")


def warm_worker(main_pid: int) -> int:
    """In a worker: import :data:`WORKER_MODULES` and run the first case of :mod:`fsmc_lab.core.warmup`
    for 5 ms simulated (nothing written): that loads numba's own registries and the plant kernels from the
    cache, about half a second of CPU a process pays on its first fast run whatever the controller (each
    law's kernel then loads in a few tens of milliseconds), then freezes what is loaded out of the garbage
    collector's way (:func:`fsmc_lab.experiment.sweeps.objects_frozen`). Returns the worker's pid.

    The worker was started before the CLI named its main process in the environment
    (``FSMC_LAB_MAIN_PID``): it is set here, and the worker ends with ``main_pid`` from now on
    (:func:`exit_with_parent`), even if that process is killed while it validates."""
    import importlib

    for name in WORKER_MODULES:
        importlib.import_module(name)
    os.environ[MAIN_PID_ENV] = str(main_pid)
    exit_with_parent()
    from fsmc_lab.core.controllers import make_controller
    from fsmc_lab.core.robots import load_robot
    from fsmc_lab.core.sim import SimConfig, simulate
    from fsmc_lab.core.tasks import make_task
    from fsmc_lab.core.uncertainty import make_uncertainty
    from fsmc_lab.core.warmup import CASES

    controller, task_name = CASES[0]
    task, uncertainty = make_task(task_name, duration=0.005), make_uncertainty("mass30")
    robot = load_robot(task.default_robot)
    simulate(robot, task, make_controller(controller, robot, uncertainty, task=task), uncertainty,
             SimConfig(backend="fast"))
    import gc

    gc.collect()
    gc.freeze()  # what was loaded lives as long as the worker: its collections need not traverse it again
    return os.getpid()


def exit_with_parent(poll_s: float = 0.25) -> None:
    """In a launcher's worker process, end the process when the sweep's main process dies.

    joblib's loky workers otherwise outlive a SIGKILLed sweep and go on simulating (and writing into its
    directory). A daemon thread polls the parent pid: when the worker is re-parented (its parent died),
    it exits at once; the job's run directory stays incomplete (no metrics.json), for `fsmc-lab resume`.
    Does nothing in the main process (basic launcher) or when already watching.
    """
    import threading
    import time

    main_pid = os.environ.get(MAIN_PID_ENV)
    if _PARENT_WATCH or not main_pid or main_pid == str(os.getpid()):
        return
    parent = os.getppid()

    def watch() -> None:
        while True:
            time.sleep(poll_s)
            if os.getppid() != parent:
                os._exit(1)

    thread = threading.Thread(target=watch, name="fsmc-lab-exit-with-parent", daemon=True)
    thread.start()
    _PARENT_WATCH.append(thread)


def worker_count(overrides: list[str]) -> int | None:
    """The number of joblib workers the command line asks for (``hydra/launcher=joblib``, at most the
    :data:`PARALLEL_KEYS` of ``hydra.launcher`` set), or None (another launcher, or other launcher settings)."""
    if "hydra/launcher=joblib" not in overrides:
        return None
    n_jobs = -1
    for override in overrides:
        key, _, value = override.partition("=")
        if key.startswith("hydra.launcher."):
            if key.removeprefix("hydra.launcher.") not in PARALLEL_KEYS:
                return None
            if key == "hydra.launcher.n_jobs":
                try:
                    n_jobs = int(value)
                except ValueError:
                    return None  # the validation names the problem
    from joblib import cpu_count

    return cpu_count() + 1 + n_jobs if n_jobs < 0 else n_jobs


def fork_wanted() -> bool:
    """Whether this platform and the environment allow forked workers (:data:`WORKERS_ENV`)."""
    import multiprocessing

    return (sys.platform.startswith("linux") and os.environ.get(WORKERS_ENV, "fork") == "fork"
            and "fork" in multiprocessing.get_all_start_methods())


def why_not_fork() -> str | None:
    """Why forking now would be unsafe (None: safe)."""
    import threading

    if threading.current_thread() is not threading.main_thread():
        return "not the main thread"
    others = [t.name for t in threading.enumerate() if t is not threading.current_thread()]
    if others:
        return f"other threads run ({', '.join(others)})"
    if "rerun" in sys.modules:
        return "rerun is loaded (native threads)"
    return None


def fork_workers(workers: int) -> bool:
    """Fork ``workers`` processes from this one for the joblib launcher to run the command's jobs on.

    Called inside :func:`fsmc_lab.experiment.sweeps.objects_frozen` (a worker's garbage collections do not touch, and so
    copy, the memory it shares with this process). Returns whether the workers were forked (False: unsafe now,
    see :func:`why_not_fork`; loky's workers will run the jobs). Kept workers (:func:`kept_across_commands`)
    of the same number are reused."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    if _POOL and _POOL[0]._max_workers == workers and not _POOL[0]._broken:  # noqa: SLF001 — kept ones
        return True
    stop_workers()
    if workers < 2 or why_not_fork() is not None:
        return False
    pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork"), initializer=_start_worker)
    # The first submission forks every worker (the fork start method forks them all at once, before the pool's
    # own thread starts), here in the main thread; they load the kernels while this process starts the sweep.
    pool.submit(os.getpid)
    _POOL.append(pool)
    return True


def _start_worker() -> None:
    """In a forked worker, before its first job: load the plant's kernels (:func:`warm_worker`)
    — both workers at once, while the main process starts the sweep."""
    import signal

    # Ctrl-C reaches the whole process group: the main process ends the sweep (and these workers). SIGTERM
    # ends a worker; the inherited handler would release the sweep's directory lock, the main process's.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    exit_with_parent()  # an idle worker too: it would otherwise wait on the pool's queue forever
    try:
        warm_worker(os.getppid())
    except Exception:  # noqa: BLE001 — a warm-up that fails only loses its head start; the job says why
        pass


def stop_workers() -> None:
    """End the forked workers (each ends after its current job; at the end of a sweep, idle)."""
    while _POOL:
        _POOL.pop().shutdown(wait=True, cancel_futures=True)


def end_of_command() -> None:
    """At the end of a command: its forked workers end, unless :func:`kept_across_commands`."""
    if not _KEPT:
        stop_workers()


@contextmanager
def kept_across_commands():
    """Within the block, a command's forked workers stay up for this process's next command that asks for as
    many: ``reproduce-papers`` runs every experiment in one process, so its workers are forked once, and
    keep what they load (each controller's kernels) from one experiment to the next, as loky's workers do.
    Their environment is the first command's; the suite's commands differ only in what the main process
    reads (the directory policy, the job count of the progress bar)."""
    _KEPT.append(True)
    try:
        yield
    finally:
        _KEPT.pop()
        end_of_command()


def _kill_workers() -> None:
    while _POOL:
        pool = _POOL.pop()
        for process in list(getattr(pool, "_processes", {}).values()):  # noqa: SLF001 — no public kill
            process.kill()
        pool.shutdown(wait=True, cancel_futures=True)


@cache
def joblib_classes() -> tuple[type, type]:
    """(:class:`ForkedWorkersBackend`, :class:`LauncherParallel`), made on first use: importing joblib (and with
    it ``ssl``) is for sweeps, not for the single run that imports this module for :func:`exit_with_parent`."""
    from joblib import Parallel
    from joblib.parallel import AutoBatchingMixin, ParallelBackendBase, SequentialBackend

    class ForkedWorkersBackend(AutoBatchingMixin, ParallelBackendBase):
        """joblib's jobs on the command's forked workers (:func:`fork_workers`), as loky's backend runs them on its
        executor: a job's exception comes back as its result, a worker that dies breaks the pool (and the sweep)."""

        supports_retrieve_callback = True

        def __init__(self, pool, **kwargs) -> None:
            super().__init__(**kwargs)
            self.pool = pool

        def effective_n_jobs(self, n_jobs) -> int:
            return self.pool._max_workers  # noqa: SLF001

        def configure(self, n_jobs=1, parallel=None, prefer=None, require=None, **_memmapping) -> int:
            self.parallel = parallel  # the jobs' arguments are configs, never large arrays: nothing to memmap
            return self.effective_n_jobs(n_jobs)

        def submit(self, func, callback=None):
            future = self.pool.submit(func)
            if callback is not None:
                future.add_done_callback(callback)
            return future

        def retrieve_result_callback(self, future):
            return future.result()

        def get_nested_backend(self):
            return SequentialBackend(nesting_level=(self.nesting_level or 0) + 1), None

        def terminate(self) -> None:
            self.reset_batch_stats()  # the workers stay for the command's next launch (an Optuna sweep's)

        def abort_everything(self, ensure_ready: bool = True) -> None:
            _kill_workers()  # a worker died, or Ctrl-C: the jobs still running end with their workers

    class LauncherParallel(Parallel):
        """The launcher's ``joblib.Parallel``: a worker process that dies (killed, out of memory, a crash in native
        code) stops the sweep, as joblib stops it, with one ``error:`` line instead of Hydra's traceback."""

        def __call__(self, iterable):
            from concurrent.futures.process import BrokenProcessPool

            from joblib.externals.loky.process_executor import TerminatedWorkerError

            try:
                return super().__call__(iterable)
            except (BrokenProcessPool, TerminatedWorkerError) as err:
                from fsmc_lab.experiment.directories import held_directories

                sweep = next(iter(held_directories()[-1:]), "SWEEP_DIR")
                print(f"error: a worker process of the sweep died while it ran a job ({str(err).splitlines()[0]}); "
                      f"the sweep stopped: `fsmc-lab resume {sweep}` runs the jobs without a metrics.json",
                      file=sys.stderr, flush=True)
                raise SystemExit(1) from None  # through Hydra, which would print the traceback of an exception

    return ForkedWorkersBackend, LauncherParallel


def use_forked_workers() -> None:
    """Have Hydra's joblib launcher run its jobs on the forked workers when there are some and its settings
    match them (the number of workers; a thread-based ``require``: loky). Idempotent."""
    try:
        from fsmc_lab.experiment.hydra_private import joblib_launcher_core as _core
    except ImportError:  # pragma: no cover - hydra-joblib-launcher is a dependency
        return
    if getattr(_core.Parallel, "uses_forked_workers", False):
        return
    from joblib import cpu_count

    backend, launcher_parallel = joblib_classes()

    def parallel(**settings):
        n_jobs = int(settings.get("n_jobs") or -1)
        n_jobs = cpu_count() + 1 + n_jobs if n_jobs < 0 else n_jobs
        if not _POOL or settings.get("require") is not None or n_jobs != _POOL[0]._max_workers:  # noqa: SLF001
            stop_workers()
            return launcher_parallel(**settings)
        settings = {k: v for k, v in settings.items() if k != "backend"}
        return launcher_parallel(backend=backend(_POOL[0]), **settings)

    parallel.uses_forked_workers = True
    _core.Parallel = parallel

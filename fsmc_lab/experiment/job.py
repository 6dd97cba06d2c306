"""One Hydra job: build the experiment from its config, simulate, write the run directory (:func:`run_job`), with a
failure recorded as ``status: failed`` so that a sweep goes on (:func:`hydra_job`, the ``@hydra.main`` task
function)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from omegaconf import DictConfig

#: What the last job of this process left: its run directory, its metrics or failure, whether it was a single
#: run (the CLI reads it for its exit status and for how the process ends).
LAST_RUN: dict = {}


def run_job(cfg: DictConfig) -> dict:
    """Build, simulate, write the run directory. A diverged or failed run is a result, never a crash."""
    from hydra.core.hydra_config import HydraConfig
    from omegaconf import OmegaConf

    from fsmc_lab.config.build import build
    from fsmc_lab.experiment.progress import ProgressBar, print_summary
    from fsmc_lab.store import runs

    hc = HydraConfig.get()
    run_dir = Path(hc.runtime.output_dir)
    LAST_RUN["run_dir"] = str(run_dir)
    overrides = list(hc.overrides.task)
    multirun = hc.mode.name == "MULTIRUN"
    experiment = build(cfg)
    runs.start_run(run_dir, cfg.uncertainty.seed, overrides,
        {"experiment": cfg.experiment,
         "backend": cfg.sim.backend,
         "decimate": cfg.decimate,  # the files keep every decimate-th control sample; the metrics saw all
         "job": {"num": OmegaConf.select(hc, "job.num", default=None), "name": hc.job.name},
         "uncertainty_draw": experiment.uncertainty.record(),
         "config": OmegaConf.to_container(cfg, resolve=True)})
    # The bar is transient: on a pipe or a file rich draws nothing, so it is not built there (rich.progress's
    # import is ≈ 0.03 s of a short run).
    if not multirun and cfg.sim.backend == "fast":
        from fsmc_lab.experiment.warmup import kernels_cached

        if not kernels_cached():  # a wheel's (or an updated checkout's) first run: say why it is slow
            print("note: compiling the fast kernels for this run (the first since an install or an update, ≈ 1 min; "
                  "`fsmc-lab warmup` compiles them all at once, with progress)", file=sys.stderr, flush=True)
    draws = int(cfg.get("draws", 1))
    progress = None
    if not multirun and sys.stdout.isatty():
        progress = ProgressBar(cfg.sim.duration) if draws == 1 else ProgressBar(draws, unit="draws")
    try:
        results, draw_table = runs.simulate_draws(cfg, experiment, progress=progress.update if progress else None)
    finally:
        if progress:
            progress.close()
    result = results[0]
    recording = None
    if cfg.record:
        recording = _recording_writer(experiment, overrides)
    metrics = runs.write_results(run_dir, result, recording=recording, decimate=cfg.decimate, draws=draw_table)
    LAST_RUN.update({"run_dir": str(run_dir), "metrics": metrics})
    if not multirun:
        for warning in result.warnings:
            print(f"warning: {warning}", file=sys.stderr)
        print_summary([(run_dir, overrides, metrics)])
        if draw_table is not None:
            print(draws_line(metrics), flush=True)
        # As the user gave it: relative (the default outputs/DATE/TIME, hydra.run.dir=outputs/NAME) or absolute.
        configured = str(OmegaConf.to_container(hc.run, resolve=False).get("dir", ""))
        relative = not Path(configured).is_absolute() and run_dir.is_relative_to(Path.cwd())
        print(f"run directory: {run_dir.relative_to(Path.cwd()) if relative else run_dir}", flush=True)
    return metrics


def draws_line(metrics: dict) -> str:
    """One line on a Monte Carlo run's draws beside the table's medians (the run's time series is draw 0's), in
    the table's units."""
    def figure(name: str, label: str, unit: str, factor: float) -> str:
        median, low, high = (metrics.get(f"{name}_{s}") for s in ("median", "p05", "p95"))
        if median is None:
            return f"{label}: no draw ran to the end"
        return f"{label} median {median * factor:.4g} {unit} (5–95 %: {low * factor:.4g}–{high * factor:.4g})"

    diverged = metrics["draws_diverged"]
    seeds = metrics["draws_diverged_seeds"]
    return (f"{metrics['draws']} draws (every draw in draws.parquet; the time series and recording are draw 0's): "
            f"{figure('force_sse', 'force SSE', 'N²', 1.0)}, {figure('tangential_error_rms', 'tangential RMS', 'mm', 1e3)}; "
            f"{diverged} diverged" + (f" (seeds {', '.join(map(str, seeds[:10]))}{', ...' if diverged > 10 else ''})"
                                       if diverged else ""))


def _recording_writer(experiment, overrides):
    from fsmc_lab.experiment.progress import describe_overrides
    from fsmc_lab.store.recording import new_recording_id, write_recording

    label = describe_overrides(overrides)
    recording_id = new_recording_id(label)

    def write(path: Path, columns) -> None:
        write_recording(path, columns, recording_id=recording_id, robot=experiment.robot,
                        surface=getattr(experiment.task, "surface", None),
                        extra_paths=getattr(experiment.task, "recording_paths", lambda: None)(),
                        recording_name=label)  # a sweep's recordings read by their overrides in the viewer
    return write


def hydra_job(cfg: DictConfig) -> float | None:
    """One job. Errors become ``status: failed`` in metrics.json so a sweep goes on.

    A tuning job (config key ``objective``, ``+experiment=tune_*``) simulates every tuning draw and returns
    the objective (:func:`fsmc_lab.experiment.tuning.run_objective`): the value Hydra's Optuna sweeper minimizes.
    """
    from hydra.core.hydra_config import HydraConfig

    from fsmc_lab.experiment.workers import exit_with_parent
    from fsmc_lab.store import runs

    exit_with_parent()
    tuning = cfg.get("objective") is not None
    try:
        if tuning:
            from fsmc_lab.config.build import plain
            from fsmc_lab.experiment.tuning import run_objective

            return run_objective(plain(cfg), Path(HydraConfig.get().runtime.output_dir))
        run_job(cfg)
    except KeyboardInterrupt:  # Ctrl-C: say so in the directory (`runs` lists it as interrupted), then stop
        run_dir = Path(HydraConfig.get().runtime.output_dir)
        LAST_RUN.update({"run_dir": str(run_dir), "interrupted": True})
        try:
            runs.mark_interrupted(run_dir)
        except OSError:
            pass  # the directory stays incomplete all the same
        raise
    except OSError as err:
        if err.errno not in WRITE_ERRNOS:
            return _failed(cfg, err, tuning)
        # A write that failed (disk full, read-only, no permission): no metrics.json is written (it would fail
        # too, and its absence marks the directory incomplete; resume finishes it). One line, no traceback.
        run_dir = Path(HydraConfig.get().runtime.output_dir)
        message = write_failure(err, run_dir)
        LAST_RUN.update({"run_dir": str(run_dir), "failed": message, "write_failed": True})
        print(f"error: {message}; the run directory {run_dir} is left incomplete", file=sys.stderr, flush=True)
        if tuning:
            return float(cfg.objective.failed)
    except Exception as err:  # noqa: BLE001 — a failed job is recorded, never a crash of the sweep
        return _failed(cfg, err, tuning)
    return None


#: The errno values of a write that failed for want of room or rights (not a bug of the job).
WRITE_ERRNOS = {28, 30, 13, 1, 122, 5, 27}  # ENOSPC, EROFS, EACCES, EPERM, EDQUOT, EIO, EFBIG


def write_failure(err: OSError, path: Path) -> str:
    """``cannot write PATH: [Errno 28 ENOSPC] No space left on device``."""
    import errno

    where = err.filename or path
    return f"cannot write {where}: [Errno {err.errno} {errno.errorcode.get(err.errno, '?')}] {err.strerror or err}"


def _failed(cfg, err: Exception, tuning: bool) -> float | None:
    """Record a job that raised as ``status: failed`` (its reason in metrics.json) so that a sweep goes on."""
    from hydra.core.hydra_config import HydraConfig

    from fsmc_lab.config.build import ConfigError
    from fsmc_lab.store import runs

    run_dir = Path(HydraConfig.get().runtime.output_dir)
    message = str(err).splitlines()[0] if str(err) else type(err).__name__
    if not isinstance(err, ConfigError):
        message = f"{type(err).__name__}: {message}"
    LAST_RUN.update({"run_dir": str(run_dir), "failed": message})
    try:
        runs.write_json_atomic(run_dir / runs.METRICS_FILE, {"status": "failed", "reason": message})
    except OSError as write_err:  # the failure cannot be recorded: the directory stays incomplete
        message = f"{message}; and {write_failure(write_err, run_dir / runs.METRICS_FILE)}"
    print(f"error: {message} (run directory {run_dir})", file=sys.stderr, flush=True)
    if tuning:  # the sweeper needs a value: a trial that cannot run scores as a failed draw
        return float(cfg.objective.failed)
    return None

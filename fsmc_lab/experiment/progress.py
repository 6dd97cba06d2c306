"""What a run or a sweep prints while it runs: a progress bar, and the summary table of the key metrics.

Outer layer: :class:`SweepProgress` is the Hydra callback named in ``conf/config.yaml`` (it runs in the
main process of a sweep); :class:`ProgressBar` and :func:`print_summary` serve single runs. Kept out of
``cli.py`` so that importing the command line does not import Hydra.
"""

from __future__ import annotations

import json
import os
import resource
import threading
from pathlib import Path

from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

#: (metrics.json key, column header with its unit, factor from the stored SI value to the unit shown).
SUMMARY_METRICS = (("force_sse", "force SSE [N²]", 1.0), ("force_error_rms", "force RMS [N]", 1.0),
                   ("tangential_error_rms", "tangential RMS [mm]", 1e3),
                   ("chattering_index", "chattering [N·m/s]", 1.0), ("wall_time_s", "wall [s]", 1.0))


def describe_overrides(overrides) -> str:
    return " ".join(overrides) if overrides else "(defaults)"


def describe_status(metrics: dict | None) -> str:
    """``ok``, ``incomplete``, ``diverged (joint speed … at 0.0125 s)`` or ``failed (ValueError: …)``."""
    if metrics is None:
        return "incomplete"
    status = str(metrics.get("status") or "ok")
    reason = metrics.get("reason")
    if reason:
        at = metrics.get("diverged_at")
        status += f" ({reason}" + (f" at {at:.6g} s" if isinstance(at, (int, float)) else "") + ")"
    draws = metrics.get("draws")
    if isinstance(draws, int) and draws > 1:  # a Monte Carlo run: its status is draw 0's; the cells are medians
        diverged = metrics.get("draws_diverged") or 0
        status = (f"{draws} draws, medians" + (f"; {diverged} diverged" if diverged else "")
                  + (f"; draw 0 {status}" if status != "ok" else ""))
    return status


class ProgressBar:
    """A rich progress bar over simulated time (or, with ``unit="draws"``, over a run's draws)."""

    def __init__(self, total: float, unit: str = "s") -> None:
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        figures = ("{task.completed:.2f}/{task.total:.2f} s" if unit == "s"
                   else "{task.completed:.0f}/{task.total:.0f} " + unit)
        self.progress = Progress(TextColumn("simulating"), BarColumn(), TextColumn(figures), TimeElapsedColumn(),
                                 transient=True)
        self.task = self.progress.add_task("sim", total=float(total))
        self.progress.start()

    def update(self, t: float, duration: float | None = None) -> None:
        """``progress(t, duration)`` of :func:`fsmc_lab.core.sim.simulate` (the simulator's own duration is the
        total), or ``progress(done)`` of :func:`fsmc_lab.core.sim.simulate_batch`."""
        if duration is None:
            self.progress.update(self.task, completed=t)
        else:
            self.progress.update(self.task, completed=t, total=float(duration))

    def close(self) -> None:
        self.progress.stop()


def summary_cells(metrics: dict | None) -> list[str]:
    """The :data:`SUMMARY_METRICS` of one run, formatted in the units of the headers; of a Monte Carlo run
    (``draws`` > 1) the medians over its draws where it has them (``force_sse_median``, ...) and the wall time of
    all its draws."""
    metrics = metrics or {}
    several = isinstance(metrics.get("draws"), int) and metrics["draws"] > 1
    cells = []
    for key, _, factor in SUMMARY_METRICS:
        summary_key = "draws_wall_time_s" if key == "wall_time_s" else f"{key}_median"
        value = metrics.get(summary_key, metrics.get(key)) if several else metrics.get(key)
        cells.append("" if not isinstance(value, (int, float)) or isinstance(value, bool)
                     else f"{value * factor:.4g}")
    return cells


def print_summary(rows) -> None:
    """A table of the key metrics: rows of (run_dir, overrides, metrics or None).

    Every text goes through :func:`rich.markup.escape`: rich would read ``[mm]`` in a header, or
    ``+tags=[a,b]`` in an override, as markup and drop it.
    """
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    table = Table(title="fsmc-lab results")
    table.add_column("run")
    table.add_column("overrides")
    table.add_column("status")
    for _, label, _ in SUMMARY_METRICS:
        table.add_column(escape(label), justify="right")
    for run_dir, overrides, metrics in rows:
        table.add_row(escape(Path(run_dir).name), escape(describe_overrides(overrides)),
                      escape(describe_status(metrics)), *summary_cells(metrics))
    console = Console()
    if not console.is_terminal:
        console = Console(width=400)  # a file or a pipe: no wrapping (a terminal keeps its own width)
    console.print(table)


class SweepProgress(Callback):
    """Hydra callback (main process): a progress bar over finished jobs, then the summary table."""

    def __getstate__(self) -> dict:
        # Launchers pickle the callbacks with each job; the polling thread stays in the main process.
        return {}

    def on_multirun_start(self, config: DictConfig, **kwargs) -> None:
        self.sweep_dir = Path(config.hydra.sweep.dir)
        self.total = int(os.environ.get("FSMC_LAB_SWEEP_JOBS", "0")) or None
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._poll, daemon=True)
        self._thread.start()

    def _poll(self) -> None:
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

        with Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                      transient=True) as bar:
            task = bar.add_task("jobs", total=self.total)
            while not self._stop.wait(0.5):
                bar.update(task, completed=len(list(self.sweep_dir.glob("*/metrics.json"))))

    def on_multirun_end(self, config: DictConfig, **kwargs) -> None:
        self._stop.set()
        self._thread.join(timeout=2)
        rows = []
        for run_dir in sorted((p for p in self.sweep_dir.iterdir() if p.is_dir() and p.name.isdigit()),
                              key=lambda p: int(p.name)):
            overrides_file = run_dir / ".hydra" / "overrides.yaml"
            overrides = OmegaConf.to_container(OmegaConf.load(overrides_file)) if overrides_file.exists() else []
            metrics_file = run_dir / "metrics.json"
            metrics = json.loads(metrics_file.read_text()) if metrics_file.exists() else None
            rows.append((run_dir, overrides, metrics))
        print_summary(rows)
        print(f"sweep directory: {self.sweep_dir}", flush=True)


def tree_cpu_seconds() -> float:
    """CPU time (user + system) of this process and all its descendants so far, live ones included.

    ``getrusage`` counts children only once they have been waited for, and a sweep's joblib workers live on
    between sweeps of one process: their time, and that of the children they reaped, is read from
    ``/proc/<pid>/stat`` (Linux; elsewhere only the finished children count).
    """
    total = sum(getattr(resource.getrusage(who), field) for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)
                for field in ("ru_utime", "ru_stime"))
    proc = Path("/proc")
    if not (proc / "self" / "stat").exists():
        return total
    children: dict[int, list[tuple[int, float]]] = {}
    ticks = os.sysconf("SC_CLK_TCK")
    for entry in proc.iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:  # ended meanwhile
            continue
        # fields[1] is the parent pid; [11:15] utime, stime, cutime, cstime (proc(5), counted from field 3)
        children.setdefault(int(fields[1]), []).append((int(entry.name), sum(map(int, fields[11:15])) / ticks))
    todo = [os.getpid()]
    while todo:
        for pid, seconds in children.get(todo.pop(), []):
            total += seconds
            todo.append(pid)
    return total

"""Sweep throughput: runs per minute with 1 and 2 joblib workers, and the parallel efficiency.

    python benchmarks/bench_sweep.py [--jobs 8] [--duration 1.0] [--suite]

Each job is the M99 plane task (3-link arm, RK4 0.5 ms, 2 kHz) for ``--duration`` seconds of simulated
time, recordings off; the sweep is a real ``fsmc-lab run -m`` through the joblib launcher, timed from
the command's start to its end (Hydra start-up and validation included). Efficiency =
(time with 1 worker) / (2 × time with 2 workers); target ≥ 0.85. ``--suite`` also times
``fsmc-lab reproduce-papers`` (every paper's experiments and reports).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CLI = [sys.executable, "-m", "fsmc_lab.cli"]


def timed_sweep(n_jobs: int, workers: int, duration: float, root: Path) -> float:
    seeds = ",".join(str(i) for i in range(n_jobs))
    command = [*CLI, "run", "-m", "controller=smc", f"uncertainty.seed={seeds}", f"sim.duration={duration}",
               "record=false", "hydra/launcher=joblib", f"hydra.launcher.n_jobs={workers}",
               f"hydra.sweep.dir={root / f'w{workers}'}"]
    start = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=8)
    parser.add_argument("--duration", type=float, default=1.0)
    parser.add_argument("--suite", action="store_true")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        one = timed_sweep(args.jobs, 1, args.duration, root)
        two = timed_sweep(args.jobs, 2, args.duration, root)
    print(f"{args.jobs} jobs × {args.duration} s plane task, joblib launcher")
    print(f"  1 worker : {one:7.2f} s  {args.jobs / one * 60:7.1f} runs/min")
    print(f"  2 workers: {two:7.2f} s  {args.jobs / two * 60:7.1f} runs/min")
    print(f"  parallel efficiency on 2 workers: {one / (2 * two):.2f} (target ≥ 0.85)")
    if args.suite:
        start = time.perf_counter()
        subprocess.run([*CLI, "reproduce-papers"], check=True)
        print(f"full paper suite (fsmc-lab reproduce-papers): {time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()

"""Sweep throughput: runs per minute with 1 and 2 joblib workers, the parallel efficiency, and CPU time.

    python benchmarks/bench_sweep.py [--jobs 8] [--duration 1.0] [--controller smc] [--task plane] [--suite]

Each job is ``--controller`` on ``--task`` (default: SMC on the M99 plane, 3-link arm, RK4 0.5 ms) for
``--duration`` seconds of simulated time, recordings off; the sweep is a real ``fsmc-lab run -m`` through
the joblib launcher, timed from the command's start to its end (start-up, validation and Hydra included).
Efficiency = (time with 1 worker) / (2 × time with 2 workers); target ≥ 0.9 (issue 12). joblib runs a
1-worker sweep in the main process (no worker process to start), so the 1-worker time is the serial one.

Each sweep is run with ``--jobs`` and with twice as many jobs, which splits its time into a fixed part (the
command's start-up, validation, Hydra, starting the workers) and a per-job part: the **per-job efficiency**
(per-job time with 1 worker / (2 × with 2 workers)) is what a long sweep tends to; the command's efficiency
is lower by the fixed part, which a short sweep cannot hide.

Every figure comes with its **CPU time** (user + system of the whole process tree: the command, its
workers and their git children, from ``getrusage(RUSAGE_CHILDREN)``) and the load average before and
after: on a machine others load, wall times and so the wall efficiency move, CPU times less (contention
still inflates them). CPU (1 worker) / CPU (2 workers) measures the work the parallel sweep adds (starting
its two worker processes: a 1-worker sweep runs in the main process); on an otherwise idle machine the wall
efficiency cannot exceed it.

The cost of starting the two workers is printed on its own (a fresh process: loky spawning two idle workers,
then :func:`fsmc_lab.sweeps.warm_worker` in each — the imports and kernel loads a sweep's workers do before their
first job), wall and CPU of the process tree: with 2 cores shared with the validating main process, it is what
the 2-worker command's fixed part adds to the in-process one.

``--suite`` also times ``fsmc-lab reproduce-papers`` (every paper's experiments; reports and sweeps go to
a temporary directory, the committed ones are not touched).
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CLI = [sys.executable, "-m", "fsmc_lab.cli"]


def children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def load() -> str:
    return "/".join(f"{x:.2f}" for x in os.getloadavg())


def timed(command: list[str]) -> tuple[float, float]:
    """(wall s, CPU s of the whole process tree) of ``command``, which must succeed."""
    cpu, start = children_cpu(), time.perf_counter()
    proc = subprocess.run(command, capture_output=True, text=True)
    wall, cpu = time.perf_counter() - start, children_cpu() - cpu
    if proc.returncode != 0:
        sys.exit(f"error: {' '.join(command)} exited {proc.returncode}:\n{proc.stderr[-2000:]}")
    return wall, cpu


def timed_sweep(n_jobs: int, workers: int, args, root: Path) -> tuple[float, float]:
    seeds = ",".join(str(i) for i in range(n_jobs))
    sweep_dir = root / f"j{n_jobs}-w{workers}-{time.monotonic_ns()}"
    return timed([*CLI, "run", "-m", f"controller={args.controller}", f"task={args.task}",
                  f"uncertainty.seed={seeds}", f"sim.duration={args.duration}", "record=false",
                  "hydra/launcher=joblib", f"hydra.launcher.n_jobs={workers}", f"hydra.sweep.dir={sweep_dir}"])


#: Run in a fresh process: two loky workers started idle, then warmed as a sweep's early start warms them.
WORKER_START = r"""
import json, os, time
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as the CLI
from joblib import Parallel, delayed
from fsmc_lab.progress import tree_cpu_seconds
from fsmc_lab.sweeps import warm_worker
cpu0, wall0 = tree_cpu_seconds(), time.perf_counter()
Parallel(n_jobs=2, batch_size=1)(delayed(os.getpid)() for _ in range(2))
cpu1, wall1 = tree_cpu_seconds(), time.perf_counter()
Parallel(n_jobs=2, batch_size=1)(delayed(warm_worker)(os.getpid()) for _ in range(2))
cpu2, wall2 = tree_cpu_seconds(), time.perf_counter()
print(json.dumps({"spawn": [wall1 - wall0, cpu1 - cpu0], "warm": [wall2 - wall1, cpu2 - cpu1]}))
"""


def worker_start() -> dict:
    """Wall and CPU seconds (this process tree) of spawning two workers and of warming them."""
    import json

    proc = subprocess.run([sys.executable, "-c", WORKER_START], capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"error: the worker-start probe exited {proc.returncode}:\n{proc.stderr[-2000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=8)
    parser.add_argument("--duration", type=float, default=1.0, help="simulated seconds per job")
    parser.add_argument("--controller", default="smc")
    parser.add_argument("--task", default="plane")
    parser.add_argument("--suite", action="store_true")
    args = parser.parse_args()
    n = args.jobs
    print(f"load average (1/5/15 min) before: {load()} on {os.cpu_count()} CPUs")
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        timed_sweep(1, 1, args, root)  # fills the kernel cache and the OS file cache; not counted
        t = {(jobs, workers): timed_sweep(jobs, workers, args, root) for jobs in (n, 2 * n) for workers in (1, 2)}
    print(f"{args.controller} on {args.task}, {args.duration} s simulated per job, joblib launcher; "
          f"load average after: {load()}")
    print(f"{'':10s} {'jobs':>5s} {'wall s':>8s} {'CPU s':>8s} {'runs/min':>9s}")
    for (jobs, workers), (wall, cpu) in t.items():
        print(f"{workers} worker{'s' if workers > 1 else ' '} {jobs:5d} {wall:8.2f} {cpu:8.2f} {jobs / wall * 60:9.1f}")
    for jobs in (n, 2 * n):
        (w1, c1), (w2, c2) = t[jobs, 1], t[jobs, 2]
        print(f"{jobs} jobs: efficiency on 2 workers {w1 / (2 * w2):.2f} (wall; target ≥ 0.9), "
              f"CPU 1 worker / CPU 2 workers {c1 / c2:.2f}")
    per_job = {w: ((t[2 * n, w][0] - t[n, w][0]) / n, (t[2 * n, w][1] - t[n, w][1]) / n) for w in (1, 2)}
    fixed = {w: (t[n, w][0] - n * per_job[w][0], t[n, w][1] - n * per_job[w][1]) for w in (1, 2)}
    for w in (1, 2):
        print(f"{w} worker{'s' if w > 1 else ' '}: per job {per_job[w][0]:.3f} s wall, {per_job[w][1]:.3f} s CPU; "
              f"fixed {fixed[w][0]:.2f} s wall, {fixed[w][1]:.2f} s CPU")
    print(f"per-job efficiency on 2 workers: {per_job[1][0] / (2 * per_job[2][0]):.2f} (wall), "
          f"per-job CPU 1 worker / 2 workers {per_job[1][1] / per_job[2][1]:.2f}")
    start = min((worker_start() for _ in range(3)), key=lambda r: r["spawn"][1] + r["warm"][1])
    print(f"starting 2 workers (best of 3): spawn {start['spawn'][0]:.2f} s wall, {start['spawn'][1]:.2f} s CPU; "
          f"imports and kernel loads {start['warm'][0]:.2f} s wall, {start['warm'][1]:.2f} s CPU")
    if args.suite:
        with tempfile.TemporaryDirectory() as tmp:
            wall, cpu = timed([*CLI, "reproduce-papers", "--sweeps-dir", f"{tmp}/sweeps",
                               "--out-dir", f"{tmp}/reports"])
        print(f"full paper suite (fsmc-lab reproduce-papers): {wall:.1f} s wall, {cpu:.1f} s CPU; "
              f"load average after: {load()}")


if __name__ == "__main__":
    main()

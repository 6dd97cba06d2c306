"""Sweep throughput: runs per minute with 1 and 2 joblib workers, the parallel efficiency, and CPU time.

    python benchmarks/bench_sweep.py [--jobs 30] [--duration 3.0] [--controller smc] [--task plane]
                                     [--repeat 3] [--record] [--spawn] [--suite | --suite-only]

Each job is ``--controller`` on ``--task`` (default: SMC on the M99 plane, 3-link arm, RK4 0.5 ms, the default
run) for ``--duration`` seconds of simulated time, recordings off unless ``--record``; the sweep is a real
``fsmc-lab run -m`` through the joblib launcher, timed from the command's start to its end (start-up,
validation and Hydra included). Efficiency = (time with 1 worker) / (2 × time with 2 workers); target ≥ 0.9
(issue 12). joblib runs a 1-worker sweep in the main process (no worker process to start), so the 1-worker
time is the serial one. On Linux the 2 workers are forked from the main process once it has validated the
jobs (``fsmc_lab/experiment/workers.py``); ``--spawn`` also times them as loky's spawned workers
(``FSMC_LAB_WORKERS=spawn``, the joblib launcher's own), side by side.

Each sweep is run with ``--jobs`` and with twice as many jobs, which splits its time into a fixed part (the
command's start-up, validation, Hydra, starting the workers) and a per-job part: the **per-job efficiency**
(per-job time with 1 worker / (2 × with 2 workers)) is what a long sweep tends to; the command's efficiency
is lower by the fixed part, which a short sweep cannot hide (Amdahl: with a serial part F and n jobs of p
seconds, at best (F + n p) / (2 F + n p)).

Every configuration runs once per round, ``--repeat`` rounds: on a shared machine the speed of the CPU moves
by up to ±30 % from one minute to the next (a fixed Python loop here took 1.3 s or 2.0 s), on CPU time as
much as on wall time, so each ratio is taken within a round (its runs are a few seconds apart) and the
figures are the medians over rounds, with their range. Every figure comes with its **CPU time** (user
+ system of the whole process tree, from ``getrusage(RUSAGE_CHILDREN)``) and the load average before and
after. CPU (1 worker) / CPU (2 workers) measures the work the parallel sweep adds.

The cost of starting loky's two workers is printed on its own (a fresh process: loky spawning two idle
workers, then :func:`fsmc_lab.experiment.workers.warm_worker` in each — the imports and kernel loads loky's workers do
before their first job), beside forking two from a process that has loaded everything.

``--suite`` also times ``fsmc-lab reproduce-papers`` (every paper's experiments; reports and sweeps go to
a temporary directory, the committed ones are not touched) both ways, the default (``--jobs 2``) and
``--launcher joblib``; ``--suite-only`` times only that, ``--repeat`` rounds in alternating order.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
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


def timed(command: list[str], env: dict | None = None) -> tuple[float, float]:
    """(wall s, CPU s of the whole process tree) of ``command``, which must succeed."""
    cpu, start = children_cpu(), time.perf_counter()
    proc = subprocess.run(command, capture_output=True, text=True, env=env)
    wall, cpu = time.perf_counter() - start, children_cpu() - cpu
    if proc.returncode != 0:
        sys.exit(f"error: {' '.join(command)} exited {proc.returncode}:\n{proc.stderr[-2000:]}")
    return wall, cpu


def timed_sweep(n_jobs: int, workers: int, start: str, args, root: Path) -> tuple[float, float]:
    seeds = ",".join(str(i) for i in range(n_jobs))
    sweep_dir = root / f"j{n_jobs}-w{workers}-{start}-{time.monotonic_ns()}"
    return timed([*CLI, "run", "-m", f"controller={args.controller}", f"task={args.task}",
                  f"uncertainty.seed={seeds}", f"sim.duration={args.duration}", f"record={args.record}",
                  "hydra/launcher=joblib", f"hydra.launcher.n_jobs={workers}", f"hydra.sweep.dir={sweep_dir}"],
                 env={**os.environ, "FSMC_LAB_WORKERS": start})


#: Run in a fresh process: two loky workers started idle, then warmed as a sweep's early start warms them;
#: then two workers forked from this process, which has loaded what they need.
WORKER_START = r"""
import json, os, time
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as the CLI
from joblib import Parallel, delayed
from joblib.externals.loky import get_reusable_executor
from fsmc_lab.experiment import workers as worker_pool
from fsmc_lab.experiment.progress import tree_cpu_seconds
from fsmc_lab.experiment.workers import warm_worker
cpu0, wall0 = tree_cpu_seconds(), time.perf_counter()
Parallel(n_jobs=2, batch_size=1)(delayed(os.getpid)() for _ in range(2))
cpu1, wall1 = tree_cpu_seconds(), time.perf_counter()
Parallel(n_jobs=2, batch_size=1)(delayed(warm_worker)(os.getpid()) for _ in range(2))
cpu2, wall2 = tree_cpu_seconds(), time.perf_counter()
get_reusable_executor().shutdown(wait=True, kill_workers=True)
warm_worker(os.getpid())
cpu3, wall3 = tree_cpu_seconds(), time.perf_counter()
assert worker_pool.fork_workers(2)
cpu4, wall4 = tree_cpu_seconds(), time.perf_counter()
worker_pool.stop_workers()
print(json.dumps({"spawn": [wall1 - wall0, cpu1 - cpu0], "warm": [wall2 - wall1, cpu2 - cpu1],
                  "fork": [wall4 - wall3, cpu4 - cpu3]}))
"""


def worker_start() -> dict:
    """Wall and CPU seconds (this process tree) of spawning two loky workers, of warming them, and of forking
    two workers from a warm process."""
    import json

    proc = subprocess.run([sys.executable, "-c", WORKER_START], capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"error: the worker-start probe exited {proc.returncode}:\n{proc.stderr[-2000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=30)
    parser.add_argument("--duration", type=float, default=3.0, help="simulated seconds per job")
    parser.add_argument("--controller", default="smc")
    parser.add_argument("--task", default="plane")
    parser.add_argument("--repeat", type=int, default=5, help="rounds (each runs every configuration once)")
    parser.add_argument("--record", action="store_true", help="write each job's rerun recording")
    parser.add_argument("--spawn", action="store_true", help="also time loky's spawned workers")
    parser.add_argument("--suite", action="store_true", help="also time the paper suite, both ways")
    parser.add_argument("--suite-only", action="store_true", help="time the paper suite only")
    args = parser.parse_args()
    if args.suite_only:
        print(f"load average (1/5/15 min) before: {load()} on {os.cpu_count()} CPUs")
        time_suite(args.repeat)
        return
    n = args.jobs
    starts = ["fork", "spawn"] if args.spawn else ["fork"]
    configs = [(jobs, w, s) for jobs in (n, 2 * n) for w, s in [(1, "fork"), *((2, s) for s in starts)]]
    print(f"load average (1/5/15 min) before: {load()} on {os.cpu_count()} CPUs")
    runs: dict = {c: [] for c in configs}
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        timed_sweep(1, 1, "fork", args, root)  # fills the kernel cache and the OS file cache; not counted
        for _ in range(args.repeat):
            for c in configs:
                runs[c].append(timed_sweep(*c, args, root))
    rounds = range(args.repeat)
    median = statistics.median
    t = {c: (median(w for w, _ in r), median(c_ for _, c_ in r)) for c, r in runs.items()}
    print(f"{args.controller} on {args.task}, {args.duration} s simulated per job, record={args.record}, joblib "
          f"launcher, median of {args.repeat} rounds; load average after: {load()}")
    print(f"{'':17s} {'jobs':>5s} {'wall s':>8s} {'range':>13s} {'CPU s':>8s} {'runs/min':>9s}")
    for (jobs, workers, start), (wall, cpu) in t.items():
        label = "1 worker (main)" if workers == 1 else f"2 workers {start}"
        walls = [w for w, _ in runs[jobs, workers, start]]
        print(f"{label:17s} {jobs:5d} {wall:8.2f} {min(walls):6.2f}–{max(walls):6.2f} {cpu:8.2f} "
              f"{jobs / wall * 60:9.1f}")
    for start in starts:
        print(f"2 workers, {start} (each round's own ratios: median, then the range over rounds):")
        for jobs in (n, 2 * n):
            eff = [runs[jobs, 1, "fork"][r][0] / (2 * runs[jobs, 2, start][r][0]) for r in rounds]
            cpu_ratio = [runs[jobs, 1, "fork"][r][1] / runs[jobs, 2, start][r][1] for r in rounds]
            print(f"  {jobs} jobs: efficiency on 2 workers {median(eff):.2f} ({min(eff):.2f}–{max(eff):.2f}; "
                  f"target ≥ 0.9), CPU 1 worker / CPU 2 workers {median(cpu_ratio):.2f}")
        per_job = {w: [(runs[2 * n, w, s][r][0] - runs[n, w, s][r][0]) / n for r in rounds]
                   for w, s in ((1, "fork"), (2, start))}
        fixed = {w: [runs[n, w, s][r][0] - n * per_job[w][r] for r in rounds] for w, s in ((1, "fork"), (2, start))}
        for w in (1, 2):
            print(f"  {w} worker{'s' if w > 1 else ' '}: per job {median(per_job[w]):.3f} s wall, fixed "
                  f"{median(fixed[w]):.2f} s wall")
        per_job_eff = [per_job[1][r] / (2 * per_job[2][r]) for r in rounds]
        print(f"  per-job efficiency on 2 workers: {median(per_job_eff):.2f} "
              f"({min(per_job_eff):.2f}–{max(per_job_eff):.2f})")
    probe = min((worker_start() for _ in range(3)), key=lambda r: r["spawn"][1] + r["warm"][1])
    print(f"starting 2 loky workers (best of 3): spawn {probe['spawn'][0]:.2f} s wall, {probe['spawn'][1]:.2f} s "
          f"CPU; imports and kernel loads {probe['warm'][0]:.2f} s wall, {probe['warm'][1]:.2f} s CPU; "
          f"forking 2 from a warm process: {probe['fork'][0]:.3f} s wall, {probe['fork'][1]:.3f} s CPU")
    if args.suite:
        time_suite(1)


#: The paper suite's two ways: the default (the basic launcher, experiments and reports two at a time) and one
#: experiment at a time on the joblib launcher's two workers, then the reports two at a time.
SUITE_WAYS = {"basic, --jobs 2": ["--jobs", "2"], "joblib, one experiment at a time": ["--launcher", "joblib"]}


def time_suite(rounds: int) -> None:
    """``fsmc-lab reproduce-papers`` into a temporary directory (the committed reports are not touched), each way of
    :data:`SUITE_WAYS` once per round, their order alternating from round to round."""
    for r in range(rounds):
        ways = list(SUITE_WAYS.items())
        for name, options in ways if r % 2 == 0 else ways[::-1]:
            with tempfile.TemporaryDirectory() as tmp:
                wall, cpu = timed([*CLI, "reproduce-papers", *options, "--sweeps-dir", f"{tmp}/sweeps",
                                   "--out-dir", f"{tmp}/reports"])
            print(f"round {r + 1}, paper suite ({name}): {wall:.1f} s wall, {cpu:.1f} s CPU; "
                  f"load average after: {load()}", flush=True)


if __name__ == "__main__":
    main()

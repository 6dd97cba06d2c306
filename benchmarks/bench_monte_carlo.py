"""Monte Carlo throughput: an M99 run of N uncertainty draws (``draws=N``), wall and CPU time, on 1 and 2 threads.

    python benchmarks/bench_monte_carlo.py [--draws 1000] [--controller fsmc2] [--duration 3.0] [--repeat 1]
                                           [--threads 1 2] [--sweep]

Each figure is one ``fsmc-lab run +experiment=marques1999 controller=C draws=N record=false`` process, timed
from its start to its end (start-up, validation, Hydra, building every draw, the batch, the metrics and the
files), with the CPU time of the process (user + system, ``getrusage(RUSAGE_CHILDREN)``), its peak resident
memory and the wall time of the draws alone (``draws_wall_time_s``); ``--threads`` sets ``NUMBA_NUM_THREADS``,
the threads of the batch's parallel loop. The rounds interleave the thread counts, so each ratio is taken
between runs a few seconds apart. ``--sweep`` also times the same draws as a sweep of one-draw jobs over
``uncertainty.seed`` through the joblib launcher (two workers): the same Monte Carlo without ``draws``.
Every figure comes with the load average before and after (2 shared cores: read them as such).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def timed(command: list[str], env: dict) -> tuple[float, float, int]:
    """(wall s, CPU s of the child, its peak RSS in MB) of one command."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    proc = subprocess.run(command, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        sys.exit(f"error: {' '.join(command)} exited {proc.returncode}: {proc.stderr.strip().splitlines()[-1:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, after.ru_maxrss // 1024


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--draws", type=int, default=1000, help="draws per run (default 1000)")
    parser.add_argument("--controller", default="fsmc2", help="smc, fsmc1 or fsmc2 (default fsmc2)")
    parser.add_argument("--duration", type=float, default=3.0, help="simulated seconds per draw (default 3.0)")
    parser.add_argument("--repeat", type=int, default=1, help="rounds (default 1)")
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2], help="NUMBA_NUM_THREADS values (1 2)")
    parser.add_argument("--sweep", action="store_true", help="also the draws as a sweep of one-draw jobs")
    args = parser.parse_args()
    cli = [sys.executable, "-m", "fsmc_lab.cli"]
    base = ["+experiment=marques1999", f"controller={args.controller}", f"task.duration={args.duration}",
            "record=false"]
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_NUM_THREADS"}
    print(f"# {args.draws} draws of {args.controller} on the M99 plane task, {args.duration} s simulated each; "
          f"{os.cpu_count()} CPUs; load average {os.getloadavg()[0]:.2f}")
    figures: dict[str, list] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for round_ in range(args.repeat):
            for threads in args.threads:
                run_dir = Path(tmp) / f"r{round_}t{threads}"
                wall, cpu, rss = timed([*cli, "run", *base, f"draws={args.draws}", f"hydra.run.dir={run_dir}"],
                                       {**env, "NUMBA_NUM_THREADS": str(threads)})
                metrics = json.loads((run_dir / "metrics.json").read_text())
                figures.setdefault(f"draws, {threads} thread(s)", []).append(
                    (wall, cpu, rss, metrics["draws_wall_time_s"], metrics["force_sse_median"]))
            if args.sweep:
                sweep_dir = Path(tmp) / f"s{round_}"
                wall, cpu, rss = timed([*cli, "run", "-m", *base, f"uncertainty.seed=range(0,{args.draws})",
                                        "hydra/launcher=joblib", f"hydra.sweep.dir={sweep_dir}"], env)
                figures.setdefault("sweep of one-draw jobs, 2 workers", []).append((wall, cpu, rss, None, None))
    print(f"{'how':38s} {'wall s':>8s} {'CPU s':>8s} {'draws s':>8s} {'ms/draw':>8s} {'peak MB':>8s}  force SSE median")
    for how, rows in figures.items():
        wall = statistics.median(r[0] for r in rows)
        cpu = statistics.median(r[1] for r in rows)
        rss = max(r[2] for r in rows)
        draws_wall = statistics.median(r[3] for r in rows) if rows[0][3] is not None else float("nan")
        sse = rows[0][4]
        print(f"{how:38s} {wall:8.1f} {cpu:8.1f} {draws_wall:8.1f} {1e3 * wall / args.draws:8.1f} {rss:8d}  "
              f"{'' if sse is None else f'{sse:.4g} N²'}")
    print(f"# load average after {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()

"""How fast ``fsmc-lab runs`` lists, filters and sorts thousands of runs.

    python benchmarks/bench_catalog.py [--runs 2000] [--repeat 3]

One real run (0.05 s of simulated time, no recording) is cloned into ``--runs`` sweep job directories
(``multirun/DAY/TIME/N/`` with its ``run.json``, ``metrics.json`` and ``.hydra/``, 20 jobs per sweep,
controller and seed varied, every tenth run tagged), then each command below is timed from process
start to exit, best of ``--repeat``: ``--help``, the table, JSON, a ``--where`` filter with a sort.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CLI = [sys.executable, "-m", "fsmc_lab.cli"]
CONTROLLERS = ("smc", "fsmc1", "fsmc2")


def make_runs(root: Path, n_runs: int, jobs_per_sweep: int = 20) -> None:
    template = root / "template"
    subprocess.run([*CLI, "run", "sim.duration=0.05", "record=false", f"hydra.run.dir={template}"], check=True,
                   capture_output=True, cwd=root)
    info = json.loads((template / "run.json").read_text())
    metrics = json.loads((template / "metrics.json").read_text())
    for i in range(n_runs):
        controller, seed = CONTROLLERS[i % 3], i // 3
        run_dir = root / "multirun" / "2026-01-01" / f"{i // jobs_per_sweep:05d}" / str(i % jobs_per_sweep)
        shutil.copytree(template / ".hydra", run_dir / ".hydra")
        overrides = [f"controller={controller}", f"uncertainty.seed={seed}"]
        (run_dir / ".hydra" / "overrides.yaml").write_text("".join(f"- {o}\n" for o in overrides))
        info["overrides"] = overrides
        info["config"]["controller"]["name"] = controller
        info["config"]["uncertainty"]["seed"] = seed
        (run_dir / "run.json").write_text(json.dumps(info, indent=2))
        metrics["force_sse"] = 50.0 + (i * 7919 % 1000) / 10.0
        (run_dir / "metrics.json").write_text(json.dumps(metrics, indent=2))
        if i % 10 == 0:
            (run_dir / "tags.json").write_text(json.dumps({"baseline": ""}))
    shutil.rmtree(template)


def best_of(command: list[str], cwd: Path, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run(command, check=True, capture_output=True, cwd=cwd)
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=2000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        make_runs(root, args.runs)
        cases = {
            "fsmc-lab --help": ["--help"],
            "fsmc-lab list": ["list"],
            f"fsmc-lab runs ({args.runs} runs, table)": ["runs"],
            "fsmc-lab runs --format json": ["runs", "--format", "json"],
            "fsmc-lab runs --where controller=fsmc2 --where tags=baseline --sort force_sse":
                ["runs", "--where", "controller=fsmc2", "--where", "tags=baseline", "--sort", "force_sse"],
        }
        print(f"{'command':<80} {'wall [s]':>9}")
        for label, arguments in cases.items():
            print(f"{label:<80} {best_of([*CLI, *arguments], root, args.repeat):>9.3f}")


if __name__ == "__main__":
    main()

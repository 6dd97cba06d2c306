"""Start-up cost of ``fsmc-lab run`` on the defaults: process time (user + sys), warm and cold kernel cache.

    python benchmarks/bench_startup.py [--repeat 5] [--cold-repeat 2] [--skip-cold]

Every figure is the best of ``--repeat`` fresh processes (``python -m fsmc_lab.cli``, what the ``fsmc-lab`` script
runs), each measured by ``resource.getrusage(RUSAGE_CHILDREN)`` (user + sys of the finished child and its own
children; wall beside it), run from a temporary directory:

- ``fsmc-lab --help``;
- ``fsmc-lab run record=false hydra.run.dir=TMP`` with the kernel cache warm (``fsmc-lab warmup`` is run
  first; it also writes fsmc-lab's bytecode, which an editable install lacks and ``PYTHONDONTWRITEBYTECODE``
  would keep from being written) and cold (``NUMBA_CACHE_DIR`` a fresh temporary directory for each process:
  numba compiles);
- the breakdown of one run in a fresh process, phase by phase (``time.process_time``): import (the CLI, the
  config layer with the core it imports, Hydra), compose (one composition of the run's config), build, simulate
  (its first call: the fast backend's numba import and cache load included; then a second call, kernels
  loaded, which is the simulation alone), write (run.json and its files, timeseries.parquet, metrics.json);
- how many times one ``fsmc-lab run`` composes the config (Hydra's ``ConfigLoaderImpl.load_configuration``).

Target (issue 12, item 4): the run ≤ 1.0 s of process time with a warm cache.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: The program as the console script runs it, without a shell wrapper in front (pyenv's shim costs ≈ 0.05 s).
CLI = [sys.executable, "-m", "fsmc_lab.cli"]
RUN = ["run", "record=false"]


def timed(command: list[str], cwd: Path, env: dict | None = None) -> tuple[float, float]:
    """(user + sys, wall) seconds of one child process; raises if it fails."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} exited {done.returncode}: {done.stderr.strip()[-400:]}")
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), wall


def best(command_for, repeat: int, cwd: Path, env_for=None) -> tuple[float, float]:
    """Best (lowest process time) of ``repeat`` runs; ``command_for(i)`` and ``env_for(i)`` give run i's."""
    results = [timed(command_for(i), cwd, env_for(i) if env_for else None) for i in range(repeat)]
    return min(results)


# --------------------------------------------------------------------------- the breakdown (child process)
def phases() -> dict:
    """One run's phases in this (fresh) process, as the CLI's single run does them: process seconds each."""
    clock = time.process_time
    out_dir = Path(tempfile.mkdtemp(prefix="bench-startup-"))
    t0 = clock()
    from hydra._internal.hydra import Hydra
    from hydra._internal.utils import create_automatic_config_search_path
    from hydra.core.global_hydra import GlobalHydra
    from hydra.types import RunMode

    from fsmc_lab.config.build import build, plain, register_schemas
    from fsmc_lab.store import runs

    t_import = clock()
    register_schemas()
    hydra = Hydra.create_main_hydra2(task_name="cli", config_search_path=create_automatic_config_search_path(
        None, None, str(__import__('fsmc_lab.locations').locations.CONF_DIR)))
    overrides = ["record=false", "hydra/sweeper=fsmc_validated", f"hydra.run.dir={out_dir / 'run'}",
                 "hydra.mode=RUN"]
    cfg = hydra.compose_config("config", overrides, run_mode=RunMode.RUN, with_log_configuration=False)
    GlobalHydra.instance().clear()
    job = plain(cfg)
    t_compose = clock()
    experiment = build(job)
    t_build = clock()
    from fsmc_lab.core.sim import simulate

    result = simulate(experiment.robot, experiment.task, experiment.controller, experiment.uncertainty,
                      experiment.sim)
    t_simulate = clock()
    again = build(job)
    simulate(again.robot, again.task, again.controller, again.uncertainty, again.sim)
    t_again = clock()
    run_dir = out_dir / "run"
    run_dir.mkdir()
    info = {"backend": cfg.sim.backend, "config": job}
    if hasattr(runs, "start_run"):
        runs.start_run(run_dir, cfg.uncertainty.seed, ["record=false"], info)
    else:
        runs.write_run_start(run_dir, runs.provenance(cfg.uncertainty.seed, ["record=false"], info))
    runs.write_results(run_dir, result)
    t_write = clock()
    shutil.rmtree(out_dir, ignore_errors=True)
    return {"import": t_import - t0, "compose": t_compose - t_import,
            "build": t_build - t_compose,
            "simulate": t_simulate - t_build, "simulate again": t_again - t_simulate,
            "write": t_write - t_again, "backend": str(cfg.sim.backend),
            "steps": round(float(cfg.sim.duration) / float(cfg.sim.dt))}


def count_composes(run_dir: Path) -> int:
    """How many times ``fsmc-lab run record=false`` composes the config (in this process)."""
    from hydra._internal.config_loader_impl import ConfigLoaderImpl

    calls = []
    original = ConfigLoaderImpl.load_configuration

    def counted(self, *args, **kwargs):
        calls.append(1)
        return original(self, *args, **kwargs)

    ConfigLoaderImpl.load_configuration = counted
    from fsmc_lab.cli.process import main

    sys.argv = ["fsmc-lab", *RUN, f"hydra.run.dir={run_dir}"]
    try:
        main()
    except SystemExit as err:
        if err.code not in (0, None):
            raise
    return len(calls)


def child(mode: str, argument: str | None) -> None:
    import contextlib
    import io

    if mode == "phases":
        print(json.dumps(phases()))
        return
    with contextlib.redirect_stdout(io.StringIO()):
        count = count_composes(Path(argument))
    print(json.dumps({"composes": count}))


def run_child(mode: str, cwd: Path, argument: str = "") -> dict:
    done = subprocess.run([sys.executable, __file__, f"--child={mode}", f"--argument={argument}"], cwd=cwd,
                          capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"child {mode} failed: {done.stderr.strip()[-600:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


# --------------------------------------------------------------------------- main
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="fresh processes per warm figure (best of)")
    parser.add_argument("--cold-repeat", type=int, default=2, help="fresh processes per cold-cache figure")
    parser.add_argument("--skip-cold", action="store_true", help="no cold-cache run (each compiles for seconds)")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    parser.add_argument("--argument", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        child(args.child, args.argument)
        return
    with tempfile.TemporaryDirectory(prefix="bench-startup-") as tmp:
        root = Path(tmp)
        subprocess.run([*CLI, "warmup"], check=True, capture_output=True)
        rows = [("fsmc-lab --help", best(lambda i: [*CLI, "--help"], args.repeat, root))]
        rows.append(("fsmc-lab run record=false (warm cache)",
                     best(lambda i: [*CLI, *RUN, f"hydra.run.dir={root / f'warm{i}'}"], args.repeat, root)))
        if not args.skip_cold:
            def cold_env(i: int) -> dict:
                return {**os.environ, "NUMBA_CACHE_DIR": str(root / f"numba-cache-{i}")}

            rows.append(("fsmc-lab run record=false (cold cache)",
                         best(lambda i: [*CLI, *RUN, f"hydra.run.dir={root / f'cold{i}'}"], args.cold_repeat, root,
                              cold_env)))
        breakdowns = [run_child("phases", root) for _ in range(args.repeat)]
        composes = run_child("composes", root, str(root / "count"))["composes"]
    print(f"process time (user + sys), best of {args.repeat} fresh processes"
          f"{'' if args.skip_cold else f' ({args.cold_repeat} for the cold cache)'}; wall beside it")
    for label, (cpu, wall) in rows:
        print(f"  {label:<42} {cpu:6.2f} s   (wall {wall:5.2f} s)")
    keys = ["import", "compose", "build", "simulate", "simulate again", "write"]
    fastest = {key: min(b[key] for b in breakdowns) for key in keys}
    first = breakdowns[0]
    print(f"breakdown of one run in a fresh process (best of {args.repeat}; defaults: {first['steps']} RK4 steps, "
          f"backend {first['backend']})")
    for key in keys:
        note = {"simulate": "first call: numba import and kernel-cache load included",
                "simulate again": "second call, kernels loaded: the simulation alone",
                "import": "CLI, config layer and the core it imports, Hydra",
                "compose": "the schemas registered, one composition",
                "write": "run.json, packages.txt, diff.patch, timeseries.parquet (pyarrow imported), metrics.json",
                }.get(key, "")
        print(f"  {key:<15} {fastest[key]:6.3f} s  {note}")
    fixed = fastest["simulate"] - fastest["simulate again"]
    print(f"  fixed cost of the first simulate (first - second call) {fixed:6.3f} s")
    print(f"  sum (simulate once) {sum(fastest[k] for k in keys if k != 'simulate again'):6.3f} s")
    print(f"compositions of the config in one `fsmc-lab run`: {composes}")


if __name__ == "__main__":
    main()

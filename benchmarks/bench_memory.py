"""Peak resident memory of ``fsmc-lab run`` against the simulated duration, with and without the recording.

    python benchmarks/bench_memory.py [--durations 3 60 120 600] [--modes record no-record decimate10]
                                      [--controller fsmc2] [--task plane]

Each case is one fresh process, ``python -m fsmc_lab.cli run controller=C task=T sim.duration=D ...`` (what the
``fsmc-lab`` script runs) into a temporary directory, and its peak resident set size is the kernel's
``ru_maxrss`` of that child alone (``os.wait4``: the figure ``/usr/bin/time -v`` prints as "Maximum resident set
size", there in KiB), in MB of 10^6 bytes. Modes: ``record`` (the default run, ``recording.rrd`` written), ``no-record`` (``record=false``),
``decimate10`` (``decimate=10``: the files keep every 10th control sample, the metrics all of them). The table
gives the peak, the wall time, the sizes of ``timeseries.parquet`` and ``recording.rrd``, and per mode the
growth per simulated second between the shortest and the longest duration.

``--stages D`` instead profiles one run of D simulated seconds stage by stage in a fresh process (the core's
objects built directly, ``fsmc2`` on ``plane`` with ``mass30``): after each stage — imports, build, ``simulate``
(its metrics included), ``timeseries.parquet`` (:func:`fsmc_lab.store.runs.write_timeseries`), ``recording.rrd``
(:func:`fsmc_lab.store.recording.write_recording`) — the resident memory then and its peak within the stage
(``VmRSS``, ``VmHWM`` of ``/proc/self/status``, the peak reset between stages through ``/proc/self/clear_refs``).

Target: a 10-minute simulated run (``sim.duration=600``, recording on) within 1 GB resident.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CLI = [sys.executable, "-m", "fsmc_lab.cli"]
MODES = {"record": [], "no-record": ["record=false"], "decimate10": ["decimate=10"]}
#: 1 GB, in the MB (10^6 bytes) the table is in.
TARGET_MB = 1000.0


def peak_rss(command: list[str], cwd: Path) -> tuple[float, float]:
    """(peak resident MB, wall s) of one child process; raises if it fails."""
    env = {k: v for k, v in os.environ.items() if k not in ("HYDRA_FULL_ERROR", "FSMC_LAB_SWEEP_JOBS")}
    start = time.perf_counter()
    proc = subprocess.Popen(command, cwd=cwd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            stdin=subprocess.DEVNULL)
    stderr = proc.stderr.read()
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} exited {proc.returncode}: {stderr.decode()[-400:]}")
    return usage.ru_maxrss * 1024 / 1e6, wall  # Linux: KiB (what /usr/bin/time -v prints as kbytes)


def _memory() -> tuple[float, float]:
    """(resident, peak resident since the last reset) of this process, MB."""
    found = {}
    for line in Path("/proc/self/status").read_text().splitlines():
        key, _, value = line.partition(":")
        if key in ("VmRSS", "VmHWM"):
            found[key] = int(value.split()[0]) * 1024 / 1e6  # KiB
    return found["VmRSS"], found["VmHWM"]


def stages(duration: float) -> None:
    """The stage-by-stage profile of one run (runs in the child process ``--child-stages``)."""
    def stage(name: str) -> None:
        now, peak = _memory()
        print(f"| {name} | {now:.0f} | {peak:.0f} |", flush=True)
        Path("/proc/self/clear_refs").write_text("5")  # resets VmHWM to the current RSS

    Path("/proc/self/clear_refs").write_text("5")
    from fsmc_lab.core.controllers import make_controller
    from fsmc_lab.core.robots import load_robot
    from fsmc_lab.core.sim import SimConfig, simulate
    from fsmc_lab.core.tasks import make_task
    from fsmc_lab.core.uncertainty import make_uncertainty
    from fsmc_lab.store import runs
    from fsmc_lab.store.recording import write_recording

    print(f"one run of {duration:g} s simulated, fsmc2 on plane, stage by stage\n")
    print("| stage | RSS after (MB) | peak within (MB) |\n|---|---:|---:|")
    stage("imports")
    robot, task, unc = load_robot("puma560_3link"), make_task("plane", duration=duration), make_uncertainty("mass30")
    controller = make_controller("fsmc2", robot, unc)
    stage("build")
    result = simulate(robot, task, controller, unc, SimConfig())
    stage("simulate (metrics included)")
    with tempfile.TemporaryDirectory(prefix="fsmc-bench-memory-") as tmp:
        runs.write_timeseries(Path(tmp) / "timeseries.parquet", result.timeseries_columns)
        stage("timeseries.parquet")
        write_recording(Path(tmp) / "recording.rrd", result.timeseries_columns, recording_id="bench", robot=robot,
                        surface=task.surface)
        stage("recording.rrd")


def main() -> None:
    if len(sys.argv) == 3 and sys.argv[1] == "--child-stages":
        stages(float(sys.argv[2]))
        return
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--durations", type=float, nargs="+", default=[3.0, 60.0, 120.0, 600.0])
    parser.add_argument("--modes", nargs="+", choices=sorted(MODES), default=list(MODES))
    parser.add_argument("--controller", default="fsmc2")
    parser.add_argument("--task", default="plane")
    parser.add_argument("--stages", type=float, metavar="D", help="profile one run of D s stage by stage instead")
    args = parser.parse_args()
    if args.stages is not None:
        subprocess.run([sys.executable, __file__, "--child-stages", str(args.stages)], check=True)
        return

    rows = []
    with tempfile.TemporaryDirectory(prefix="fsmc-bench-memory-") as tmp:
        root = Path(tmp)
        for duration in args.durations:
            for mode in args.modes:
                run_dir = root / f"{mode}-{duration:g}"
                command = [*CLI, "run", f"controller={args.controller}", f"task={args.task}",
                           f"sim.duration={duration:g}", *MODES[mode], f"hydra.run.dir={run_dir}"]
                peak, wall = peak_rss(command, root)
                sizes = [(run_dir / name).stat().st_size / 1e6 if (run_dir / name).exists() else 0.0
                         for name in ("timeseries.parquet", "recording.rrd")]
                rows.append((duration, mode, peak, wall, *sizes))
                print(f"  {mode:>10} {duration:6g} s: peak {peak:7.1f} MB, {wall:5.1f} s wall", file=sys.stderr,
                      flush=True)

    print(f"`fsmc-lab run controller={args.controller} task={args.task} sim.duration=D [mode]`, one process each\n")
    print("| sim.duration (s) | mode | peak RSS (MB) | wall (s) | timeseries.parquet (MB) | recording.rrd (MB) |")
    print("|---:|---|---:|---:|---:|---:|")
    for duration, mode, peak, wall, parquet, rrd in rows:
        print(f"| {duration:g} | {mode} | {peak:.0f} | {wall:.1f} | {parquet:.1f} | {rrd:.1f} |")
    print()
    for mode in args.modes:
        mine = sorted((d, p) for d, m, p, *_ in rows if m == mode)
        if len(mine) > 1 and mine[-1][0] > mine[0][0]:
            (d0, p0), (d1, p1) = mine[0], mine[-1]
            print(f"{mode}: {(p1 - p0) / (d1 - d0):.2f} MB per simulated second ({d0:g} s → {d1:g} s)")
    longest = max(args.durations)
    for duration, mode, peak, *_ in rows:
        if duration == longest and mode == "record":
            verdict = "met" if peak <= TARGET_MB else "NOT met"
            print(f"target: sim.duration={longest:g} with the recording {peak:.0f} MB against {TARGET_MB:.0f} "
                  f"MB: {verdict}")


if __name__ == "__main__":
    main()

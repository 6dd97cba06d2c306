"""Closed-loop simulation cost against a bare plant RK4 loop, per robot (same process, side by side).

    python benchmarks/bench_sim.py [--repeat 3] [--duration 3.0]

For each robot it prints microseconds per simulation step of
- the bare plant loop: fixed-step RK4 with four ``pinocchio.aba`` calls per step and nothing else;
- the closed loop: ``fsmc_lab.simulate`` on the plane task with ``smc`` (contact at every stage,
  friction, controller at 2 kHz, logging);
their ratio (target ≤ 3) and the real-time factor of the closed loop, plus the cost of each
controller family on the 3-link arm. Best of ``--repeat`` runs (least disturbed by other load).

``--instructions`` also counts CPU instructions per step with valgrind's callgrind (two run lengths,
the difference divided by the extra steps, so start-up cancels): a ratio that does not depend on what
else the machine is doing.
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import time

import numpy as np
import pinocchio as pin

from fsmc_lab.controllers import make_controller
from fsmc_lab.robots import load_robot
from fsmc_lab.sim import SimConfig, rk4_step, simulate
from fsmc_lab.tasks import make_task
from fsmc_lab.uncertainty import make_uncertainty


def bare_plant_us_per_step(robot, q0: np.ndarray, n_steps: int, dt: float) -> float:
    """RK4 with four ``pinocchio.aba`` calls per step and nothing else (same ``rk4_step`` as the sim)."""
    model, data = robot.model, robot.data
    q, qd, tau = q0.copy(), np.zeros(robot.n), np.zeros(robot.n)

    def accel(t, q_now, qd_now):
        return pin.aba(model, data, q_now, qd_now, tau).copy()

    start = time.perf_counter()
    for k in range(n_steps):
        q, qd = rk4_step(accel, k * dt, q, qd, accel(k * dt, q, qd), dt)
    return (time.perf_counter() - start) / n_steps * 1e6


def closed_loop(robot_name: str, controller: str, duration: float):
    robot = load_robot(robot_name)
    task = make_task("plane", duration=duration)
    uncertainty = make_uncertainty("mass30")
    ctrl = make_controller(controller, robot, uncertainty, task=task)
    result = simulate(robot, task, ctrl, uncertainty, SimConfig())
    steps = result.metrics["simulated_time"] / 0.5e-3
    return result.metrics["wall_time_s"] / steps * 1e6, result.metrics["real_time_factor"], \
        result.metrics["wall_time_s"], robot, task


def _run_steps(mode: str, robot_name: str, n_steps: int) -> None:
    robot = load_robot(robot_name)
    task = make_task("plane", duration=n_steps * 0.5e-3)
    if mode == "closed":
        uncertainty = make_uncertainty("mass30")
        simulate(robot, task, make_controller("smc", robot, uncertainty, task=task), uncertainty, SimConfig())
    else:
        bare_plant_us_per_step(robot, task.initial_state(robot)[0], n_steps, 0.5e-3)


def instructions_per_step(mode: str, robot_name: str, short: int = 200, long: int = 1200) -> float:
    counts = []
    for n_steps in (short, long):
        out = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", sys.executable,
                              __file__, "--steps", mode, robot_name, str(n_steps)],
                             capture_output=True, text=True, check=True).stderr
        counts.append(int(re.search(r"Collected : (\d+)", out).group(1)))
    return (counts[1] - counts[0]) / (long - short)


def main() -> None:
    if len(sys.argv) == 5 and sys.argv[1] == "--steps":
        _run_steps(sys.argv[2], sys.argv[3], int(sys.argv[4]))
        return
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--duration", type=float, default=3.0)
    parser.add_argument("--instructions", action="store_true", help="also count instructions (valgrind)")
    args = parser.parse_args()
    print(f"plane task, {args.duration} s at dt = 0.5 ms, controller 2 kHz, best of {args.repeat}")
    print(f"{'robot':<15} {'bare plant µs/step':>19} {'closed loop µs/step':>20} {'ratio':>6} "
          f"{'wall s':>7} {'real-time factor':>17}")
    for robot_name in ("puma560_3link", "arm5dof", "puma560"):
        runs = [closed_loop(robot_name, "smc", args.duration) for _ in range(args.repeat)]
        us, rtf, wall, robot, task = min(runs, key=lambda r: r[0])
        q0, _ = task.initial_state(robot)
        n_steps = int(round(args.duration / 0.5e-3))
        bare = min(bare_plant_us_per_step(robot, q0, n_steps, 0.5e-3) for _ in range(args.repeat))
        print(f"{robot_name:<15} {bare:>19.1f} {us:>20.1f} {us / bare:>6.2f} {wall:>7.3f} {rtf:>17.1f}")
    if args.instructions and shutil.which("valgrind"):
        print("\ninstructions per step (callgrind; independent of machine load):")
        for robot_name in ("puma560_3link", "arm5dof", "puma560"):
            bare = instructions_per_step("bare", robot_name)
            closed = instructions_per_step("closed", robot_name)
            print(f"  {robot_name:<15} bare {bare / 1e3:7.1f} k  closed {closed / 1e3:7.1f} k  "
                  f"ratio {closed / bare:5.2f}")
    print("\ncontroller cost on puma560_3link (closed loop µs/step):")
    for controller in ("smc", "fsmc1", "fsmc2"):
        us = min(closed_loop("puma560_3link", controller, args.duration)[0] for _ in range(args.repeat))
        print(f"  {controller:<8} {us:8.1f}")


if __name__ == "__main__":
    main()

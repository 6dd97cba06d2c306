"""Cost of the afhc controller with and without its adaptive fuzzy compensator (same process, side by side).

    python benchmarks/bench_afhc.py [--repeat 3] [--duration 2.0]

Prints, for ``afhc`` on the HF95 circle task (arm5dof, dt = 0.5 ms, controller at 2 kHz):
- µs per controller step, timed around ``controller.step`` alone (the fuzzy compensator evaluates and
  updates 4 of the 441 rules on each of the 5 axes: HF95 Prop. 2);
- µs per simulation step of the whole closed loop (plant RK4 + contact + controller + logging);
with and without the fuzzy term, and their differences. Best of ``--repeat`` runs (least disturbed by
other load on the machine).
"""

from __future__ import annotations

import argparse
import time

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty


def measure(fuzzy: bool, duration: float) -> tuple[float, float]:
    """(µs per controller step, µs per simulation step) of one run."""
    robot = load_robot("arm5dof")
    task = make_task("circle", duration=duration)
    uncertainty = make_uncertainty("none")
    ctrl = make_controller("afhc", robot, uncertainty, task=task, fuzzy=fuzzy)
    step = ctrl.step
    spent = [0.0, 0]

    def timed_step(*args):
        start = time.perf_counter()
        tau = step(*args)
        spent[0] += time.perf_counter() - start
        spent[1] += 1
        return tau

    ctrl.step = timed_step
    result = simulate(robot, task, ctrl, uncertainty, SimConfig())
    assert result.status == "ok", result.reason
    n_steps = result.metrics["simulated_time"] / 0.5e-3
    # the timing wrapper's own cost is in the closed-loop figure too; it is the same for both variants
    return spent[0] / spent[1] * 1e6, result.metrics["wall_time_s"] / n_steps * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--duration", type=float, default=2.0)
    args = parser.parse_args()
    best = {}
    for _ in range(args.repeat):
        for fuzzy in (True, False):  # interleaved, so both see the same machine load
            ctrl_us, sim_us = measure(fuzzy, args.duration)
            old = best.get(fuzzy, (float("inf"), float("inf")))
            best[fuzzy] = (min(old[0], ctrl_us), min(old[1], sim_us))
    print(f"afhc on circle/arm5dof, {args.duration} s simulated, best of {args.repeat}")
    print(f"{'':28}{'controller step [µs]':>22}{'simulation step [µs]':>22}")
    for fuzzy, label in ((True, "with fuzzy compensator"), (False, "without (fuzzy=false)")):
        print(f"{label:28}{best[fuzzy][0]:>22.1f}{best[fuzzy][1]:>22.1f}")
    print(f"{'difference':28}{best[True][0] - best[False][0]:>22.1f}{best[True][1] - best[False][1]:>22.1f}")


if __name__ == "__main__":
    main()

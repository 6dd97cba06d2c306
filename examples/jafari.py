"""Jafari et al.: fuzzy sliding mode hybrid impedance control (VSMRC) through free space, impact and friction.

The 6-DOF PUMA 560 starts 19 mm above a plane tilted 30° about y (μ = 0.2), approaches it under the
objective impedance M_d ë + C_d ė = F_d, hits it, then presses F_d = 10 N while drawing a 5 cm circle.
J's claims: a bounded impact at ≈ 0.29 s and chattering-free tracking, unlike a sign-based reaching law.
fsmhic with the fuzzy reaching law (J Table 1) against the sign law −E sgn(s_s) with the same E.
Model and choices: docs/tasks.md#tilted_plane, docs/controllers.md#fsmhic.

    python examples/jafari.py [--duration 20.0]
"""

import argparse
import os

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty


def main(duration: float = 20.0) -> dict:
    robot = load_robot("puma560")  # all six links, tool 0.10 m along z6
    task = make_task("tilted_plane")
    uncertainty = make_uncertainty("exact")  # J's exact-model case: the controller knows the plant
    sim = SimConfig(dt=1e-3, control_period=1e-3, duration=duration)  # J: 1 ms

    metrics = {}
    for reaching in ("fuzzy", "sign"):
        controller = make_controller("fsmhic", robot, uncertainty, task=task, control_period=sim.control_period,
                                     reaching=reaching)
        metrics[reaching] = simulate(robot, task, controller, uncertainty, sim).metrics

    print(f"J tilted plane, {duration:g} s, exact model")
    print(f"{'reaching':8} {'impact (s)':>10} {'peak f_n (N)':>12} {'force RMS after (N)':>20} "
          f"{'chattering after (N·m/s)':>25}")
    for reaching, m in metrics.items():
        print(f"{reaching:8} {m['impact_time']:10.3f} {m['impact_peak_force']:12.2f} "
              f"{m['force_error_rms_after_impact']:20.4f} {m['chattering_index_after_impact']:25.0f}")
    return metrics


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=float(os.environ.get("FSMC_EXAMPLE_DURATION", 20.0)),
                        help="simulated time, s (J: 20)")
    main(parser.parse_args().duration)

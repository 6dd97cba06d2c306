"""Hsu & Fu (ICRA 1995): adaptive fuzzy hybrid force/position control on an unknown surface.

A 5-DOF arm (PUMA links 1–5) draws a 5 cm circle on a horizontal surface whose stiffness (10 000 N/m,
told 5000) and position (5 mm closer than the controller believes) are unknown, pressing
f_d = 10(1 − e^(−t)) N. afhc estimates the stiffness and the surface on line and learns the rest with a
decentralized adaptive fuzzy compensator. HF95's claim: PD-like force error in the first 4 s period, then
driven towards zero; the virtual force error e_p converges fast. The same run without the fuzzy term is
the PD reference. Model and choices: docs/tasks.md#circle, docs/controllers.md#afhc.

    python examples/hsufu1995.py [--duration 12.0]
"""

import argparse
import os

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty


def main(duration: float = 12.0) -> dict:
    robot = load_robot("arm5dof")  # PUMA links 1–5, tool 0.15 m along z5, pointing down
    task = make_task("circle")  # k_e = 10 000 N/m (told 5000), surface 5 mm off
    uncertainty = make_uncertainty("mass30", seed=0)  # afhc uses no model terms: only kinematics matter
    sim = SimConfig(dt=0.5e-3, control_period=0.5e-3, duration=duration)  # RK4 0.5 ms, control 2 kHz

    metrics = {}
    for label, fuzzy in (("afhc", True), ("afhc, no fuzzy term", False)):
        controller = make_controller("afhc", robot, uncertainty, task=task, control_period=sim.control_period,
                                     fuzzy=fuzzy)
        metrics[label] = simulate(robot, task, controller, uncertainty, sim).metrics

    print(f"HF95 circle task, {duration:g} s (periods of {task.period:g} s)")
    for label, m in metrics.items():
        per_period = " / ".join(f"{v:.3f}" for v in m["force_rms_per_period"])
        print(f"{label:20}  force error RMS per period {per_period} N,  |e_p| < 1 N after "
              f"{m['ep_below_1N_after']:.3f} s,  k̂_e(end) = {m['ke_hat_final']:.0f} N/m")
    return metrics


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=float(os.environ.get("FSMC_EXAMPLE_DURATION", 12.0)),
                        help="simulated time, s (HF95: 12, three periods)")
    main(parser.parse_args().duration)

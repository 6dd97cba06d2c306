"""Hsu & Fu (ICRA 1996): following the contour of an object of unknown shape.

The 5-DOF arm follows an elliptic cylinder (truth 60 × 45 mm) of which the controller is told only a 50 mm
circle about its centre. The task builds a moving frame from the measured force, records the contact
points x_s = x_p − f/k̂_e, and replaces the virtual desired contour lap by lap with the recorded one
(repetitive contour correction). HF96's claim: the virtual contour of lap 2 lies on the real contour; the
force and position errors then fall. Controller afcf: PD on the sliding vector plus the adaptive fuzzy
compensator. Model and choices: docs/tasks.md#ellipse, docs/controllers.md#afcf.

    python examples/hsufu1996.py [--duration 12.0]
"""

import argparse
import os

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty


def main(duration: float = 12.0) -> dict:
    robot = load_robot("arm5dof")
    task = make_task("ellipse")  # truth 60 × 45 mm at (0.50, 0); k_e = 10 N/mm known
    uncertainty = make_uncertainty("mass30", seed=0)
    sim = SimConfig(dt=0.5e-3, control_period=0.5e-3, duration=duration)  # RK4 0.5 ms, control 2 kHz
    controller = make_controller("afcf", robot, uncertainty, task=task, control_period=sim.control_period)
    m = simulate(robot, task, controller, uncertainty, sim).metrics

    print(f"HF96 ellipse task, afcf, {duration:g} s (laps of {task.period:g} s)")
    print(f"{'lap':>3} {'contour RMS (mm)':>17} {'contour max (mm)':>17} {'force RMS (N)':>14}")
    for lap, (rms, peak, force) in enumerate(zip(m["contour_rms_per_lap"], m["contour_max_per_lap"],
                                                 m["force_rms_per_lap"], strict=False), start=1):
        print(f"{lap:3d} {rms * 1e3:17.3f} {peak * 1e3:17.3f} {force:14.3f}")
    print(f"time out of contact: {m['time_out_of_contact']:.3f} s")
    return m


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=float(os.environ.get("FSMC_EXAMPLE_DURATION", 12.0)),
                        help="simulated time, s (three laps: 12)")
    main(parser.parse_args().duration)

"""Marques & Sá da Costa (IFAC 1999): SMC vs one- and two-input fuzzy sliding mode force control.

The PUMA 560's first three links press 10 N on the plane x = 0.30 m while drawing a 5 cm circle, with the
link masses and inertias of the controller's model off by up to 30 %. M99's figure of merit is the force
SSE over the 3 s task sampled at 1 ms: published SMC 143.8, FSMC1 116.5, FSMC2 61.32 N².
The model, the laws and the reconstruction choices are in docs/tasks.md#plane and docs/controllers.md#smc.

    python examples/marques1999.py [--duration 3.0]
"""

import argparse
import os

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty

PUBLISHED_SSE = {"smc": 143.8, "fsmc1": 116.5, "fsmc2": 61.32}  # N², M99 §5


def main(duration: float = 3.0) -> dict:
    robot = load_robot("puma560_3link")  # the plant: true inertia, joint friction
    task = make_task("plane")  # 3 s: f_d 0 → 10 N → 0 (cycloidal), one 5 cm circle; a shorter run stops early
    uncertainty = make_uncertainty("mass30", seed=0)  # controller's links ×(1 + 0.3ε), ε drawn from seed 0
    # RK4 at 0.5 ms, controller at 2 kHz: the printed gains give K_d·T ≈ 1.1 here, 2.2 at 1 kHz
    # (past the zero-order-hold limit 2, docs/sampling.md#the-loop-figure).
    sim = SimConfig(dt=0.5e-3, control_period=0.5e-3, duration=duration)

    metrics = {}
    for name in ("smc", "fsmc1", "fsmc2"):  # M99's printed G, K, λ, φ for all three (gains: paper)
        controller = make_controller(name, robot, uncertainty, task=task, control_period=sim.control_period)
        result = simulate(robot, task, controller, uncertainty, sim)
        metrics[name] = result.metrics

    print(f"M99 plane task, {duration:g} s, mass30 seed 0")
    print(f"{'':6} {'force SSE (N²)':>15} {'published':>10} {'/ SMC':>6} {'force RMS (N)':>14} "
          f"{'chattering (N·m/s)':>19} {'HF torque RMS (N·m)':>20}")
    for name, m in metrics.items():
        ratio = m["force_sse"] / metrics["smc"]["force_sse"]
        print(f"{name:6} {m['force_sse']:15.2f} {PUBLISHED_SSE[name]:10.2f} {ratio:6.2f} "
              f"{m['force_error_rms']:14.3f} {m['chattering_index']:19.0f} {m['torque_hf_rms']:20.3f}")
    return metrics


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=float(os.environ.get("FSMC_EXAMPLE_DURATION", 3.0)),
                        help="simulated time, s (M99: 3; the task keeps its 3 s profile)")
    main(parser.parse_args().duration)

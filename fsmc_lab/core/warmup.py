"""Fill the kernel cache: one short fast-backend run per controller on a task it is written for.

Numba compiles per argument-type signature, not per branch: a run's calls carry exactly the loop's types,
so these runs compile every kernel of the plant (each surface), of every law and of every task reference
that has one. A kernel added to a controller or a task is warmed here without listing it. One more run
warms the fast plant on Pinocchio's dynamics (``sim.dynamics=pinocchio``, what ``reproduce`` of a run saved
before that option existed uses), and one batch of two draws the parallel run kernel of Monte Carlo draws.
"""

from __future__ import annotations

from collections.abc import Callable

#: (controller, task): every controller once, every task at least once.
CASES = (("fsmc2", "plane"), ("smc", "circle"), ("afhc", "circle"), ("afcf", "ellipse"), ("fsmc2", "ellipse"),
         ("fsmhic", "tilted_plane"), ("hybrid_pi", "plane"), ("impedance", "plane"))
#: The same loop with the fast plant on Pinocchio's aba (its kernels take other arguments).
PINOCCHIO_CASE = ("smc", "plane")
#: Two draws run as one batch (the parallel run kernel of Monte Carlo draws, :func:`fsmc_lab.core.sim.simulate_batch`).
BATCH_CASE = ("fsmc2", "plane")


def run_all(on_case: Callable[[int, int, str], None] | None = None) -> list[str]:
    """Run every case of :data:`CASES`; ``on_case(n, total, "controller on task")`` is called before the n-th
    (from 0), and with n = total at the end, for a progress display. Returns one line per case."""
    from fsmc_lab.core.controllers import make_controller
    from fsmc_lab.core.robots import load_robot
    from fsmc_lab.core.sim import SimConfig, simulate, simulate_batch
    from fsmc_lab.core.tasks import make_task
    from fsmc_lab.core.uncertainty import make_uncertainty

    done = []
    runs = [(c, t, "compiled") for c, t in CASES] + [(*PINOCCHIO_CASE, "pinocchio"), (*BATCH_CASE, "batch")]
    for n, (controller, task_name, dynamics) in enumerate(runs):
        if on_case is not None:
            suffix = {"pinocchio": " (Pinocchio's aba)", "batch": " (a batch of draws)"}.get(dynamics, "")
            on_case(n, len(runs), f"{controller} on {task_name}{suffix}")

        def parts(seed=0):
            task, uncertainty = make_task(task_name, duration=0.005), make_uncertainty("mass30", seed=seed)
            robot = load_robot(task.default_robot)
            return robot, task, make_controller(controller, robot, uncertainty, task=task), uncertainty

        if dynamics == "batch":
            result = simulate_batch([parts(0), parts(1)], SimConfig(backend="fast"))[0]
        else:
            result = simulate(*parts(), SimConfig(backend="fast", dynamics=dynamics))
        if result.info["backend"] != "fast":  # pragma: no cover
            raise RuntimeError("warmup: the fast backend did not run")
        done.append(f"{controller} on {task_name}: law {result.info['law_backend']}, "
                    f"reference {result.info['reference_backend']}, loop {result.info['loop_backend']}, "
                    f"dynamics {'compiled' if dynamics == 'batch' else dynamics}")
    if on_case is not None:
        on_case(len(runs), len(runs), "done")
    return done

"""Closed-loop simulation cost, fast and python backends, against a bare plant RK4 loop (same process).

    python benchmarks/bench_sim.py [--repeat 3] [--duration 1.0] [--instructions] [--cases CTRL/TASK ...]
                                   [--no-mujoco]

For each controller on its task (smc/fsmc1/fsmc2 plane, afhc circle, afcf ellipse, fsmhic tilted_plane, the
baselines hybrid_pi and impedance on plane; the task's default robot and dt) it prints microseconds per
simulation step of
- the bare plant loop: fixed-step RK4 with four ``pinocchio.aba`` calls per step and nothing else;
- the closed loop, ``fsmc_lab.simulate`` with ``sim.backend=python`` (the readable reference) and
  ``sim.backend=fast`` (compiled kernels; the law too where it has one — column ``law``);
and each one's ratio to the bare loop (the target of issue 12 is ≤ 2). Wall times are the best of
``--repeat`` runs (least disturbed by other load) and count the loop only (``metrics.wall_time_s``).
``--cases`` takes any controller/task pair (``fsmc2/ellipse``, ``smc/circle``, …) that the controller's
builder accepts on the task's default robot.

When ``mujoco`` is importable (the optional extra ``pip install -e ".[bench]"``), a last row ``mujoco / plane``
gives the cost of one ``mujoco.mj_step`` (called from Python, as a Python loop would) of
``benchmarks/models/puma3_contact.xml`` next to the bare loop of the plane task's arm, measured in the same
run: a problem of the same size, not the same numbers. Comparable: the arm (the three PUMA 560 links of
``puma560_3link`` with their masses, inertias, DH lengths and rotor inertia), the step (RK4, 0.5 ms), the
viscous joint friction, one contact of the tool on the plane x ≈ 0.30 m pressed with 10 N (constant joint
torques g(q0) + J(q0)ᵀ 10 N x̂, the contact active throughout the timed steps) and a contact stiffness near
the task's k_e = 1e4 N/m. Not comparable: MuJoCo's contact is a soft constraint solved by its Newton solver
(mass-normalized stiffness, solimp impedance), ours an explicit penalty spring; its Coulomb joint friction is
a dry-friction constraint (frictionloss), ours a smooth tanh law; and each of its RK4 stages runs the whole
pipeline (kinematics, mass matrix and factorization, collision, constraint solve) where the bare loop runs
one ``aba`` without contact or friction. The XML header lists every difference. ``--no-mujoco`` skips the row.

``--instructions`` also counts CPU instructions per step with valgrind's callgrind, which machine load does
not move: one valgrind process per case runs each loop at two lengths inside ``exec`` (collection is on only
there: ``--toggle-collect=builtin_exec``, one dump after each), and the difference divided by the extra steps
cancels the set-up (for the MuJoCo row: the model's load and its 0.1 s of settling into contact).
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

from fsmc_lab.core.controllers import CONTROLLERS, make_controller
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, rk4_step, simulate
from fsmc_lab.core.tasks import TASKS, make_task
from fsmc_lab.core.uncertainty import make_uncertainty

CASES = (("smc", "plane"), ("fsmc1", "plane"), ("fsmc2", "plane"), ("afhc", "circle"), ("afcf", "ellipse"),
         ("fsmhic", "tilted_plane"), ("hybrid_pi", "plane"), ("impedance", "plane"))
MODES = ("bare", "python", "fast")

#: The MuJoCo row: the plane task's arm pressing a tool sphere on a plane (see the file's header).
MUJOCO_MODEL = Path(__file__).resolve().parent / "models" / "puma3_contact.xml"
MUJOCO_CASE = ("mujoco", "plane")
MUJOCO_MODES = ("bare", "mujoco")
PRESS_FORCE = 10.0  # N along +x (into the plane): the plane task's held force
SETTLE_STEPS = 200  # 0.1 s at 0.5 ms, untimed: the sphere is pressed in before the timed steps


def _setup(controller: str, task_name: str, duration: float):
    task = make_task(task_name, duration=duration)
    robot, uncertainty = load_robot(task.default_robot), make_uncertainty("mass30")
    return robot, task, make_controller(controller, robot, uncertainty, task=task), uncertainty


def task_dt(task_name: str) -> float:
    return getattr(make_task(task_name), "dt", None) or 0.5e-3


def bare_plant_us_per_step(robot, q0: np.ndarray, n_steps: int, dt: float) -> float:
    """RK4 with four ``pinocchio.aba`` calls per step and nothing else (same ``rk4_step`` as the sim)."""
    model, data = robot.model, robot.data
    q, qd, tau = q0.copy(), np.zeros(robot.n), np.zeros(robot.n)

    def accel(t, q_now, qd_now):
        return pin.aba(model, data, q_now, qd_now, tau)

    start = time.perf_counter()
    for k in range(n_steps):
        q, qd = rk4_step(accel, k * dt, q, qd, accel(k * dt, q, qd), dt)
    return (time.perf_counter() - start) / n_steps * 1e6


def mujoco_pressing_arm(q0: np.ndarray, dt: float = 0.5e-3, settle_steps: int = SETTLE_STEPS,
                        joint_frictionloss: bool = True):
    """``(mujoco, model, data)`` of ``puma3_contact.xml`` started at rest at ``q0`` and pressing the plane:
    joint torques g(q0) + J(q0)ᵀ (PRESS_FORCE x̂) held in ``qfrc_applied``, then ``settle_steps`` steps.
    ``joint_frictionloss=False`` zeroes the dry joint friction (tests: then the contact takes the whole push)."""
    import mujoco

    model = mujoco.MjModel.from_xml_path(str(MUJOCO_MODEL))
    model.opt.timestep = dt
    if not joint_frictionloss:
        model.dof_frictionloss[:] = 0.0
    data = mujoco.MjData(model)
    data.qpos[:] = q0
    mujoco.mj_forward(model, data)  # at rest: qfrc_bias = g(q0)
    jac = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jac, None, model.site("tool").id)
    data.qfrc_applied[:] = data.qfrc_bias + jac.T @ np.array([PRESS_FORCE, 0.0, 0.0])
    for _ in range(settle_steps):
        mujoco.mj_step(model, data)
    return mujoco, model, data


def mujoco_us_per_step(q0: np.ndarray, n_steps: int, dt: float) -> float:
    """One ``mujoco.mj_step`` per step from Python (RK4 of the file's ``<option>``), the contact active."""
    mujoco, model, data = mujoco_pressing_arm(q0, dt)
    step = mujoco.mj_step
    start = time.perf_counter()
    for _ in range(n_steps):
        step(model, data)
    elapsed = time.perf_counter() - start
    if data.ncon != 1:
        raise RuntimeError(f"{MUJOCO_MODEL.name}: {data.ncon} contacts after the timed steps, expected 1")
    return elapsed / n_steps * 1e6


def mujoco_version() -> str | None:
    """MuJoCo's version, or None when it is not importable."""
    try:
        import mujoco
    except ImportError:
        return None
    return mujoco.__version__


def run_mode(mode: str, controller: str, task_name: str, duration: float) -> tuple[float, str]:
    """µs per step of one loop, and which law ran (``compiled`` / ``python``; ``-`` for the bare loop and
    MuJoCo). ``bare`` and ``mujoco`` use the task's robot and start pose only (``controller`` is not built)."""
    dt = task_dt(task_name)
    if mode in ("bare", "mujoco"):
        task = make_task(task_name, duration=duration)
        robot = load_robot(task.default_robot)
        q0, n_steps = task.initial_state(robot)[0], int(round(duration / dt))
        if mode == "mujoco":
            return mujoco_us_per_step(q0, n_steps, dt), "-"
        return bare_plant_us_per_step(robot, q0, n_steps, dt), "-"
    robot, task, ctrl, uncertainty = _setup(controller, task_name, duration)
    result = simulate(robot, task, ctrl, uncertainty, SimConfig(backend=mode))
    steps = result.metrics["simulated_time"] / result.info["dt"]
    return result.metrics["wall_time_s"] / steps * 1e6, result.info["law_backend"]


def _measure_in_valgrind(controller: str, task_name: str, short: int, long: int, modes=MODES) -> None:
    """Inside valgrind: every mode once untimed (imports, kernel cache: their ``exec`` calls dump too), then
    each at two lengths inside ``exec``: the last 2 × len(modes) dumps."""
    dt = task_dt(task_name)
    for mode in modes:
        run_mode(mode, controller, task_name, 20 * dt)
    for mode in modes:
        for n_steps in (short, long):
            exec("run_mode(mode, controller, task_name, n_steps * dt)",
                 {"run_mode": run_mode, "mode": mode, "controller": controller, "task_name": task_name,
                  "n_steps": n_steps, "dt": dt})


def instructions_per_step(controller: str, task_name: str, short: int = 100, long: int = 500,
                          modes=MODES) -> dict:
    with tempfile.TemporaryDirectory(prefix="fsmc-bench-") as folder:
        out = Path(folder) / "callgrind.out"
        subprocess.run(["valgrind", "--tool=callgrind", "--collect-atstart=no", "--toggle-collect=builtin_exec",
                        "--dump-after=builtin_exec", f"--callgrind-out-file={out}", sys.executable, __file__,
                        "--in-valgrind", controller, task_name, str(short), str(long), ",".join(modes)],
                       capture_output=True, text=True, check=True)
        dumps = sorted(Path(folder).glob("callgrind.out.*"), key=lambda p: int(p.suffix[1:]))
        totals = [int(re.search(r"^totals: (\d+)", p.read_text(), re.M).group(1)) for p in dumps[-2 * len(modes):]]
    return {mode: (totals[2 * i + 1] - totals[2 * i]) / (long - short) for i, mode in enumerate(modes)}


def parse_cases(values: list[str] | None) -> list[tuple[str, str]]:
    """``CTRL/TASK`` strings → pairs, each built once (a builder refuses a robot it cannot run on: afhc
    needs the 5-DOF arm of circle and ellipse). ValueError names the bad value and what is allowed."""
    if not values:
        return list(CASES)
    cases = []
    for value in values:
        controller, _, task_name = value.partition("/")
        if controller not in CONTROLLERS or task_name not in TASKS:
            raise ValueError(f"--cases {value!r}: expected CONTROLLER/TASK with CONTROLLER one of "
                             f"{', '.join(CONTROLLERS)} and TASK one of {', '.join(TASKS)}")
        try:
            _setup(controller, task_name, 0.01)
        except ValueError as exc:
            raise ValueError(f"--cases {value!r}: {exc}") from None
        cases.append((controller, task_name))
    return cases


def _exit_2(message: str) -> None:
    print(message, file=sys.stderr)
    raise SystemExit(2)


def main() -> None:
    if len(sys.argv) == 7 and sys.argv[1] == "--in-valgrind":
        _measure_in_valgrind(sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]), sys.argv[6].split(","))
        return
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--duration", type=float, default=1.0, help="simulated time per run, s")
    parser.add_argument("--instructions", action="store_true", help="also count instructions (valgrind)")
    parser.add_argument("--cases", nargs="*", help="controller/task pairs, e.g. smc/plane (default: all)")
    parser.add_argument("--no-mujoco", action="store_true", help="skip the MuJoCo row")
    args = parser.parse_args()
    for name in ("repeat", "duration"):
        if not getattr(args, name) > 0:
            _exit_2(f"error: --{name} {getattr(args, name)}: must be > 0")
    try:
        cases = parse_cases(args.cases)
    except ValueError as exc:
        _exit_2(f"error: {exc}")
    mujoco = None if args.no_mujoco else mujoco_version()
    run_mode("fast", "fsmc2", "plane", 0.005)  # load the kernel cache outside the timings
    print(f"{args.duration} s per run, best of {args.repeat}; µs per step (ratio to the bare plant RK4 loop)")
    header = f"{'controller / task':<22} {'law':<9} {'bare':>7} {'python':>15} {'fast':>15}"
    print(header)
    for controller, task_name in cases:
        best = {}
        for mode in MODES:
            runs = [run_mode(mode, controller, task_name, args.duration) for _ in range(args.repeat)]
            best[mode] = min(runs)
        bare = best["bare"][0]
        cells = "".join(f" {best[m][0]:>7.1f} ({best[m][0] / bare:4.2f})" for m in ("python", "fast"))
        print(f"{controller + ' / ' + task_name:<22} {best['fast'][1]:<9} {bare:>7.1f}{cells}", flush=True)
    if mujoco:
        print(f"\nMuJoCo {mujoco}, {MUJOCO_MODEL.name} (RK4, one sphere-plane contact; µs per mj_step, ratio to the "
              "bare loop):")
        print(f"{'':<22} {'':<9} {'bare':>7} {'mujoco':>15}")
        best = {mode: min(run_mode(mode, *MUJOCO_CASE, args.duration)[0] for _ in range(args.repeat))
                for mode in MUJOCO_MODES}
        print(f"{'mujoco / ' + MUJOCO_CASE[1]:<22} {'-':<9} {best['bare']:>7.1f} {best['mujoco']:>7.1f} "
              f"({best['mujoco'] / best['bare']:4.2f})", flush=True)
    elif not args.no_mujoco:
        print("\nMuJoCo row skipped: mujoco is not importable (pip install -e \".[bench]\")")
    if args.instructions and shutil.which("valgrind"):
        print("\nthousand instructions per step (callgrind; ratio to the bare loop):")
        print(f"{'controller / task':<22} {'bare':>7} {'python':>15} {'fast':>15}")
        for controller, task_name in cases:
            counts = instructions_per_step(controller, task_name)
            bare = counts["bare"]
            cells = "".join(f" {counts[m] / 1e3:>7.1f} ({counts[m] / bare:4.2f})" for m in ("python", "fast"))
            print(f"{controller + ' / ' + task_name:<22} {bare / 1e3:>7.1f}{cells}", flush=True)
        if mujoco:
            counts = instructions_per_step(*MUJOCO_CASE, modes=MUJOCO_MODES)
            print(f"{'':<22} {'bare':>7} {'mujoco':>15}")
            print(f"{'mujoco / ' + MUJOCO_CASE[1]:<22} {counts['bare'] / 1e3:>7.1f} {counts['mujoco'] / 1e3:>7.1f} "
                  f"({counts['mujoco'] / counts['bare']:4.2f})", flush=True)


if __name__ == "__main__":
    main()

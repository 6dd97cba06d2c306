"""Closed-loop simulation cost, every backend, against four bare ``aba`` calls and a bare plant RK4 loop.

    python benchmarks/bench_sim.py [--repeat 5] [--duration 2.0] [--instructions] [--cases CTRL/TASK ...]
                                   [--no-mujoco]

For each controller on its task (smc/fsmc1/fsmc2 plane, afhc circle, afcf ellipse, fsmhic tilted_plane, the
baselines hybrid_pi and impedance on plane; the task's default robot and dt) it prints CPU microseconds per
simulation step (``time.process_time``) of
- ``aba4``: four ``pinocchio.aba`` calls per step in a tight Python loop and nothing else, the closest to four
  bare C++ ``aba`` calls that Python can time (each call still pays the binding's argument conversion);
- ``bare``: the bare plant loop, fixed-step RK4 with four ``pinocchio.aba`` calls per step and nothing else;
- the whole ``fsmc_lab.simulate`` call (set-up, loop, logging, metrics) with ``sim.backend=python`` (the
  readable reference), ``sim.backend=fast sim.dynamics=pinocchio`` (column ``before``: the plant's kernels
  with Pinocchio's Jacobian and ``aba`` called from Python at every RK4 stage, as the fast backend ran before
  ``kernels/dynamics.py``) and ``sim.backend=fast`` (column ``fast``: the whole RK4 step in one compiled call;
  the law too where it has one — column ``law``).
The modes run interleaved — every round runs every case in every mode, in one process — and the table gives
the median over ``--repeat`` rounds of the CPU time per step and of each round's ratios to ``aba4`` and to
``bare`` (ratios measured side by side, so slow drifts of the machine's load cancel).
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
cancels the set-up (for the MuJoCo row: the model's load and its 0.1 s of settling into contact): the cost
of one more step, where the CPU times above include the set-up and the metrics of a run.
"""

from __future__ import annotations

import argparse
import re
import shutil
import statistics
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
MODES = ("aba4", "bare", "python", "before", "fast")
#: simulate()'s settings per closed-loop mode.
SIM_MODES = {"python": {"backend": "python"}, "before": {"backend": "fast", "dynamics": "pinocchio"},
             "fast": {"backend": "fast", "dynamics": "compiled"}}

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
    """CPU µs per step of RK4 with four ``pinocchio.aba`` calls per step and nothing else (same ``rk4_step``
    as the sim)."""
    model, data = robot.model, robot.data
    q, qd, tau = q0.copy(), np.zeros(robot.n), np.zeros(robot.n)

    def accel(t, q_now, qd_now):
        return pin.aba(model, data, q_now, qd_now, tau)

    start = time.process_time()
    for k in range(n_steps):
        q, qd = rk4_step(accel, k * dt, q, qd, accel(k * dt, q, qd), dt)
    return (time.process_time() - start) / n_steps * 1e6


def four_aba_us_per_step(robot, q0: np.ndarray, n_steps: int) -> float:
    """CPU µs per step of four ``pinocchio.aba`` calls on one state, in a tight loop: no integration, no
    allocation besides the result Pinocchio returns."""
    model, data, aba = robot.model, robot.data, pin.aba
    q, qd, tau = q0.copy(), np.full(robot.n, 0.1), np.zeros(robot.n)
    start = time.process_time()
    for _ in range(n_steps):
        aba(model, data, q, qd, tau)
        aba(model, data, q, qd, tau)
        aba(model, data, q, qd, tau)
        aba(model, data, q, qd, tau)
    return (time.process_time() - start) / n_steps * 1e6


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
    """CPU µs per step of one loop, and which law ran (``compiled`` / ``python``; ``-`` for the bare loops and
    MuJoCo). ``aba4``, ``bare`` and ``mujoco`` use the task's robot and start pose only (``controller`` is not
    built); the closed-loop modes time the whole ``simulate`` call."""
    dt = task_dt(task_name)
    if mode in ("aba4", "bare", "mujoco"):
        task = make_task(task_name, duration=duration)
        robot = load_robot(task.default_robot)
        q0, n_steps = task.initial_state(robot)[0], int(round(duration / dt))
        if mode == "mujoco":
            return mujoco_us_per_step(q0, n_steps, dt), "-"
        if mode == "aba4":
            return four_aba_us_per_step(robot, q0, n_steps), "-"
        return bare_plant_us_per_step(robot, q0, n_steps, dt), "-"
    robot, task, ctrl, uncertainty = _setup(controller, task_name, duration)
    start = time.process_time()
    result = simulate(robot, task, ctrl, uncertainty, SimConfig(**SIM_MODES[mode]))
    elapsed = time.process_time() - start
    steps = result.metrics["simulated_time"] / result.info["dt"]
    return elapsed / steps * 1e6, result.info["law_backend"]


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
    parser.add_argument("--repeat", type=int, default=5, help="interleaved rounds")
    parser.add_argument("--duration", type=float, default=2.0, help="simulated time per run, s")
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
    for controller, task_name in cases:  # load the kernel caches (and every lazy import) outside the timings
        for mode in MODES:
            run_mode(mode, controller, task_name, 0.005)
    per_step = {case: {mode: [] for mode in MODES} for case in cases}
    law = {}
    for _ in range(args.repeat):
        for case in cases:
            for mode in MODES:
                value, law_backend = run_mode(mode, *case, args.duration)
                per_step[case][mode].append(value)
                if mode == "fast":
                    law[case] = law_backend
    print(f"{args.duration} s per run, {args.repeat} interleaved rounds; CPU µs per step, median over rounds "
          "(median of the per-round ratios to aba4 | to bare)")
    print(f"{'controller / task':<22} {'law':<9} {'aba4':>6} {'bare':>6} {'python':>20} {'before':>20} {'fast':>20} "
          f"{'fast/before':>11}")
    for case in cases:
        runs = per_step[case]

        def cell(mode, runs=runs):
            ratio_aba = statistics.median(m / a for m, a in zip(runs[mode], runs["aba4"], strict=True))
            ratio_bare = statistics.median(m / b for m, b in zip(runs[mode], runs["bare"], strict=True))
            return f" {statistics.median(runs[mode]):>6.1f} ({ratio_aba:4.2f} | {ratio_bare:4.2f})"

        gain = statistics.median(f / b for f, b in zip(runs["fast"], runs["before"], strict=True))
        print(f"{case[0] + ' / ' + case[1]:<22} {law[case]:<9} {statistics.median(runs['aba4']):>6.1f} "
              f"{statistics.median(runs['bare']):>6.1f}" + "".join(cell(m) for m in ("python", "before", "fast"))
              + f" {gain:>11.2f}", flush=True)
    if mujoco:
        print(f"\nMuJoCo {mujoco}, {MUJOCO_MODEL.name} (RK4, one sphere-plane contact; µs per mj_step, ratio to the "
              "bare loop):")
        print(f"{'':<22} {'':<9} {'bare':>7} {'mujoco':>15}")
        best = {mode: statistics.median(run_mode(mode, *MUJOCO_CASE, args.duration)[0] for _ in range(args.repeat))
                for mode in MUJOCO_MODES}
        print(f"{'mujoco / ' + MUJOCO_CASE[1]:<22} {'-':<9} {best['bare']:>7.1f} {best['mujoco']:>7.1f} "
              f"({best['mujoco'] / best['bare']:4.2f})", flush=True)
    elif not args.no_mujoco:
        print("\nMuJoCo row skipped: mujoco is not importable (pip install -e \".[bench]\")")
    if args.instructions and shutil.which("valgrind"):
        print("\nthousand instructions per step (callgrind; ratio to aba4 | to bare):")
        print(f"{'controller / task':<22} {'aba4':>7} {'bare':>7} {'python':>21} {'before':>21} {'fast':>21}")
        for controller, task_name in cases:
            counts = instructions_per_step(controller, task_name)
            aba4, bare = counts["aba4"], counts["bare"]
            cells = "".join(f" {counts[m] / 1e3:>7.1f} ({counts[m] / aba4:4.2f} | {counts[m] / bare:4.2f})"
                            for m in ("python", "before", "fast"))
            print(f"{controller + ' / ' + task_name:<22} {aba4 / 1e3:>7.1f} {bare / 1e3:>7.1f}{cells}", flush=True)
        if mujoco:
            counts = instructions_per_step(*MUJOCO_CASE, modes=MUJOCO_MODES)
            print(f"{'':<22} {'bare':>7} {'mujoco':>15}")
            print(f"{'mujoco / ' + MUJOCO_CASE[1]:<22} {counts['bare'] / 1e3:>7.1f} {counts['mujoco'] / 1e3:>7.1f} "
                  f"({counts['mujoco'] / counts['bare']:4.2f})", flush=True)


if __name__ == "__main__":
    main()

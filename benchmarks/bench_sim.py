"""Closed-loop simulation cost, every backend, against four bare ``aba`` calls, a bare plant RK4 loop and MuJoCo.

    python benchmarks/bench_sim.py [--repeat 5] [--duration 2.0] [--cases CTRL/TASK ...] [--no-mujoco]
                                   [--instructions | --instructions-only] [--callgrind-steps 400]

For each controller on its task (smc/fsmc1/fsmc2 plane, afhc circle, afcf ellipse, fsmhic tilted_plane, the
baselines hybrid_pi and impedance on plane; the task's default robot and dt) it prints CPU microseconds per
simulation step (``time.process_time``) of
- ``aba4``: four ``pinocchio.aba`` calls per step in a tight Python loop and nothing else, the closest to four
  bare C++ ``aba`` calls that Python can time (each call still pays the binding's argument conversion);
- ``bare``: the bare plant loop, fixed-step RK4 with four ``pinocchio.aba`` calls per step and nothing else;
- the whole ``fsmc_lab.simulate`` call (set-up, loop, logging, metrics) with ``sim.backend=python`` (the
  readable reference), ``sim.backend=fast sim.dynamics=pinocchio`` (column ``fast_pin``: the plant's kernels
  with Pinocchio's ``aba`` called from Python at every RK4 stage), ``sim.loop=python`` (column ``fast_steps``:
  the loop in Python, each RK4 step and each sample one compiled call) and ``sim.backend=fast`` (column
  ``fast``: the default, whatever ``simulate`` compiles; column ``loop`` says whether the whole loop ran
  compiled).
The modes run interleaved — every round runs every case in every mode, in one process — and the table gives
the median over ``--repeat`` rounds of the CPU time per step and of each round's ratios to ``aba4`` and to
``bare`` (ratios measured side by side, so slow drifts of the machine's load cancel).
``--cases`` takes any controller/task pair (``fsmc2/ellipse``, ``smc/circle``, …) that the controller's
builder accepts on the task's default robot.

MuJoCo row. When ``mujoco`` is importable (the optional extra: ``pip install -e ".[bench]"``), every round
also runs ``mujoco / plane``: CPU time of one ``mujoco.mj_step`` (called from Python, as a Python loop would)
of ``benchmarks/models/puma3_contact.xml``, whose ``<option>`` selects RK4 (``mjINT_RK4``, 0.5 ms), with its
one contact active, next to ``aba4`` and ``bare`` of the plane task's arm in the same round; the closed-loop
cases on that arm get a column ``fast/mujoco`` (median of the per-round ratios). A problem of the same size,
not the same numbers. Comparable: the arm (the three PUMA 560 links of ``puma560_3link`` with their masses,
inertias, DH lengths and rotor inertia; ``tests/test_benchmarks.py`` checks kinematics, M(q) and g(q) against
Pinocchio's), the step, the viscous joint friction, one contact of the tool on the plane x ≈ 0.30 m pressed
with 10 N (constant joint torques g(q0) + J(q0)ᵀ 10 N x̂, the contact active throughout the timed steps) and a
contact stiffness near the task's k_e = 1e4 N/m. Not comparable: MuJoCo's contact is a soft constraint solved
by its Newton solver, ours an explicit penalty spring; its Coulomb joint friction is a dry-friction constraint
(frictionloss), ours a smooth tanh law; each of its RK4 stages runs the whole pipeline (kinematics, mass
matrix and factorization, collision, constraint solve); and the closed loop has a controller, which MuJoCo's
step has not. The XML header lists every difference. ``--no-mujoco`` skips the row.

Instructions. ``--instructions`` (after the CPU table) or ``--instructions-only`` counts CPU instructions per
step with valgrind's callgrind, which machine load does not move. One valgrind process per case runs every
mode once untimed and uncounted (imports, kernel loads, first calls), then each mode at two lengths, N/2 and N
steps (``--callgrind-steps N``), each inside ``sys.call_tracing``: collection is on only there
(``--collect-atstart=no --toggle-collect=sys_call_tracing``) and a dump follows each
(``--dump-after=sys_call_tracing``). Instructions per step = (count of N steps − count of N/2) / (N/2): what
does not grow with the run — building the task, robot and controller, simulate()'s set-up, the MuJoCo model's
load and its 0.1 s of settling into contact — cancels; what grows with it (the loop, the logging, the metrics
over the series) is kept. Under valgrind the CPU looks older to LLVM (valgrind hides some of the host's
features), so numba would miss its cache and compile every kernel inside valgrind (tens of minutes). Before
the counts the harness therefore asks valgrind which CPU name and features it shows, and runs
``fsmc-lab warmup`` natively for that CPU (``NUMBA_CPU_NAME``/``NUMBA_CPU_FEATURES``) into a cache of its own
beside the kernel cache (``…/numba-callgrind``; a few seconds once warm); the valgrind processes use that
cache, so they only load kernels. The counted machine code is thus compiled for that CPU, not the host's.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as the CLI: one BLAS thread, before numpy's import

import argparse
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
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
MODES = ("aba4", "bare", "python", "fast_pin", "fast_steps", "fast")
#: simulate()'s settings per closed-loop mode.
SIM_MODES = {"python": {"backend": "python"}, "fast_pin": {"backend": "fast", "dynamics": "pinocchio"},
             "fast_steps": {"backend": "fast", "dynamics": "compiled", "loop": "python"},
             "fast": {"backend": "fast", "dynamics": "compiled"}}

#: The MuJoCo row: the plane task's arm pressing a tool sphere on a plane (see the file's header).
MUJOCO_MODEL = Path(__file__).resolve().parent / "models" / "puma3_contact.xml"
MUJOCO_CASE = ("mujoco", "plane")
MUJOCO_MODES = ("aba4", "bare", "mujoco")
MUJOCO_ROBOT = "puma560_3link"  # the arm of the XML; cases on it get the fast/mujoco column
PRESS_FORCE = 10.0  # N along +x (into the plane): the plane task's held force
SETTLE_STEPS = 200  # 0.1 s at 0.5 ms, untimed: the sphere is pressed in before the timed steps

#: Count only inside ``sys.call_tracing`` (which nothing else calls), one dump after each call.
CALLGRIND_FLAGS = ("--tool=callgrind", "--collect-atstart=no", "--toggle-collect=sys_call_tracing",
                   "--dump-after=sys_call_tracing")
#: Printed under valgrind: the CPU name and features LLVM (so numba) sees there.
_CPU_PROBE = ("import llvmlite.binding as ll; "
              "print(ll.get_host_cpu_name()); print(ll.get_host_cpu_features().flatten())")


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
    """CPU µs per ``mujoco.mj_step`` from Python (RK4, the file's ``<option>``), the contact active."""
    mujoco, model, data = mujoco_pressing_arm(q0, dt)
    if model.opt.integrator != mujoco.mjtIntegrator.mjINT_RK4:
        raise RuntimeError(f"{MUJOCO_MODEL.name}: integrator {model.opt.integrator}, expected mjINT_RK4")
    step = mujoco.mj_step
    start = time.process_time()
    for _ in range(n_steps):
        step(model, data)
    elapsed = time.process_time() - start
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
    return elapsed / steps * 1e6, result.info["loop_backend"]


# --- instruction counts (callgrind) ---------------------------------------------------------------------

def callgrind_lengths(n_steps: int) -> tuple[int, int]:
    """The two run lengths counted per mode: N/2 and N steps (N even, ≥ 2)."""
    if n_steps < 2 or n_steps % 2:
        raise ValueError(f"--callgrind-steps {n_steps}: must be an even number ≥ 2")
    return n_steps // 2, n_steps


def per_step_counts(totals: Sequence[int], modes: Sequence[str], short: int, long: int) -> dict[str, float]:
    """Instructions per step of each mode from its two dumps (``totals``: short then long run, mode by mode):
    (count(long) − count(short)) / (long − short), so the cost that does not grow with the run cancels."""
    if len(totals) != 2 * len(modes):
        raise ValueError(f"{len(totals)} callgrind dumps for {len(modes)} modes, expected {2 * len(modes)}")
    if not 0 < short < long:
        raise ValueError(f"run lengths {short} and {long}: expected 0 < short < long")
    return {mode: (totals[2 * i + 1] - totals[2 * i]) / (long - short) for i, mode in enumerate(modes)}


def callgrind_totals(folder: Path, stem: str = "callgrind.out") -> list[int]:
    """The ``totals:`` line of every numbered dump ``stem.N`` in ``folder``, in dump order (the file without a
    number is the rest of the process, after the last dump)."""
    dumps = [p for p in folder.glob(f"{stem}.*") if p.suffix[1:].isdigit()]
    totals = []
    for path in sorted(dumps, key=lambda p: int(p.suffix[1:])):
        found = re.search(r"^totals: (\d+)", path.read_text(), re.M)
        if found is None:
            raise ValueError(f"{path}: no 'totals:' line")
        totals.append(int(found.group(1)))
    return totals


def _measure_in_valgrind(controller: str, task_name: str, short: int, long: int, modes: Sequence[str]) -> None:
    """Inside valgrind: every mode once uncounted (imports, kernel loads, first calls), then each at the two
    lengths inside ``sys.call_tracing`` (counted, one dump after each)."""
    dt = task_dt(task_name)
    for mode in modes:
        run_mode(mode, controller, task_name, 20 * dt)
    for mode in modes:
        for n_steps in (short, long):
            sys.call_tracing(run_mode, (mode, controller, task_name, n_steps * dt))


def valgrind_numba_env(valgrind: str) -> tuple[dict[str, str], str, float]:
    """The environment of the valgrind processes (numba targets the CPU valgrind shows, with a kernel cache of
    its own, warmed natively here by ``fsmc-lab warmup``), that CPU's name, and the warm-up's wall seconds."""
    probe = subprocess.run([valgrind, "--tool=none", "-q", sys.executable, "-c", _CPU_PROBE], capture_output=True,
                           text=True, check=True, stdin=subprocess.DEVNULL)
    cpu_name, features = probe.stdout.split()[-2:]
    from fsmc_lab.kernels import cache_dir  # numba's import: only when counting

    env = dict(os.environ, NUMBA_CPU_NAME=cpu_name, NUMBA_CPU_FEATURES=features,
               NUMBA_CACHE_DIR=str(cache_dir().with_name(cache_dir().name + "-callgrind")),
               OPENBLAS_NUM_THREADS="1", PYTHONHASHSEED="0")
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "fsmc_lab.cli", "warmup"], env=env, check=True, capture_output=True,
                   stdin=subprocess.DEVNULL)
    return env, cpu_name, time.perf_counter() - start


def instructions_per_step(controller: str, task_name: str, n_steps: int, env: dict[str, str], valgrind: str,
                          modes: Sequence[str] = MODES) -> dict[str, float]:
    """Instructions per step of every mode of one case, from one valgrind process (see the module's doc)."""
    short, long = callgrind_lengths(n_steps)
    with tempfile.TemporaryDirectory(prefix="fsmc-bench-") as folder:
        out = Path(folder) / "callgrind.out"
        done = subprocess.run([valgrind, *CALLGRIND_FLAGS, f"--callgrind-out-file={out}", sys.executable, __file__,
                               "--in-valgrind",
                               controller, task_name, str(short), str(long), ",".join(modes)],
                              capture_output=True, text=True, env=env, stdin=subprocess.DEVNULL)
        if done.returncode:
            raise RuntimeError(f"valgrind on {controller}/{task_name} exited {done.returncode}:\n{done.stderr[-2000:]}")
        return per_step_counts(callgrind_totals(Path(folder)), modes, short, long)


# --- command line ---------------------------------------------------------------------------------------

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


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=5, help="interleaved rounds of the CPU timings (default 5)")
    parser.add_argument("--duration", type=float, default=2.0,
                        help="simulated time per timed run, s (default 2.0)")
    parser.add_argument("--cases", nargs="*", metavar="CTRL/TASK",
                        help="controller/task pairs, e.g. smc/plane fsmc2/ellipse (default: the 8 listed above)")
    parser.add_argument("--no-mujoco", action="store_true", help="skip the MuJoCo row")
    parser.add_argument("--instructions", action="store_true",
                        help="after the CPU table, count instructions per step with callgrind (needs valgrind)")
    parser.add_argument("--instructions-only", action="store_true",
                        help="only the callgrind counts, no CPU timings")
    parser.add_argument("--callgrind-steps", type=int, default=400, metavar="N",
                        help="steps of the longer counted run (the shorter has N/2; even, default 400: 0.2 s "
                             "at 0.5 ms, ≈ 1–2.5 min of valgrind per case)")
    parser.add_argument("--in-valgrind", nargs=5, metavar=("CTRL", "TASK", "SHORT", "LONG", "MODES"),
                        help="internal: what the harness runs inside valgrind for one case")
    return parser


def _print_cpu_table(cases, repeat: float, duration: float, mujoco: str | None) -> None:
    all_cases = list(cases) + ([MUJOCO_CASE] if mujoco else [])
    modes_of = {case: MUJOCO_MODES if case == MUJOCO_CASE else MODES for case in all_cases}
    for case in all_cases:  # load the kernel caches (and every lazy import) outside the timings
        for mode in modes_of[case]:
            run_mode(mode, *case, 0.005)
    per_step = {case: {mode: [] for mode in modes_of[case]} for case in all_cases}
    law = {}
    for _ in range(repeat):
        for case in all_cases:
            for mode in modes_of[case]:
                value, law_backend = run_mode(mode, *case, duration)
                per_step[case][mode].append(value)
                if mode == "fast":
                    law[case] = law_backend

    def ratio(a, b):
        return statistics.median(x / y for x, y in zip(a, b, strict=True))

    def cell(runs, mode):
        return (f" {statistics.median(runs[mode]):>6.1f} ({ratio(runs[mode], runs['aba4']):5.2f} | "
                f"{ratio(runs[mode], runs['bare']):5.2f})")

    print(f"{duration} s per run, {repeat} interleaved rounds; CPU µs per step, median over rounds "
          "(median of the per-round ratios to aba4 | to bare)")
    print(f"{'controller / task':<22} {'loop':<9} {'aba4':>6} {'bare':>6} {'python':>22} {'fast_pin':>22} "
          f"{'fast_steps':>22} {'fast':>22} {'fast/fast_pin':>13} {'fast/fast_steps':>15}"
          + (f" {'fast/mujoco':>11}" if mujoco else ""))
    for case in cases:
        runs = per_step[case]
        line = (f"{case[0] + ' / ' + case[1]:<22} {law[case]:<9} {statistics.median(runs['aba4']):>6.1f} "
                f"{statistics.median(runs['bare']):>6.1f}"
                + "".join(cell(runs, m) for m in ("python", "fast_pin", "fast_steps", "fast"))
                + f" {ratio(runs['fast'], runs['fast_pin']):>13.2f} {ratio(runs['fast'], runs['fast_steps']):>15.2f}")
        if mujoco and _on_mujoco_arm(case):
            line += f" {ratio(runs['fast'], per_step[MUJOCO_CASE]['mujoco']):>11.2f}"
        print(line, flush=True)
    if mujoco:
        runs = per_step[MUJOCO_CASE]
        print(f"\nMuJoCo {mujoco}, one mj_step of {MUJOCO_MODEL.name} (RK4, one contact), the plane task's arm:")
        print(f"{'':<32} {'aba4':>6} {'bare':>6} {'mujoco':>22}")
        print(f"{'mujoco / plane':<32} {statistics.median(runs['aba4']):>6.1f} "
              f"{statistics.median(runs['bare']):>6.1f}{cell(runs, 'mujoco')}", flush=True)


def _on_mujoco_arm(case: tuple[str, str]) -> bool:
    """Whether a case runs the arm and step of the MuJoCo model (its fast/mujoco ratio means something)."""
    return make_task(case[1]).default_robot == MUJOCO_ROBOT and task_dt(case[1]) == task_dt(MUJOCO_CASE[1])


def _print_instruction_table(cases, n_steps: int, mujoco: str | None, valgrind: str) -> None:
    env, cpu_name, warm = valgrind_numba_env(valgrind)
    short, long = callgrind_lengths(n_steps)
    print(f"\nthousand instructions per step (callgrind: runs of {long} and {short} steps, the difference per step; "
          f"kernels compiled for valgrind's CPU {cpu_name}, cache {env['NUMBA_CACHE_DIR']} warmed in {warm:.1f} s; "
          "ratio to aba4 | to bare; valgrind's wall seconds per case)", flush=True)

    def cell(counts, mode):
        value = counts[mode]
        return f" {value / 1e3:>8.1f} ({value / counts['aba4']:5.2f} | {value / counts['bare']:5.2f})"

    def counted(case, modes):
        start = time.perf_counter()
        counts = instructions_per_step(*case, n_steps, env, valgrind, modes)
        return counts, time.perf_counter() - start

    if mujoco:  # first: the closed-loop rows on its arm get their ratio to it
        on_mujoco, mujoco_seconds = counted(MUJOCO_CASE, MUJOCO_MODES)
    print(f"{'controller / task':<22} {'aba4':>7} {'bare':>7} {'python':>24} {'fast_pin':>24} {'fast_steps':>24} "
          f"{'fast':>24} {'s':>4}" + (f" {'fast/mujoco':>11}" if mujoco else ""), flush=True)
    for case in cases:
        counts, seconds = counted(case, MODES)
        line = (f"{case[0] + ' / ' + case[1]:<22} {counts['aba4'] / 1e3:>7.1f} {counts['bare'] / 1e3:>7.1f}"
                + "".join(cell(counts, m) for m in ("python", "fast_pin", "fast_steps", "fast")) + f" {seconds:>4.0f}")
        if mujoco and _on_mujoco_arm(case):
            line += f" {counts['fast'] / on_mujoco['mujoco']:>11.2f}"
        print(line, flush=True)
    if mujoco:
        print(f"\nMuJoCo {mujoco}, one mj_step of {MUJOCO_MODEL.name} (RK4, one contact), the plane task's arm:")
        print(f"{'':<22} {'aba4':>7} {'bare':>7} {'mujoco':>24} {'s':>4}")
        print(f"{'mujoco / plane':<22} {on_mujoco['aba4'] / 1e3:>7.1f} {on_mujoco['bare'] / 1e3:>7.1f}"
              f"{cell(on_mujoco, 'mujoco')} {mujoco_seconds:>4.0f}", flush=True)


def main() -> None:
    args = _parser().parse_args()
    if args.in_valgrind:
        controller, task_name, short, long, modes = args.in_valgrind
        _measure_in_valgrind(controller, task_name, int(short), int(long), modes.split(","))
        return
    for name in ("repeat", "duration"):
        if not getattr(args, name) > 0:
            _exit_2(f"error: --{name} {getattr(args, name)}: must be > 0")
    try:
        callgrind_lengths(args.callgrind_steps)
        cases = parse_cases(args.cases)
    except ValueError as exc:
        _exit_2(f"error: {exc}")
    counting = args.instructions or args.instructions_only
    valgrind = shutil.which("valgrind")
    if counting and valgrind is None:
        flag = "--instructions-only" if args.instructions_only else "--instructions"
        _exit_2(f"error: {flag}: valgrind is not on PATH (callgrind counts the instructions)")
    mujoco = None if args.no_mujoco else mujoco_version()
    if not args.no_mujoco and mujoco is None:
        print("MuJoCo row skipped: mujoco is not importable (pip install -e \".[bench]\")")
    if not args.instructions_only:
        _print_cpu_table(cases, args.repeat, args.duration, mujoco)
    if counting:
        _print_instruction_table(cases, args.callgrind_steps, mujoco, valgrind)


if __name__ == "__main__":
    main()

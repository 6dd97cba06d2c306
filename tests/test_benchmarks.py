"""benchmarks/bench_sim.py: its --cases, its instructions-per-step arithmetic and callgrind's counting window,
and the MuJoCo model of its `mujoco` row (benchmarks/models/).

The MuJoCo tests need the optional extra ``bench`` (``pip install -e ".[bench]"``) and are skipped without it.
They check that ``puma3_contact.xml`` is the plane task's arm (kinematics, mass matrix, gravity, armature and
viscous friction against the Pinocchio model) and that its one contact carries the load it is pressed with.
"""

from __future__ import annotations

import importlib.util
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.robots.puma560 import PUMA560_LINKS
from fsmc_lab.core.tasks import make_task

REPO = Path(__file__).resolve().parents[1]
BENCH_SIM = REPO / "benchmarks" / "bench_sim.py"


def _load_bench_sim():
    spec = importlib.util.spec_from_file_location("bench_sim", BENCH_SIM)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


bench_sim = _load_bench_sim()


@pytest.fixture(scope="module")
def plane_arm():
    robot = load_robot("puma560_3link")
    q0, _ = make_task("plane").initial_state(robot)
    return robot, q0


def _normal_force(mujoco, model, data) -> float:
    force = np.zeros(6)
    mujoco.mj_contactForce(model, data, 0, force)
    return float(force[0])


def _mujoco_mass_matrix(mujoco, model, data) -> np.ndarray:
    """M(q) column by column with mj_mulM (its signature is the same in every MuJoCo 3 release)."""
    columns = []
    for j in range(model.nv):
        unit, out = np.zeros(model.nv), np.zeros(model.nv)
        unit[j] = 1.0
        mujoco.mj_mulM(model, data, out, unit)
        columns.append(out)
    return np.column_stack(columns)


def test_cases_accept_every_controller_task_pair_the_builders_accept():
    assert bench_sim.parse_cases(["fsmc2/ellipse", "smc/circle", "hybrid_pi/tilted_plane"]) == [
        ("fsmc2", "ellipse"), ("smc", "circle"), ("hybrid_pi", "tilted_plane")]
    assert bench_sim.parse_cases(None) == list(bench_sim.CASES)
    with pytest.raises(ValueError, match=r"'smc'.*CONTROLLER one of smc, .*TASK one of plane"):
        bench_sim.parse_cases(["smc"])
    with pytest.raises(ValueError, match=r"'smc/cube'"):
        bench_sim.parse_cases(["smc/cube"])
    with pytest.raises(ValueError, match=r"'afhc/plane'.*arm5dof"):  # the builder's own refusal
        bench_sim.parse_cases(["afhc/plane"])


def test_instructions_per_step_is_the_difference_of_two_lengths_per_extra_step(tmp_path):
    """Two dumps per mode (N/2 then N steps): a fixed cost F cancels, the cost per step c is what remains."""
    assert bench_sim.callgrind_lengths(400) == (200, 400)
    for bad in (0, 1, 401):
        with pytest.raises(ValueError, match=rf"--callgrind-steps {bad}: must be an even number"):
            bench_sim.callgrind_lengths(bad)
    fixed, per_step = {"bare": 9_000_000, "fast": 31_000_000}, {"bare": 148_000, "fast": 141_500}
    totals = [fixed[m] + n * per_step[m] for m in ("bare", "fast") for n in (200, 400)]
    assert bench_sim.per_step_counts(totals, ("bare", "fast"), 200, 400) == per_step
    with pytest.raises(ValueError, match="3 callgrind dumps for 2 modes, expected 4"):
        bench_sim.per_step_counts(totals[:3], ("bare", "fast"), 200, 400)
    # the dumps are read in their numeric order (.10 after .9); the file without a number is not a dump
    for number, total in [(1, 5), (2, 7), (9, 11), (10, 13)]:
        (tmp_path / f"callgrind.out.{number}").write_text(f"# callgrind format\nevents: Ir\ntotals: {total}\n")
    (tmp_path / "callgrind.out").write_text("events: Ir\ntotals: 999\n")
    assert bench_sim.callgrind_totals(tmp_path) == [5, 7, 11, 13]


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("valgrind") is None, reason="needs valgrind")
def test_callgrind_counts_only_inside_call_tracing_and_in_proportion_to_the_work(tmp_path):
    """The harness's flags on a loop of n = 1000, 2000, 3000 iterations, each in sys.call_tracing, with an exec
    inside (libraries exec at import and at class creation: it must not split or stop the count): three dumps,
    the two increments equal (so the count is linear in the work and the fixed part cancels)."""
    script = tmp_path / "loop.py"
    script.write_text("import sys\n\ndef loop(n):\n    s = 0\n    for i in range(n):\n        s = (s + i) & 1023\n"
                      "    exec('x = 1')\n    return s\n\nfor n in (1000, 2000, 3000):\n"
                      "    sys.call_tracing(loop, (n,))\n")
    subprocess.run(["valgrind", "-q", *bench_sim.CALLGRIND_FLAGS, f"--callgrind-out-file={tmp_path / 'callgrind.out'}",
                    sys.executable, str(script)], check=True, capture_output=True, timeout=300,
                   stdin=subprocess.DEVNULL)
    first, second, third = bench_sim.callgrind_totals(tmp_path)
    per_iteration = (second - first) / 1000
    assert 50 < per_iteration < 5000  # a few bytecodes of CPython's loop
    assert (third - second) / 1000 == pytest.approx(per_iteration, rel=0.01)
    assert first > 1000 * per_iteration  # the call's own fixed cost (the exec) is counted, then cancels


@pytest.mark.slow
def test_bad_cases_is_one_error_line_and_exit_2():
    done = subprocess.run([sys.executable, str(BENCH_SIM), "--cases", "afhc/plane"], capture_output=True,
                          text=True, timeout=300, stdin=subprocess.DEVNULL)
    assert done.returncode == 2
    assert done.stdout == ""
    assert done.stderr.strip().splitlines() == [
        "error: --cases 'afhc/plane': afhc runs on the 5-DOF tool-axis task (arm5dof), not puma560_3link"]


def test_mjcf_is_the_plane_tasks_arm(plane_arm):
    mujoco = pytest.importorskip("mujoco")
    robot, q0 = plane_arm
    model = mujoco.MjModel.from_xml_path(str(bench_sim.MUJOCO_MODEL))
    data = mujoco.MjData(model)
    assert (model.nq, model.nv, model.ngeom, model.opt.integrator, model.opt.timestep) == (
        3, 3, 2, mujoco.mjtIntegrator.mjINT_RK4, 0.0005)
    # rotor inertia Jm G² and viscous friction B G², link side, as the plant (Robot.friction_torque)
    gear = np.array([abs(link.gear_ratio) for link in PUMA560_LINKS[:3]])
    np.testing.assert_allclose(model.dof_armature, robot.model.armature, rtol=1e-12)
    np.testing.assert_allclose(model.dof_damping, [link.viscous for link in PUMA560_LINKS[:3]] * gear**2,
                               rtol=1e-12)
    # Pinocchio given the XML's one change of inertia (link 3's Iyy 0.0125 → 0.020 kg m², see the XML header)
    same = robot.model.copy()
    link3 = same.inertias[3]
    inertia = link3.inertia.copy()
    assert inertia[1, 1] == pytest.approx(0.0125)
    inertia[1, 1] = 0.020
    same.inertias[3] = pin.Inertia(link3.mass, link3.lever, inertia)
    same_data = same.createData()
    rng = np.random.default_rng(12)
    for q in [q0, *rng.uniform(-np.pi, np.pi, (3, 3))]:
        data.qpos[:], data.qvel[:] = q, 0.0
        mujoco.mj_forward(model, data)
        np.testing.assert_allclose(data.site_xpos[0], robot.tool_pose(q)[0], atol=1e-12)
        mass = _mujoco_mass_matrix(mujoco, model, data)
        upper = pin.crba(same, same_data, q)
        np.testing.assert_allclose(mass, np.triu(upper) + np.triu(upper, 1).T, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(data.qfrc_bias, robot.gravity(q), rtol=1e-9, atol=1e-9)
        # against the plant itself, the change is a few thousandths of a kg m² (of 0.7 to 3.9 on the diagonal)
        assert np.abs(mass - robot.mass_matrix(q)).max() < 0.0075 + 1e-12
    # at q0 the tool sphere (centred on the tool point) just touches the plane x = 0.31 m
    data.qpos[:] = q0
    mujoco.mj_forward(model, data)
    sphere, surface = model.geom("tool"), model.geom("surface")
    assert data.geom_xpos[sphere.id] == pytest.approx(robot.tool_pose(q0)[0], abs=1e-12)
    assert data.geom_xpos[sphere.id][0] + sphere.size[0] == pytest.approx(surface.pos[0], abs=1e-9)


def test_contact_carries_the_push_when_the_joints_have_no_dry_friction(plane_arm):
    """Joint torques g(q0) + Jᵀ(10 N x̂): at rest the contact's normal force balances the 10 N, and the depth it
    takes is that of a spring near the plane task's k_e = 1e4 N/m (1 mm at 10 N)."""
    pytest.importorskip("mujoco")
    _, q0 = plane_arm
    mujoco, model, data = bench_sim.mujoco_pressing_arm(q0, settle_steps=1000, joint_frictionloss=False)
    assert data.ncon == 1
    assert np.abs(data.qvel).max() < 5e-3  # settled (the constant torques let it drift slowly along the plane)
    normal = _normal_force(mujoco, model, data)
    assert normal == pytest.approx(bench_sim.PRESS_FORCE, rel=0.02)
    depth = -data.contact.dist[0]
    assert 0.5e-3 < depth < 1.2e-3
    assert 0.8e4 < normal / depth < 2e4


def test_benchmark_steps_keep_one_pressed_contact(plane_arm):
    """As the benchmark times it (dry joint friction on): the contact stays on every step and takes a growing
    share of the push as the joints creep, never more than the push."""
    pytest.importorskip("mujoco")
    _, q0 = plane_arm
    mujoco, model, data = bench_sim.mujoco_pressing_arm(q0)
    settled = _normal_force(mujoco, model, data)
    assert 0.1 < settled < bench_sim.PRESS_FORCE
    contacts = []
    for _ in range(2000):
        mujoco.mj_step(model, data)
        contacts.append(data.ncon)
    assert set(contacts) == {1}
    later = _normal_force(mujoco, model, data)
    assert settled < later < 1.05 * bench_sim.PRESS_FORCE
    assert bench_sim.mujoco_us_per_step(q0, 50, 0.5e-3) > 0

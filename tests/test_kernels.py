"""The compiled kernels (fsmc_lab/kernels, ``sim.backend=fast``) against their readable Python references.

Bit for bit where the kernel does the reference's scalar arithmetic in the same order (joint friction, the
actuator clip, the RK4 stage arithmetic, the switching laws and fuzzy systems); to a few ulps where numpy
hands the reference's small vector products to BLAS/LAPACK, which fuse multiply-adds and reorder sums
(contact's dot products, J_pᵀF, J q̇, the task-frame rotations, the solve of J a = b) or where numba's
``hypot`` differs from CPython's in the last bit (the ellipse). Whole runs: those ulps stay ulps in runs that
do not chatter, so the force and torque series agree to ≤ 1e-9 relative to their largest value.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fsmc_lab.core.contact import ContactModel, EllipticCylinder, Plane
from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.controllers.sliding_mode import (
    FSMC1_DEFAULT,
    FSMC2_DEFAULT,
    FuzzyLaw1,
    FuzzyLaw2,
    SaturationLaw,
    resolve_table,
)
from fsmc_lab.core.fuzzy import FuzzySystem1, FuzzySystem2
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import Plant, SimConfig, rk4_step, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty

kc = pytest.importorskip("fsmc_lab.kernels.contact")
from fsmc_lab.core import plant as core_plant  # noqa: E402
from fsmc_lab.kernels import friction as kf  # noqa: E402
from fsmc_lab.kernels import laws as kl  # noqa: E402
from fsmc_lab.kernels import plant as kp  # noqa: E402, F401
from fsmc_lab.kernels import task_space as kts  # noqa: E402


def test_joint_friction_kernel_equals_robot_friction_torque_bit_for_bit():
    rng = np.random.default_rng(0)
    for name in ("puma560_3link", "puma560"):
        robot = load_robot(name)
        coefficients = core_plant.pack_friction(robot)
        for _ in range(200):
            qd = rng.normal(0.0, 0.05, robot.n) * rng.choice([1e-3, 1.0, 30.0])
            out = np.empty(robot.n)
            kf.joint_friction(coefficients, qd, out)
            assert np.array_equal(out, robot.friction_torque(qd))


def test_joint_friction_kernel_with_exact_sign_and_unmodelled_friction():
    robot = load_robot("puma560_3link", coulomb_smoothing=0.0)
    qd = np.array([0.2, 0.0, -0.3])
    out = np.empty(3)
    kf.joint_friction(core_plant.pack_friction(robot), qd, out)
    assert np.array_equal(out, robot.friction_torque(qd))
    nominal = robot.perturbed(np.ones(3), friction_modelled=False)
    kf.joint_friction(core_plant.pack_friction(nominal), qd, out)
    assert np.array_equal(out, np.zeros(3))


def _contact_pair(contact, p, v):
    expected_force, f_n, depth, n1 = contact.force(p, v)
    packed = core_plant.pack_surface(contact)
    n1_k, force_k = np.empty(3), np.empty(3)
    f_n_k, depth_k = kc.contact_force(packed, p, v, n1_k, force_k)
    return (expected_force, f_n, depth, n1), (force_k, f_n_k, depth_k, n1_k)


@pytest.mark.parametrize("surface", [Plane((0.3, 0.0, 0.0), (1.0, 0.0, 0.0)),
                                     Plane.rotated_about_y((0.5, 0.1, 0.2), math.radians(20.0))],
                         ids=["plane", "tilted_plane"])
def test_plane_contact_kernel_equals_contact_model(surface):
    rng = np.random.default_rng(2)
    contact = ContactModel(surface, 1e4, damping=30.0, friction_coefficient=0.3, friction_smoothing=1e-3)
    in_contact = 0
    for _ in range(300):
        p = surface.point + rng.normal(0.0, 2e-3, 3)
        v = rng.normal(0.0, 0.05, 3)
        (force, f_n, depth, n1), (force_k, f_n_k, depth_k, n1_k) = _contact_pair(contact, p, v)
        # δ = n1·p − n1·p₀ cancels: its rounding is absolute, ulps of n1·p (~0.5 m)
        assert depth_k == pytest.approx(depth, rel=0, abs=1e-15)
        assert np.array_equal(n1_k, n1)
        assert f_n_k == pytest.approx(f_n, rel=1e-12, abs=1e4 * 1e-15)
        if force is None:
            assert f_n_k == 0.0 and not force_k.any()
        else:
            in_contact += 1
            np.testing.assert_allclose(force_k, force, rtol=1e-12, atol=1e-11)
    assert 50 < in_contact < 250  # both branches exercised


def test_ellipse_closest_point_kernel_equals_reference_inside_and_outside():
    rng = np.random.default_rng(3)
    for a, b in ((0.08, 0.05), (0.05, 0.08), (0.1, 0.1)):
        surface = EllipticCylinder((0.0, 0.0), (a, b), (-1.0, 1.0))
        for _ in range(500):
            u, v = rng.uniform(-2.0 * a, 2.0 * a), rng.uniform(-2.0 * b, 2.0 * b)
            expected = surface._closest_point_local(u, v)
            got = kc.ellipse_closest_point(a, b, u, v)
            np.testing.assert_allclose(got, expected, rtol=0, atol=1e-15 * max(a, b))


def test_contour_distances_on_the_kernel_equal_the_python_metric():
    # The ellipse's metrics take every recorded contact point's distance to the contour from the kernel in a
    # compiled loop: the same floats inside the ellipse (the same operations, no contraction, one libm in the
    # process); outside, the root's bracket takes libm's hypot (Python's is correctly rounded), and both roots
    # stop within 2e-16 relative of the true one, so the closest points agree to ≈ 4e-16 e_0: 1e-15 max(a, b).
    from fsmc_lab.core.tasks.references_compiled import CompiledContourDistance

    rng = np.random.default_rng(5)
    for (a, b), angle in (((0.06, 0.045), 0.0), ((0.055, 0.05), 0.3), ((0.05, 0.08), -1.0), ((0.1, 0.1), 0.2)):
        surface = EllipticCylinder((0.5, 0.01), (a, b), (0.0, 1.0), angle_rad=angle)
        theta, radius = rng.uniform(0.0, 2 * math.pi, 3000), 1.0 + rng.normal(0.0, 0.02, 3000)
        rot = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
        local = np.c_[a * radius * np.cos(theta), b * radius * np.sin(theta)]
        points = surface.center + local @ rot.T
        far = surface.center + rng.uniform(-3 * a, 3 * a, (500, 2))
        got, expected = CompiledContourDistance(surface)(points), surface.distance_to_contour(points)
        inside = radius < 1.0
        assert np.array_equal(got[inside], expected[inside])
        assert np.abs(got - expected).max() <= 1e-15 * max(a, b)
        got, expected = CompiledContourDistance(surface)(far[::2]), surface.distance_to_contour(far[::2])  # a strided view
        assert np.abs(got - expected).max() <= 1e-15 * max(a, b) and expected.max() > a


def test_elliptic_cylinder_contact_kernel_equals_contact_model():
    rng = np.random.default_rng(4)
    surface = EllipticCylinder((0.55, 0.1), (0.08, 0.05), (0.0, 0.3), angle_rad=0.4)
    contact = ContactModel(surface, 5e3, damping=10.0, friction_coefficient=0.2)
    in_contact = 0
    for _ in range(400):
        theta = rng.uniform(0.0, 2 * math.pi)
        radius = 1.0 + rng.normal(0.0, 0.05)
        local = np.array([0.08 * radius * math.cos(theta), 0.05 * radius * math.sin(theta)])
        rot = np.array([[math.cos(0.4), -math.sin(0.4)], [math.sin(0.4), math.cos(0.4)]])
        p = np.array([*(surface.center + rot @ local), rng.uniform(-0.05, 0.35)])
        v = rng.normal(0.0, 0.05, 3)
        (force, f_n, depth, n1), (force_k, f_n_k, depth_k, n1_k) = _contact_pair(contact, p, v)
        assert depth_k == pytest.approx(depth, rel=1e-12, abs=1e-16)
        np.testing.assert_allclose(n1_k, n1, rtol=0, atol=1e-14)
        assert f_n_k == pytest.approx(f_n, rel=1e-10, abs=1e-11)
        if force is not None:
            in_contact += 1
            np.testing.assert_allclose(force_k, force, rtol=1e-10, atol=1e-11)
    assert in_contact > 50


def test_rk4_stage_kernel_is_the_reference_rk4_step_bit_for_bit():
    """The same stage accelerations in: the same stage states and the same new state out."""
    rng = np.random.default_rng(5)
    n, dt = 6, 0.5e-3
    work = np.zeros((kp.ROWS, n))
    for _ in range(50):
        q, qd = rng.normal(size=n), rng.normal(size=n)
        accelerations = [rng.normal(0.0, 100.0, n) for _ in range(4)]
        seen = []

        def accel(t, q_now, qd_now, stages=iter(accelerations[1:]), seen=seen):
            seen.append((q_now.copy(), qd_now.copy()))
            return next(stages)

        q_ref, qd_ref = rk4_step(accel, 0.0, q, qd, accelerations[0], dt)
        work[kp.Q], work[kp.QD] = q, qd
        for stage in range(4):
            speed = kp.rk4_stage(work, accelerations[stage], stage, dt)
            if stage < 3:
                assert np.array_equal(work[kp.Q_STAGE], seen[stage][0])
                assert np.array_equal(work[kp.QD_STAGE], seen[stage][1])
        assert np.array_equal(work[kp.Q], q_ref) and np.array_equal(work[kp.QD], qd_ref)
        assert speed == np.abs(qd_ref).max()
    work[kp.QD, 0] = np.nan
    assert math.isnan(kp.rk4_stage(work, np.zeros(n), 3, dt))


@pytest.mark.parametrize("dynamics", ["compiled", "pinocchio"])
@pytest.mark.parametrize(("robot_name", "task_name"), [("puma560_3link", "plane"), ("puma560", "tilted_plane")])
def test_fast_plant_step_equals_plant_with_rk4_step(robot_name, task_name, dynamics):
    """One RK4 step in contact, with friction and a torque disturbance, from perturbed start states; the
    compiled dynamics (kernels/dynamics.py) and Pinocchio's aba within the same tolerance."""
    rng = np.random.default_rng(6)
    robot = load_robot(robot_name)
    task = make_task(task_name)
    uncertainty = make_uncertainty("mass30", disturbance_amplitude=2.0)
    q0, _ = task.initial_state(robot)
    reference, fast = Plant(robot, task.contact_model(), uncertainty), \
        core_plant.FastPlant(robot, task.contact_model(), uncertainty, dynamics)
    dt = 0.5e-3
    for _ in range(20):
        q, qd = q0 + rng.normal(0.0, 2e-3, robot.n), rng.normal(0.0, 0.05, robot.n)
        tau = rng.normal(0.0, 10.0, robot.n)
        t = rng.uniform(0.0, 1.0)
        reference.contact(q, qd)
        f_n = reference.normal_force
        reference.held_torque = tau
        q_ref, qd_ref = rk4_step(reference.acceleration_held, t, q, qd,
                                 reference.acceleration_after_contact(t, q, qd, tau), dt)
        fast.set_state(q, qd)
        assert fast.normal_force == pytest.approx(f_n, rel=1e-12, abs=1e-11)
        q_new, qd_new, speed = fast.advance(t, tau, dt)
        np.testing.assert_allclose(q_new, q_ref, rtol=1e-14, atol=1e-15)
        np.testing.assert_allclose(qd_new, qd_ref, rtol=1e-11, atol=1e-12)
        assert speed == pytest.approx(np.abs(qd_ref).max(), rel=1e-11)


unit = st.floats(-3.0, 3.0, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(e=unit, ed=unit, lam=st.floats(1.0, 100.0), phi=st.floats(1e-3, 1.0))
def test_switching_kernels_equal_the_python_laws_bit_for_bit(e, ed, lam, phi):
    e, ed = e * phi / lam, ed * phi  # around the boundary layer
    assert kl.saturation_switching(e, ed, lam, phi) == SaturationLaw()(e, ed, lam, phi)
    law1 = FuzzyLaw1(FSMC1_DEFAULT["cores"], FSMC1_DEFAULT["outputs"])
    outputs = np.asarray(FSMC1_DEFAULT["outputs"])
    assert kl.fuzzy1_switching(law1.system.partition.cores, outputs, e, ed, lam, phi) == law1(e, ed, lam, phi)
    table = resolve_table(FSMC2_DEFAULT["table"], FSMC2_DEFAULT["output_sets"])
    law2 = FuzzyLaw2(FSMC2_DEFAULT["cores_sp"], FSMC2_DEFAULT["cores_d"], table, 1.3)
    assert kl.fuzzy2_switching(law2.system.partition_x.cores, law2.system.partition_y.cores, law2.system.table,
                               1.3, e, ed, lam, phi) == law2(e, ed, lam, phi)


@settings(max_examples=200, deadline=None)
@given(x=st.floats(-3.0, 3.0), y=st.floats(-1.0, 3.0),
       cores=st.lists(st.floats(-2.0, 2.0), min_size=2, max_size=9, unique=True))
def test_fuzzy_kernels_equal_fuzzy_systems_bit_for_bit(x, y, cores):
    cores = np.sort(np.asarray(cores))
    if np.any(np.diff(cores) <= 1e-9):
        return
    outputs = np.cos(3.0 * cores)
    assert kl.fuzzy1(cores, outputs, x) == FuzzySystem1(cores, outputs)(x)
    table = np.outer(np.arange(1.0, 4.0), outputs)
    cores_y = np.array([0.0, 0.5, 2.0])
    assert kl.fuzzy2(cores, cores_y, table, x, y) == FuzzySystem2(cores, cores_y, table)(x, y)


def test_solve_kernel_equals_numpy_solve():
    rng = np.random.default_rng(7)
    for _ in range(100):
        jac, rhs = rng.normal(size=(3, 3)), rng.normal(size=3)
        out = np.empty(3)
        kts.solve_small(jac, rhs, out)
        np.testing.assert_allclose(out, np.linalg.solve(jac, rhs), rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("name", ["smc", "fsmc1", "fsmc2", "fsmc2_literal"])
def test_compiled_sliding_mode_step_equals_controller_step(name):
    rng = np.random.default_rng(8)
    robot, task, uncertainty = load_robot("puma560_3link"), make_task("plane"), make_uncertainty("mass30")
    reference = make_controller(name, robot, uncertainty, task=task)
    compiled_controller = make_controller(name, robot, uncertainty, task=task)
    step = compiled_controller.compiled_step()
    assert step is not None
    ref = task.new_reference(uncertainty)
    q0, _ = task.initial_state(robot)
    for _ in range(50):
        t = rng.uniform(0.0, 3.0)
        task.update_reference(ref, t)
        q, qd = q0 + rng.normal(0.0, 1e-3, 3), rng.normal(0.0, 0.05, 3)
        force = np.array([rng.uniform(0.0, 15.0), *rng.normal(0.0, 0.5, 2)])
        expected = reference.step(t, q, qd, force, ref)
        got = step(t, q, qd, force, ref)
        np.testing.assert_allclose(got, expected, rtol=1e-11, atol=1e-11 * np.abs(expected).max())
        np.testing.assert_allclose(compiled_controller.signals, reference.signals, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(compiled_controller.task.e, reference.task.e, rtol=1e-12, atol=1e-17)


def test_compiled_law_is_none_for_controllers_without_kernel():
    uncertainty = make_uncertainty("mass30")
    # a switching law the kernel does not know: the Python law
    custom = make_controller("smc", load_robot("puma560_3link"), uncertainty, task=make_task("plane"))
    custom.law = lambda e, ed, lam, phi: -math.tanh((ed + lam * e) / phi)
    assert custom.compiled_step() is None
    # orientation axes (5-DOF task vector) have one now
    assert make_controller("smc", load_robot("arm5dof"), uncertainty, task=make_task("plane")).compiled_step()

    class Subclass(type(custom)):
        pass

    subclass = make_controller("smc", load_robot("puma560_3link"), uncertainty, task=make_task("plane"))
    subclass.__class__ = Subclass  # a subclass may change the law: it runs in Python
    assert subclass.compiled_step() is None


def test_unknown_backend_is_refused():
    robot, task, uncertainty = load_robot("puma560_3link"), make_task("plane", duration=0.01), \
        make_uncertainty("none")
    with pytest.raises(ValueError, match="sim.backend must be 'fast' or 'python', got 'gpu'"):
        simulate(robot, task, make_controller("smc", robot, uncertainty), uncertainty, SimConfig(backend="gpu"))


def _run(controller: str, task_name: str, backend: str, duration: float):
    task = make_task(task_name, duration=duration)
    robot, uncertainty = load_robot(task.default_robot), make_uncertainty("mass30")
    ctrl = make_controller(controller, robot, uncertainty, task=task)
    return simulate(robot, task, ctrl, uncertainty, SimConfig(backend=backend))


def _force_and_torque(result) -> dict:
    table = result.timeseries
    return {c: table[c].to_numpy() for c in table.columns if c == "f_n" or c.startswith("tau_")}


@pytest.mark.slow
@pytest.mark.parametrize(("controller", "task_name", "duration", "law"), [
    ("smc", "plane", 0.3, "compiled"), ("fsmc1", "plane", 0.3, "compiled"), ("fsmc2", "plane", 0.3, "compiled"),
    ("afhc", "circle", 0.3, "compiled"), ("fsmhic", "tilted_plane", 0.3, "compiled")])
def test_fast_backend_run_equals_python_backend_run(controller, task_name, duration, law):
    """Force and torque series within 1e-9 of their largest value: none of these runs chatters (the
    sampling figure K_d T is below the zero-order-hold limit), so the ulps of the BLAS-ordered products do
    not grow."""
    python, fast = _run(controller, task_name, "python", duration), _run(controller, task_name, "fast", duration)
    assert python.status == fast.status == "ok"
    assert fast.info["backend"] == "fast" and fast.info["law_backend"] == law
    assert fast.info["dynamics"] == "compiled"
    assert python.info["backend"] == "python"
    reference, got = _force_and_torque(python), _force_and_torque(fast)
    assert reference.keys() == got.keys() and len(reference["f_n"]) > 100
    assert reference["f_n"].max() > 1.0  # in contact
    for column, values in reference.items():
        scale = np.abs(values).max()
        assert np.abs(got[column] - values).max() <= 1e-9 * scale, column


@pytest.mark.slow
def test_fast_backend_is_deterministic_bit_for_bit():
    first, second = _run("fsmc2", "plane", "fast", 0.2), _run("fsmc2", "plane", "fast", 0.2)
    assert first.timeseries.equals(second.timeseries)


def test_kernel_cache_lives_in_the_user_cache_directory(monkeypatch, tmp_path):
    from fsmc_lab.kernels import cache_dir

    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert cache_dir() == tmp_path / "fsmc-lab" / "numba"
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "elsewhere"))
    assert cache_dir() == tmp_path / "elsewhere"


#: A kernel module of its own (numba caches functions defined in files), called once in a fresh process.
CACHED_KERNEL = """
import numpy as np
from numba import njit

@njit(cache=True)
def weighted_sum(x, w):
    total = 0.0
    for i in range(x.shape[0]):
        total += w[i] * x[i]
    return total
"""

CACHE_PROBE = r"""
import json, sys
sys.path.insert(0, sys.argv[1])
import numpy as np
import fsmc_lab.kernels  # noqa: F401  (its loading rules, before the first kernel)
import probe_kernel
value = probe_kernel.weighted_sum(np.arange(4.0), np.full(4, 0.5))
print(json.dumps({"value": value, "hits": sum(probe_kernel.weighted_sum.stats.cache_hits.values()),
                  "registries": "numba.np.arraymath" in sys.modules, "scipy.linalg": "scipy.linalg" in sys.modules}))
"""


def test_a_cached_kernel_loads_without_the_registries_and_a_compilation_still_installs_them(tmp_path):
    import json
    import os
    import subprocess
    import sys

    (tmp_path / "probe_kernel.py").write_text(CACHED_KERNEL)
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}

    def probe() -> dict:
        done = subprocess.run([sys.executable, "-c", CACHE_PROBE, str(tmp_path)], env=env, capture_output=True,
                              text=True, timeout=120)
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout.strip().splitlines()[-1])

    compiled, loaded = probe(), probe()
    # A cache miss compiles: numba's implementation registries are installed, with SciPy's BLAS left out.
    assert compiled == {"value": 3.0, "hits": 0, "registries": True, "scipy.linalg": False}
    # A cache hit rebuilds the machine code alone: the same value, no registries imported.
    assert loaded == {"value": 3.0, "hits": 1, "registries": False, "scipy.linalg": False}


def test_warmup_command_compiles_the_kernels_and_names_the_cache():
    from typer.testing import CliRunner

    from fsmc_lab.cli.commands import app

    result = CliRunner().invoke(app, ["warmup"])
    assert result.exit_code == 0, result.output
    assert "kernels ready" in result.output and "cache: " in result.output
    assert "fsmc2 on plane: law compiled" in result.output
    assert "bytecode written" in result.output


def test_warmup_writes_the_packages_bytecode_even_where_python_would_not(monkeypatch):
    import importlib.util
    import sys

    from fsmc_lab.experiment import compose_cache
    from fsmc_lab.experiment import warmup as cli

    monkeypatch.setattr(sys, "dont_write_bytecode", True)  # as PYTHONDONTWRITEBYTECODE=1
    assert cli.write_bytecode()
    for module in (cli, compose_cache):
        cached = Path(importlib.util.cache_from_source(module.__file__))
        assert cached.is_file() and cached.stat().st_mtime >= Path(module.__file__).stat().st_mtime


def test_run_provenance_names_the_blas_kernel():
    from fsmc_lab.store.runs import blas_kernel

    blas = blas_kernel()
    assert set(blas) == {"internal_api", "version", "architecture", "num_threads"}
    assert blas["internal_api"]  # e.g. openblas

"""The dynamics kernels (fsmc_lab/kernels/dynamics.py) against Pinocchio, their model source and oracle.

Tolerance: ≤ 1e-12 relative to the largest entry of Pinocchio's result. Both sides evaluate the same
recursions in double precision in a different order of operations (Pinocchio's Eigen code fuses and
vectorizes; the kernels are scalar loops), so they differ by rounding only: a few ulps per operation along
chains of at most six joints, amplified for ABA by the condition of M(q) (≈ 1e2–1e3 for the PUMA with its
rotor inertia). The measured worst case is ≈ 1e-15; 1e-12 leaves three decades of margin for other CPUs
and Pinocchio builds and still fails any modelling difference (a missing armature, gravity term or bias
acceleration changes the result at the 1e-4 level or more).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from fsmc_lab.core.plant import pack_model
from fsmc_lab.core.robots import load_robot

kd = pytest.importorskip("fsmc_lab.kernels.dynamics")

ROBOTS = ("puma560_3link", "arm5dof", "puma560")
RTOL = 1e-12


def _relative(got, expected):
    return float(np.abs(np.asarray(got) - np.asarray(expected)).max() / np.abs(expected).max())


def _states(n, count, seed):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        yield (rng.uniform(-np.pi, np.pi, n), rng.normal(0.0, 2.0, n), rng.normal(0.0, 10.0, n),
               rng.normal(0.0, 30.0, n))


@pytest.fixture(scope="module", params=ROBOTS)
def chain(request):
    robot = load_robot(request.param)
    return robot, pack_model(robot.model, robot.tool_frame), np.zeros(kd.scratch_size(robot.n))


def test_aba_rnea_crba_equal_pinocchio_on_random_states(chain):
    robot, packed, scratch = chain
    model, data, n = robot.model, robot.model.createData(), robot.n
    out, mass = np.empty(n), np.empty((n, n))
    for q, qd, qdd, tau in _states(n, 100, 1):
        kd.aba(packed, scratch, q, qd, tau, out)
        assert _relative(out, pin.aba(model, data, q, qd, tau)) <= RTOL
        kd.rnea(packed, scratch, q, qd, qdd, out)
        assert _relative(out, pin.rnea(model, data, q, qd, qdd)) <= RTOL
        kd.crba(packed, scratch, q, mass)
        upper = pin.crba(model, data, q)
        assert _relative(mass, np.triu(upper) + np.triu(upper, 1).T) <= RTOL


def test_aba_inverts_rnea_and_the_mass_matrix_carries_the_armature(chain):
    """Internal consistency, independent of Pinocchio: rnea(aba(τ)) = τ and M − armature is the rigid-body
    mass matrix (the rotor inertia sits on the diagonal only)."""
    robot, packed, scratch = chain
    n = robot.n
    qdd, back, mass = np.empty(n), np.empty(n), np.empty((n, n))
    for q, qd, _, tau in _states(n, 30, 2):
        kd.aba(packed, scratch, q, qd, tau, qdd)
        kd.rnea(packed, scratch, q, qd, qdd, back)
        np.testing.assert_allclose(back, tau, rtol=0, atol=1e-11 * np.abs(tau).max())
    no_rotor = robot.model.copy()
    no_rotor.armature = np.zeros(n)
    rigid = np.empty((n, n))
    kd.crba(packed, scratch, q, mass)
    kd.crba(pack_model(no_rotor, robot.tool_frame), scratch, q, rigid)
    np.testing.assert_allclose(np.diag(mass - rigid), robot.model.armature, rtol=1e-12)
    np.testing.assert_array_equal(mass - np.diag(np.diag(mass)), rigid - np.diag(np.diag(rigid)))


def test_frame_jacobian_position_rotation_and_classical_acceleration_equal_pinocchio(chain):
    robot, packed, scratch = chain
    model, data, frame, n = robot.model, robot.model.createData(), robot.tool_frame, robot.n
    position, acc = np.empty(3), np.empty(6)
    for q, qd, _, _ in _states(n, 100, 3):
        kd.kinematics(packed, scratch, q, position)
        kd.classical_acceleration(packed, scratch, qd, acc)
        pin.forwardKinematics(model, data, q, qd, np.zeros(n))
        jac = pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
        placement = data.oMf[frame]
        assert _relative(kd.jacobian_of(scratch, n), jac) <= RTOL
        np.testing.assert_allclose(position, placement.translation, rtol=0, atol=RTOL)  # metres, arm ≈ 1 m
        np.testing.assert_allclose(kd.tool_rotation_of(scratch, n), placement.rotation, rtol=0, atol=RTOL)
        expected = pin.getFrameClassicalAcceleration(model, data, frame, pin.LOCAL_WORLD_ALIGNED).vector
        assert _relative(acc, expected) <= RTOL


def test_kernels_read_the_models_own_inertia_and_gravity():
    """A changed Pinocchio model changes the kernels' answer the same way (they read it, nothing is built in):
    the controller's perturbed copy and a model without gravity."""
    robot = load_robot("puma560")
    nominal = robot.perturbed(np.array([1.3, 0.7, 1.2, 0.8, 1.1, 0.9]))
    q, qd, tau = np.full(6, 0.4), np.full(6, -0.3), np.zeros(6)
    scratch, out = np.zeros(kd.scratch_size(6)), np.empty(6)
    for model in (nominal.model, robot.model):
        weightless = model.copy()
        weightless.gravity = pin.Motion.Zero()
        for m in (model, weightless):
            kd.aba(pack_model(m, robot.tool_frame), scratch, q, qd, tau, out)
            assert _relative(out, pin.aba(m, m.createData(), q, qd, tau)) <= RTOL
    kd.aba(pack_model(robot.model, robot.tool_frame), scratch, q, qd, tau, out)
    assert _relative(out, pin.aba(nominal.model, nominal.model.createData(), q, qd, tau)) > 1e-3


def test_pack_model_refuses_what_the_kernels_do_not_cover():
    model = pin.Model()
    joint = model.addJoint(0, pin.JointModelPX(), pin.SE3.Identity(), "slider")
    model.appendBodyToJoint(joint, pin.Inertia.Random(), pin.SE3.Identity())
    frame = model.addFrame(pin.Frame("tool", joint, 0, pin.SE3.Identity(), pin.FrameType.OP_FRAME))
    with pytest.raises(ValueError, match="revolute joints only"):
        pack_model(model, frame)
    tree = pin.Model()
    first = tree.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "a")
    tree.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "b")
    with pytest.raises(ValueError, match="serial chains only"):
        pack_model(tree, tree.addFrame(pin.Frame("tool", first, 0, pin.SE3.Identity(), pin.FrameType.OP_FRAME)))


def test_unaligned_revolute_axis_equals_pinocchio():
    """A revolute joint about any unit axis (RevoluteUnaligned), not only the PUMA's z axes."""
    rng = np.random.default_rng(4)
    model = pin.Model()
    parent = 0
    for j in range(4):
        axis = rng.normal(size=3)
        parent = model.addJoint(parent, pin.JointModelRevoluteUnaligned(axis / np.linalg.norm(axis)),
                                pin.SE3.Random(), f"j{j}")
        model.appendBodyToJoint(parent, pin.Inertia.Random(), pin.SE3.Identity())
    model.armature = rng.uniform(0.0, 0.5, 4)
    frame = model.addFrame(pin.Frame("tool", parent, 0, pin.SE3.Random(), pin.FrameType.OP_FRAME))
    packed, scratch, out = pack_model(model, frame), np.zeros(kd.scratch_size(4)), np.empty(4)
    data = model.createData()
    for q, qd, qdd, tau in _states(4, 50, 5):
        kd.aba(packed, scratch, q, qd, tau, out)
        assert _relative(out, pin.aba(model, data, q, qd, tau)) <= RTOL
        kd.rnea(packed, scratch, q, qd, qdd, out)
        assert _relative(out, pin.rnea(model, data, q, qd, qdd)) <= RTOL
        position = np.empty(3)
        kd.kinematics(packed, scratch, q, position)
        jac = pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
        assert _relative(kd.jacobian_of(scratch, 4), jac) <= RTOL


@pytest.mark.parametrize("name", ROBOTS)
def test_task_space_on_the_kernels_equals_it_on_pinocchio(name):
    """CompiledTaskSpace (the compiled laws' nominal model) with the dynamics kernels against Pinocchio's
    calls: J, J̇q̇, the tool pose (written into the same data.oMf views) and rnea."""
    from fsmc_lab.core.controllers.task_space import CompiledTaskSpace, law_dynamics

    nominal = load_robot(name).perturbed(np.linspace(0.8, 1.2, 6))
    with law_dynamics("pinocchio"):
        reference = CompiledTaskSpace(nominal)
    compiled = CompiledTaskSpace(nominal.perturbed(np.linspace(0.8, 1.2, 6)))
    assert (reference.dynamics, compiled.dynamics) == ("pinocchio", "compiled")
    for q, qd, qdd, _ in _states(nominal.n, 30, 6):
        jac, acc = (a.copy() for a in reference.kinematics(q, qd))
        pose = reference.position.copy(), reference.rotation.copy()
        jac_k, acc_k = compiled.kinematics(q, qd)
        assert _relative(jac_k, jac) <= RTOL and _relative(acc_k, acc) <= RTOL
        np.testing.assert_allclose(compiled.position, pose[0], rtol=0, atol=RTOL)
        np.testing.assert_allclose(compiled.rotation, pose[1], rtol=0, atol=RTOL)
        assert _relative(compiled.jacobian(q + 0.1), reference.jacobian(q + 0.1)) <= RTOL
        reference.joint_acc[:], compiled.joint_acc[:] = qdd, qdd
        assert _relative(compiled.inverse_dynamics(q, qd), reference.inverse_dynamics(q, qd)) <= RTOL
    with pytest.raises(ValueError, match="sim.dynamics must be one of compiled, pinocchio, got 'mujoco'"):
        CompiledTaskSpace(nominal, "mujoco")


def test_jacobian_time_variation_and_the_coriolis_offset_equal_pinocchio(chain):
    """J̇ of the world-aligned tool Jacobian (``getFrameJacobianTimeVariation``), and fsmhic's
    rnea(q, q̇, q̈) − C(q, q̇) y with Pinocchio's Christoffel-consistent C (``computeCoriolisMatrix``) as the
    compiled loop takes it: rnea(q, q̇ − y/2, q̈) − c(y/2), c rnea's velocity product (q̈ = 0, no gravity)."""
    robot, packed, scratch = chain
    model, data, n = robot.model, robot.model.createData(), robot.n
    without_gravity = packed.copy()
    without_gravity[n, kd.GRAVITY:kd.GRAVITY + 3] = 0.0
    position, djac, tau, offset = np.empty(3), np.empty((6, n)), np.empty(n), np.empty(n)
    for q, qd, y, qdd in _states(n, 100, 3):
        kd.kinematics(packed, scratch, q, position)
        kd.jacobian_time_variation(packed, scratch, qd, djac)
        pin.computeJointJacobiansTimeVariation(model, data, q, qd)
        pin.updateFramePlacement(model, data, robot.tool_frame)
        expected = pin.getFrameJacobianTimeVariation(model, data, robot.tool_frame, pin.LOCAL_WORLD_ALIGNED)
        assert _relative(djac, expected) <= RTOL
        kd.rnea(packed, scratch, q, qd - y / 2, qdd, tau)
        kd.rnea(without_gravity, scratch, q, y / 2, np.zeros(n), offset)
        expected = pin.rnea(model, data, q, qd, qdd) - pin.computeCoriolisMatrix(model, data, q, qd) @ y
        assert _relative(tau - offset, expected) <= RTOL
        # the check tells factorizations apart: Cᵀ y (a plausible slip, Ṁ = C + Cᵀ) gives another torque
        assert _relative(tau - offset, pin.rnea(model, data, q, qd, qdd) - pin.computeCoriolisMatrix(model, data, q, qd).T @ y) > 1e-6


def test_the_placed_variants_equal_aba_and_rnea_bit_for_bit_after_kinematics_at_the_same_q(chain):
    """aba_placed / rnea_placed skip the joint placements the last kinematics call left: the same floats as
    aba / rnea (the plant's RK4 stages and the laws call them so); at placements of another q they differ,
    so the precondition is what makes them equal."""
    robot, packed, scratch = chain
    n = robot.n
    full, placed, position = np.empty(n), np.empty(n), np.empty(3)
    for q, qd, qdd, tau in _states(n, 50, 7):
        kd.kinematics(packed, scratch, q, position)
        kd.aba_placed(packed, scratch, q, qd, tau, placed)
        kd.aba(packed, scratch, q, qd, tau, full)
        assert np.array_equal(placed, full)
        kd.kinematics(packed, scratch, q, position)
        kd.rnea_placed(packed, scratch, q, qd, qdd, placed)
        kd.rnea(packed, scratch, q, qd, qdd, full)
        assert np.array_equal(placed, full)
    kd.kinematics(packed, scratch, q + 0.1, position)
    kd.aba_placed(packed, scratch, q, qd, tau, placed)
    assert not np.allclose(placed, full)

"""PUMA 560 models against the Robotics Toolbox, and the identities every rigid-body model must satisfy.

Reference values: ``tests/data/rtb_reference`` (rtb 1.5.0, 12 states per arm; see its README). Joint
friction is compared with the exact Coulomb sign (``coulomb_smoothing=0``), the rtb formula.
"""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.robots.puma560 import PUMA560_LINKS, WRIST_OFFSET, dh_fixed_transform

REFERENCE_DIR = Path(__file__).parent / "data" / "rtb_reference"
#: Number of links -> (registered robot, load_robot options reproducing rtb's subset).
ROBOT_OF = {3: ("puma560_3link", {"lump_wrist": False}), 5: ("arm5dof", {}), 6: ("puma560", {})}
N_LINKS = sorted(ROBOT_OF)
RTB_TOLERANCE = 1e-9
#: Jm G² per joint, rounded to 4 decimals as in docs/robots.md#armature.
ARMATURE = np.array([0.7840, 2.3248, 0.5769, 0.1908, 0.1707, 0.1941])
G0 = 9.81


@cache
def reference(n_links: int) -> dict:
    data = json.loads((REFERENCE_DIR / f"puma560_{n_links}link.json").read_text())
    assert len(data["states"]) == 12
    return data


def states(n_links: int):
    for state in reference(n_links)["states"]:
        yield {key: np.asarray(value, dtype=float) for key, value in state.items()}


@cache
def robot_for(n_links: int, coulomb_smoothing: float = 0.0):
    name, options = ROBOT_OF[n_links]
    return load_robot(name, coulomb_smoothing=coulomb_smoothing, **options)


def rel_err(actual, expected, floor: float = 1e-12) -> float:
    """‖actual − expected‖ / max(‖expected‖, floor): relative, with a tiny absolute floor for zeros."""
    actual, expected = np.asarray(actual, dtype=float), np.asarray(expected, dtype=float)
    assert actual.shape == expected.shape
    return float(np.linalg.norm(actual - expected) / max(np.linalg.norm(expected), floor))


def well_conditioned_states(robot, n_links: int, max_cond: float = 1e3):
    """Reference states where the task Jacobian is safely invertible (q = 0 is a wrist singularity)."""
    chosen = []
    for s in states(n_links):
        _, _, jac, _, _ = robot.task_kinematics(s["q"], s["qd"])
        if np.linalg.cond(jac) < max_cond:
            chosen.append(s)
    assert len(chosen) >= 8, "too few usable reference states"
    return chosen


# ---------------------------------------------------------------------------------------------- vs rtb
@pytest.mark.parametrize("n_links", N_LINKS)
def test_mass_matrix_matches_rtb_with_armature(n_links):
    robot = robot_for(n_links)
    for s in states(n_links):
        assert rel_err(robot.mass_matrix(s["q"]), s["M"]) < RTB_TOLERANCE


@pytest.mark.parametrize("n_links", N_LINKS)
def test_gravity_torque_matches_rtb_gravload(n_links):
    robot = robot_for(n_links)
    for s in states(n_links):
        assert rel_err(robot.gravity(s["q"]), s["g"]) < RTB_TOLERANCE


@pytest.mark.parametrize("n_links", N_LINKS)
def test_rnea_without_friction_matches_rtb(n_links):
    robot = robot_for(n_links)
    for s in states(n_links):
        assert rel_err(robot.rnea(s["q"], s["qd"], s["qdd"]), s["rnea"]) < RTB_TOLERANCE


@pytest.mark.parametrize("n_links", N_LINKS)
def test_friction_torque_matches_rtb_with_exact_coulomb_sign(n_links):
    robot = robot_for(n_links)
    for s in states(n_links):
        assert rel_err(robot.friction_torque(s["qd"]), s["friction"]) < RTB_TOLERANCE


@pytest.mark.parametrize("n_links", N_LINKS)
def test_rnea_minus_friction_matches_rtb_rne_with_friction(n_links):
    robot = robot_for(n_links)
    for s in states(n_links):
        q, qd, qdd = s["q"], s["qd"], s["qdd"]
        assert rel_err(robot.rnea(q, qd, qdd) - robot.friction_torque(qd), s["rnea_with_friction"]) < RTB_TOLERANCE
        assert rel_err(robot.inverse_dynamics(q, qd, qdd), s["rnea_with_friction"]) < RTB_TOLERANCE


@pytest.mark.parametrize("n_links", N_LINKS)
def test_coriolis_matrix_times_qd_matches_rtb(n_links):
    robot = robot_for(n_links)
    for s in states(n_links):
        c = pin.computeCoriolisMatrix(robot.model, robot.data, s["q"], s["qd"])
        assert rel_err(c @ s["qd"], s["C_qd"]) < RTB_TOLERANCE


@pytest.mark.parametrize("n_links", N_LINKS)
def test_last_joint_placement_times_dh_transform_matches_rtb_fkine(n_links):
    robot = robot_for(n_links)
    last_dh = dh_fixed_transform(PUMA560_LINKS[n_links - 1])
    for s in states(n_links):
        pin.forwardKinematics(robot.model, robot.data, s["q"])
        pose = (robot.data.oMi[n_links] * last_dh).homogeneous
        np.testing.assert_allclose(pose, s["tool_T"], rtol=0, atol=1e-12)


def test_3link_tool_point_is_rtb_wrist_centre():
    robot = robot_for(3)
    for s in states(3):
        p, _ = robot.tool_pose(s["q"])
        np.testing.assert_allclose(p, s["wrist_centre"], rtol=0, atol=1e-12)


@pytest.mark.parametrize("n_links", [5, 6])
def test_tool_point_lies_tool_length_along_last_dh_z_axis(n_links):
    robot = robot_for(n_links)
    for s in states(n_links):
        p, rotation = robot.tool_pose(s["q"])
        tool_t = s["tool_T"]
        np.testing.assert_allclose(rotation, tool_t[:3, :3], rtol=0, atol=1e-12)
        np.testing.assert_allclose(p, tool_t[:3, 3] + robot.spec.tool_length * tool_t[:3, 2], rtol=0, atol=1e-12)


# -------------------------------------------------------------------------------------- identities
@pytest.mark.parametrize("n_links", N_LINKS)
def test_mass_matrix_is_symmetric_positive_definite(n_links):
    robot = robot_for(n_links)
    for s in states(n_links):
        mass = robot.mass_matrix(s["q"])
        np.testing.assert_array_equal(mass, mass.T)
        # The smallest eigenvalue is bounded below by the smallest rotor inertia (M = M_rigid + diag(Jm G²)).
        assert np.linalg.eigvalsh(mass).min() >= 0.99 * robot.model.armature.min()


@pytest.mark.parametrize("n_links", N_LINKS)
def test_mdot_minus_2c_is_skew_symmetric(n_links):
    robot = robot_for(n_links)
    h = 1e-6
    for s in list(states(n_links))[1:]:  # state 0 has q̇ = 0
        q, qd = s["q"], s["qd"]
        mdot = (robot.mass_matrix(q + h * qd) - robot.mass_matrix(q - h * qd)) / (2 * h)
        c = pin.computeCoriolisMatrix(robot.model, robot.data, q, qd).copy()
        scale = np.linalg.norm(mdot) + np.linalg.norm(c)
        assert scale > 1e-3  # the identity is not satisfied trivially
        n_mat = mdot - 2 * c
        assert np.linalg.norm(n_mat + n_mat.T) < 1e-7 * scale
        assert np.linalg.norm(mdot - (c + c.T)) < 1e-7 * scale


@pytest.mark.parametrize("n_links", N_LINKS)
def test_aba_inverts_rnea(n_links):
    robot = robot_for(n_links)
    for s in states(n_links):
        q, qd, qdd = s["q"], s["qd"], s["qdd"]
        tau = robot.rnea(q, qd, qdd)
        assert rel_err(robot.forward_dynamics(q, qd, tau), qdd, floor=1.0) < 1e-12


@pytest.mark.parametrize("n_links", N_LINKS)
def test_aba_solves_crba_equation_of_motion(n_links):
    robot = robot_for(n_links)
    rng = np.random.default_rng(n_links)
    for s in states(n_links):
        q, qd = s["q"], s["qd"]
        tau = rng.uniform(-50, 50, robot.n)
        expected = np.linalg.solve(robot.mass_matrix(q), tau - robot.nonlinear_effects(q, qd))
        assert rel_err(robot.forward_dynamics(q, qd, tau), expected, floor=1.0) < 1e-11


@pytest.mark.parametrize("n_links", N_LINKS)
def test_gravity_torque_is_gradient_of_potential_energy(n_links):
    robot = robot_for(n_links)
    h = 1e-6
    for s in states(n_links):
        q = s["q"]
        grad = np.array([
            (pin.computePotentialEnergy(robot.model, robot.data, q + h * e)
             - pin.computePotentialEnergy(robot.model, robot.data, q - h * e)) / (2 * h)
            for e in np.eye(robot.n)
        ])
        np.testing.assert_allclose(grad, robot.gravity(q), rtol=0, atol=1e-7)


@given(qd=arrays(np.float64, 6, elements=st.floats(-5.0, 5.0)),
       smoothing=st.sampled_from([0.0, 1e-3, 0.01, 0.1]))
def test_friction_opposes_motion(qd, smoothing):
    robot = robot_for(6, smoothing)
    tau_f = robot.friction_torque(qd)
    assert np.all(qd * tau_f <= 0.0)
    assert np.all(tau_f[qd == 0.0] == 0.0)


@given(qd=arrays(np.float64, 6, elements=st.floats(-3.0, 3.0).filter(lambda x: abs(x) >= 0.05)))
def test_smooth_friction_converges_to_exact_as_width_shrinks(qd):
    exact = robot_for(6, 0.0).friction_torque(qd)
    coulomb_max = np.array([abs(link.gear_ratio) * max(link.coulomb_pos, -link.coulomb_neg)
                            for link in PUMA560_LINKS])
    errors = []
    for width in (0.05, 0.01, 1e-3, 1e-4):
        error = np.abs(robot_for(6, width).friction_torque(qd) - exact)
        # |sign − tanh(q̇/ω)| = 1 − tanh(|q̇|/ω) bounds the Coulomb error.
        assert np.all(error <= coulomb_max * (1.0 - np.tanh(np.abs(qd) / width)) + 1e-12)
        errors.append(error.max())
    assert errors[-1] <= 1e-12
    assert all(later <= earlier for earlier, later in zip(errors[:-1], errors[1:], strict=True))


def test_smooth_friction_is_continuous_through_zero_velocity():
    robot = robot_for(6, 0.01)
    tiny = 1e-9 * np.ones(6)
    np.testing.assert_array_equal(robot.friction_torque(np.zeros(6)), 0.0)
    left, right = robot.friction_torque(-tiny), robot.friction_torque(tiny)
    assert np.all(np.abs(right - left) < 1e-5)
    # The exact sign jumps by |G|(Tc+ − Tc−) there.
    exact = robot_for(6, 0.0)
    jump = exact.friction_torque(tiny) - exact.friction_torque(-tiny)
    expected = [-abs(link.gear_ratio) * (link.coulomb_pos - link.coulomb_neg) for link in PUMA560_LINKS]
    np.testing.assert_allclose(jump, expected, rtol=1e-6)


@pytest.mark.parametrize("n_links", N_LINKS)
def test_armature_equals_rotor_inertia_times_gear_ratio_squared(n_links):
    robot = robot_for(n_links)
    np.testing.assert_allclose(robot.model.armature, ARMATURE[:n_links], rtol=0, atol=5e-5)
    exact = [link.motor_inertia * link.gear_ratio**2 for link in PUMA560_LINKS[:n_links]]
    np.testing.assert_allclose(robot.model.armature, exact, rtol=1e-15)
    # It enters M once: with the rotor inertia removed, M loses exactly diag(Jm G²).
    bare = load_robot(ROBOT_OF[n_links][0], **ROBOT_OF[n_links][1])
    bare.model.armature = np.zeros(n_links)
    for s in states(n_links):
        np.testing.assert_allclose(robot.mass_matrix(s["q"]) - bare.mass_matrix(s["q"]),
                                   np.diag(exact), rtol=0, atol=1e-13)


# --------------------------------------------------------------------------------- task kinematics
def orientation_jacobian_fd(robot, q, h=1e-6):
    """World angular-velocity Jacobian by central differences: ω ≈ log3(R(q+h e_i) R(q−h e_i)ᵀ)/2h."""
    cols = []
    for e in np.eye(robot.n):
        _, r_plus = robot.tool_pose(q + h * e)
        _, r_minus = robot.tool_pose(q - h * e)
        cols.append(pin.log3(r_plus @ r_minus.T) / (2 * h))
    return np.array(cols).T


def position_jacobian_fd(robot, q, h=1e-6):
    return np.array([(robot.tool_pose(q + h * e)[0] - robot.tool_pose(q - h * e)[0]) / (2 * h)
                     for e in np.eye(robot.n)]).T


@pytest.mark.parametrize("n_links", N_LINKS)
def test_task_jacobian_position_rows_match_finite_differences(n_links):
    robot = robot_for(n_links)
    for s in states(n_links):
        _, _, jac, _, xdot = robot.task_kinematics(s["q"], s["qd"])
        assert jac.shape == (robot.task_dim, robot.n)
        np.testing.assert_allclose(jac[:3], position_jacobian_fd(robot, s["q"]), rtol=0, atol=1e-8)
        np.testing.assert_allclose(xdot, jac @ s["qd"], rtol=0, atol=1e-12)


def test_6dof_task_jacobian_orientation_rows_match_finite_differences_of_log3():
    robot = robot_for(6)
    for s in states(6):
        _, _, jac, _, _ = robot.task_kinematics(s["q"], s["qd"])
        np.testing.assert_allclose(jac[3:], orientation_jacobian_fd(robot, s["q"]), rtol=0, atol=1e-8)


def test_5dof_tilt_rows_are_tool_xy_axes_times_angular_jacobian():
    robot = robot_for(5)
    for s in states(5):
        _, rotation, jac, _, _ = robot.task_kinematics(s["q"], s["qd"])
        j_omega = orientation_jacobian_fd(robot, s["q"])
        np.testing.assert_allclose(jac[3:5], rotation[:, :2].T @ j_omega, rtol=0, atol=1e-8)
        # The roll about the tool axis a = z_tool is not a task coordinate.
        np.testing.assert_allclose(rotation[:, :2].T @ rotation[:, 2], 0.0, atol=1e-15)


@pytest.mark.parametrize("n_links", N_LINKS)
def test_jdot_qd_matches_derivative_of_task_velocity_along_path(n_links):
    """J̇q̇ = d/dt [J(q + t q̇) q̇] at t = 0 (for 5 DOF too: d/dt(Uᵀ)ω = (ω × U)ᵀω = 0)."""
    robot = robot_for(n_links)
    h = 1e-6
    for s in list(states(n_links))[1:]:
        q, qd = s["q"], s["qd"]
        _, _, _, jdot_qd, _ = robot.task_kinematics(q, qd)
        jac_plus = robot.task_kinematics(q + h * qd, qd)[2]
        jac_minus = robot.task_kinematics(q - h * qd, qd)[2]
        expected = (jac_plus - jac_minus) @ qd / (2 * h)
        assert np.linalg.norm(expected) > 1e-2
        assert rel_err(jdot_qd, expected) < 1e-7


@pytest.mark.parametrize("n_links", N_LINKS)
def test_task_kinematics_outputs_survive_later_kinematics_calls(n_links):
    """Regression: p and R were views into data.oMf and changed at the next call."""
    robot = robot_for(n_links)
    s0, s1 = list(states(n_links))[2:4]
    out = robot.task_kinematics(s0["q"], s0["qd"])
    saved = [np.array(x, copy=True) for x in out]
    robot.task_kinematics(s1["q"], s1["qd"])
    robot.tool_pose(s1["q"])
    for before, after in zip(saved, out, strict=True):
        np.testing.assert_array_equal(after, before)


# --------------------------------------------------------------------------------- perturbed copies
@pytest.mark.parametrize("n_links", N_LINKS)
def test_perturbed_copy_scales_link_masses_and_inertias_but_not_armature(n_links):
    robot = robot_for(n_links)
    scale = np.array([0.7, 1.3, 1.1, 0.8, 1.25, 0.9])[:n_links]
    nominal = robot.perturbed(scale)
    for j in range(n_links):
        true, pert = robot.model.inertias[j + 1], nominal.model.inertias[j + 1]
        if PUMA560_LINKS[j].mass > 0:
            assert pert.mass / true.mass == pytest.approx(scale[j], rel=1e-15)
        np.testing.assert_allclose(pert.lever, true.lever, rtol=0, atol=1e-15)
        np.testing.assert_allclose(pert.inertia, scale[j] * true.inertia, rtol=1e-14, atol=1e-15)
    np.testing.assert_array_equal(nominal.model.armature, robot.model.armature)
    assert not nominal.friction_modelled
    np.testing.assert_array_equal(nominal.friction_torque(np.ones(n_links)), 0.0)


@pytest.mark.parametrize("n_links", N_LINKS)
def test_uniform_inertia_scale_scales_rigid_mass_matrix_and_gravity(n_links):
    robot = robot_for(n_links)
    nominal = robot.perturbed(np.full(n_links, 1.3))
    armature = np.diag(robot.model.armature)
    for s in states(n_links):
        q = s["q"]
        assert rel_err(nominal.mass_matrix(q) - armature, 1.3 * (robot.mass_matrix(q) - armature)) < 1e-13
        assert rel_err(nominal.gravity(q), 1.3 * robot.gravity(q), floor=1.0) < 1e-13


def test_lumped_wrist_adds_1_25_kg_point_mass_at_wrist_centre():
    plain, lumped = robot_for(3), load_robot("puma560_3link", lump_wrist=True, coulomb_smoothing=0.0)
    wrist_mass = sum(link.mass for link in PUMA560_LINKS[3:])
    assert wrist_mass == pytest.approx(1.25)
    total = [sum(inertia.mass for inertia in r.model.inertias) for r in (plain, lumped)]
    assert total[1] - total[0] == pytest.approx(1.25, rel=1e-14)
    for s in states(3):
        q = s["q"]
        jac_p = lumped.point_jacobian(q)  # the 3-link tool point is the wrist centre
        np.testing.assert_allclose(lumped.gravity(q) - plain.gravity(q), wrist_mass * G0 * jac_p[2],
                                   rtol=0, atol=1e-12)
        np.testing.assert_allclose(lumped.mass_matrix(q) - plain.mass_matrix(q), wrist_mass * jac_p.T @ jac_p,
                                   rtol=0, atol=1e-12)


def test_perturbed_lumped_wrist_takes_one_factor_per_arm_link():
    """Regression: the controller's copy gets one factor per built link (3), the wrist keeps its mass."""
    lumped = load_robot("puma560_3link", lump_wrist=True)
    nominal = lumped.perturbed(np.array([1.1, 1.2, 0.9]))
    masses = [inertia.mass for inertia in nominal.model.inertias]
    assert masses[2] == pytest.approx(1.2 * 17.4)
    assert masses[3] == pytest.approx(0.9 * 4.8 + 1.25)
    all_links = lumped.perturbed(np.array([1.1, 1.2, 0.9, 2.0, 2.0, 2.0]))
    assert all_links.model.inertias[3].mass == pytest.approx(0.9 * 4.8 + 2.0 * 1.25)
    with pytest.raises(ValueError):
        lumped.perturbed(np.ones(4))


def test_wrist_offset_is_d4():
    assert WRIST_OFFSET == pytest.approx(0.4318)


# ------------------------------------------------------------------------------------ task dynamics
@pytest.mark.parametrize("n_links", N_LINKS)
def test_task_space_inertia_is_symmetric_pd_and_inverse_of_j_minv_jt(n_links):
    robot = robot_for(n_links)
    for s in well_conditioned_states(robot, n_links):
        q, qd = s["q"], s["qd"]
        inertia_x, _ = robot.task_dynamics(q, qd)
        assert np.linalg.norm(inertia_x - inertia_x.T) < 1e-10 * np.linalg.norm(inertia_x)
        assert np.linalg.eigvalsh(0.5 * (inertia_x + inertia_x.T)).min() > 0
        jac = robot.task_kinematics(q, qd)[2]
        lambda_inv = jac @ np.linalg.solve(robot.mass_matrix(q), jac.T)
        assert rel_err(inertia_x @ lambda_inv, np.eye(robot.task_dim)) < 1e-9


@pytest.mark.parametrize("n_links", N_LINKS)
def test_task_dynamics_reproduces_joint_inverse_dynamics(n_links):
    """τ = Jᵀ(H_x ẍ + h_x) with ẍ = J q̈ + J̇q̇ equals rnea − τ_f for any q̈."""
    robot = robot_for(n_links, 0.01)
    for s in well_conditioned_states(robot, n_links):
        q, qd, qdd = s["q"], s["qd"], s["qdd"]
        inertia_x, h_x = robot.task_dynamics(q, qd)
        _, _, jac, jdot_qd, _ = robot.task_kinematics(q, qd)
        tau = jac.T @ (inertia_x @ (jac @ qdd + jdot_qd) + h_x)
        assert rel_err(tau, robot.inverse_dynamics(q, qd, qdd)) < 1e-9


# ------------------------------------------------------------------------------------ inverse kinematics
@pytest.mark.parametrize("n_links", N_LINKS)
def test_inverse_kinematics_reaches_target_position(n_links):
    robot = robot_for(n_links)
    rng = np.random.default_rng(7)
    for s in list(states(n_links))[2:7]:
        q_true = s["q"]
        target, rotation = robot.tool_pose(q_true)
        guess = q_true + rng.uniform(-0.1, 0.1, robot.n)
        axis = rotation[:, 2] if n_links == 5 else rotation if n_links == 6 else None
        q = robot.inverse_kinematics_position(target, guess, target_axis=axis)
        p, r = robot.tool_pose(q)
        assert np.linalg.norm(p - target) < 1e-9
        if n_links == 5:
            assert np.linalg.norm(r[:, 2] - rotation[:, 2]) < 1e-9
        if n_links == 6:
            assert np.linalg.norm(pin.log3(r.T @ rotation)) < 1e-9
        # Position only (no axis): a different, still exact, solution.
        q_pos = robot.inverse_kinematics_position(target, guess)
        assert np.linalg.norm(robot.tool_pose(q_pos)[0] - target) < 1e-9


def test_inverse_kinematics_raises_for_unreachable_target():
    robot = robot_for(3)
    with pytest.raises(ValueError):
        robot.inverse_kinematics_position(np.array([5.0, 0.0, 0.0]), np.zeros(3), max_iter=30)


def test_a_frictionless_plant_has_no_joint_friction_and_its_model_none_to_model():
    qd = np.array([0.3, -0.2, 0.1, 0.5, -0.4])
    plant = load_robot("arm5dof", friction=False)
    assert np.all(plant.friction_torque(qd) == 0.0)
    assert np.all(load_robot("arm5dof").friction_torque(qd) != 0.0)  # the default plant has it on every joint
    # a controller told to model the friction of a frictionless plant models none
    assert np.all(plant.perturbed(np.ones(5), friction_modelled=True).friction_torque(qd) == 0.0)

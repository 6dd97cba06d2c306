"""Contact geometry, penalty force with friction and the force sensor (docs/contact.md).

Geometry is checked against closed forms (plane distance, distances on the ellipse axes) and against an
independent brute-force search over the ellipse; the force law against its definition.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from fsmc_lab.core.contact import ContactModel, EllipticCylinder, ForceSensor, Plane

KE = 10_000.0
finite = st.floats(-1.0, 1.0, allow_nan=False)
vectors = arrays(np.float64, 3, elements=finite)
angles = st.floats(-math.pi, math.pi)
semi_axes = st.tuples(st.floats(0.02, 0.1), st.floats(0.02, 0.1))


def unit(v):
    return np.asarray(v, dtype=float) / np.linalg.norm(v)


def ry(theta):
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def tangent_basis(n):
    """Two unit vectors perpendicular to n."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    t1 = unit(np.cross(n, helper))
    return t1, np.cross(n, t1)


def ellipse_world(cyl, u, v, z=0.5):
    """World point of local ellipse coordinates (u, v) (independent of the class's own transform)."""
    c, s = math.cos(cyl.angle), math.sin(cyl.angle)
    return np.array([cyl.center[0] + c * u - s * v, cyl.center[1] + s * u + c * v, z])


def world_to_local(cyl, p):
    c, s = math.cos(cyl.angle), math.sin(cyl.angle)
    dx, dy = p[0] - cyl.center[0], p[1] - cyl.center[1]
    return c * dx + s * dy, -s * dx + c * dy


def make_cylinder(axes, angle):
    return EllipticCylinder(center=(0.5, -0.1), semi_axes=axes, z_range=(0.0, 1.0), angle_rad=angle)


# ------------------------------------------------------------------------------------------- plane
@given(normal=vectors.filter(lambda v: np.linalg.norm(v) > 0.1), offset=st.floats(-0.2, 0.2),
       t1=finite, t2=finite)
def test_plane_penetration_is_signed_distance_along_unit_normal(normal, offset, t1, t2):
    point = np.array([0.3, 0.1, 0.5])
    plane = Plane(point, normal)
    n = unit(normal)
    np.testing.assert_allclose(plane.normal, n, atol=1e-15)
    a, b = tangent_basis(n)
    p = point + offset * n + t1 * a + t2 * b
    depth, n1 = plane.penetration(p)
    assert depth == pytest.approx(offset, abs=1e-14)
    np.testing.assert_allclose(n1, n, atol=1e-15)
    np.testing.assert_allclose(plane.closest_point(p), point + t1 * a + t2 * b, atol=1e-14)


@given(theta=angles)
def test_rotated_plane_normal_is_ry_applied_to_minus_z(theta):
    point = (0.45, 0.0, 0.6)
    plane = Plane.rotated_about_y(point, theta)
    np.testing.assert_allclose(plane.normal, ry(theta) @ np.array([0.0, 0.0, -1.0]), atol=1e-15)
    # The plane passes through its point, and a point below it (inside the material) penetrates.
    assert plane.penetration(np.asarray(point))[0] == pytest.approx(0.0, abs=1e-15)
    assert plane.penetration(np.asarray(point) + 0.01 * plane.normal)[0] == pytest.approx(0.01, abs=1e-15)


def test_rotated_plane_at_30_degrees_has_the_documented_normal():
    plane = Plane.rotated_about_y((0.45, 0.0, 0.60), math.radians(30.0))
    np.testing.assert_allclose(plane.normal, [-0.5, 0.0, -math.sqrt(3) / 2], atol=1e-15)


# ------------------------------------------------------------------------------------- force law
def plane_contact(**options):
    return ContactModel(Plane((0.3, 0.0, 0.0), (1.0, 0.0, 0.0)), KE, **options)


@given(gap=st.floats(0.0, 0.1), v=vectors, mu=st.sampled_from([0.0, 0.2]), be=st.sampled_from([0.0, 50.0]))
def test_force_is_zero_out_of_contact(gap, v, mu, be):
    contact = plane_contact(friction_coefficient=mu, damping=be)
    force, f_n, depth, _ = contact.force(np.array([0.3 - gap, 0.2, 0.9]), v)
    assert force is None
    assert f_n == 0.0
    assert depth == pytest.approx(-gap, abs=1e-15)


def test_normal_force_is_continuous_through_the_surface():
    contact = plane_contact()
    forces = []
    for depth in (1e-3, 1e-5, 1e-7, 1e-9, 1e-11):
        force, f_n, _, _ = contact.force(np.array([0.3 + depth, 0.0, 0.0]), np.zeros(3))
        assert f_n == pytest.approx(KE * depth, rel=1e-4)
        assert np.linalg.norm(force) == pytest.approx(f_n, rel=1e-15)
        forces.append(f_n)
    assert forces[-1] < 1e-6
    assert contact.force(np.array([0.3, 0.0, 0.0]), np.zeros(3))[1] == 0.0


@given(depth=st.floats(1e-6, 0.01), v=vectors, normal=vectors.filter(lambda v: np.linalg.norm(v) > 0.1))
def test_frictionless_force_on_robot_is_minus_ke_delta_n1(depth, v, normal):
    n = unit(normal)
    point = np.array([0.3, 0.1, 0.5])
    contact = ContactModel(Plane(point, n), KE)
    a, _ = tangent_basis(n)
    force, f_n, got_depth, n1 = contact.force(point + depth * n + 0.05 * a, v)
    assert got_depth == pytest.approx(depth, abs=1e-14)
    assert f_n == pytest.approx(KE * depth, rel=1e-9, abs=1e-10)
    np.testing.assert_allclose(force, -f_n * n, atol=1e-12)
    np.testing.assert_allclose(n1, n, atol=1e-15)


@given(depth=st.floats(1e-5, 0.01), v=vectors, mu=st.floats(0.05, 1.0))
def test_friction_opposes_sliding_and_is_bounded_by_mu_fn(depth, v, mu):
    contact = plane_contact(friction_coefficient=mu)
    force, f_n, _, n1 = contact.force(np.array([0.3 + depth, 0.0, 0.0]), v)
    normal_part = force @ n1
    tangential = force - normal_part * n1
    v_t = v - (v @ n1) * n1
    assert normal_part == pytest.approx(-f_n, rel=1e-12)
    assert tangential @ v_t <= 1e-15
    assert np.linalg.norm(tangential) <= mu * f_n * (1 + 1e-12)
    speed = np.linalg.norm(v_t)
    if speed > 0:
        # Opposite direction, and the full Coulomb force once sliding is well above the smoothing speed.
        np.testing.assert_allclose(np.cross(tangential, v_t), 0.0, atol=1e-9 * max(1.0, f_n))
        smooth = contact.friction_smoothing
        assert np.linalg.norm(tangential) == pytest.approx(mu * f_n * speed / math.hypot(speed, smooth), rel=1e-9)


def test_friction_reaches_mu_fn_when_sliding_fast():
    contact = plane_contact(friction_coefficient=0.2)
    force, f_n, _, _ = contact.force(np.array([0.301, 0.0, 0.0]), np.array([0.0, 0.5, 0.0]))
    assert force[1] == pytest.approx(-0.2 * f_n, rel=1e-5)


@given(depth=st.floats(1e-5, 0.01), v=vectors, be=st.floats(1.0, 1000.0))
def test_damping_adds_be_times_penetration_rate_and_never_pulls(depth, v, be):
    p = np.array([0.3 + depth, 0.0, 0.0])
    stiff = plane_contact().force(p, v)[1]
    force, f_n, _, n1 = plane_contact(damping=be).force(p, v)
    rate = float(v @ n1)  # δ̇
    expected = KE * depth + be * rate
    assert f_n >= 0.0
    if expected > 0:
        assert f_n == pytest.approx(expected, rel=1e-9, abs=1e-9)
        assert f_n - stiff == pytest.approx(be * rate, rel=1e-6, abs=1e-9)
    else:
        assert f_n == 0.0 and force is None


def test_contact_model_rejects_nonphysical_parameters():
    surface = Plane((0.3, 0.0, 0.0), (1.0, 0.0, 0.0))
    for bad in ({"stiffness": 0.0}, {"stiffness": KE, "damping": -1.0},
                {"stiffness": KE, "friction_coefficient": -0.1}):
        with pytest.raises(ValueError):
            ContactModel(surface, **bad)


# ------------------------------------------------------------------------------- elliptic cylinder
def exact_axis_distance(a, b, u):
    """Distance from the inside point (u, 0) on the a axis to the ellipse (closed form, any a, b)."""
    if a > b and abs(u) < (a * a - b * b) / a:
        return b * math.sqrt(1.0 - u * u / (a * a - b * b))  # closest point off the axis (evolute)
    return a - abs(u)


@given(axes=semi_axes, angle=angles, fraction=st.floats(-0.999, 0.999), outside=st.floats(1e-4, 0.1))
def test_ellipse_penetration_is_exact_on_the_axes(axes, angle, fraction, outside):
    a, b = axes
    cyl = make_cylinder(axes, angle)
    # First axis (semi-axis a), inside and outside.
    depth, _ = cyl.penetration(ellipse_world(cyl, fraction * a, 0.0))
    assert depth == pytest.approx(exact_axis_distance(a, b, fraction * a), abs=1e-12)
    depth, n1 = cyl.penetration(ellipse_world(cyl, a + outside, 0.0))
    assert depth == pytest.approx(-outside, abs=1e-12)
    np.testing.assert_allclose(n1, [-math.cos(angle), -math.sin(angle), 0.0], atol=1e-12)
    # Second axis (semi-axis b).
    depth, _ = cyl.penetration(ellipse_world(cyl, 0.0, fraction * b))
    assert depth == pytest.approx(exact_axis_distance(b, a, fraction * b), abs=1e-12)
    depth, n1 = cyl.penetration(ellipse_world(cyl, 0.0, -(b + outside)))
    assert depth == pytest.approx(-outside, abs=1e-12)
    np.testing.assert_allclose(n1, [-math.sin(angle), math.cos(angle), 0.0], atol=1e-12)


point_in_plane = st.tuples(st.floats(0.0, 2.0), angles)  # radius as a multiple of max(a, b), polar angle


@given(axes=semi_axes, angle=angles, where=point_in_plane)
def test_ellipse_closest_point_lies_on_the_ellipse_with_normal_perpendicular_to_tangent(axes, angle, where):
    a, b = axes
    cyl = make_cylinder(axes, angle)
    r, phi = where
    p = ellipse_world(cyl, r * max(a, b) * math.cos(phi), r * max(a, b) * math.sin(phi))
    closest = cyl.closest_point(p)
    x, y = world_to_local(cyl, closest)
    assert (x / a) ** 2 + (y / b) ** 2 == pytest.approx(1.0, abs=1e-12)
    assert closest[2] == p[2]
    depth, n1 = cyl.penetration(p)
    assert abs(np.linalg.norm(n1) - 1.0) < 1e-14 and n1[2] == 0.0
    t = cyl.closest_parameter(*world_to_local(cyl, p))
    tangent_local = np.array([-a * math.sin(t), b * math.cos(t)])
    c, s = math.cos(angle), math.sin(angle)
    tangent = np.array([c * tangent_local[0] - s * tangent_local[1], s * tangent_local[0] + c * tangent_local[1], 0])
    assert abs(n1 @ unit(tangent)) < 1e-12
    # The point lies on the normal line through its closest point, at distance |δ| (inside: along n1).
    np.testing.assert_allclose(p - closest, depth * n1, atol=1e-12)


@given(axes=semi_axes, angle=angles, where=point_in_plane)
def test_ellipse_closest_point_is_the_global_minimum_of_the_distance(axes, angle, where):
    """Brute force over the whole ellipse: catches convergence to a wrong stationary point (inside)."""
    a, b = axes
    cyl = make_cylinder(axes, angle)
    r, phi = where
    u, v = r * max(a, b) * math.cos(phi), r * max(a, b) * math.sin(phi)
    depth, _ = cyl.penetration(ellipse_world(cyl, u, v))
    ts = np.linspace(0.0, 2 * math.pi, 100_001)
    samples = np.hypot(u - a * np.cos(ts), v - b * np.sin(ts))
    k = int(np.argmin(samples))
    # Refine the best sample with a golden-section search on its bracket.
    lo, hi = ts[k - 1] if k else ts[-2] - 2 * math.pi, ts[k + 1] if k < len(ts) - 1 else ts[1] + 2 * math.pi
    ratio = (math.sqrt(5) - 1) / 2
    dist = lambda t: math.hypot(u - a * math.cos(t), v - b * math.sin(t))  # noqa: E731
    for _ in range(80):
        m1, m2 = hi - ratio * (hi - lo), lo + ratio * (hi - lo)
        lo, hi = (lo, m2) if dist(m1) < dist(m2) else (m1, hi)
    brute = dist(0.5 * (lo + hi))
    assert abs(depth) == pytest.approx(brute, abs=1e-12)
    if abs(depth) > 1e-12:  # sign: positive inside
        assert (depth > 0) == ((u / a) ** 2 + (v / b) ** 2 < 1.0)


@given(axes=semi_axes, angle=angles, t=angles, eps=st.floats(1e-9, 1e-3))
def test_ellipse_penetration_is_continuous_across_the_surface(axes, angle, t, eps):
    a, b = axes
    cyl = make_cylinder(axes, angle)
    assume(eps < 0.5 * min(a, b) ** 2 / max(a, b))  # stay inside the smallest radius of curvature
    on_surface = ellipse_world(cyl, a * math.cos(t), b * math.sin(t))
    outward_local = unit([b * math.cos(t), a * math.sin(t)])
    c, s = math.cos(angle), math.sin(angle)
    outward = np.array([c * outward_local[0] - s * outward_local[1], s * outward_local[0] + c * outward_local[1], 0])
    assert abs(cyl.penetration(on_surface)[0]) < 1e-15
    inside, n_in = cyl.penetration(on_surface - eps * outward)
    outside, n_out = cyl.penetration(on_surface + eps * outward)
    assert inside == pytest.approx(eps, abs=1e-15 + 1e-9 * eps)
    assert outside == pytest.approx(-eps, abs=1e-15 + 1e-9 * eps)
    np.testing.assert_allclose(n_in, -outward, atol=1e-9)
    np.testing.assert_allclose(n_out, -outward, atol=1e-9)


def test_ellipse_contact_force_points_along_minus_inward_normal():
    cyl = make_cylinder((0.06, 0.045), 0.3)
    contact = ContactModel(cyl, KE)
    t = 0.7
    p = ellipse_world(cyl, 0.06 * math.cos(t), 0.045 * math.sin(t))
    force, f_n, depth, n1 = contact.force(p + 0.001 * cyl.penetration(p)[1], np.zeros(3))
    assert depth == pytest.approx(0.001, abs=1e-12)
    assert f_n == pytest.approx(10.0, rel=1e-9)
    np.testing.assert_allclose(force, -f_n * n1, atol=1e-12)


@pytest.mark.parametrize("z", [-0.01, 1.01, 5.0])
def test_ellipse_has_no_contact_outside_its_height_range(z):
    cyl = make_cylinder((0.06, 0.045), 0.0)
    p = ellipse_world(cyl, 0.0, 0.0, z=z)  # on the axis, deep "inside" the footprint
    depth, _ = cyl.penetration(p)
    assert depth < 0
    force, f_n, _, _ = ContactModel(cyl, KE, damping=100.0).force(p, np.array([0.0, 0.0, -1.0]))
    assert force is None and f_n == 0.0
    assert cyl.penetration(ellipse_world(cyl, 0.0, 0.0, z=0.5))[0] == pytest.approx(0.045, abs=1e-15)


def test_distance_to_contour_matches_penetration():
    cyl = make_cylinder((0.06, 0.045), 0.4)
    rng = np.random.default_rng(3)
    xy = np.array([0.5, -0.1]) + rng.uniform(-0.1, 0.1, (50, 2))
    expected = [abs(cyl.penetration(np.array([x, y, 0.5]))[0]) for x, y in xy]
    np.testing.assert_allclose(cyl.distance_to_contour(xy), expected, atol=1e-15)


# ------------------------------------------------------------------------------------ force sensor
def test_ideal_sensor_returns_the_exerted_force():
    sensor = ForceSensor()
    for f in ([0.0, 0.0, 0.0], [1.0, -2.0, 3.5]):
        np.testing.assert_array_equal(sensor.measure(np.array(f), 1e-3), f)


def test_sensor_bias_is_added():
    sensor = ForceSensor(bias=(0.5, -1.0, 2.0))
    np.testing.assert_allclose(sensor.measure(np.array([1.0, 1.0, 1.0]), 1e-3), [1.5, 0.0, 3.0])


def test_sensor_noise_is_reproducible_from_the_seed_and_has_std_sigma():
    sigma, n = 0.3, 20_000

    def record(seed):
        sensor = ForceSensor(noise_std=sigma, rng=np.random.default_rng(seed))
        return np.array([sensor.measure(np.array([1.0, 2.0, 3.0]), 1e-3) for _ in range(n)])

    first, again, other = record(11), record(11), record(12)
    np.testing.assert_array_equal(first, again)
    assert not np.array_equal(first, other)
    noise = first - np.array([1.0, 2.0, 3.0])
    np.testing.assert_allclose(noise.std(axis=0), sigma, rtol=0.03)
    np.testing.assert_allclose(noise.mean(axis=0), 0.0, atol=5 * sigma / math.sqrt(n))
    with pytest.raises(ValueError):
        ForceSensor(noise_std=sigma)  # an unseeded noise source is refused


def test_sensor_delay_shifts_by_n_samples():
    delay = 3
    sensor = ForceSensor(delay_samples=delay)
    inputs = [np.array([k, -k, 2.0 * k]) for k in range(1, 11)]
    outputs = [sensor.measure(f, 1e-3) for f in inputs]
    for k in range(delay):
        np.testing.assert_array_equal(outputs[k], 0.0)
    for k in range(delay, len(inputs)):
        np.testing.assert_array_equal(outputs[k], inputs[k - delay])
    sensor.reset()
    np.testing.assert_array_equal(sensor.measure(inputs[0], 1e-3), 0.0)


@pytest.mark.parametrize("steps_per_tau", [50, 200])
def test_sensor_filter_is_first_order_with_its_time_constant(steps_per_tau):
    tau = 0.02
    dt = tau / steps_per_tau
    sensor = ForceSensor(filter_time_constant=tau)
    sensor.measure(np.zeros(3), dt)  # at rest before the step
    response = np.array([sensor.measure(np.array([1.0, 2.0, -1.0]), dt) for _ in range(4 * steps_per_tau)])
    t = dt * np.arange(1, len(response) + 1)
    exact = 1.0 - np.exp(-t / tau)
    assert np.max(np.abs(response[:, 0] - exact)) < 1.0 / steps_per_tau  # first order in dt/τ
    assert response[steps_per_tau - 1, 0] == pytest.approx(1.0 - math.exp(-1.0), abs=1.0 / steps_per_tau)
    np.testing.assert_allclose(response[:, 1], 2.0 * response[:, 0], rtol=1e-14)
    assert np.all(np.diff(response[:, 0]) > 0)  # no overshoot: first order, not second

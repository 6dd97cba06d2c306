"""Takagi–Sugeno fuzzy systems (M99 §3, HF95 Prop. 2) and the M99 switching laws built from them.

The fuzzy systems are checked against independent formulas (triangular membership functions written
out, numpy's piecewise-linear interpolation, sums over the rule base) with hypothesis.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from fsmc_lab.core.controllers.sliding_mode import (
    FSMC1_DEFAULT,
    FSMC2_DEFAULT,
    FSMC2_OUTPUT_SETS,
    FuzzyLaw1,
    SaturationLaw,
    make_switching_law,
    resolve_table,
)
from fsmc_lab.core.fuzzy import AdaptiveFuzzyTable, FuzzyPartition, FuzzySystem1, FuzzySystem2, deadzone

EPS = np.finfo(float).eps
reals = st.floats(-20.0, 20.0, allow_nan=False)


@st.composite
def cores_strategy(draw, min_size=2, max_size=9):
    """Strictly increasing cores with gaps of at least 1e-3."""
    start = draw(st.floats(-5.0, 5.0))
    gaps = draw(st.lists(st.floats(1e-3, 3.0), min_size=min_size - 1, max_size=max_size - 1))
    return np.concatenate([[start], start + np.cumsum(gaps)])


@st.composite
def system1_strategy(draw, monotone=False):
    cores = draw(cores_strategy())
    outputs = np.array(draw(st.lists(st.floats(-10.0, 10.0), min_size=len(cores), max_size=len(cores))))
    if monotone:
        outputs = np.sort(outputs)
    return cores, outputs


@st.composite
def system2_strategy(draw, monotone=False):
    cores_x = draw(cores_strategy(max_size=7))
    cores_y = draw(cores_strategy(max_size=6))
    shape = (len(cores_y), len(cores_x))
    if monotone:
        # Non-decreasing along both axes: cumulative sums of non-negative steps.
        steps = np.array(draw(st.lists(st.floats(0.0, 2.0), min_size=shape[0] * shape[1],
                                       max_size=shape[0] * shape[1]))).reshape(shape)
        table = np.cumsum(np.cumsum(steps, axis=0), axis=1) - 5.0
    else:
        table = np.array(draw(st.lists(st.floats(-10.0, 10.0), min_size=shape[0] * shape[1],
                                       max_size=shape[0] * shape[1]))).reshape(shape)
    return cores_x, cores_y, table


def triangle_memberships(cores, x):
    """Triangular sets with shoulders at the ends, written out independently of FuzzyPartition."""
    c = np.asarray(cores)
    x = min(max(x, c[0]), c[-1])
    mu = np.zeros(len(c))
    for i in range(len(c)):
        left = 1.0 if i == 0 else (x - c[i - 1]) / (c[i] - c[i - 1])
        right = 1.0 if i == len(c) - 1 else (c[i + 1] - x) / (c[i + 1] - c[i])
        mu[i] = max(0.0, min(left, right, 1.0))
    return mu


# ------------------------------------------------------------------------------------- partition
@given(cores=cores_strategy(), x=reals)
def test_partition_memberships_sum_to_one_and_at_most_two_fire(cores, x):
    mu = FuzzyPartition(cores).memberships(x)
    assert mu.sum() == pytest.approx(1.0, abs=4 * EPS)
    assert np.all(mu >= 0.0)
    assert np.count_nonzero(mu) <= 2
    nonzero = np.flatnonzero(mu)
    assert len(nonzero) < 2 or nonzero[1] == nonzero[0] + 1  # neighbours only
    np.testing.assert_allclose(mu, triangle_memberships(cores, x), atol=1e-12)


@pytest.mark.parametrize("cores", [[0.0], [0.0, 0.0], [1.0, 0.0], [[0.0, 1.0]]])
def test_partition_rejects_cores_that_are_not_strictly_increasing(cores):
    with pytest.raises(ValueError):
        FuzzyPartition(cores)


# ------------------------------------------------------------------------------------- one input
@given(system=system1_strategy())
def test_fuzzy1_output_equals_the_consequent_at_every_core(system):
    cores, outputs = system
    f = FuzzySystem1(cores, outputs)
    for c, b in zip(cores, outputs, strict=True):
        assert f(float(c)) == b


@given(system=system1_strategy(), x=reals)
def test_fuzzy1_is_piecewise_linear_interpolation_clipped_outside_the_universe(system, x):
    cores, outputs = system
    f = FuzzySystem1(cores, outputs)
    assert f(x) == pytest.approx(float(np.interp(x, cores, outputs)), abs=1e-12)
    assert f(cores[0] - abs(x) - 1.0) == outputs[0]
    assert f(cores[-1] + abs(x) + 1.0) == outputs[-1]


@given(system=system1_strategy(monotone=True), x1=reals, x2=reals)
def test_fuzzy1_is_monotone_where_outputs_are_monotone(system, x1, x2):
    f = FuzzySystem1(*system)
    lo, hi = sorted((x1, x2))
    assert f(lo) <= f(hi) + 1e-12


@given(n_sets=st.integers(2, 15), x=st.floats(-3.0, 3.0))
def test_fuzzy1_with_uniform_cores_and_outputs_equal_cores_is_saturation(n_sets, x):
    cores = np.linspace(-1.0, 1.0, n_sets)
    f = FuzzySystem1(cores, cores)
    assert abs(f(x) - float(np.clip(x, -1.0, 1.0))) <= EPS  # exact up to one rounding


@given(system=system1_strategy(), x=reals)
def test_fuzzy1_slope_is_that_of_the_linear_piece(system, x):
    cores, outputs = system
    f = FuzzySystem1(cores, outputs)
    i = int(np.clip(np.searchsorted(cores, x, side="right") - 1, 0, len(cores) - 2))
    expected = (outputs[i + 1] - outputs[i]) / (cores[i + 1] - cores[i])
    assert f.slope_at(x) == pytest.approx(expected, rel=1e-12, abs=1e-12)


# ------------------------------------------------------------------------------------ two inputs
@given(system=system2_strategy())
def test_fuzzy2_equals_the_table_entry_at_every_core_pair(system):
    cores_x, cores_y, table = system
    f = FuzzySystem2(cores_x, cores_y, table)
    for j, y in enumerate(cores_y):
        for i, x in enumerate(cores_x):
            assert f(float(x), float(y)) == table[j, i]


@given(system=system2_strategy(), x=reals, y=reals)
def test_fuzzy2_strengths_sum_to_one_and_output_is_their_weighted_table_sum(system, x, y):
    cores_x, cores_y, table = system
    f = FuzzySystem2(cores_x, cores_y, table)
    xi = f.strengths(x, y)
    assert xi.shape == table.shape
    assert xi.sum() == pytest.approx(1.0, abs=8 * EPS)
    assert np.all(xi >= 0.0) and np.count_nonzero(xi) <= 4
    # Product t-norm of independently written triangular memberships.
    np.testing.assert_allclose(xi, np.outer(triangle_memberships(cores_y, y), triangle_memberships(cores_x, x)),
                               atol=1e-12)
    assert f(x, y) == pytest.approx(float(np.sum(xi * table)), abs=1e-12)


@given(system=system2_strategy(monotone=True), x1=reals, x2=reals, y1=reals, y2=reals)
def test_fuzzy2_is_monotone_in_each_input_where_the_table_is(system, x1, x2, y1, y2):
    f = FuzzySystem2(*system)
    (xa, xb), (ya, yb) = sorted((x1, x2)), sorted((y1, y2))
    assert f(xa, ya) <= f(xb, ya) + 1e-12
    assert f(xa, yb) <= f(xb, yb) + 1e-12
    assert f(xa, ya) <= f(xa, yb) + 1e-12
    assert f(xb, ya) <= f(xb, yb) + 1e-12


def test_fuzzy2_rejects_a_table_of_the_wrong_shape():
    with pytest.raises(ValueError):
        FuzzySystem2([0.0, 1.0, 2.0], [0.0, 1.0], np.zeros((3, 2)))


# ------------------------------------------------------------------------------ adaptive table
@given(cores_x=cores_strategy(), cores_s=cores_strategy(), x=reals, s=reals)
def test_adaptive_table_output_is_zero_at_zero_theta(cores_x, cores_s, x, s):
    table = AdaptiveFuzzyTable(cores_x, cores_s)
    np.testing.assert_array_equal(table.theta, 0.0)
    assert table(x, s) == 0.0


@given(cores_x=cores_strategy(), cores_s=cores_strategy(), x=reals, s=reals, gain=st.floats(-5.0, 5.0),
       prior=st.integers(0, 2**32 - 1))
def test_adaptive_update_raises_output_at_the_point_by_gain_times_sum_of_squared_basis(
        cores_x, cores_s, x, s, gain, prior):
    table = AdaptiveFuzzyTable(cores_x, cores_s)
    table.theta[:] = np.random.default_rng(prior).uniform(-1.0, 1.0, table.theta.shape)
    xi = np.outer(triangle_memberships(cores_s, s), triangle_memberships(cores_x, x))
    before, theta_before = table(x, s), table.theta.copy()
    assert before == pytest.approx(float(np.sum(xi * theta_before)), abs=1e-12)
    table.update(gain)
    np.testing.assert_allclose(table.theta - theta_before, gain * xi, atol=1e-12)  # Θ̇ = γ s_Δ ξ
    assert np.count_nonzero(table.theta - theta_before) <= 4
    assert table(x, s) - before == pytest.approx(gain * float(np.sum(xi**2)), abs=1e-11)
    table.reset()
    np.testing.assert_array_equal(table.theta, 0.0)


@given(s=reals, lower=st.floats(-1.0, 0.0), width=st.floats(0.0, 2.0))
def test_deadzone_is_zero_inside_and_shifts_by_the_nearest_bound_outside(s, lower, width):
    upper = lower + width
    out = deadzone(s, lower, upper)
    if lower <= s <= upper:
        assert out == 0.0
    elif s < lower:
        assert out == s - lower and out < 0
    else:
        assert out == s - upper and out > 0
    # Continuous and 1-Lipschitz: |s_Δ(s) − s_Δ(s')| ≤ |s − s'|.
    assert abs(deadzone(s + 1e-3, lower, upper) - out) <= 1e-3 + 1e-12


# ------------------------------------------------------------------------- M99 switching laws
@given(n_sets=st.integers(2, 15), e=st.floats(-0.01, 0.01), ed=st.floats(-1.0, 1.0),
       lam=st.floats(1.0, 100.0), phi=st.floats(1e-3, 0.1))
def test_fsmc1_with_uniform_cores_equals_saturation(n_sets, e, ed, lam, phi):
    cores = np.linspace(-1.0, 1.0, n_sets).tolist()
    fuzzy = make_switching_law("fsmc1", cores=cores, outputs=cores)
    assert isinstance(fuzzy, FuzzyLaw1)
    assert fuzzy(e, ed, lam, phi) == pytest.approx(SaturationLaw()(e, ed, lam, phi), abs=2 * EPS)
    assert fuzzy.slope_at_origin == pytest.approx(SaturationLaw.slope_at_origin, rel=1e-12)


def test_fsmc1_default_table_has_slope_1_over_0_9_at_the_origin():
    """M99's FSMC1/SMC ≈ 0.81 = 0.9² follows from this slope (docs/controllers.md#fsmc1)."""
    law = make_switching_law("fsmc1", **FSMC1_DEFAULT)
    assert law.slope_at_origin == pytest.approx(1 / 0.9, rel=1e-12)
    # y = −F1(s/φ) opposes s and saturates at ±1 outside the universe.
    assert law(0.0, 0.5, 50.0, 0.005) == -1.0 and law(0.0, -0.5, 50.0, 0.005) == 1.0


LAM, PHI = 50.0, 0.005


def fsmc2_law(d_gain=1.0):
    return make_switching_law("fsmc2", cores_sp=FSMC2_DEFAULT["cores_sp"], cores_d=FSMC2_DEFAULT["cores_d"],
                              table=resolve_table(FSMC2_DEFAULT["table"], FSMC2_OUTPUT_SETS), d_gain=d_gain)


def test_fsmc2_table_resolves_to_eight_uniform_output_singletons():
    table = resolve_table(FSMC2_DEFAULT["table"], FSMC2_OUTPUT_SETS)
    assert table.shape == (4, 8)
    np.testing.assert_allclose(sorted(FSMC2_OUTPUT_SETS.values()), np.linspace(-1.0, 1.0, 8), atol=1e-15)
    # Every row decreases along s_p (the law opposes s) and |y| does not shrink with d on either side.
    assert np.all(np.diff(table, axis=1) <= 0)
    assert np.all(np.diff(np.abs(table), axis=0) >= 0)


@given(e=st.floats(-0.01, 0.01), ed=st.floats(-1.0, 1.0), d_gain=st.sampled_from([1.0, 2.0]))
def test_fsmc2_output_opposes_s_off_the_sliding_line(e, ed, d_gain):
    s = ed + LAM * e
    assume(abs(s) > 1e-9 * PHI)
    y = fsmc2_law(d_gain)(e, ed, LAM, PHI)
    assert y != 0.0
    assert math.copysign(1.0, y) == -math.copysign(1.0, s)
    assert abs(y) <= 1.0


@given(e=st.floats(-0.01, 0.01), ed=st.floats(-1.0, 1.0), d_gain=st.sampled_from([1.0, 2.0]))
def test_fsmc2_is_antisymmetric_in_the_phase_plane(e, ed, d_gain):
    law = fsmc2_law(d_gain)
    assert law(-e, -ed, LAM, PHI) == pytest.approx(-law(e, ed, LAM, PHI), abs=1e-12)


def test_fsmc2_is_zero_on_the_sliding_line_near_the_origin_and_full_far_from_it():
    law = fsmc2_law()
    assert law(0.0, 0.0, LAM, PHI) == pytest.approx(0.0, abs=1e-15)
    assert law(0.0, 10.0, LAM, PHI) == -1.0  # s_p and d clipped at √2: PB/NB corner
    assert law(0.0, -10.0, LAM, PHI) == 1.0

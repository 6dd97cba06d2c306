"""A report draws a long time series through its envelope (fsmc_lab/report/plots.py::envelope): a subset of its
samples, in time order, with every per-pixel extreme, gap and end kept."""

from __future__ import annotations

import numpy as np


def test_a_long_series_is_drawn_through_its_envelope_with_every_extreme_kept():
    from fsmc_lab.report.plots import ENVELOPE_BINS, envelope

    t = np.linspace(0.0, 20.0, 60001)
    rng = np.random.default_rng(3)
    y = np.sin(t) + 0.2 * np.sign(np.sin(900.0 * t)) + 0.01 * rng.normal(size=t.size)  # a chattering band
    y[31234] = 5.0  # one spike: kept
    y[40000:40010] = np.nan  # a gap: kept as a gap
    tt, yy = envelope(t, y)
    assert len(tt) <= 2 * ENVELOPE_BINS + 40 and np.all(np.diff(tt) > 0)  # a subset of the samples, in time order
    assert tt[0] == t[0] and tt[-1] == t[-1]
    assert np.nanmax(yy) == np.nanmax(y) == 5.0 and np.nanmin(yy) == np.nanmin(y)
    assert np.isin(tt, t).all() and np.array_equal(yy[~np.isnan(yy)], y[np.isin(t, tt) & ~np.isnan(y)])
    assert np.isnan(yy).any()
    # every ~1/ENVELOPE_BINS stretch keeps its own extremes: the band of the chattering signal stays a band
    per_bin = len(y) // ENVELOPE_BINS
    for k in (0, 17, 1000, ENVELOPE_BINS - 1):
        block = y[k * per_bin:(k + 1) * per_bin]
        inside = (tt >= t[k * per_bin]) & (tt <= t[(k + 1) * per_bin - 1])
        if not np.isnan(block).any():
            assert yy[inside].max() == block.max() and yy[inside].min() == block.min()


def test_a_short_series_is_drawn_as_it_is():
    from fsmc_lab.report.plots import envelope

    t = np.arange(5000.0)
    y = np.cos(t)
    tt, yy = envelope(t, y)
    assert np.array_equal(tt, t) and np.array_equal(yy, y)

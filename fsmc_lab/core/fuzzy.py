"""Takagi–Sugeno singleton fuzzy systems on triangular fuzzy partitions (M99 §3, HF95 Prop. 2).

Triangular membership functions whose cores are ``cores`` form a fuzzy partition (memberships sum to
one), the rule connective is the product t-norm and the output is the fuzzy mean. With one input only
the two neighbouring rules fire and the output is piecewise-linear interpolation between the cores
(M99 eq. 14); with two inputs four rules fire and the output is bilinear interpolation (M99 eq. 13).
Inputs outside the universe are clipped to its edges. Everything is plain arrays so systems can be
printed and tested.

Examples
--------
>>> import numpy as np
>>> f1 = FuzzySystem1(cores=[-1, 0, 1], outputs=[-1, 0, 1])
>>> f1(0.5), f1(3.0)
(0.5, 1.0)
"""

from __future__ import annotations

from bisect import bisect_right
from itertools import product

import numpy as np


class FuzzyPartition:
    """Triangular fuzzy partition of one input universe by strictly increasing ``cores``."""

    def __init__(self, cores) -> None:
        cores = np.asarray(cores, dtype=float)
        if cores.ndim != 1 or len(cores) < 2 or np.any(np.diff(cores) <= 0):
            raise ValueError("fuzzy cores must be a strictly increasing list of at least 2 values")
        self.cores = cores
        self._cores = cores.tolist()
        self._last = len(cores) - 2

    def __len__(self) -> int:
        return len(self.cores)

    def locate(self, x: float) -> tuple[int, float]:
        """(i, w): sets i and i+1 fire with memberships 1 − w and w (x clipped to the universe)."""
        cores = self._cores
        if x <= cores[0]:
            return 0, 0.0
        if x >= cores[-1]:
            return self._last, 1.0
        i = min(bisect_right(cores, x) - 1, self._last)
        return i, (x - cores[i]) / (cores[i + 1] - cores[i])

    def locate_many(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`locate` for an array: (i, w, inside), inside = x strictly within the universe (where the
        output moves with x; outside it is clipped and its derivative along x is zero)."""
        x = np.asarray(x, dtype=float)
        cores = self.cores
        i = np.clip(np.searchsorted(cores, x, side="right") - 1, 0, self._last)
        w = np.clip((x - cores[i]) / (cores[i + 1] - cores[i]), 0.0, 1.0)
        return i, w, (x > cores[0]) & (x < cores[-1])

    def memberships(self, x: float) -> np.ndarray:
        """All membership degrees at ``x`` (mostly zeros; they sum to one)."""
        mu = np.zeros(len(self.cores))
        i, w = self.locate(x)
        mu[i] += 1.0 - w
        mu[i + 1] += w
        return mu


class FuzzySystem1:
    """One-input TS singleton system: output = Σ μ_i b_i (only two rules fire).

    Parameters
    ----------
    cores : array (N,)
        Input set cores.
    outputs : array (N,)
        Singleton consequent of the rule of each set.
    """

    def __init__(self, cores, outputs) -> None:
        self.partition = FuzzyPartition(cores)
        self.outputs = np.asarray(outputs, dtype=float)
        if self.outputs.shape != (len(self.partition),):
            raise ValueError("one output singleton per input set is required")
        self._outputs = self.outputs.tolist()

    def __call__(self, x: float) -> float:
        i, w = self.partition.locate(x)
        return (1.0 - w) * self._outputs[i] + w * self._outputs[i + 1]

    def slope_at(self, x: float) -> float:
        """dy/dx on the linear piece containing ``x``."""
        i, _ = self.partition.locate(x)
        c = self.partition.cores
        return (self.outputs[i + 1] - self.outputs[i]) / (c[i + 1] - c[i])

    def gradient_many(self, x: np.ndarray) -> np.ndarray:
        """dy/dx at an array of points: the slope of the piece holding each (zero outside the universe, where
        the input is clipped)."""
        i, _, inside = self.partition.locate_many(x)
        c = self.partition.cores
        return np.where(inside, (self.outputs[i + 1] - self.outputs[i]) / (c[i + 1] - c[i]), 0.0)

    def max_slope(self) -> float:
        """Largest |dy/dx| over the universe (the steepest linear piece)."""
        return float(np.max(np.abs(np.diff(self.outputs) / np.diff(self.partition.cores))))


class FuzzySystem2:
    """Two-input TS singleton system with a rule table (only four rules fire).

    Parameters
    ----------
    cores_x : array (N,)
        Cores of the first input (table columns).
    cores_y : array (M,)
        Cores of the second input (table rows).
    table : array (M, N)
        Singleton consequent of rule (row j, column i).
    """

    def __init__(self, cores_x, cores_y, table) -> None:
        self.partition_x = FuzzyPartition(cores_x)
        self.partition_y = FuzzyPartition(cores_y)
        self.table = np.asarray(table, dtype=float)
        if self.table.shape != (len(self.partition_y), len(self.partition_x)):
            raise ValueError(
                f"rule table must have shape ({len(self.partition_y)}, {len(self.partition_x)}) "
                f"(rows = second input sets, columns = first input sets), got {self.table.shape}"
            )
        self._table = self.table.tolist()

    def firing(self, x: float, y: float) -> tuple[int, int, float, float]:
        """(i, j, wx, wy): rules (j..j+1, i..i+1) fire with product strengths of (1−w, w) pairs."""
        i, wx = self.partition_x.locate(x)
        j, wy = self.partition_y.locate(y)
        return i, j, wx, wy

    def __call__(self, x: float, y: float) -> float:
        i, wx = self.partition_x.locate(x)
        j, wy = self.partition_y.locate(y)
        row0, row1 = self._table[j], self._table[j + 1]
        return ((1.0 - wy) * ((1.0 - wx) * row0[i] + wx * row0[i + 1])
                + wy * ((1.0 - wx) * row1[i] + wx * row1[i + 1]))

    def row_slopes(self) -> np.ndarray:
        """Largest |∂out/∂x| along the first input, per row (M,): the steepest piece of each row.

        Bilinear interpolation makes ∂out/∂x between two rows the interpolation of theirs, so the largest
        slope anywhere in the table is the largest of these.
        """
        return np.max(np.abs(np.diff(self.table, axis=1)) / np.diff(self.partition_x.cores)[None, :], axis=1)

    def gradient_many(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(∂out/∂x, ∂out/∂y) of the bilinear interpolation at arrays of points (zero along a clipped input)."""
        i, wx, in_x = self.partition_x.locate_many(x)
        j, wy, in_y = self.partition_y.locate_many(y)
        t, cx, cy = self.table, self.partition_x.cores, self.partition_y.cores
        dx = (1.0 - wy) * (t[j, i + 1] - t[j, i]) + wy * (t[j + 1, i + 1] - t[j + 1, i])
        dy = (1.0 - wx) * (t[j + 1, i] - t[j, i]) + wx * (t[j + 1, i + 1] - t[j, i + 1])
        return (np.where(in_x, dx / (cx[i + 1] - cx[i]), 0.0),
                np.where(in_y, dy / (cy[j + 1] - cy[j]), 0.0))

    def max_directional_slope(self, weight_x: float, weight_y: float) -> float:
        """Largest weight_x |∂out/∂x| + weight_y |∂out/∂y| anywhere in the table.

        In a cell ∂out/∂x is affine in y and ∂out/∂y affine in x, so the sum of their magnitudes is convex
        there and its largest value is at one of the cell's four corners.
        """
        t = self.table
        slope_x = np.diff(t, axis=1) / np.diff(self.partition_x.cores)[None, :]   # (M, N-1): per row, per cell
        slope_y = np.diff(t, axis=0) / np.diff(self.partition_y.cores)[:, None]   # (M-1, N): per column, per cell
        best = 0.0
        # a corner of cell (j, i): row j or j+1 for ∂/∂x, column i or i+1 for ∂/∂y
        for row, column in product((slice(None, -1), slice(1, None)), repeat=2):
            corner = weight_x * np.abs(slope_x[row, :]) + weight_y * np.abs(slope_y[:, column])
            best = max(best, float(corner.max()))
        return best

    def strengths(self, x: float, y: float) -> np.ndarray:
        """Full (M, N) array of normalized firing strengths (fuzzy basis functions); sums to one."""
        return np.outer(self.partition_y.memberships(y), self.partition_x.memberships(x))


class AdaptiveFuzzyTable:
    """Adaptive TS system f = Θᵀ ξ(x, s) on a 2-D partition with learned consequents (HF95 §3).

    Θ starts at zero. :meth:`update` integrates Θ̇ = γ s_Δ ξ on the four firing rules only
    (HF95 Prop. 2) with forward Euler over the control period. With ``slope_max`` set, each update is
    followed by a projection of the two touched columns back onto ∂f/∂s ≤ ``slope_max`` (:meth:`_project`:
    the updated pair of cells moves symmetrically onto the bound, keeping its mean, the learned force level).

    Parameters
    ----------
    cores_x, cores_s : array
        Cores of the position input and the sliding-variable input.
    """

    def __init__(self, cores_x, cores_s) -> None:
        self.partition_x = FuzzyPartition(cores_x)
        self.partition_s = FuzzyPartition(cores_s)
        self.theta = np.zeros((len(self.partition_s), len(self.partition_x)))
        self._last = (0, 0, 0.0, 0.0)
        self.slope_max: float | None = None
        self.steps_s = np.diff(self.partition_s.cores).tolist()

    def reset(self) -> None:
        self.theta[:] = 0.0

    def __call__(self, x: float, s: float) -> float:
        i, wx = self.partition_x.locate(x)
        j, ws = self.partition_s.locate(s)
        self._last = (i, j, wx, ws)
        th = self.theta
        return ((1.0 - ws) * ((1.0 - wx) * th[j, i] + wx * th[j, i + 1])
                + ws * ((1.0 - wx) * th[j + 1, i] + wx * th[j + 1, i + 1]))

    def update(self, gain_dt: float) -> None:
        """Θ += gain_dt · ξ at the point of the last evaluation (gain_dt = γ s_Δ T)."""
        i, j, wx, ws = self._last
        th = self.theta
        th[j, i] += gain_dt * (1.0 - ws) * (1.0 - wx)
        th[j, i + 1] += gain_dt * (1.0 - ws) * wx
        th[j + 1, i] += gain_dt * ws * (1.0 - wx)
        th[j + 1, i + 1] += gain_dt * ws * wx
        if self.slope_max is not None:
            self._project(i, j)
            self._project(i + 1, j)

    def _project(self, col: int, row: int) -> None:
        """Restore ∂f/∂s ≤ slope_max in column ``col`` after an update of cells ``row`` and ``row + 1``.

        The updated pair moves symmetrically onto the bound; then, outwards in both directions, each cell
        beyond is moved just enough to respect the bound with its inner neighbour, until a pair already
        does (a column that satisfied the bound before the update satisfies it after).
        """
        th, steps, cap = self.theta, self.steps_s, self.slope_max
        excess = th[row + 1, col] - th[row, col] - cap * steps[row]
        if excess > 0.0:
            th[row + 1, col] -= 0.5 * excess
            th[row, col] += 0.5 * excess
        for r in range(row - 1, -1, -1):  # below: raise θ[r] up to θ[r+1] − cap Δs
            floor = th[r + 1, col] - cap * steps[r]
            if th[r, col] >= floor:
                break
            th[r, col] = floor
        for r in range(row + 1, len(steps)):  # above: lower θ[r+1] down to θ[r] + cap Δs
            ceiling = th[r, col] + cap * steps[r]
            if th[r + 1, col] <= ceiling:
                break
            th[r + 1, col] = ceiling

    def max_s_slope(self) -> float:
        """Largest ∂f/∂s between neighbouring cells anywhere in the table."""
        return float(np.max(np.diff(self.theta, axis=0) / np.asarray(self.steps_s)[:, None]))


def deadzone(s: float, lower: float, upper: float) -> float:
    """s_Δ of HF95: s − lower below ``lower``, s − upper above ``upper``, 0 in between."""
    if s < lower:
        return s - lower
    if s > upper:
        return s - upper
    return 0.0

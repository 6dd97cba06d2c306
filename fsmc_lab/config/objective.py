"""The objective of a gain-tuning sweep (config key ``objective``), declared here with the other schemas; the
sweep itself is :mod:`fsmc_lab.experiment.tuning`."""

from __future__ import annotations

import math
from dataclasses import dataclass

from fsmc_lab.core.schema import param


@dataclass
class ObjectiveConf:
    """The tuning objective (config key ``objective``).

    terms : dict of str to float
        Metric name → weight (objective units per metric unit); the draw's value is the weighted sum.
    draws : list of int
        ``uncertainty.seed`` of the tuning draws (keep them apart from the evaluation's seeds).
    failed : float
        Value of a draw whose run diverges, fails or lacks a term's metric.
    """

    terms: dict[str, float] = param({"force_error_rms": 1.0}, "objective units per metric unit", ">= 0")
    draws: list[int] = param([1000, 1001], "", ">= 0")
    failed: float = param(1000.0, "objective units", ">= 0")


def check_objective(objective: dict | None) -> str | None:
    """The one-line complaint about an ``objective`` node (None when it is usable)."""
    if objective is None:
        return None
    terms, draws = objective.get("terms") or {}, objective.get("draws") or []
    if not terms:
        return "objective.terms: empty; give metric: weight pairs, e.g. {force_error_rms: 1.0}"
    for name, weight in terms.items():
        if not isinstance(weight, (int, float)) or not math.isfinite(weight) or weight < 0:
            return f"objective.terms.{name}={weight}: must be finite, >= 0"
    if not draws:
        return "objective.draws: empty; give the uncertainty.seed values of the tuning draws, e.g. [1000, 1001]"
    return None

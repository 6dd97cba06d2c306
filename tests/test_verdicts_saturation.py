"""The saturated share in the index (fsmc_lab.report.checks): a comparison made while both laws clip the
actuators more than 10 % of the time is `not studied` with that reason, and a row whose runs clip prints the
share beside our figure. Synthetic run tables, no simulation."""

from __future__ import annotations

import pandas as pd
import pytest

from fsmc_lab.report.checks import SATURATION_LIMIT, evaluate_row, saturated_shares
from fsmc_lab.report.registry import NOT_STUDIED, REPRODUCED


def runs(fsmhic: float | None, smc: float | None) -> pd.DataFrame:
    """fsmhic and smc, chattering 10 and 100, with the given saturated fractions (None: no actuator limits)."""
    rows = [{"controller": "fsmhic", "chattering_index": 10.0}, {"controller": "smc", "chattering_index": 100.0}]
    for row, share in zip(rows, (fsmhic, smc), strict=True):
        if share is not None:
            row["saturated_fraction"] = share
    return pd.DataFrame([{"run_dir": f"r/{i}", "status": "ok", **row} for i, row in enumerate(rows)])


ROW = {"claim": "fsmhic chatters less", "check": {"ratio": {"metric": "chattering_index",
                                                              "where": {"controller": "fsmhic"},
                                                              "over": {"controller": "smc"}},
                                                    "op": "<", "value": 0.5}}


def test_a_comparison_while_both_laws_clip_is_not_studied_with_the_shares():
    result = evaluate_row(runs(0.3, 0.525), ROW)
    assert result["verdict"] == NOT_STUDIED and result["evidence"] is False
    assert "both laws clip the actuators more than 10 % of the time" in result["why"]
    assert "30 % / 52 %" in result["why"] or "30 % / 53 %" in result["why"]


@pytest.mark.parametrize(("fsmhic", "smc"), [(0.0, 0.525), (SATURATION_LIMIT, 0.9), (None, 0.9)])
def test_one_side_within_the_limit_keeps_the_verdict_and_prints_the_share(fsmhic, smc):
    result = evaluate_row(runs(fsmhic, smc), ROW)
    assert result["verdict"] == REPRODUCED and result["holds"] is True
    assert "actuators clip" in result["ours"] and result["ours"].startswith("0.1")


def test_no_clipping_prints_nothing_and_any_clipping_is_printed():
    result = evaluate_row(runs(0.0, 0.0), ROW)
    assert result["verdict"] == REPRODUCED and result["ours"] == "0.1"
    assert evaluate_row(runs(0.0, 0.0094), ROW)["ours"] == "0.1 (actuators clip 0 % / 0.94 % of the time)"


def test_shares_are_the_largest_over_each_sides_runs():
    df = pd.concat([runs(0.2, 0.0), runs(0.05, 0.4)], ignore_index=True)
    assert saturated_shares(df, ROW["check"]) == [0.2, 0.4]
    assert saturated_shares(df, {"metric": "chattering_index", "where": {"controller": "smc"}}) == [0.4]
    row = {**ROW, "check": {**ROW["check"], "op": "<", "value": 1.0}}
    assert evaluate_row(df, row)["ours"].endswith("(actuators clip ≤ 20 % / ≤ 40 % of the time)")

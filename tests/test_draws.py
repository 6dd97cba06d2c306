"""Monte Carlo runs (``draws`` > 1): the draws of one run simulated as one batch, each equal to a run of its seed
alone; the run directory with its per-draw table; the report reading it as a sweep over ``uncertainty.seed``;
``reproduce`` checking every draw; the refusals."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hydra import compose, initialize_config_dir

from fsmc_lab.config.build import ConfigError, build, register_schemas, validate
from fsmc_lab.core.metrics import DRAW_SUMMARY, DRAWS_WALL_CLOCK_FIELDS, draw_summary
from fsmc_lab.core.sim import simulate
from fsmc_lab.locations import CONF_DIR
from fsmc_lab.store.runs import simulate_draws

SHORT = ["+experiment=marques1999", "controller=fsmc1", "task.duration=0.3", "record=false"]


def compose_job(*overrides: str):
    register_schemas()
    with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
        return compose("config", overrides=list(overrides))


def fsmc_lab(*args: str, cwd: Path, timeout: float = 300) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("HYDRA_FULL_ERROR", "FSMC_LAB_SWEEP_JOBS")}
    env["PYTHONIOENCODING"] = "utf-8"
    return subprocess.run([sys.executable, "-m", "fsmc_lab.cli", *args], cwd=cwd, env=env, capture_output=True,
                          text=True, encoding="utf-8", timeout=timeout, stdin=subprocess.DEVNULL)


def test_every_draw_equals_the_run_of_its_seed_alone():
    cfg = compose_job(*SHORT, "draws=4", "uncertainty.seed=7")
    results, table = simulate_draws(cfg)
    assert list(table["seed"]) == [7, 8, 9, 10]
    for draw, seed in enumerate(range(7, 11)):
        alone = build(compose_job(*SHORT, f"uncertainty.seed={seed}"))
        single = simulate(alone.robot, alone.task, alone.controller, alone.uncertainty, alone.sim)
        for name, value in single.metrics.items():
            if name in table and name not in DRAWS_WALL_CLOCK_FIELDS:
                stored = table[name][draw]
                assert stored == value or (np.isnan(stored) and (value is None or np.isnan(value))), name
        for i, value in enumerate(single.metrics["peak_torque_per_joint"]):  # a list metric, one column each
            assert table[f"peak_torque_per_joint[{i}]"][draw] == value
        assert results[0].metrics["draws_warnings"].get(str(seed), []) == list(single.warnings)
        if draw == 0:  # the run's own time series is draw 0's, bit for bit
            for name, column in single.timeseries_columns.items():
                assert np.array_equal(results[0].timeseries_columns[name], column), name
        else:
            assert results[draw].timeseries_columns == {}
    # the draws differ, and the summary is their distribution
    assert len(set(table["force_sse"])) == 4
    metrics = results[0].metrics
    assert metrics["draws"] == 4 and metrics["draws_diverged"] == 0
    assert metrics["force_sse_median"] == pytest.approx(np.median(table["force_sse"]), rel=1e-15)
    assert metrics["force_sse_p05"] < metrics["force_sse_median"] < metrics["force_sse_p95"]


def test_the_summary_leaves_out_diverged_draws_and_names_their_seeds():
    table = {"seed": np.array([3, 4, 5]), "diverged": np.array([0, 1, 0]), "diverged_at": np.array([np.nan, 0.1, np.nan]),
             "force_sse": np.array([10.0, 1e9, 30.0])}
    summary = draw_summary(table)
    assert summary["draws"] == 3 and summary["draws_diverged"] == 1 and summary["draws_diverged_seeds"] == [4]
    assert summary["force_sse_median"] == 20.0 and summary["force_sse_mean"] == 20.0
    assert set(DRAW_SUMMARY) - {"force_sse"} and "force_error_rms_median" not in summary  # only what the table has


def test_the_report_gives_each_draw_its_own_warnings(tmp_path):
    from fsmc_lab.report.load import _draw_rows

    pd.DataFrame({"seed": [5, 6, 7], "diverged": [0, 0, 1], "diverged_at": [np.nan, np.nan, 0.2],
                  "force_sse": [1.0, 2.0, np.nan]}).to_parquet(tmp_path / "draws.parquet", index=False)
    row = {"run_dir": str(tmp_path), "status": "ok", "force_sse": 1.0, "warnings": ["sampling: near"],
           "draws": 3, "draws_warnings": {"5": ["sampling: near"], "7": ["saturation: joint 1"]}}
    rows = _draw_rows(tmp_path, row)
    assert [r["warnings"] for r in rows] == [["sampling: near"], [], ["saturation: joint 1"]]
    assert [r["status"] for r in rows] == ["ok", "ok", "diverged"] and rows[1]["force_sse"] == 2.0
    assert "draws_warnings" not in rows[1] and rows[1]["run_dir"] == f"{tmp_path}#draw=1"


@pytest.mark.parametrize(("overrides", "start"), [
    (["draws=0"], "draws=0: must be an integer in [1, 100000]"),
    (["draws=2.5"], "draws=2.5"),
    (["draws=2", "uncertainty=exact"], "draws=2: uncertainty=exact draws nothing from its seed"),
    (["draws=2", "uncertainty.pattern=fixed"], "draws=2: uncertainty=mass30 draws nothing from its seed"),
])
def test_bad_draws_are_refused_with_one_line(overrides, start):
    try:
        cfg = compose_job(*SHORT, *overrides)
    except Exception as err:  # noqa: BLE001 - OmegaConf refuses a float for an int field itself
        assert "draws" in str(err)
        return
    with pytest.raises(ConfigError) as err:
        validate(cfg)
    assert str(err.value).startswith(start) and "\n" not in str(err.value)


@pytest.mark.slow
def test_a_monte_carlo_run_from_the_cli_its_report_and_reproduce(tmp_path):
    run_dir = tmp_path / "mc"
    proc = fsmc_lab("run", *SHORT, "draws=3", f"hydra.run.dir={run_dir}", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "3 draws, medians" in proc.stdout and "3 draws (every draw in draws.parquet" in proc.stdout
    table = pd.read_parquet(run_dir / "draws.parquet")
    assert list(table["seed"]) == [0, 1, 2] and (table["diverged"] == 0).all()
    metrics = json.loads((run_dir / "metrics.json").read_text())
    assert metrics["draws"] == 3 and metrics["force_sse_median"] == float(np.median(table["force_sse"]))
    assert metrics["force_sse"] == table["force_sse"][0]  # the run's own metrics are draw 0's
    # the report reads the draws as a sweep over uncertainty.seed
    proc = fsmc_lab("report", str(run_dir), cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    report = (run_dir / "report.md").read_text()
    assert "3 runs: 3 ok" in report and "Varying: `uncertainty.seed`" in report
    line = next(line for line in report.splitlines() if line.startswith("| fsmc1 | 3 | ok | "))
    cell = line.split("|")[4].strip()  # "median (min–max)" over the draws, in the report's 4 digits
    assert float(cell.split(" (")[0]) == pytest.approx(np.median(table["force_sse"]), rel=1e-3)
    assert float(cell.split(" (")[1].split("–")[0]) == pytest.approx(table["force_sse"].min(), rel=1e-3)
    # reproduce reruns every draw; a changed draw is found
    proc = fsmc_lab("reproduce", str(run_dir), cwd=tmp_path)
    assert proc.returncode == 0 and "identical" in proc.stdout, proc.stdout + proc.stderr
    table.loc[2, "force_sse"] += 1e-9
    table.to_parquet(run_dir / "draws.parquet", index=False)
    proc = fsmc_lab("reproduce", str(run_dir), cwd=tmp_path)
    assert proc.returncode != 0 and "draws.parquet" in proc.stdout + proc.stderr

"""``decimate=K``: ``timeseries.parquet`` and ``recording.rrd`` keep every K-th control sample, the first included,
while the metrics stay those of every sample; ``run.json`` says so and ``fsmc-lab reproduce`` compares the kept
rows. The bad values (0, negative, not an integer) are refused in ``tests/test_newcomer.py``'s table."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.metrics import force_sse
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty
from fsmc_lab.store import runs
from fsmc_lab.store.recording import read_scalar_columns, write_recording

CLI = [sys.executable, "-m", "fsmc_lab.cli"]
#: 0.2 s at 0.5 ms: 401 control samples, not a multiple of K, so the last kept row is not the last sample.
DURATION = "sim.duration=0.2"
K = 7


@pytest.fixture(scope="module")
def result():
    robot, task, unc = load_robot("puma560_3link"), make_task("plane", duration=0.2), make_uncertainty("mass30")
    return simulate(robot, task, make_controller("fsmc2", robot, unc), unc, SimConfig())


def test_decimated_columns_are_every_kth_row_from_the_first_as_views(result):
    full = result.timeseries_columns
    kept = runs.decimated(full, K)
    n = len(full["t"])
    assert n == 401 and list(kept) == list(full)
    for name, values in kept.items():
        assert len(values) == len(range(0, n, K)) == 58
        np.testing.assert_array_equal(values, full[name][np.arange(0, n, K)])
        assert np.shares_memory(values, full[name])  # no copy of the run's log
    assert kept["t"][0] == 0.0 and np.allclose(np.diff(kept["t"]), K * 0.5e-3, rtol=0, atol=1e-12)
    assert runs.decimated(full, 1).keys() == full.keys()


@pytest.mark.parametrize("every", [0, -1, 1.5])
def test_decimated_refuses_a_factor_that_is_not_a_positive_integer(result, every):
    with pytest.raises(ValueError, match="decimate"):
        runs.decimated(result.timeseries_columns, every)


def test_written_table_and_recording_hold_the_kept_rows_and_the_metrics_all_rows(result, tmp_path):
    def recording(path, columns):
        write_recording(path, columns, recording_id="decimated", chunk_rows=16)  # several chunks

    metrics = runs.write_results(tmp_path, result, recording=recording, decimate=K)
    table = pd.read_parquet(tmp_path / runs.TIMESERIES_FILE)
    full = result.timeseries
    expected = full.iloc[::K].reset_index(drop=True)
    pd.testing.assert_frame_equal(table, expected, check_exact=True)
    assert len(table) == 58 and table["t"].iloc[0] == 0.0 and table["t"].iloc[-1] == pytest.approx(57 * K * 0.5e-3)
    times, values = read_scalar_columns(tmp_path / runs.RECORDING_FILE)["/force/normal"]
    np.testing.assert_array_equal(values, expected["f_n"].to_numpy())
    np.testing.assert_allclose(times, expected["t"].to_numpy(), rtol=0, atol=1e-12)
    assert metrics["force_sse"] == result.metrics["force_sse"]
    # The metric is that of every sample: the kept rows alone give another sum (it would pass by accident if not).
    from_table, _ = force_sse(table["t"].to_numpy(), table["f_n"].to_numpy(), table["f_d"].to_numpy(), 1e-3)
    assert not np.isclose(from_table, metrics["force_sse"], rtol=1e-3)


def _run(run_dir: Path, *overrides: str) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("HYDRA_FULL_ERROR", "FSMC_LAB_SWEEP_JOBS")}
    proc = subprocess.run([*CLI, "run", "controller=fsmc2", DURATION, *overrides, f"hydra.run.dir={run_dir}"],
                          capture_output=True, text=True, timeout=300, env=env, cwd=run_dir.parent,
                          stdin=subprocess.DEVNULL)
    assert proc.returncode == 0, proc.stderr
    return runs.comparable_metrics(runs.read_metrics(run_dir))


@pytest.fixture(scope="module")
def cli_runs(tmp_path_factory) -> tuple[Path, Path]:
    root = tmp_path_factory.mktemp("decimation")
    full, decimated = root / "full", root / "decimated"
    _run(full, "record=false")
    _run(decimated, f"decimate={K}")
    return full, decimated


def test_cli_run_with_decimate_writes_the_kept_rows_with_the_metrics_of_the_full_rate_run(cli_runs):
    full, decimated = cli_runs
    assert runs.comparable_metrics(runs.read_metrics(decimated)) == runs.comparable_metrics(runs.read_metrics(full))
    stored_full = pd.read_parquet(full / runs.TIMESERIES_FILE)
    pd.testing.assert_frame_equal(pd.read_parquet(decimated / runs.TIMESERIES_FILE),
                                  stored_full.iloc[::K].reset_index(drop=True), check_exact=True)
    assert len(read_scalar_columns(decimated / runs.RECORDING_FILE)["/torque/joint_0"][0]) == 58
    info = json.loads((decimated / runs.RUN_FILE).read_text())
    assert info["decimate"] == K and info["config"]["decimate"] == K
    assert json.loads((full / runs.RUN_FILE).read_text())["decimate"] == 1


def test_reproduce_of_a_decimated_run_compares_the_kept_rows_and_sees_a_changed_one(cli_runs, tmp_path):
    _, decimated = cli_runs
    outcome = runs.reproduce_run(decimated)
    assert outcome["identical"] and outcome["timeseries_diff"] is None, outcome
    tampered = tmp_path / "tampered"
    subprocess.run(["cp", "-r", str(decimated), str(tampered)], check=True)
    stored = pd.read_parquet(decimated / runs.TIMESERIES_FILE)
    columns = {name: stored[name].to_numpy().copy() for name in stored.columns}
    columns["f_n"][30] += 1e-9
    runs.write_timeseries(tampered / runs.TIMESERIES_FILE, columns)
    outcome = runs.reproduce_run(tampered)
    assert not outcome["identical"] and outcome["timeseries_diff"].startswith("1 columns differ: f_n (1 of 58")

"""The time series without pandas on the run path (issue 12, item 4): ``Result.timeseries`` is built on first
access from the logged columns, and ``timeseries.parquet`` is written by pyarrow from those columns
(:func:`fsmc_lab.store.runs.write_timeseries`). The file must be the one pandas wrote before
(``DataFrame.to_parquet(index=False)``): read back with pandas it gives the same DataFrame bit for bit, and
``fsmc-lab reproduce`` accepts new run directories and the ones pandas wrote alike."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from fsmc_lab.core.controllers import make_controller
from fsmc_lab.core.robots import load_robot
from fsmc_lab.core.sim import Result, SimConfig, simulate
from fsmc_lab.core.tasks import make_task
from fsmc_lab.core.uncertainty import make_uncertainty
from fsmc_lab.store import runs

CLI = [sys.executable, "-m", "fsmc_lab.cli"]


def old_and_new(tmp_path: Path, columns: dict) -> tuple[Path, Path]:
    """The file the old path wrote (pandas) and the one :func:`runs.write_timeseries` writes, same columns."""
    old, new = tmp_path / "old.parquet", tmp_path / "new.parquet"
    pd.DataFrame(columns).to_parquet(old, index=False)
    runs.write_timeseries(new, columns)
    return old, new


def assert_same_file_contents(old: Path, new: Path) -> None:
    stored, written = pd.read_parquet(old), pd.read_parquet(new)
    pd.testing.assert_frame_equal(written, stored, check_exact=True)
    assert isinstance(written.index, pd.RangeIndex) and written.index.start == 0
    # The Arrow side too: the same schema with the same pandas metadata, NaN as null in the same places.
    assert pq.read_table(new).equals(pq.read_table(old), check_metadata=True)
    assert pq.read_schema(new).metadata == pq.read_schema(old).metadata


@pytest.fixture(scope="module")
def smc_plane():
    robot, task, unc = load_robot("puma560_3link"), make_task("plane", duration=0.05), make_uncertainty("mass30")
    return simulate(robot, task, make_controller("smc", robot, unc), unc, SimConfig())


def test_simulate_hands_over_columns_and_builds_the_dataframe_once_on_first_access():
    # A result of its own: the module's shared one may have built its table in an earlier test (any order).
    robot, task, unc = load_robot("puma560_3link"), make_task("plane", duration=0.05), make_uncertainty("mass30")
    smc_plane = simulate(robot, task, make_controller("smc", robot, unc), unc, SimConfig())
    columns = smc_plane.timeseries_columns
    assert smc_plane._table is None  # nothing built yet: the run itself did not need pandas
    assert all(isinstance(v, np.ndarray) and v.ndim == 1 and not v.flags.writeable for v in columns.values())
    assert list(columns)[:4] == ["t", "q_0", "q_1", "q_2"] and "tau_demanded_0" in columns  # PUMA limits on
    table = smc_plane.timeseries
    assert table is smc_plane.timeseries
    assert list(table.columns) == list(columns) and isinstance(table.index, pd.RangeIndex)
    for name, values in columns.items():
        np.testing.assert_array_equal(table[name].to_numpy(), values)
    assert table["f_n"].max() > 1.0  # a contact run, not an empty table
    np.testing.assert_array_equal(table["f_err"], table["f_n"] - table["f_d"])


def test_a_result_made_from_a_dataframe_keeps_it_and_is_written_by_pandas(smc_plane, tmp_path):
    frame = smc_plane.timeseries.iloc[:7].copy()
    made = Result("ok", frame, {"force_sse": 1.0}, warnings=["w"])
    assert made.timeseries is frame and made.timeseries_columns is None
    assert made.info == {} and made.reason is None and made.diverged_at is None
    runs.write_results(tmp_path, made)
    pd.testing.assert_frame_equal(pd.read_parquet(tmp_path / runs.TIMESERIES_FILE), frame.reset_index(drop=True),
                                  check_exact=True)
    assert runs.read_metrics(tmp_path)["warnings"] == ["w"]


def test_a_run_written_by_pyarrow_reads_back_as_the_file_pandas_wrote(smc_plane, tmp_path):
    old, new = old_and_new(tmp_path, smc_plane.timeseries_columns)
    assert_same_file_contents(old, new)
    # The one option that differs: plain pages, no dictionary (pandas' file has one per column).
    encodings = {e for group in range(pq.ParquetFile(new).metadata.num_row_groups)
                 for c in range(pq.ParquetFile(new).metadata.num_columns)
                 for e in pq.ParquetFile(new).metadata.row_group(group).column(c).encodings}
    assert not any("DICTIONARY" in e for e in encodings), encodings
    assert any("DICTIONARY" in e for e in pq.ParquetFile(old).metadata.row_group(0).column(1).encodings)


def test_nan_infinities_signed_zeros_integers_and_strided_columns_round_trip(tmp_path):
    rng = np.random.default_rng(12)
    block = rng.normal(size=(257, 3))
    block[[0, 9, 256], 1] = np.nan
    block[5, 2], block[6, 2], block[7, 2] = np.inf, -np.inf, -0.0
    columns = {"t": block[:, 0], "x_with_nan": block[:, 1], "edge": block[:, 2],  # strided views
               "all_nan": np.full(257, np.nan), "count": np.arange(257, dtype=np.int64),
               "single": block[:, 0].astype(np.float32)}
    old, new = old_and_new(tmp_path, columns)
    assert_same_file_contents(old, new)
    written = pq.read_table(new)
    assert written.column("x_with_nan").null_count == 3 and written.column("all_nan").null_count == 257
    back = pd.read_parquet(new)
    assert np.signbit(back["edge"].iloc[7]) and back["edge"].iloc[5] == np.inf
    assert back.dtypes.astype(str).tolist() == ["float64"] * 4 + ["int64", "float32"]


def test_a_table_longer_than_a_row_group_is_written_group_by_group_and_reads_back_as_pandas_wrote_it(tmp_path):
    """The writer copies one row group at a time (the log's columns are strided views): 1000 rows in groups of
    256 give four groups and the same table, NaN (null) in the same places, as pandas' one-group file."""
    rng = np.random.default_rng(3)
    block = rng.normal(size=(1000, 3))
    block[[0, 255, 256, 999], 1] = np.nan  # on both sides of a group boundary
    columns = {"t": block[:, 0], "f_n": block[:, 1], "count": np.arange(1000, dtype=np.int64)}
    old, new = tmp_path / "old.parquet", tmp_path / "new.parquet"
    pd.DataFrame(columns).to_parquet(old, index=False)
    runs.write_timeseries(new, columns, row_group_rows=256)
    assert pq.ParquetFile(new).metadata.num_row_groups == 4 and pq.ParquetFile(old).metadata.num_row_groups == 1
    assert [pq.ParquetFile(new).metadata.row_group(i).num_rows for i in range(4)] == [256, 256, 256, 232]
    assert_same_file_contents(old, new)
    assert pq.read_table(new).column("f_n").null_count == 4


def test_an_empty_time_series_round_trips(tmp_path):
    old, new = old_and_new(tmp_path, {"t": np.zeros(0), "f_n": np.zeros(0)})
    assert_same_file_contents(old, new)


@pytest.mark.parametrize(("columns", "error", "message"), [
    ({"t": np.zeros(3), "q": np.zeros((3, 2))}, TypeError, "column 'q': a 1-D array .* got 2-D float64"),
    ({"t": np.zeros(3), "flag": np.zeros(3, bool)}, TypeError, "column 'flag'.*got 1-D bool"),
    ({"t": np.zeros(3), "name": np.array(["a", "b", "c"], object)}, TypeError, "column 'name'.*object"),
    ({"t": np.zeros(3), "big": np.zeros(3, ">f8")}, TypeError, "column 'big'"),
    ({"t": np.zeros(3), "f_n": np.zeros(2)}, ValueError, "column 'f_n': 2 rows, the columns before it 3"),
])
def test_columns_the_writer_cannot_store_as_pandas_would_are_refused_and_nothing_is_written(
        tmp_path, columns, error, message):
    with pytest.raises(error, match=message):
        runs.write_timeseries(tmp_path / "x.parquet", columns)
    assert not (tmp_path / "x.parquet").exists()


#: One `fsmc-lab run` in this process, as the console script runs it; then what it imported.
DRIVER = r"""
import json, sys
from fsmc_lab.cli import process as cli
sys.argv = ["fsmc-lab", "run", *sys.argv[1:]]
try:
    cli.main()
except SystemExit as err:
    assert not err.code, err.code
print(json.dumps({name: name in sys.modules for name in ("pandas", "pyarrow", "rerun", "pyarrow.parquet", "ssl",
                                                      "rich.progress", "pydantic")}))
"""


@pytest.fixture(scope="module")
def new_run(tmp_path_factory) -> tuple[Path, dict]:
    run_dir = tmp_path_factory.mktemp("timeseries_io") / "run"
    env = {k: v for k, v in os.environ.items() if k not in ("HYDRA_FULL_ERROR", "FSMC_LAB_SWEEP_JOBS")}
    proc = subprocess.run([sys.executable, "-c", DRIVER, "controller=fsmc2", "sim.duration=0.1", "record=false",
                           f"hydra.run.dir={run_dir}"], capture_output=True, text=True, timeout=300, env=env,
                          cwd=run_dir.parent, stdin=subprocess.DEVNULL)
    assert proc.returncode == 0, proc.stderr
    return run_dir, json.loads(proc.stdout.strip().splitlines()[-1])


def test_a_run_that_writes_its_results_imports_neither_pandas_nor_rerun(new_run):
    run_dir, imported = new_run
    # pyarrow.parquet would import pyarrow.fs and with it ssl (≈ 0.1 s of the start): the writer goes around it.
    # No progress bar on a pipe (rich would draw nothing); typer < 0.29 needs no pydantic.
    assert imported == {"pandas": False, "pyarrow": True, "rerun": False, "pyarrow.parquet": False, "ssl": False,
                        "rich.progress": False, "pydantic": False}
    assert (run_dir / runs.METRICS_FILE).exists() and len(pd.read_parquet(run_dir / runs.TIMESERIES_FILE)) == 201


def test_reproduce_of_a_new_run_is_bit_for_bit(new_run):
    run_dir, _ = new_run
    outcome = runs.reproduce_run(run_dir)
    assert outcome["identical"], outcome
    assert outcome["timeseries_diff"] is None and outcome["metric_diffs"] == []
    proc = subprocess.run([*CLI, "reproduce", str(run_dir)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0 and "identical" in proc.stdout, proc.stdout + proc.stderr


def test_a_run_directory_written_by_pandas_still_reproduces_and_holds_the_same_table(new_run, tmp_path):
    run_dir, _ = new_run
    old_dir = tmp_path / "old"
    subprocess.run(["cp", "-r", str(run_dir), str(old_dir)], check=True)
    # What write_results did before: the DataFrame of the rerun written by pandas.
    from omegaconf import OmegaConf

    from fsmc_lab.config.build import build, register_schemas

    register_schemas()
    experiment = build(OmegaConf.load(run_dir / ".hydra" / "config.yaml"))
    result = simulate(experiment.robot, experiment.task, experiment.controller, experiment.uncertainty,
                      experiment.sim)
    result.timeseries.to_parquet(old_dir / runs.TIMESERIES_FILE, index=False)
    assert_same_file_contents(old_dir / runs.TIMESERIES_FILE, run_dir / runs.TIMESERIES_FILE)
    outcome = runs.reproduce_run(old_dir)
    assert outcome["identical"] and outcome["timeseries_diff"] is None, outcome


def test_reproduce_still_sees_one_changed_sample_in_a_file_written_by_pyarrow(new_run, tmp_path):
    """The comparison is not satisfied by accident: a 1e-12 N change of one sample is reported."""
    run_dir, _ = new_run
    tampered = tmp_path / "tampered"
    subprocess.run(["cp", "-r", str(run_dir), str(tampered)], check=True)
    stored = pq.read_table(run_dir / runs.TIMESERIES_FILE)
    columns = {name: stored.column(name).to_numpy() for name in stored.column_names}
    columns["f_n"] = columns["f_n"].copy()
    columns["f_n"][100] += 1e-12
    runs.write_timeseries(tampered / runs.TIMESERIES_FILE, columns)
    outcome = runs.reproduce_run(tampered)
    assert not outcome["identical"] and outcome["timeseries_diff"].startswith("1 columns differ: f_n (1 of 201")

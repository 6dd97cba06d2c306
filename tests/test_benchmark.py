"""The cross-paper benchmark (issue 13): tuned gain sets, refusals, study reproducibility, the report matrix."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from hydra import compose, initialize_config_dir

from fsmc_lab.config.build import build, register_schemas
from fsmc_lab.experiment.tuning import draw_value, objective_value
from fsmc_lab.report.matrix import NOT_RUN, matrix_cells, matrix_section

REPO = Path(__file__).resolve().parents[1]
CONF = REPO / "conf"
TUNED = sorted((CONF / "gains" / "tuned").glob("*.yaml"))
TUNING_EXPERIMENTS = sorted(p.stem for p in (CONF / "experiment").glob("tune_*.yaml"))


def fsmc_lab(*args: str, cwd: Path, timeout: float = 600) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("HYDRA_FULL_ERROR", "FSMC_LAB_SWEEP_JOBS")}
    env["PYTHONIOENCODING"] = "utf-8"
    return subprocess.run([sys.executable, "-m", "fsmc_lab.cli", *args], cwd=cwd, env=env, capture_output=True,
                          text=True, encoding="utf-8", timeout=timeout, stdin=subprocess.DEVNULL)


def compose_job(*overrides: str):
    register_schemas()
    with initialize_config_dir(str(CONF), version_base="1.3"):
        return compose("config", overrides=list(overrides))


def test_every_tuning_experiment_has_its_committed_gain_set():
    names = [p.stem for p in TUNED]
    assert len(TUNING_EXPERIMENTS) == 8
    for experiment in TUNING_EXPERIMENTS:
        assert experiment.removeprefix("tune_") in names, experiment


@pytest.mark.parametrize("path", TUNED, ids=[p.stem for p in TUNED])
def test_tuned_gain_set_builds_with_its_values_and_records_its_study(path):
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    record = data["gains"]
    assert path.stem == f"{record['controller']}_{record['task']}"
    cfg = compose_job(f"controller={record['controller']}", f"task={record['task']}", "gain_set=tuned")
    for key, value in data["controller"].items():
        assert cfg.controller[key] == value, key  # the gain set, not the controller file's default
    default = compose_job(f"controller={record['controller']}", f"task={record['task']}")
    assert any(default.controller[k] != v for k, v in data["controller"].items())
    build(cfg)
    # the study is on record: sampler and seed, budget, objective, draws apart from the evaluation's 0, 1, 2
    assert record["sampler_seed"] == 0 and record["trials"] >= 20
    assert record["objective"]["terms"]["force_error_rms"] > 0
    assert not set(record["objective"]["mean_over_draws"]) & {0, 1, 2}
    assert record["best_objective"] > 0


def test_objective_is_the_weighted_sum_and_a_failed_draw_scores_failed():
    objective = {"terms": {"force_error_rms": 1.0, "time_out_of_contact": 20.0}, "failed": 1000.0}
    ok = {"status": "ok", "force_error_rms": 2.0, "time_out_of_contact": 0.5}
    assert draw_value(ok, objective) == pytest.approx(12.0)
    assert draw_value({**ok, "status": "diverged"}, objective) == 1000.0
    assert draw_value({"status": "ok", "force_error_rms": 2.0}, objective) == 1000.0  # a term's metric missing
    assert objective_value([ok, {**ok, "force_error_rms": 4.0}], objective) == pytest.approx(13.0)


@pytest.mark.parametrize("overrides, start", [
    (["controller=smc", "gain_set=tuned"], "error: gain_set=tuned: no tuned gains for controller smc on task plane"),
    (["controller=hybrid_pi", "gain_set=nope"], "error: gain_set=nope: unknown option; allowed: default, tuned"),
    (["task=plane", "controller=afhc"], "error: afhc runs on the 5-DOF tool-axis task"),
    (["task=tilted_plane", "controller=afhc"], "error: afhc runs on the 5-DOF tool-axis task"),
])
def test_a_pair_that_cannot_run_is_refused_in_one_line(tmp_path, overrides, start):
    proc = fsmc_lab("run", *overrides, "record=false", f"hydra.run.dir={tmp_path / 'run'}", cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.startswith(start), proc.stderr
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert not (tmp_path / "run").exists()


def _study(tmp_path: Path, name: str, *extra: str) -> dict:
    sweep = tmp_path / name
    proc = fsmc_lab("run", "-m", "+experiment=tune_hybrid_pi_plane", "hydra.sweeper.n_trials=4",
                    "task.duration=0.3", "objective.draws=[1000]", f"hydra.sweep.dir={sweep}", *extra, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    return yaml.safe_load((sweep / "optimization_results.yaml").read_text(encoding="utf-8"))


@pytest.mark.slow
def test_tiny_study_with_the_same_seed_gives_the_same_best_gains(tmp_path):
    first, second = _study(tmp_path, "a"), _study(tmp_path, "b")
    assert first == second  # best_params and best_value, bit for bit
    other = _study(tmp_path, "c", "hydra.sweeper.sampler.seed=1")
    assert other["best_params"] != first["best_params"]  # the seed, not a fixed start, decides the trials


def _table() -> pd.DataFrame:
    rows = []
    for controller, task, values, statuses in [
        ("smc", "plane", [1.0, 2.0, 3.0], ["ok"] * 3),
        ("pi", "plane", [0.5, 0.6, 0.7], ["ok"] * 3),
        ("smc", "circle", [5.0, 6.0, 7.0], ["ok"] * 3),
        ("pi", "circle", [0.1, 9.0, 9.0], ["ok", "diverged", "ok"]),  # lowest values, but one draw diverged
    ]:
        for seed, (value, status) in enumerate(zip(values, statuses, strict=True)):
            rows.append({"run_dir": f"/r/{controller}/{task}/{seed}", "status": status, "reason": None,
                         "controller": controller, "task": task, "uncertainty.seed": seed,
                         "force_error_rms": value})
    return pd.DataFrame(rows)


def test_matrix_marks_the_best_all_ok_median_per_column_and_says_failures_plainly():
    spec = {"rows": ["controller"], "columns": "task", "metrics": [{"metric": "force_error_rms", "best": "min"}]}
    data = matrix_cells(_table(), spec)
    cell = data["cells"]["force_error_rms"][(("pi",), "circle")]
    assert cell["n"] == 3 and cell["n_ok"] == 2 and np.array_equal(cell["values"], [0.1, 9.0])
    text = matrix_section(_table(), spec)
    lines = {line.split("|")[1].strip(): line for line in text.splitlines() if line.startswith("| ")}
    assert "**0.6 (0.5–0.7)**" in lines["pi"]  # plane: pi's median 0.6 < smc's 2
    assert "**6 (5–7)**" in lines["smc"]  # circle: smc, since pi's cell has a diverged run
    assert "(1 diverged of 3)" in lines["pi"] and "**4.55" not in lines["pi"]
    missing = _table().query("not (controller == 'smc' and task == 'circle')")
    assert NOT_RUN in matrix_section(missing, spec)


@pytest.mark.slow
def test_the_committed_plane_gain_set_is_what_its_study_gives_again(tmp_path):
    """The whole hybrid_pi plane study (24 trials, ~40 s of CPU) rerun: the committed gains come back."""
    from fsmc_lab.experiment.tuning import gain_set_text

    sweep = tmp_path / "study"
    proc = fsmc_lab("run", "-m", "+experiment=tune_hybrid_pi_plane", f"hydra.sweep.dir={sweep}", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    committed = yaml.safe_load((CONF / "gains" / "tuned" / "hybrid_pi_plane.yaml").read_text(encoding="utf-8"))
    again = yaml.safe_load(gain_set_text(sweep))
    assert again["controller"] == committed["controller"]
    assert again["gains"]["best_objective"] == committed["gains"]["best_objective"]

"""The report layer: run directories → table → Markdown with plots (fsmc_lab.report; docs/metrics.md).

The fake sweeps are built by hand with known force SSE values, so every number the report prints can be
checked against arithmetic done here; one test runs the real simulator and checks the report against its
metrics.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from fsmc_lab.report import find_run_dirs, format_number, load_runs, write_report
from fsmc_lab.report.registry import find_paper

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

# (dir name, controller, seed, force_sse or None = incomplete, status)
FAKE_SWEEP = [
    ("0", "smc", 0, 90.0, "ok"),
    ("1", "fsmc1", 0, 72.0, "ok"),
    ("2", "fsmc2", 0, 36.0, "ok"),
    ("3", "smc", 1, 110.0, "ok"),
    ("4", "fsmc1", 1, 88.0, "ok"),
    ("5", "fsmc2", 1, 44.0, "ok"),
    ("6", "fsmc2", 2, 1.0e4, "diverged"),
    ("10", "smc", 2, None, "incomplete"),
]


def make_run(run_dir: Path, overrides: list[str], controller: str, seed: int, metrics: dict | None,
             timeseries: pd.DataFrame | None = None, d_gain: float | None = None) -> Path:
    """A run directory as fsmc_lab.store.runs writes it; ``metrics=None`` leaves it incomplete."""
    (run_dir / ".hydra").mkdir(parents=True)
    config = {
        "robot": {"name": "puma560_3link"},
        "task": {"name": "plane", "duration": 0.1},
        "controller": {"name": controller, "d_gain": d_gain},
        "uncertainty": {"name": "mass30", "scale": 0.3, "seed": seed},
        "sim": {"dt": 0.0005},
        "experiment": "marques1999",
    }
    (run_dir / ".hydra" / "config.yaml").write_text(yaml.safe_dump(config))
    (run_dir / ".hydra" / "overrides.yaml").write_text(yaml.safe_dump(overrides))
    (run_dir / "run.json").write_text(json.dumps({"seed": seed, "experiment": "marques1999", "command": []}))
    if timeseries is not None:
        timeseries.to_parquet(run_dir / "timeseries.parquet")
    if metrics is not None:
        (run_dir / "metrics.json").write_text(json.dumps(metrics))
    return run_dir


def fake_timeseries(offset: float, n: int = 101) -> pd.DataFrame:
    t = np.arange(n) * 1e-3
    f_d = np.minimum(t / 0.05, 1.0) * 10.0
    f_n = f_d + offset * np.sin(60 * t)
    return pd.DataFrame({"t": t, "f_n": f_n, "f_d": f_d, "f_err": f_n - f_d, "e_0": 1e-4 * np.sin(t),
                         "tau_0": np.cos(t), "tau_1": np.sin(t), "tau_2": t})


def fake_metrics(sse: float, status: str, chattering: float) -> dict:
    return {
        "status": status, "force_sse": sse, "force_sse_samples": 101, "force_sse_sample_period": 0.001,
        "force_error_rms": math.sqrt(sse / 101), "force_error_max": 2.0, "tangential_error_rms": 0.0012,
        "chattering_index": chattering, "peak_torque": 80.0, "time_out_of_contact": 0.0,
        "diverged_at": 0.0655 if status == "diverged" else None,
        "reason": "non-finite state" if status == "diverged" else None,
        "wall_time_s": 0.1, "steps_per_second": 2000.0, "real_time_factor": 1.0,
        "force_rms_per_period": [sse / 100, sse / 200],
    }


def build_sweep(base: Path) -> Path:
    root = base / "multirun" / "2025-01-01" / "12-00-00"
    root.mkdir(parents=True)
    (root / "multirun.yaml").write_text("hydra: {}\n")
    for name, controller, seed, sse, status in FAKE_SWEEP:
        overrides = ["+experiment=marques1999", f"controller={controller}", f"uncertainty.seed={seed}",
                     "uncertainty.scale=0.3"]
        metrics = None if sse is None else fake_metrics(sse, status, chattering=1000.0 + sse)
        make_run(root / name, overrides, controller, seed, metrics, fake_timeseries(0.1 + sse ** 0.5 / 50
                                                                                    if sse else 0.1))
    return root


@pytest.fixture
def sweep(tmp_path: Path) -> Path:
    return build_sweep(tmp_path)


@pytest.fixture(scope="module")
def sweep_report(tmp_path_factory) -> Path:
    """The report of the fake sweep, written once for the tests that only read it."""
    base = tmp_path_factory.mktemp("report")
    return write_report(build_sweep(base), base / "reports" / "m99.md")


def section(markdown: str, heading: str) -> str:
    """The text of the ``## heading…`` section, up to the next ``## ``."""
    match = re.search(rf"^## {re.escape(heading)}.*?(?=^## |\Z)", markdown, flags=re.M | re.S)
    assert match, f"no section {heading!r}"
    return match.group(0)


def table_rows(text: str) -> list[list[str]]:
    """Cells of the rows of every Markdown table in ``text`` (headers and separators excluded)."""
    lines = text.splitlines()
    is_separator = [re.fullmatch(r"\|(-+:?\|)+", ln) is not None for ln in lines]
    return [[c.strip() for c in ln.strip("|").split("|")] for i, ln in enumerate(lines)
            if ln.startswith("|") and not is_separator[i] and not (i + 1 < len(lines) and is_separator[i + 1])]


def test_find_run_dirs_expands_sweeps_and_sorts_naturally(sweep: Path, tmp_path: Path):
    (sweep / "not_a_run").mkdir()
    found = find_run_dirs(tmp_path)
    assert [p.name for p in found] == ["0", "1", "2", "3", "4", "5", "6", "10"]
    assert find_run_dirs([sweep / "3"]) == [sweep / "3"]
    assert find_run_dirs([sweep / "3", sweep]) == found  # deduplicated


def test_missing_path_raises_file_not_found_naming_it(tmp_path: Path):
    missing = tmp_path / "no_such_sweep"
    for call in (find_run_dirs, load_runs, lambda p: write_report(p, tmp_path / "r.md")):
        with pytest.raises(FileNotFoundError, match="no_such_sweep"):
            call([missing])


def test_load_runs_gives_one_row_per_run_with_typed_override_columns(sweep: Path):
    df = load_runs(sweep)
    assert len(df) == len(FAKE_SWEEP)
    assert {"run_dir", "status", "reason", "controller", "uncertainty.seed", "uncertainty.scale",
            "experiment", "task", "robot", "uncertainty", "force_sse", "chattering_index"} <= set(df.columns)
    assert "+experiment" not in df.columns
    by_name = df.set_index(df["run_dir"].map(lambda d: Path(d).name))
    assert by_name.loc["1", "controller"] == "fsmc1"
    assert by_name.loc["4", "uncertainty.seed"] == 1
    assert by_name.loc["4", "uncertainty.scale"] == pytest.approx(0.3)  # a number, not "0.3"
    assert by_name.loc["4", "task"] == "plane"  # no override names the task: taken from config.yaml
    assert by_name.loc["4", "robot"] == "puma560_3link"
    assert by_name.loc["4", "experiment"] == "marques1999"
    assert by_name.loc["3", "force_sse"] == 110.0
    assert by_name.loc["3", "force_rms_per_period"] == [1.1, 0.55]  # list metrics stay lists
    assert by_name.loc["10", "status"] == "incomplete"
    assert math.isnan(by_name.loc["10", "force_sse"])
    assert by_name.loc["6", "status"] == "diverged"
    assert by_name.loc["6", "reason"] == "non-finite state"
    assert sorted(df.attrs["varying"]) == ["controller", "uncertainty.seed"]


def test_config_group_name_fills_the_column_when_no_override_names_it(tmp_path: Path):
    make_run(tmp_path / "run", [], "fsmc2", 0, fake_metrics(5.0, "ok", 10.0))
    df = load_runs(tmp_path / "run")
    assert df.loc[0, "controller"] == "fsmc2"
    assert df.attrs["varying"] == []


def test_summary_shows_median_and_range_over_seeds(sweep_report: Path):
    text = sweep_report.read_text()
    summary = section(text, "Summary")
    assert "force_sse [N²] (101 samples, 1 ms)" in summary
    assert "tangential_error_rms [mm]" in summary
    rows = {row[0]: row for row in table_rows(summary)}
    assert set(rows) == {"smc", "fsmc1", "fsmc2"}
    assert rows["smc"][1:4] == ["3", "2 ok, 1 incomplete", "100 (90–110)"]
    assert rows["fsmc2"][1:4] == ["3", "2 ok, 1 diverged", "40 (36–44)"]  # the diverged 1e4 is left out
    assert "1.2" in rows["smc"]  # 0.0012 m shown in mm
    assert text.splitlines()[2].startswith("8 runs: 6 ok, 1 diverged, 1 incomplete.")


def test_published_table_shows_paper_figures_and_ratios_of_our_medians(sweep_report: Path):
    text = sweep_report.read_text()
    published = section(text, "Published vs ours")
    assert find_paper("marques1999")["published"]["title"] in published
    rows = {row[0]: row for row in table_rows(published)}
    # name | published | ours (median over seeds) | n ok/n | published/smc | ours/smc
    assert rows["smc"] == ["smc", "143.8", "100", "2/3", "1", "1"]
    assert rows["fsmc1"] == ["fsmc1", "116.5", "80", "2/2", "0.81", "0.8"]  # 116.5/143.8 = 0.8102
    assert rows["fsmc2"] == ["fsmc2", "61.32", "40", "2/3", "0.426", "0.4"]  # 61.32/143.8 = 0.4264
    assert "Published ordering smc > fsmc1 > fsmc2: **holds** in ours." in published
    assert "Per perturbation draw (uncertainty.seed): holds in 2 of 2." in published


def test_ordering_verdict_flips_when_fsmc1_and_fsmc2_swap(sweep: Path, tmp_path: Path):
    df = load_runs(sweep)
    fsmc1, fsmc2 = df["controller"] == "fsmc1", df["controller"] == "fsmc2"
    ok = df["status"] == "ok"
    swapped = df.copy()
    swapped.loc[fsmc1, "force_sse"] = df.loc[fsmc2 & ok, "force_sse"].to_numpy()
    swapped.loc[fsmc2 & ok, "force_sse"] = df.loc[fsmc1, "force_sse"].to_numpy()
    text = write_report(swapped, tmp_path / "swapped.md", experiment="marques1999").read_text()
    published = section(text, "Published vs ours")
    assert "**does not hold** in ours (ours: smc > fsmc2 > fsmc1)" in published
    assert "holds in 0 of 2" in published
    assert {row[0]: row[5] for row in table_rows(published)} == {"smc": "1", "fsmc1": "0.4", "fsmc2": "0.8"}


def test_plots_are_png_files_linked_relative_to_the_report(sweep_report: Path):
    out = sweep_report
    links = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", out.read_text())
    assert {Path(link).name for link in links} >= {"force.png", "force_error.png", "chattering_vs_sse.png"}
    for link in links:
        assert not Path(link).is_absolute() and link.startswith("m99_plots/")
        png = out.parent / link
        assert png.stat().st_size > 0
        assert png.read_bytes()[:8] == PNG_SIGNATURE


def test_diverged_and_incomplete_runs_are_listed_with_time_and_reason(sweep_report: Path):
    text = sweep_report.read_text()
    diverged = table_rows(section(text, "Diverged runs"))
    assert diverged == [["6", "fsmc2", "2", "0.0655", "non-finite state"]]
    incomplete = table_rows(section(text, "Incomplete runs"))
    assert incomplete == [["10", "smc", "2", "no metrics.json", "run.json, timeseries.parquet"]]


def test_d_gain_sweep_gives_a_table_per_gain_and_a_ratio_plot(tmp_path: Path):
    sweep = tmp_path / "sweep"
    sse = {("smc", None): 100.0, ("fsmc2", 1.0): 70.0, ("fsmc2", 2.0): 45.0}
    for i, ((controller, d_gain), value) in enumerate(sse.items()):
        overrides = ["+experiment=marques1999", f"controller={controller}"]
        if d_gain is not None:  # smc has no d_gain: it is the reference at every gain
            overrides.append(f"controller.d_gain={d_gain}")
        make_run(sweep / str(i), overrides, controller, 0, fake_metrics(value, "ok", 500.0), fake_timeseries(0.2),
                 d_gain=d_gain)
    out = write_report(sweep, tmp_path / "gain.md", notes="G_d swept as docs/controllers.md asks.")
    text = out.read_text()
    published = section(text, "Published vs ours")
    assert "**controller.d_gain = 1**" in published and "**controller.d_gain = 2**" in published
    ratios = [row[5] for row in table_rows(published) if row[0] == "fsmc2"]
    assert ratios == ["0.7", "0.45"]
    assert (out.parent / "gain_plots" / "ratio_vs_controller.d_gain.png").stat().st_size > 0
    assert "](gain_plots/ratio_vs_controller.d_gain.png)" in text
    assert section(text, "Notes").strip().endswith("G_d swept as docs/controllers.md asks.")


@pytest.mark.parametrize(("value", "sig", "text"), [
    (143.8, 4, "143.8"), (61.32, 4, "61.32"), (116.5 / 143.8, 3, "0.81"), (34677.04, 4, "34677"),
    (0.0415, 4, "0.0415"), (2.5e-5, 4, "2.5e-05"), (0.0, 4, "0"), (float("nan"), 4, "—"), (201, 4, "201"),
])
def test_format_number_keeps_significant_figures(value, sig, text):
    assert format_number(value, sig) == text


def test_report_of_real_runs_prints_the_simulated_force_sse(tmp_path: Path):
    from fsmc_lab.core.controllers import make_controller
    from fsmc_lab.core.robots import load_robot
    from fsmc_lab.core.sim import SimConfig, simulate
    from fsmc_lab.core.tasks import make_task
    from fsmc_lab.core.uncertainty import make_uncertainty

    robot, unc = load_robot("puma560_3link"), make_uncertainty("mass30")
    task = make_task("plane", duration=0.2)
    results = {}
    for i, controller in enumerate(("smc", "fsmc2")):
        result = simulate(robot, task, make_controller(controller, robot, unc), unc, SimConfig())
        metrics = {**result.metrics, "reason": result.reason}
        make_run(tmp_path / "real" / str(i), ["+experiment=marques1999"], controller, 0,
                 json.loads(json.dumps(metrics)), result.timeseries)
        results[controller] = result
    out = write_report(tmp_path / "real", tmp_path / "real.md")
    text = out.read_text()
    summary = {row[0]: row for row in table_rows(section(text, "Summary"))}
    published = {row[0]: row for row in table_rows(section(text, "Published vs ours"))}
    for controller, result in results.items():
        sse = result.metrics["force_sse"]
        expected = f"{sse:.{max(0, 3 - math.floor(math.log10(sse)))}f}".rstrip("0").rstrip(".")
        assert summary[controller][3] == expected
        assert published[controller][2] == expected
    ratio = results["fsmc2"].metrics["force_sse"] / results["smc"].metrics["force_sse"]
    assert published["fsmc2"][5] == format_number(ratio, 3)
    assert published["fsmc1"][2] == "—"  # not run: shown, not invented
    assert "cannot be checked (no ok runs of fsmc1)" in text
    assert (out.parent / "real_plots" / "force.png").read_bytes()[:8] == PNG_SIGNATURE



def test_a_report_defined_by_registry_data_alone(tmp_path: Path):
    # reports/papers/marques1999_baselines.yaml names no engine code: its runs, published block (taken from
    # M99, pooled over two experiments), summary columns, one chosen plot and one row are all data.
    sweep = build_sweep(tmp_path)
    for i, (controller, sse) in enumerate((("hybrid_pi", 7.6e4), ("impedance", 6.9e5))):
        make_run(tmp_path / "baselines" / str(i), ["+experiment=marques1999_baselines", f"controller={controller}"],
                 controller, 0, fake_metrics(sse, "ok", 100.0), fake_timeseries(2.0))
    out = write_report([sweep, tmp_path / "baselines"], tmp_path / "b.md", paper="marques1999_baselines")
    text = out.read_text()
    assert text.startswith("# Marques & Sá da Costa 1999 (IFAC)")  # the published title, as any paper's report
    published = {row[0]: row for row in table_rows(section(text, "Published vs ours"))}
    assert published["hybrid_pi"][1:4] == ["—", "76000", "1/1"] and published["smc"][2] == "100"  # one block
    assert "1 claim. Evidence about the method: none. Not evidence: 1 by construction." in section(text, "Claims")
    assert "](b_plots/force_error_baselines.png)" in text

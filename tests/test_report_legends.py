"""Every figure the report draws keeps its axes at least half the figure, whatever its legend holds.

The runs here are labelled by many long settings (as a paper's sweep labels them), which used to put a legend
wider than its axes inside them: constrained layout then shrank the axes to a sliver (J's torque plots). Each
plot function of fsmc_lab/report/plots.py and contours.py is drawn on them and every figure it saves is laid
out and measured.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from fsmc_lab.report import contours, plots

#: Settings that differ between the runs (each a line label part), long as a sweep's are.
LONG = {"controller": ["fsmhic", "smc", "hybrid_pi", "impedance", "fsmhic"],
        "experiment": ["jafari", "jafari", "jafari", "jafari", "jafari_sign"],
        "controller.reaching_gain": ["[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]", None, None, None,
                                     "[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]"],
        "controller.tangential_force_error_on_the_position_axes": [True, None, None, None, False],
        "uncertainty.pattern_of_the_draw": ["random", "random-fixed", "random", "fixed", "random"]}


def _runs(tmp_path: Path) -> pd.DataFrame:
    rows = []
    t = np.linspace(0.0, 2.0, 401)
    for i in range(5):
        run_dir = tmp_path / f"run{i}"
        run_dir.mkdir()
        phi = 2 * np.pi * t / 2.0
        series = {"t": t, "f_n": 10 + i * np.sin(9 * t), "f_d": np.full_like(t, 10.0)}
        series["f_err"] = series["f_n"] - series["f_d"]
        series.update({f"tau_{j}": np.sin((j + 1) * t) + i for j in range(6)})
        series.update({"x_x": 0.45 + 0.05 * np.cos(phi), "x_y": -0.05 * np.sin(phi), "x_z": 0.6 + 0 * t,
                       "x_d_x": 0.45 + 0.05 * np.cos(phi), "x_d_y": -0.05 * np.sin(phi), "x_d_z": 0.6 + 0 * t,
                       "e_1": 1e-4 * (1 + i) + 0 * t, "e_2": 1e-4 + 0 * t, "ctrl_s_0": np.cos(t) * i})
        pd.DataFrame(series).to_parquet(run_dir / "timeseries.parquet")
        row = {"run_dir": str(run_dir), "status": "ok", "force_sse": 10.0 + i, "chattering_index": 100.0 * (i + 1),
               "contour_error_per_lap": [1e-3 * (i + 1), 5e-4]}
        row.update({key: values[i] for key, values in LONG.items()})
        rows.append(row)
    return pd.DataFrame(rows)


@pytest.fixture
def figures(monkeypatch) -> list:
    saved = []

    def capture(fig, path):
        saved.append(fig)
        plots.save_figure.__wrapped__(fig, path)

    capture.__wrapped__ = plots.save_figure
    monkeypatch.setattr(plots, "save_figure", capture)
    monkeypatch.setattr(contours, "save_figure", capture)
    return saved


def _axes_share(fig) -> tuple[float, float]:
    """Width and height of the union of the figure's axes, as fractions of the figure, after layout."""
    fig.draw_without_rendering()
    boxes = [ax.get_position() for ax in fig.axes]
    return (max(b.x1 for b in boxes) - min(b.x0 for b in boxes), max(b.y1 for b in boxes) - min(b.y0 for b in boxes))


def _legends_apart(fig) -> bool:
    """No two legends of the figure overlap."""
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    boxes = [legend.get_window_extent() for legend in legends]
    return not any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1:])


def _legends_inside_the_figure(fig) -> bool:
    renderer = fig.canvas.get_renderer() if hasattr(fig.canvas, "get_renderer") else None
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    full = fig.bbox
    for legend in legends:
        box = legend.get_window_extent(renderer)
        if box.x0 < full.x0 - 1 or box.x1 > full.x1 + 1 or box.y0 < full.y0 - 1 or box.y1 > full.y1 + 1:
            return False
    return bool(legends)


def test_every_legend_leaves_the_axes_at_least_half_the_figure(tmp_path: Path, figures: list):
    df = _runs(tmp_path)
    keys = list(LONG)
    out = tmp_path / "plots"
    out.mkdir()
    made = []
    made += plots.trace_plots(df, None, keys, out)
    made += plots.trace_plots(df, "experiment", keys, out)  # two panels of several runs: two large legends
    made += plots.selected_plot(df, {"name": "torques", "columns": [f"tau_{j}" for j in range(6)]}, keys, out)
    made += plots.selected_plot(df, {"name": "impact", "columns": ["f_n"], "reference": "f_d",
                                     "label": keys}, keys, out)
    made += plots.signal_plots(df, [{"column": "ctrl_s_0", "label": "s_0"}], keys, out)
    made += plots.lap_plots(df, {"name": "laps", "metrics": [{"metric": "contour_error_per_lap", "label": "e"}]},
                            keys, out)
    made += plots.scatter_plot(df, "controller.reaching_gain", None, out)
    made += contours.contour_plot(df, {"origin": [0.45, 0.0, 0.6], "axes": [[1, 0, 0], [0, 1, 0]]}, keys, out)
    assert len(figures) == len(made) >= 7
    for fig, (caption, path) in zip(figures, made, strict=True):
        width, height = _axes_share(fig)
        assert width >= 0.5 and height >= 0.5, (caption, width, height)
        assert _legends_inside_the_figure(fig), caption
        assert _legends_apart(fig), caption
        assert Path(path).is_file()


def test_the_contour_panel_spans_the_path_not_the_other_panel(tmp_path: Path, figures: list):
    """A 50 mm circle (±50 mm about the origin) gets limits a few mm beyond ±50 mm in both directions."""
    df = _runs(tmp_path)
    contours.contour_plot(df, {"origin": [0.45, 0.0, 0.6], "axes": [[1, 0, 0], [0, 1, 0]]}, list(LONG), tmp_path)
    (fig,) = figures
    fig.draw_without_rendering()
    path_axes = fig.axes[0]
    for low, high in (path_axes.get_xlim(), path_axes.get_ylim()):
        assert -60.0 < low < -50.0 and 50.0 < high < 60.0


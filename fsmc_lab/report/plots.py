"""The report's time-series and metric plots (matplotlib :class:`~matplotlib.figure.Figure` objects, so writing
a report from a notebook does not change its plotting backend). Which plots a paper's report draws, and of
which runs, is data of its registry file (``presentation``); the functions here know no paper.
"""

from __future__ import annotations

import textwrap
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from fsmc_lab.report.common import (
    cell_keys,
    finite,
    format_value,
    group_rows,
    is_missing,
    match_combo,
    matches_any,
    median,
    metric_display,
    ok_runs,
    safe_name,
    varying_keys,
    where_runs,
)
from fsmc_lab.report.load import read_timeseries

MAX_LINES_PER_AXIS = 20
#: A legend of at most this many labels, none longer than LEGEND_INSIDE_CHARS, goes inside its axes; a
#: larger one below all axes, the figure grown to hold it.
LEGEND_INSIDE_LINES = 6
LEGEND_INSIDE_CHARS = 40


#: A time-series line keeps at most this many (min, max) pairs of its samples (:func:`envelope`): more than two
#: per pixel column of a saved figure (8 in at 110 dpi: 880 px).
ENVELOPE_BINS = 2000


def envelope(t, y, bins: int = ENVELOPE_BINS) -> tuple[np.ndarray, np.ndarray]:
    """The samples of a line ``(t, y)`` that a plot of it shows: in each of ``bins`` runs of consecutive samples,
    its lowest and its highest one, in time order, and the first and last sample (all of them when there are
    fewer than three per run). The drawn line has the same extremes and, at the figures' resolution, the same
    ink — a chattering signal stays a band — while matplotlib lays out, draws and places legends around
    4000 points instead of 20 000–60 000 (a 20 s run at 1–3 kHz)."""
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    per_bin = len(y) // bins
    if per_bin < 3:
        return t, y
    whole = len(y) // per_bin * per_bin
    blocks = y[:whole].reshape(-1, per_bin)
    starts = np.arange(0, whole, per_bin)
    low, high = blocks.argmin(axis=1), blocks.argmax(axis=1)  # a run with a NaN: that NaN, a gap in the line
    picked = np.unique(np.concatenate([[0], starts + low, starts + high, np.arange(whole, len(y)), [len(y) - 1]]))
    return t[picked], y[picked]


def plot_series(ax, t, y, *style, **kwargs):
    """``ax.plot(t, y, ...)`` of a time series through :func:`envelope`."""
    return ax.plot(*envelope(t, y), *style, **kwargs)


def new_figure(n_axes: int, height_per_axis: float = 2.3):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.0, 1.0 + height_per_axis * n_axes), layout="constrained")
    axes = fig.subplots(n_axes, 1, sharex=True, squeeze=False)[:, 0]
    return fig, list(axes)


def place_legend(fig, ax, fontsize: float = 7):
    """The legend of ``ax``'s labelled artists, placed so that it never squeezes the axes.

    A small one (≤ :data:`LEGEND_INSIDE_LINES` labels of ≤ :data:`LEGEND_INSIDE_CHARS` characters) goes inside
    the axes (``loc="best"``). A larger one becomes the figure legend below all axes, its labels wrapped to the
    figure's width, and the figure grows by the legend's height: constrained layout would otherwise take that
    height (or, for an over-wide legend inside the axes, the width) from the axes. The large legends of several
    panels of one figure share that legend (each entry prefixed with its panel's title), so they never overlap.
    Returns the legend or None.
    """
    handles, labels = ax.get_legend_handles_labels()
    if not handles:
        return None
    if len(labels) <= LEGEND_INSIDE_LINES and max(len(label) for label in labels) <= LEGEND_INSIDE_CHARS:
        return ax.legend(fontsize=fontsize, loc="best")
    groups = getattr(fig, "_outside_legend_groups", [])
    groups.append((ax.get_title(), handles, labels))
    several = len(groups) > 1
    entries = [(h, f"{title}: {label}" if several and title else label)
               for title, hs, ls in groups for h, label in zip(hs, ls, strict=True)]
    old = getattr(fig, "_outside_legend", None)
    grown = 0.0
    if old is not None:
        old.remove()
        grown = fig._outside_legend_height
    width = max(20, int(fig.get_figwidth() * 72 / (0.62 * fontsize)) - 12)  # characters per line at this size
    legend = fig.legend([h for h, _ in entries],
                        [textwrap.fill(label, width, subsequent_indent="  ") for _, label in entries],
                        fontsize=fontsize, loc="outside lower center", ncol=1)
    # The legend's size is its text's: measured on a renderer, without laying out and drawing the whole figure.
    height = legend.get_window_extent(_renderer(fig)).height / fig.dpi + 0.15
    fig.set_figheight(fig.get_figheight() - grown + height)
    fig._outside_legend_groups, fig._outside_legend, fig._outside_legend_height = groups, legend, height
    return legend


def _renderer(fig):
    """An Agg renderer of ``fig`` (its canvas becomes Agg's, as ``savefig`` to a PNG makes it)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
    return canvas.get_renderer()


def line_keys(runs: pd.DataFrame, keys: list[str]) -> list[str]:
    """The ``keys`` that tell the lines of ``runs`` apart: those with two or more set values among them
    (:func:`~fsmc_lab.report.common.varying_keys`: a key only some runs have, with one value, is dropped), or,
    when that leaves two runs alike, every key whose cells differ at all."""
    chosen = varying_keys(runs, keys)
    labels = [tuple(format_value(row.get(k)) for k in chosen) for _, row in runs.iterrows()]
    if len(set(labels)) == len(labels):
        return chosen
    return [k for k in keys if k in runs.columns and len(set(cell_keys(runs[k]))) > 1]


def save_figure(fig, path: Path) -> None:
    fig.savefig(path, dpi=110, metadata={"Software": None})  # no version stamp: reruns give equal files


def line_label(row: pd.Series, keys: list[str]) -> str:
    label = ", ".join(f"{k.rsplit('.', 1)[-1]}={format_value(row.get(k))}" for k in keys
                      if not is_missing(row.get(k))) or Path(row["run_dir"]).name
    return label + (" (diverged)" if row.get("status") == "diverged" else "")


def trace_plots(df: pd.DataFrame, by: str | None, label_keys: list[str], plots_dir: Path) -> list[tuple]:
    """(a) f_n and f_d vs t, (b) f_n − f_d vs t: one subplot per value of ``by``, one line per run."""
    runs = df[df["status"] != "incomplete"]
    series = {}
    for label, row in runs.iterrows():
        ts = read_timeseries(row["run_dir"], ["t", "f_n", "f_d", "f_err"])
        if ts is not None and "f_n" in ts.columns:
            series[label] = ts
    if not series:
        return []
    runs = runs.loc[list(series)]
    panels = group_rows(runs, [by]) if by else [((None,), list(runs.index))]
    overlay = len(panels) <= 3 and all(len(labels) == 1 for _, labels in panels)
    made = []
    for name, what in (("force", "normal force"), ("force_error", "force error")):
        fig, axes = new_figure(1 if overlay else len(panels))
        for i, ((value,), labels) in enumerate(panels):
            ax = axes[0] if overlay else axes[i]
            keys = line_keys(runs.loc[labels[:MAX_LINES_PER_AXIS]], label_keys)  # what tells this panel's lines apart
            for j, label in enumerate(labels[:MAX_LINES_PER_AXIS]):
                ts, row = series[label], runs.loc[label]
                name_of_line = str(value) if overlay else line_label(row, keys)
                if name == "force":
                    plot_series(ax, ts["t"], ts["f_n"], lw=0.9, label=name_of_line)
                    if "f_d" in ts.columns and (j == 0 and (not overlay or i == 0)):
                        plot_series(ax, ts["t"], ts["f_d"], "k--", lw=0.9, label="f_d")
                else:
                    err = ts["f_err"] if "f_err" in ts.columns else ts["f_n"] - ts.get("f_d", 0.0)
                    plot_series(ax, ts["t"], err, lw=0.9, label=name_of_line)
            ax.set_ylabel("f_n [N]" if name == "force" else "f_n − f_d [N]")
            if not overlay and value is not None:
                ax.set_title(f"{by} = {value}" + (f" (first {MAX_LINES_PER_AXIS} of {len(labels)} runs)"
                                                  if len(labels) > MAX_LINES_PER_AXIS else ""), fontsize=9)
            if name == "force_error":
                ax.axhline(0.0, color="k", lw=0.5)
            if len(ax.get_lines()) <= 10:
                place_legend(fig, ax)
            ax.grid(alpha=0.3)
        axes[-1].set_xlabel("t [s]")
        path = plots_dir / f"{name}.png"
        save_figure(fig, path)
        made.append((what + (f" per {by}" if by and not overlay else ""), path))
    return made


def ratio_plots(df: pd.DataFrame, by: str, reference: str, metric: str, published: Mapping | None,
                 context: list[str], plots_dir: Path) -> list[tuple]:
    """(c) ours metric ratio to ``reference`` against each numeric swept key (e.g. ``controller.d_gain``)."""
    ok = ok_runs(df)
    made = []
    for key in context:
        values = sorted({v for v in cell_keys(ok[key]) if isinstance(v, (int, float)) and not isinstance(v, bool)})
        if len(values) < 2:
            continue
        names = [n for n in dict.fromkeys(cell_keys(ok[by])) if n is not None and n != reference
                 and any(v is not None for v in cell_keys(ok.loc[ok[by] == n, key]))]
        if not names:
            continue
        fig, (ax,) = new_figure(1, 3.2)
        for name in names:
            ratios = []
            for x in values:
                here = ok[match_combo(ok, [key], (x,))]
                ref = median(here.loc[here[by] == reference, metric])
                ratios.append(median(here.loc[here[by] == name, metric]) / ref if ref else float("nan"))
            (line,) = ax.plot(values, ratios, "o-", label=f"ours {name}/{reference}")
            figures = (published or {}).get("values") or {}
            if name in figures and reference in figures:
                ax.axhline(figures[name] / figures[reference], color=line.get_color(), ls="--",
                           lw=0.9, label=f"published {name}/{reference}")
        ax.set_xlabel(key)
        ax.set_ylabel(f"{metric} / {metric}({reference})")
        ax.set_title(f"{metric} ratio to {reference} against {key} (median over the other settings)", fontsize=9)
        ax.grid(alpha=0.3)
        place_legend(fig, ax)
        path = plots_dir / f"ratio_vs_{safe_name(key)}.png"
        save_figure(fig, path)
        made.append((f"{metric} ratio to {reference} against {key}", path))
    return made


def scatter_plot(df: pd.DataFrame, by: str | None, published: Mapping | None, plots_dir: Path) -> list[tuple]:
    """(d) chattering index against force SSE, one colour per ``by`` value, published SSE as verticals."""
    if "chattering_index" not in df.columns or "force_sse" not in df.columns:
        return []
    ok = ok_runs(df)
    ok = ok[ok["chattering_index"].map(lambda v: finite([v]).size > 0)
            & ok["force_sse"].map(lambda v: finite([v]).size > 0)]
    if ok.empty:
        return []
    fig, (ax,) = new_figure(1, 3.6)
    panels = group_rows(ok, [by]) if by else [((None,), list(ok.index))]
    for (value,), labels in panels:
        group = ok.loc[labels]
        points = ax.scatter(group["force_sse"].astype(float), group["chattering_index"].astype(float),
                            label=str(value) if value is not None else "runs", s=22)
        if value in ((published or {}).get("values") or {}):
            ax.axvline(published["values"][value], color=points.get_facecolor()[0], ls=":", lw=1.0)
    for column, setter in (("force_sse", ax.set_xscale), ("chattering_index", ax.set_yscale)):
        arr = ok[column].astype(float).to_numpy()
        if (arr > 0).all() and arr.max() > 10 * arr.min():
            setter("log")
    ax.set_xlabel("force_sse [N²]" + ("  (dotted: published)" if published else ""))
    ax.set_ylabel("chattering_index [N·m/s]")
    ax.grid(alpha=0.3)
    place_legend(fig, ax)
    path = plots_dir / "chattering_vs_sse.png"
    save_figure(fig, path)
    return [("chattering index against force SSE", path)]


def signal_plots(df: pd.DataFrame, signals, label_keys: list[str], plots_dir: Path) -> list[tuple]:
    """(e) signals (e.g. e_p, k̂_e) against time: one figure per ``{column, label, scale, where}`` (scale
    ``linear`` or ``symlog``; ``where`` a list of mappings, a run matching any, see
    :func:`~fsmc_lab.report.common.matches_any`), one line per run that has the column; lines are labelled by
    the keys that differ among the plotted runs."""
    runs = df[df["status"] != "incomplete"]
    made = []
    for signal in signals:
        column, label, scale = signal["column"], signal["label"], signal.get("scale", "linear")
        chosen = runs.loc[np.array([matches_any(row, signal.get("where")) for _, row in runs.iterrows()], dtype=bool)]
        chosen = chosen.iloc[:MAX_LINES_PER_AXIS]
        keys = [k for k in label_keys if len(set(cell_keys(chosen[k])) if k in chosen.columns else ()) > 1]
        fig, (ax,) = new_figure(1, 3.0)
        for _, row in chosen.iterrows():
            ts = read_timeseries(row["run_dir"], ["t", column])
            if ts is None or column not in ts.columns:
                continue
            plot_series(ax, ts["t"], ts[column], lw=0.9, label=line_label(row, keys))
        if not ax.get_lines():
            continue
        if scale == "symlog":
            ax.set_yscale("symlog", linthresh=1e-2)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        if len(ax.get_lines()) <= 11:
            place_legend(fig, ax)
        path = plots_dir / f"signal_{safe_name(column.removeprefix('ctrl_'))}.png"
        save_figure(fig, path)
        made.append((f"{label} against time", path))
    return made


def selected_plot(df: pd.DataFrame, spec: Mapping, label_keys: list[str], plots_dir: Path) -> list[tuple]:
    """(g) time plots of chosen columns for chosen runs: one subplot per column, one line per run.

    ``spec``: name (file stem), caption, columns, labels (y labels), where (see
    :func:`~fsmc_lab.report.common.where_runs`), t_range (s, optional), reference (a column drawn dashed
    from the first run, optional, e.g. f_d), norm (a y label: draw the Euclidean norm of the columns in one
    subplot instead, optional), label (the keys that name a line, optional; default every varying key)."""
    runs = where_runs(df, spec.get("where"))
    label_keys = list(spec["label"]) if "label" in spec else line_keys(runs.iloc[:MAX_LINES_PER_AXIS], label_keys)
    columns = list(spec["columns"])
    reference = spec.get("reference")
    wanted = ["t", *columns, *([reference] if reference else [])]
    norm = spec.get("norm")
    fig, axes = new_figure(1 if norm else len(columns), 2.6 if norm or len(columns) <= 2 else 1.9)
    t_range = spec.get("t_range")
    drawn = False
    for _, row in runs.iloc[:MAX_LINES_PER_AXIS].iterrows():
        ts = read_timeseries(row["run_dir"], wanted)
        if ts is None or not set(columns) <= set(ts.columns):
            continue
        if t_range is not None:
            ts = ts[(ts["t"] >= t_range[0]) & (ts["t"] <= t_range[1])]
        if norm:
            plot_series(axes[0], ts["t"], np.linalg.norm(ts[columns].to_numpy(), axis=1), lw=0.8,
                         label=line_label(row, label_keys))
        else:
            for ax, column in zip(axes, columns, strict=True):
                plot_series(ax, ts["t"], ts[column], lw=0.8, label=line_label(row, label_keys))
        if reference and reference in ts.columns and not drawn:
            plot_series(axes[0], ts["t"], ts[reference], "k--", lw=0.8, label=reference)
        drawn = True
    if not drawn:
        return []
    for ax, label in zip(axes, [norm] if norm else spec.get("labels", columns), strict=True):
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    if norm:  # log scale down to 1e-4 of the largest value (a zero error at t = 0 would stretch it)
        axes[0].set_yscale("log")
        axes[0].set_ylim(bottom=1e-4 * max(float(np.nanmax(line.get_ydata())) for line in axes[0].get_lines()))
    axes[-1].set_xlabel("t [s]")
    place_legend(fig, axes[0])
    path = plots_dir / f"{safe_name(spec['name'])}.png"
    save_figure(fig, path)
    return [(spec.get("caption", spec["name"]), path)]


def lap_plots(df: pd.DataFrame, spec: Mapping, label_keys: list[str], plots_dir: Path) -> list[tuple]:
    """(i) per-lap list metrics against the lap number: one subplot per (metric, y label, factor, y scale),
    one line per run that ``spec["where"]`` selects. ``spec``: name, caption, where, metrics (mappings metric,
    label, factor, scale), label (as in :func:`selected_plot`)."""
    runs = where_runs(df[df["status"] == "ok"], spec.get("where"))
    label_keys = list(spec["label"]) if "label" in spec else line_keys(runs.iloc[:MAX_LINES_PER_AXIS], label_keys)
    metrics = [(m["metric"], m["label"], float(m.get("factor", 1.0)), m.get("scale", "linear"))
               for m in spec["metrics"] if m["metric"] in runs.columns]
    if not len(runs) or not metrics:
        return []
    fig, axes = new_figure(len(metrics), 2.2)
    drawn = False
    for _, row in runs.iloc[:MAX_LINES_PER_AXIS].iterrows():
        for ax, (metric, _, factor, _) in zip(axes, metrics, strict=True):
            values = row.get(metric)
            if isinstance(values, (list, tuple)) and values:
                ax.plot(np.arange(1, len(values) + 1), np.asarray(values, dtype=float) * factor, marker="o",
                        lw=1.0, label=line_label(row, label_keys))
                drawn = True
    if not drawn:
        return []
    for ax, (_, label, _, scale) in zip(axes, metrics, strict=True):
        ax.set_ylabel(label)
        ax.set_yscale(scale)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("lap")
    axes[-1].xaxis.get_major_locator().set_params(integer=True)
    place_legend(fig, axes[0])
    path = plots_dir / f"{safe_name(spec['name'])}.png"
    save_figure(fig, path)
    return [(spec.get("caption", spec["name"]), path)]



def robustness_plot(rows: list[dict], group_keys: list[str], seed_key: str, plots_dir: Path,
                    metric: str = "force_sse") -> list[tuple]:
    """Box plot of ``metric`` over the draws of each :func:`~fsmc_lab.report.tables.robustness_table` row."""
    unit = metric_display(metric)[0]
    fig, axes = new_figure(1, 3.2)
    ax = axes[0]
    ax.boxplot([row["values"] for row in rows], showfliers=True)
    ax.set_xticks(range(1, len(rows) + 1),
                  [", ".join(format_value(row[k]) for k in group_keys) for row in rows], rotation=20)
    ax.set_ylabel(f"{metric.replace('_', ' ').replace('sse', 'SSE')}" + (f" [{unit}]" if unit else ""))
    ax.set_title(f"{metric.replace('_', ' ').replace('sse', 'SSE')} over uncertainty draws ({seed_key})")
    ax.grid(True, alpha=0.3)
    path = plots_dir / f"robustness_{safe_name(metric)}.png"
    save_figure(fig, path)
    return [(f"{metric.replace('_', ' ').replace('sse', 'SSE')} over uncertainty draws", path)]


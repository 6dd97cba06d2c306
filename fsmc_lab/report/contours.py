"""Plots of paths on a surface: the tool path on a plane (J Fig. 3 style) and the virtual contour of each lap
over the true ellipse (HF96 Fig. 7 style). Which runs they draw is data of the paper's registry file."""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from fsmc_lab.report.common import where_runs
from fsmc_lab.report.load import read_timeseries, run_config
from fsmc_lab.report.plots import MAX_LINES_PER_AXIS, line_keys, line_label, place_legend, plot_series, save_figure


def contour_plot(df: pd.DataFrame, spec: Mapping, label_keys: list[str], plots_dir: Path) -> list[tuple]:
    """(f) the tool path on a surface (e.g. J Fig. 3): tool point x projected on two in-plane axes about an
    origin, desired path x_d dashed, for the runs ``spec["where"]`` selects; beside it the tangential error
    ‖(e_1, e_2)‖ against time. ``spec``: origin (3), axes (2 × 3), labels (2), where, t_from (s, optional)."""
    runs = where_runs(df, spec.get("where"))
    label_keys = line_keys(runs.iloc[:MAX_LINES_PER_AXIS], label_keys)
    origin, axes = np.asarray(spec["origin"], dtype=float), np.asarray(spec["axes"], dtype=float)
    columns = ["t", "x_x", "x_y", "x_z", "x_d_x", "x_d_y", "x_d_z", "e_1", "e_2"]
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11.0, 4.8), layout="constrained")
    ax_path, ax_err = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.0, 1.4]})
    desired_drawn = False
    extent = []  # the drawn paths, mm: the panel's limits
    for _, row in runs.iloc[:MAX_LINES_PER_AXIS].iterrows():
        ts = read_timeseries(row["run_dir"], columns)
        if ts is None or not set(columns) <= set(ts.columns):
            continue
        ts = ts[ts["t"] >= spec.get("t_from", 0.0)]
        x = (ts[["x_x", "x_y", "x_z"]].to_numpy() - origin) @ axes.T
        label = line_label(row, label_keys)
        ax_path.plot(x[:, 0] * 1e3, x[:, 1] * 1e3, lw=0.9, label=label)
        extent.append(x * 1e3)
        if not desired_drawn:
            xd = (ts[["x_d_x", "x_d_y", "x_d_z"]].to_numpy() - origin) @ axes.T
            ax_path.plot(xd[:, 0] * 1e3, xd[:, 1] * 1e3, "k--", lw=0.8, label="desired")
            extent.append(xd * 1e3)
            desired_drawn = True
        plot_series(ax_err, ts["t"], np.hypot(ts["e_1"], ts["e_2"]) * 1e3, lw=0.8, label=label)
    if not ax_path.get_lines():
        return []
    labels = spec.get("labels", ("axis 1", "axis 2"))
    ax_path.set_xlabel(f"{labels[0]} [mm]")
    ax_path.set_ylabel(f"{labels[1]} [mm]")
    # Limits from the data (a square about its centre, 8 % margin), the box shrunk to the equal aspect: with
    # adjustable="datalim" the other panel's height stretched the limits far beyond the path.
    points = np.vstack(extent)
    points = points[np.all(np.isfinite(points), axis=1)]
    low, high = points.min(axis=0), points.max(axis=0)
    centre, half = 0.5 * (low + high), 0.54 * max(float(np.max(high - low)), 1e-3)
    ax_path.set_xlim(centre[0] - half, centre[0] + half)
    ax_path.set_ylim(centre[1] - half, centre[1] + half)
    ax_path.set_aspect("equal", adjustable="box")
    ax_err.set_xlabel("t [s]")
    ax_err.set_ylabel("tangential error ‖(e_1, e_2)‖ [mm]")
    ax_err.set_yscale("log")
    for ax in (ax_path, ax_err):
        ax.grid(alpha=0.3)
    place_legend(fig, ax_path)
    path = plots_dir / "contour.png"
    save_figure(fig, path)
    return [(spec.get("caption", "tool path on the surface and tangential error"), path)]


def contour_laps_plot(df: pd.DataFrame, spec: Mapping, plots_dir: Path) -> list[tuple]:
    """(h) HF96 Fig. 7: per panel (the first run its ``where`` selects), the true ellipse of the run's config
    (``task.semi_axes``, ``center``, ``angle_deg``) and the virtual desired contour of each lap (metric
    ``virtual_contour_xy_per_lap``, m); beside it the distance of each lap's contour from the truth against the
    polar angle about the nominal centre, log scale. ``spec``: caption, panels (list of where mappings; the
    panel's title names the keys its mapping selects on)."""
    from matplotlib.figure import Figure

    from fsmc_lab.core.contact import EllipticCylinder

    chosen = []
    ok = df[df["status"] == "ok"]
    if "virtual_contour_xy_per_lap" not in ok.columns:
        return []
    for where in spec.get("panels", ()):
        runs = where_runs(ok, where)
        runs = runs.loc[np.array([isinstance(v, (list, tuple)) and len(v) > 0
                                  for v in runs["virtual_contour_xy_per_lap"]], dtype=bool)]
        if len(runs):
            chosen.append((runs.iloc[0], list(where)))
    if not chosen:
        return []
    fig = Figure(figsize=(10.0, 3.4 * len(chosen)), layout="constrained")
    axes = fig.subplots(len(chosen), 2, squeeze=False, gridspec_kw={"width_ratios": [1.0, 1.5]})
    theta = np.linspace(0.0, 2.0 * math.pi, 361)
    for (ax_xy, ax_err), (row, selected) in zip(axes, chosen, strict=True):
        task = run_config(row["run_dir"]).get("task", {})
        a, b = task.get("semi_axes", (0.06, 0.045))
        center = task.get("center", (0.5, 0.0))
        nominal = task.get("nominal_center", center)
        angle = math.radians(task.get("angle_deg", 0.0) or 0.0)
        truth = EllipticCylinder(center, (a, b), (-1.0, 1.0), angle)
        c, s_ = math.cos(angle), math.sin(angle)
        u, v = a * np.cos(theta), b * np.sin(theta)
        ex, ey = center[0] + c * u - s_ * v, center[1] + s_ * u + c * v
        ax_xy.plot((ex - nominal[0]) * 1e3, (ey - nominal[1]) * 1e3, "k-", lw=2.0, label="true contour")
        for lap, points in enumerate(row["virtual_contour_xy_per_lap"]):
            xy = np.asarray(points, dtype=float)
            closed = np.vstack([xy, xy[:1]])
            style = "--" if lap == 0 else "-"
            ax_xy.plot((closed[:, 0] - nominal[0]) * 1e3, (closed[:, 1] - nominal[1]) * 1e3, style, lw=1.0,
                       label=f"lap {lap + 1}")
            polar = np.degrees(np.mod(np.arctan2(xy[:, 1] - nominal[1], xy[:, 0] - nominal[0]), 2.0 * math.pi))
            order = np.argsort(polar)
            distance = np.maximum(truth.distance_to_contour(xy) * 1e3, 1e-5)
            ax_err.plot(polar[order], distance[order], style, lw=1.0, marker=".", ms=3, label=f"lap {lap + 1}")
        ax_xy.set_aspect("equal", adjustable="datalim")
        ax_xy.set_xlabel("x − c_x [mm]")
        ax_xy.set_ylabel("y − c_y [mm]")
        ax_xy.set_title(line_label(row, selected), fontsize=8, loc="left")
        ax_err.set_yscale("log")
        ax_err.set_xlabel("polar angle about the nominal centre [deg]")
        ax_err.set_ylabel("distance to the true contour [mm]")
        for ax in (ax_xy, ax_err):
            ax.grid(alpha=0.3)
        place_legend(fig, ax_xy)
    path = plots_dir / "contours_per_lap.png"
    save_figure(fig, path)
    return [(spec.get("caption", "virtual desired contour per lap"), path)]


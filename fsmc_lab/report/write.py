"""Write one Markdown report (and its PNG plots) from a run table and, optionally, a paper's registry entry.

load → tables/plots → sections → here: :func:`write_report` only decides which sections and plots a report
gets, from the paper's data (``published``, ``presentation`` and ``rows`` of ``reports/papers/<paper>.yaml``).
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from fsmc_lab.report.checks import evaluate_rows, fill_template
from fsmc_lab.report.common import STATUSES, cell_keys, configuration_keys, is_seed_key, varying_keys
from fsmc_lab.report.contours import contour_laps_plot, contour_plot
from fsmc_lab.report.load import load_runs
from fsmc_lab.report.matrix import matrix_plots, matrix_section
from fsmc_lab.report.plots import (
    lap_plots,
    ratio_plots,
    robustness_plot,
    scatter_plot,
    selected_plot,
    signal_plots,
    trace_plots,
)
from fsmc_lab.report.registry import find_paper, load_registry
from fsmc_lab.report.sections import (
    claims_section,
    failures_section,
    list_metrics_section,
    published_section,
    robustness_section,
    summary_section,
    warnings_section,
)
from fsmc_lab.report.tables import robustness_table


def _papers_of_runs(df: pd.DataFrame) -> list[dict]:
    """Registry entries of the papers whose key an ``experiment`` of the runs names (runs of
    ``+experiment=marques1999`` are compared with the marques1999 paper)."""
    if "experiment" not in df.columns:
        return []
    try:
        registry = load_registry()
    except FileNotFoundError:
        return []
    names = [e for e in dict.fromkeys(cell_keys(df["experiment"])) if isinstance(e, str) and e in registry]
    return [registry[name] for name in names]


def _common_root(run_dirs: list[str]) -> Path | None:
    if not run_dirs:
        return None
    try:
        root = Path(os.path.commonpath([os.path.abspath(d) for d in run_dirs]))
    except ValueError:
        return None
    if str(root) in {os.path.abspath(d) for d in run_dirs}:
        root = root.parent
    return root


def write_report(df_or_paths, out: Path, *, title: str | None = None, experiment: str | None = None,
                 paper: Mapping | str | None = None, notes: str | None = None,
                 claims: list[dict] | None = None) -> Path:
    """Write a Markdown report of runs to ``out`` and its PNG plots to ``<out stem>_plots/`` beside it.

    df_or_paths : DataFrame or paths
        A table from :func:`~fsmc_lab.report.load.load_runs`, or the paths to give it.
    out : Path
        The Markdown file; its directory is created. Plot links are relative to it.
    title : str, optional
        Heading; default the paper's published title, else ``fsmc-lab report``.
    experiment : str, optional
        A paper key of the registry (``reports/papers/<key>.yaml``) to compare with; default the paper an
        ``experiment`` of the runs is named after.
    paper : mapping or str, optional
        The paper's registry entry (or key) itself; takes precedence over ``experiment``.
    notes : str, optional
        Markdown appended under ``## Notes``; its ``{{ ... }}`` placeholders are filled from the runs
        (:func:`~fsmc_lab.report.checks.fill_template`), one without a value gives ``—`` and a warning.
    claims : list of dict, optional
        The paper's claim rows already evaluated over these runs (:func:`~fsmc_lab.report.checks.evaluate_rows`);
        evaluated here when not given.

    Returns ``out``. The text has no timestamps, so the same runs give the same report.
    """
    df = df_or_paths if isinstance(df_or_paths, pd.DataFrame) else load_runs(df_or_paths)
    notes_text, problems = fill_template(notes, df) if notes else ("", [])  # a malformed placeholder: nothing written
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    plots_dir = out.parent / f"{out.stem}_plots"

    if isinstance(paper, str):
        paper = find_paper(paper)
    unknown_experiment = False
    if paper is not None:
        papers = [paper]
    elif experiment is not None:
        found = find_paper(experiment)
        papers = [found] if found and found.get("published") else []
        unknown_experiment = not papers
    else:
        papers = [p for p in _papers_of_runs(df) if p.get("published")]
    entry = papers[0] if papers else {}
    published = entry.get("published") or {}
    presentation = entry.get("presentation") or {}

    config_keys = configuration_keys(df)
    varying = varying_keys(df, config_keys)
    by = published.get("by") or presentation.get("by") or ("controller" if "controller" in df.columns else None)
    reference = published.get("reference") or presentation.get("reference") or "smc"
    group_keys = ([by] if by else []) + [k for k in varying if k != by and not is_seed_key(k)]
    label_keys = [k for k in varying if k != by]
    context = [k for k in varying if k != by and not is_seed_key(k)]
    root = _common_root(list(df["run_dir"])) if "run_dir" in df.columns else None

    counts = df["status"].value_counts() if "status" in df.columns else pd.Series(dtype=int)
    count_text = ", ".join(f"{int(counts.get(s, 0))} {s}" for s in STATUSES)
    others = [s for s in counts.index if s not in STATUSES]
    count_text += "".join(f", {int(counts[s])} {s}" for s in others)
    heading = title or published.get("title") or entry.get("title") or "fsmc-lab report"
    parts = [f"# {heading}", "",
             f"{len(df)} run{'' if len(df) == 1 else 's'}: {count_text}."
             + (f" Varying: {', '.join(f'`{k}`' for k in varying)}." if varying else "")]
    if root is not None:
        shown = os.path.relpath(root) if not os.path.relpath(root).startswith("..") else str(root)
        parts.append(f"Runs under `{shown}`.")
    if len(df):
        parts += ["", summary_section(df, group_keys, presentation.get("summary_metrics"))]
        listed = list_metrics_section(df, group_keys, presentation.get("list_metrics"))
        if listed:
            parts += ["", listed]
    for each in papers:
        if each.get("published"):
            parts += ["", published_section(df, each["published"])]
    if unknown_experiment:
        parts += ["", f"No published figures registered for experiment `{experiment}`."]
    if len(df) and presentation.get("matrix"):
        parts += ["", matrix_section(df, presentation["matrix"])]
    if len(df) and entry.get("rows"):
        parts += ["", claims_section(claims if claims is not None else evaluate_rows(df, entry["rows"]))]
    if len(df):
        failures = failures_section(df, [*([by] if by else []), *label_keys], root)
        if failures:
            parts += ["", failures]
        warned = warnings_section(df, group_keys)
        if warned:
            parts += ["", warned]

    plots: list[tuple] = []
    if len(df):
        plots_dir.mkdir(parents=True, exist_ok=True)
        line_keys = [*([by] if by else []), *label_keys]
        if presentation.get("trace_plots", True):
            plots += trace_plots(df, by, label_keys, plots_dir)
        if by and (df[by] == reference).any() and presentation.get("ratio_plots", True):
            plots += ratio_plots(df, by, reference, published.get("metric", "force_sse"), published or None,
                                 context, plots_dir)
        if presentation.get("sse_scatter", True):
            plots += scatter_plot(df, by, published or None, plots_dir)
        plots += signal_plots(df, presentation.get("signal_plots") or (), line_keys, plots_dir)
        if presentation.get("contour_plot"):
            plots += contour_plot(df, presentation["contour_plot"], line_keys, plots_dir)
        for spec in presentation.get("selected_plots") or ():
            plots += selected_plot(df, spec, line_keys, plots_dir)
        if presentation.get("contour_laps_plot"):
            plots += contour_laps_plot(df, presentation["contour_laps_plot"], plots_dir)
        for spec in presentation.get("lap_plots") or ():
            plots += lap_plots(df, spec, line_keys, plots_dir)
        if presentation.get("matrix"):
            plots += matrix_plots(df, presentation["matrix"], plots_dir)
        seeds = [k for k in varying if is_seed_key(k)]
        rows = robustness_table(df, by, group_keys, seeds[0], reference=reference) if by and seeds else []
        if rows:
            parts += ["", robustness_section(rows, group_keys, seeds[0], reference)]
            plots += robustness_plot(rows, group_keys, seeds[0], plots_dir)
    if plots:
        parts += ["", "## Plots"]
        for caption, path in plots:
            parts += ["", f"![{caption}]({plots_dir.name}/{path.name})"]
    if notes_text:
        for problem in problems:
            warnings.warn(f"{out.name} notes: {problem}", stacklevel=2)
        parts += ["", "## Notes", "", notes_text.strip()]
    out.write_text("\n".join(parts).rstrip() + "\n", encoding="utf-8")
    return out

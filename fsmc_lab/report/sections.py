"""The Markdown sections of a report, each a function of the run table (or of rows computed from it).

Summary, per-period/per-lap metrics, published vs ours, robustness, claims and verdicts, failed runs.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from fsmc_lab.report.checks import claims_table, verdict_summary
from fsmc_lab.report.common import (
    BOOKKEEPING,
    DASH,
    cell_key,
    default_summary_metrics,
    finite,
    format_number,
    format_value,
    group_rows,
    md_table,
    metric_display,
    ok_runs,
)
from fsmc_lab.report.tables import aggregate_cell, compare_published, status_cell


def summary_section(df: pd.DataFrame, group_keys: list[str], columns: list[str] | None = None) -> str:
    """``## Summary``: one row per setting of ``group_keys``, the metrics ``columns`` (names; default the
    engine's :func:`~fsmc_lab.report.common.default_summary_metrics`), units from ``metrics.yaml``."""
    ok = ok_runs(df)
    metrics = [(m, *metric_display(m)) for m in (columns or default_summary_metrics())
               if m in df.columns and finite(df[m]).size]
    sse_note, sse_column = "", False
    if "force_sse" in df.columns and "force_sse_samples" in df.columns:
        periods = ok["force_sse_sample_period"] if "force_sse_sample_period" in ok.columns else [None] * len(ok)
        pairs = {(cell_key(a), cell_key(b)) for a, b in zip(ok["force_sse_samples"], periods, strict=True)}
        pairs.discard((None, None))
        if len(pairs) == 1:
            samples, period = next(iter(pairs))
            sse_note = f" ({format_number(samples)} samples" + (
                f", {format_number(period * 1e3)} ms)" if period is not None else ")")
        elif pairs:
            sse_column = True
    header = [*group_keys, "n", "status"]
    for metric, unit, _ in metrics:
        header.append(f"{metric}{f' [{unit}]' if unit else ''}" + (sse_note if metric == "force_sse" else ""))
        if metric == "force_sse" and sse_column:
            header.append("SSE samples")
    rows = []
    for values, labels in group_rows(df, group_keys):
        group = df.loc[labels]
        group_ok = ok_runs(group)
        row = [format_value(v) for v in values] + [str(len(labels)), status_cell(group["status"])]
        for metric, _, factor in metrics:
            row.append(aggregate_cell(group_ok[metric], factor))
            if metric == "force_sse" and sse_column:
                row.append(aggregate_cell(group_ok["force_sse_samples"]))
        rows.append(row)
    text = ["## Summary", "",
            md_table(header, rows, right=[len(group_keys), *range(len(group_keys) + 2, len(header))]), "",
            "Metrics over each row's ok runs; several runs → median (min–max)."
            + (" Chattering index = total variation of τ per second (docs/metrics.md)."
               if any(m == "chattering_index" for m, _, _ in metrics) else "")]
    return "\n".join(text)


def list_metrics_section(df: pd.DataFrame, group_keys: list[str], only: list[str] | None = None) -> str:
    """``## Per-period and per-lap metrics``: the element-wise median of each list metric (all, or ``only``)."""
    metric_keys = df.attrs.get("metric_keys") or [c for c in df.columns if c not in BOOKKEEPING]
    if only:
        metric_keys = [m for m in only if m in metric_keys]
    list_metrics = [m for m in metric_keys if m in df.columns
                    and any(isinstance(v, (list, tuple)) and v and all(isinstance(x, (int, float)) for x in v)
                            for v in df[m])]
    if not list_metrics:
        return ""
    rows = []
    for values, labels in group_rows(df, group_keys):
        group_ok = ok_runs(df.loc[labels])
        row = [format_value(v) for v in values]
        for metric in list_metrics:
            series = [v for v in group_ok[metric] if isinstance(v, (list, tuple))]
            lengths = {len(v) for v in series}
            if not series or len(lengths) != 1:
                row.append(DASH)
                continue
            medians = np.nanmedian(np.asarray(series, dtype=float), axis=0)
            medians = medians * metric_display(metric)[1]
            row.append("[" + ", ".join(format_number(x) for x in medians) + "]")
        rows.append(row)
    header = [*group_keys, *(f"{m} [{metric_display(m)[0]}]" if metric_display(m)[0] else m
                             for m in list_metrics)]
    return "\n".join(["## Per-period and per-lap metrics", "",
                      md_table(header, rows), "",
                      "Element-wise median over each row's ok runs."])


def _display_dir(run_dir: str, root: Path | None) -> str:
    if root is None:
        return run_dir
    try:
        return Path(run_dir).relative_to(root).as_posix()
    except ValueError:
        return run_dir


def failures_section(df: pd.DataFrame, label_keys: list[str], root: Path | None) -> str:
    lines = []
    diverged = df[df["status"] == "diverged"]
    if len(diverged):
        rows = [[_display_dir(r["run_dir"], root), *[format_value(r.get(k)) for k in label_keys],
                 format_number(r.get("diverged_at")), format_value(r.get("reason"))]
                for _, r in diverged.iterrows()]
        lines += ["## Diverged runs", "",
                  md_table(["run", *label_keys, "diverged at [s]", "reason"], rows,
                            right=[len(label_keys) + 1]), ""]
    incomplete = df[df["status"] == "incomplete"]
    if len(incomplete):
        rows = []
        for _, r in incomplete.iterrows():
            run_dir = Path(r["run_dir"])
            present = [n for n in ("run.json", "timeseries.parquet", "recording.rrd") if (run_dir / n).exists()]
            rows.append([_display_dir(r["run_dir"], root), *[format_value(r.get(k)) for k in label_keys],
                         format_value(r.get("reason")), ", ".join(present) or DASH])
        lines += ["## Incomplete runs", "",
                  md_table(["run", *label_keys, "why", "files present"], rows), "",
                  "No metrics.json: the run is still going, was killed, or crashed before writing it.", ""]
    return "\n".join(lines).rstrip()


def published_section(df: pd.DataFrame, entry: Mapping) -> str:
    """``## Published vs ours``: a paper's ``published`` block (registry) beside our medians, or its claims
    when it prints no figures of merit."""
    by, metric, unit, reference = entry.get("by"), entry.get("metric"), entry.get("unit"), entry.get("reference")
    lines = [f"## Published vs ours: {entry['title']}", ""]
    if not entry.get("values"):
        lines += ["The paper prints no figures of merit; its published behaviour, to compare with the tables "
                  "above and the plots below:", ""]
        return "\n".join(lines + [f"- {claim}" for claim in entry.get("claims", ())])
    blocks = compare_published(df, entry)
    if not blocks:
        lines.append(f"No `{by}` / `{metric}` columns in these runs: nothing to compare.")
        return "\n".join(lines)
    lines.append(f"{metric} [{unit}]; ours = median over the ok runs of each {by} (n ok / n runs).")
    for block in blocks:
        lines.append("")
        if block["setting"]:
            lines += [f"**{block['setting']}**", ""]
        rows = [[r["name"], format_number(r["published"]), format_number(r["ours"]), f"{r['n_ok']}/{r['n_runs']}",
                 format_number(r["published_ratio"], 3), format_number(r["ours_ratio"], 3)]
                for r in block["rows"]]
        header = [by, f"published {metric}", f"ours {metric}", "n",
                  f"published/{reference}", f"ours/{reference}"]
        lines += [md_table(header, rows, right=range(1, 6)), ""]
        published_order = " > ".join(block["order"])
        if block["holds"] is None:
            missing = [r["name"] for r in block["rows"] if r["name"] in block["order"] and
                       not math.isfinite(r["ours"])]
            lines.append(f"- Published ordering {published_order}: cannot be checked "
                         f"(no ok runs of {', '.join(missing)}).")
        elif block["holds"]:
            lines.append(f"- Published ordering {published_order}: **holds** in ours.")
        else:
            lines.append(f"- Published ordering {published_order}: **does not hold** in ours "
                         f"(ours: {' > '.join(block['ours_order'])}).")
        if block["per_draw"] is not None:
            held, checked, seed_keys = block["per_draw"]
            lines.append(f"- Per perturbation draw ({', '.join(seed_keys)}): holds in {held} of {checked}.")
    return "\n".join(lines)


def robustness_section(rows: list[dict], group_keys: list[str], seed_key: str, reference: str,
                       metric: str = "force_sse") -> str:
    """``## Robustness across uncertainty draws`` from :func:`~fsmc_lab.report.tables.robustness_table` rows."""
    unit = metric_display(metric)[0]
    unit = f" [{unit}]" if unit else ""
    header = [*group_keys, "draws", f"median{unit}", f"IQR{unit}", f"best{unit}", f"worst{unit}", f"beats {reference}"]
    table = []
    for row in rows:
        beats = row.get("beats_reference")
        table.append([*(format_value(row[k]) for k in group_keys), str(row["n"]), format_number(row["median"]),
                      f"{format_number(row['q25'])}–{format_number(row['q75'])}", format_number(row["best"]),
                      format_number(row["worst"]), f"{beats[0]} of {beats[1]}" if beats else DASH])
    return "\n".join(["## Robustness across uncertainty draws", "",
                      f"{metric} over the draws of `{seed_key}` (ok runs). \"beats {reference}\" pairs each draw "
                      f"with {reference} on the same draw (keys only one of the two controllers has, such as "
                      f"a gain of its own, are not part of the pairing).", "",
                      md_table(header, table, right=range(len(group_keys), len(header) - 1))])


def claims_section(results: list[dict]) -> str:
    """``## Claims and verdicts``: the registry rows of the paper evaluated on these runs
    (:func:`~fsmc_lab.report.checks.evaluate_rows`)."""
    if not results:
        return ""
    return "\n".join(["## Claims and verdicts", "", verdict_summary(results), "", claims_table(results), "",
                      "How to read a verdict: `reports/papers/README.md`."])


def warnings_section(df: pd.DataFrame, group_keys: list[str]) -> str:
    """``## Run warnings``: the ``warnings`` list of metrics.json (sampling limit, actuator saturation, ...),
    per setting of ``group_keys`` and kind of warning (its text before the first colon): how many of the
    setting's runs gave it, and the first such message."""
    if "warnings" not in df.columns:
        return ""
    rows = []
    for values, labels in group_rows(df, group_keys):
        kinds: dict[str, list] = {}
        for messages in df.loc[labels, "warnings"]:
            messages = (messages if isinstance(messages, (list, tuple))
                        else [messages] if isinstance(messages, str) and messages else [])  # NaN: none stored
            seen = set()
            for message in map(str, messages):
                kind = message.split(":", 1)[0]
                if kind not in seen:
                    seen.add(kind)
                    kinds.setdefault(kind, []).append(message)
        for kind, messages in kinds.items():
            rows.append([*(format_value(v) for v in values), kind, f"{len(messages)} of {len(labels)}", messages[0]])
    if not rows:
        return ""
    return "\n".join(["## Run warnings", "",
                      md_table([*group_keys, "warning", "runs", "first message"], rows), "",
                      "From each run's metrics.json (`warnings`); a warned run's metrics are still in the tables."])


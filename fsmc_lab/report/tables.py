"""Tables computed from a run table: cell aggregates, the published comparison and the robustness table.

They return plain rows (dicts and lists); :mod:`fsmc_lab.report.sections` turns them into Markdown.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import pandas as pd

from fsmc_lab.report.common import (
    DASH,
    STATUSES,
    cell_key,
    cell_keys,
    combo_label,
    configuration_keys,
    context_combos,
    finite,
    format_number,
    group_rows,
    is_seed_key,
    match_combo,
    median,
    ok_runs,
    varying_keys,
    where_runs,
)
from fsmc_lab.report.registry import find_paper


def aggregate_cell(values, factor: float = 1.0) -> str:
    """One value as is; several as ``median (min–max)``."""
    arr = finite(values) * factor
    if arr.size == 0:
        return DASH
    if arr.size == 1:
        return format_number(arr[0])
    low, high = format_number(arr.min()), format_number(arr.max())
    return format_number(np.median(arr)) if low == high else f"{format_number(np.median(arr))} ({low}–{high})"


def status_cell(statuses) -> str:
    counts = pd.Series(list(statuses)).value_counts()
    if len(counts) == 1:
        return str(counts.index[0])
    order = [s for s in STATUSES if s in counts.index] + [s for s in counts.index if s not in STATUSES]
    return ", ".join(f"{counts[s]} {s}" for s in order)


def _ordering_holds(values: Mapping[str, float], order: list[str]) -> bool | None:
    """Whether ``values`` are strictly descending along ``order``; None when a value is missing."""
    numbers = [values.get(name, float("nan")) for name in order]
    if any(not math.isfinite(v) for v in numbers):
        return None
    return all(a > b for a, b in zip(numbers[:-1], numbers[1:], strict=True))


def compare_published(df: pd.DataFrame, published: Mapping | str) -> list[dict]:
    """The published figures beside ours, one block per setting of the other varying keys.

    published : mapping or str
        A paper's ``published`` block (``by``, ``metric``, ``reference``, ``values``, optional ``where``
        selecting the runs to compare, see :func:`~fsmc_lab.report.common.where_runs`; optional ``pool``, keys
        whose settings are compared in one block instead of one block each), or a paper's key in the registry.

    Each block: ``setting`` (label), ``rows`` (``name``, ``published``, ``ours`` = median over the ok runs,
    ``n_ok``, ``n_runs``, ``published_ratio``, ``ours_ratio``), ``order`` (published descending order),
    ``ours_order``, ``holds`` (True/False/None) and ``per_draw`` ((holds, checked, seed keys) or None).
    """
    entry = find_paper(published).get("published", {}) if isinstance(published, str) else published
    by, metric, reference = entry.get("by"), entry.get("metric"), entry.get("reference")
    if by not in df.columns or metric not in df.columns:
        return []
    if entry.get("where"):
        df = where_runs(df, entry["where"], incomplete=True)
    varying = varying_keys(df, configuration_keys(df))
    seed_keys = [k for k in varying if is_seed_key(k)]
    pooled = set(entry.get("pool") or ())
    context = [k for k in varying if k != by and not is_seed_key(k) and k not in pooled]
    published = entry.get("values") or {}
    order = sorted(published, key=lambda name: -published[name])
    ours_names = [n for n in dict.fromkeys(cell_keys(df[by])) if n is not None and n not in published]
    blocks = []
    for combo in context_combos(df, context):
        sub = df[match_combo(df, context, combo)]
        ok = ok_runs(sub)
        ours = {name: median(ok.loc[ok[by] == name, metric]) for name in [*order, *ours_names]}
        ref_pub, ref_ours = published.get(reference, float("nan")), ours.get(reference, float("nan"))
        rows = []
        for name in [*order, *ours_names]:
            pub = published.get(name, float("nan"))
            rows.append({
                "name": name, "published": pub, "ours": ours[name],
                "n_ok": int((ok[by] == name).sum()), "n_runs": int((sub[by] == name).sum()),
                "published_ratio": pub / ref_pub if ref_pub else float("nan"),
                "ours_ratio": ours[name] / ref_ours if ref_ours else float("nan"),
            })
        per_draw = None
        if seed_keys:
            checked = held = 0
            for _values, labels in group_rows(ok, seed_keys):
                draw = ok.loc[labels]
                verdict = _ordering_holds({n: median(draw.loc[draw[by] == n, metric]) for n in order}, order)
                if verdict is not None:
                    checked += 1
                    held += verdict
            per_draw = (held, checked, seed_keys)
        ours_known = [n for n in order if math.isfinite(ours[n])]
        blocks.append({
            "setting": combo_label(context, combo), "rows": rows, "order": order,
            "ours_order": sorted(ours_known, key=lambda n: -ours[n]),
            "holds": _ordering_holds(ours, order), "per_draw": per_draw,
        })
    return blocks


ROBUSTNESS_MIN_DRAWS = 5


def robustness_table(df: pd.DataFrame, by: str, group_keys: list[str], seed_key: str,
                     metric: str = "force_sse", reference: str = "smc") -> list[dict]:
    """Distribution of ``metric`` over uncertainty draws, per group, with the paired comparison to
    ``reference`` on the same draw (how often this row beats it). Groups with fewer than
    :data:`ROBUSTNESS_MIN_DRAWS` ok draws are left out.

    A draw is paired with the reference run of the same ``seed_key`` value and the same setting of the other
    group keys, ignoring the keys that only one of the two has (``controller.d_gain`` exists for fsmc2, not
    for smc)."""
    ok = ok_runs(df)
    rows = []
    for values, labels in group_rows(ok, group_keys):
        group = ok.loc[labels]
        draws = finite(group[metric])
        if len(draws) < ROBUSTNESS_MIN_DRAWS:
            continue
        row = dict(zip(group_keys, values, strict=True))
        q25, q50, q75 = np.percentile(draws, [25, 50, 75])
        row.update({"n": len(draws), "median": q50, "q25": q25, "q75": q75, "best": draws.min(),
                    "worst": draws.max(), "values": draws})
        context = {k: v for k, v in zip(group_keys, values, strict=True) if k != by}
        ref = ok[(ok[by] == reference)]
        for key, value in context.items():
            ref_values = cell_keys(ref[key])
            if value is None or all(v is None for v in ref_values):
                continue  # a key only one of the two controllers has (fsmc2's d_gain): not part of the pairing
            ref = ref.loc[np.array([v == cell_key(value) for v in ref_values], dtype=bool)]
        ref_by_seed = {cell_key(s): m for s, m in zip(ref[seed_key], ref[metric], strict=True)}
        pairs = [(m, ref_by_seed[cell_key(s)]) for s, m in zip(group[seed_key], group[metric], strict=True)
                 if cell_key(s) in ref_by_seed]
        if row.get(by) != reference and pairs:
            row["beats_reference"] = (sum(m < r for m, r in pairs), len(pairs))
        rows.append(row)
    return rows


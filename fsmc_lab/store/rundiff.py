"""Differences between two runs, or two sweeps job by job: the config keys and every metric.

``fsmc-lab diff RUN_A RUN_B`` prints :func:`diff_markdown` of :func:`diff_paths` (``--format json``: the
dict itself). A config group whose option differs (``controller`` smc → fsmc2) is one row under the
group's name; metrics carry ``delta`` = b − a. Two sweeps are paired on the overrides that vary within
them (:func:`match_jobs`), as DVC's ``exp diff`` and MLflow's run comparison pair runs on their params.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

from fsmc_lab.store.catalog import (
    METRIC_UNITS,
    CatalogError,
    Run,
    flatten,
    is_run_dir,
    load_catalog,
    number,
    user_overrides,
)


def _groups(config: Mapping) -> dict[str, object]:
    """Config groups (top-level sections with a ``name``) → the option chosen."""
    return {k: v["name"] for k, v in config.items() if isinstance(v, Mapping) and "name" in v}


def _same(a, b) -> bool:
    if number(a) is not None and number(b) is not None:
        return number(a) == number(b) or (math.isnan(number(a)) and math.isnan(number(b)))
    return a == b


def config_diff(a: Mapping, b: Mapping) -> list[dict]:
    """The config keys whose values differ, as ``{"key", "a", "b"}`` (a missing key is ``None``).

    A group whose option differs (``controller`` smc → fsmc1) is one row under the group's name; of its
    parameters only those both options have and that differ are listed (the others come with the choice).
    """
    groups_a, groups_b = _groups(a), _groups(b)
    changed_groups = {g for g in set(groups_a) | set(groups_b) if groups_a.get(g) != groups_b.get(g)}
    rows = [{"key": g, "a": groups_a.get(g), "b": groups_b.get(g)} for g in sorted(changed_groups)]
    flat_a, flat_b = flatten(a), flatten(b)
    for key in sorted(set(flat_a) | set(flat_b)):
        group, _, rest = key.partition(".")
        if rest == "name" and group in groups_a | groups_b:
            continue
        in_a, in_b = key in flat_a, key in flat_b
        if group in changed_groups and rest and not (in_a and in_b):
            continue
        if in_a and in_b and _same(flat_a[key], flat_b[key]):
            continue
        rows.append({"key": key, "a": flat_a.get(key), "b": flat_b.get(key)})
    return rows


def metrics_diff(a: Mapping, b: Mapping) -> list[dict]:
    """Every metric of either run as ``{"metric", "a", "b", "delta"}``, delta = b − a.

    A list-valued metric of the same length in both (per joint, per lap) has a list of deltas; delta is
    None when either side is missing or not a number.
    """
    rows = []
    for key in [*a, *[k for k in b if k not in a]]:
        va, vb = a.get(key), b.get(key)
        na, nb = number(va), number(vb)
        delta = nb - na if na is not None and nb is not None else None
        if isinstance(va, list) and isinstance(vb, list) and len(va) == len(vb) \
                and all(number(x) is not None for x in [*va, *vb]):
            delta = [number(y) - number(x) for x, y in zip(va, vb, strict=True)]  # per entry (per joint)
        rows.append({"metric": key, "a": va, "b": vb, "delta": delta})
    return rows


def diff_runs(a: Run, b: Run) -> dict:
    """``{"a": …, "b": …, "config": [...], "metrics": [...]}`` of two runs; the status is a metric row."""
    # Tags are compared as tags (``tags.NAME``), whether they came with the config or later.
    config = [row for row in config_diff(a.load_config(), b.load_config()) if row["key"] != "tags"]
    tags_a, tags_b = a.tags, b.tags
    config += [{"key": f"tags.{k}", "a": tags_a.get(k), "b": tags_b.get(k)}
               for k in sorted(set(tags_a) | set(tags_b)) if tags_a.get(k) != tags_b.get(k)]
    metrics = metrics_diff({"status": a.status, **a.metrics}, {"status": b.status, **b.metrics})
    return {"a": str(a.run_dir), "b": str(b.run_dir), "config": config, "metrics": metrics}


def _override_map(overrides: Iterable[str]) -> dict[str, str]:
    out = {}
    for text in user_overrides(overrides):
        key, _, value = text.partition("=")
        out[key.lstrip("+~")] = value
    return out


def match_jobs(runs_a: Sequence[Run], runs_b: Sequence[Run]) -> tuple[list[tuple[str, Run, Run]], list[Run], list[Run]]:
    """Pair the jobs of two sweeps on the overrides that vary within either sweep.

    Returns (pairs as (label, run a, run b), runs only in a, runs only in b). Sweeps whose jobs all share
    their overrides (nothing varies) are paired by position.
    """
    maps_a = [_override_map(r.overrides) for r in runs_a]
    maps_b = [_override_map(r.overrides) for r in runs_b]

    def varying(maps: list[dict]) -> set[str]:
        keys = {k for m in maps for k in m}
        return {k for k in keys if len({m.get(k) for m in maps}) > 1}

    keys = sorted(varying(maps_a) | varying(maps_b))
    if not keys:
        n = min(len(runs_a), len(runs_b))
        pairs = [(f"job {i}", runs_a[i], runs_b[i]) for i in range(n)]
        return pairs, list(runs_a[n:]), list(runs_b[n:])

    def label(m: dict) -> tuple:
        return tuple(m.get(k) for k in keys)

    by_label_b: dict[tuple, list[int]] = {}
    for j, m in enumerate(maps_b):
        by_label_b.setdefault(label(m), []).append(j)
    pairs, only_a, used_b = [], [], set()
    for i, m in enumerate(maps_a):
        candidates = [j for j in by_label_b.get(label(m), []) if j not in used_b]
        if not candidates:
            only_a.append(runs_a[i])
            continue
        used_b.add(candidates[0])
        text = " ".join(f"{k}={v}" for k, v in zip(keys, label(m), strict=True) if v is not None) or "(defaults)"
        pairs.append((text, runs_a[i], runs_b[candidates[0]]))
    only_b = [run for j, run in enumerate(runs_b) if j not in used_b]
    return pairs, only_a, only_b


def diff_paths(path_a: str | os.PathLike, path_b: str | os.PathLike) -> dict:
    """Diff two runs, or two sweeps job by job (rows then carry a ``job`` label; unmatched jobs listed)."""
    runs_a, runs_b = load_catalog([path_a]), load_catalog([path_b])
    for path, runs in ((path_a, runs_a), (path_b, runs_b)):
        if not runs:
            raise FileNotFoundError(f"{path}: no run directory here or below")
    single_a, single_b = is_run_dir(Path(path_a)), is_run_dir(Path(path_b))
    if single_a and single_b:
        return diff_runs(runs_a[0], runs_b[0])
    if single_a != single_b:
        raise CatalogError(f"diff: {path_a if single_a else path_b} is one run and "
                           f"{path_b if single_a else path_a} a sweep; give two runs or two sweeps")
    pairs, only_a, only_b = match_jobs(runs_a, runs_b)
    config, metrics = [], []
    for label, a, b in pairs:
        one = diff_runs(a, b)
        config += [{"job": label, **row} for row in one["config"]]
        metrics += [{"job": label, **row} for row in one["metrics"]]
    return {"a": str(path_a), "b": str(path_b), "config": config, "metrics": metrics,
            "pairs": [{"job": label, "a": str(a.run_dir), "b": str(b.run_dir)} for label, a, b in pairs],
            "only_a": [str(r.run_dir) for r in only_a], "only_b": [str(r.run_dir) for r in only_b]}


def _cell(value) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    if value is None:
        return "—"
    if isinstance(value, list) and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        return "[" + ", ".join(f"{v:.4g}" for v in value) + "]"  # not json's 17 digits
    text = json.dumps(value) if isinstance(value, (list, dict, bool)) else str(value)
    return text.replace("|", "\\|")


def diff_markdown(diff: Mapping) -> str:
    """The diff as Markdown: a config table and a metrics table (with a job column for sweeps)."""
    job = any("job" in row for row in [*diff["config"], *diff["metrics"]])
    lead = ["job"] if job else []
    lines = [f"a: `{diff['a']}`  ", f"b: `{diff['b']}`", "", "## config", ""]
    if diff["config"]:
        lines += ["| " + " | ".join([*lead, "key", "a", "b"]) + " |", "|" + "---|" * (len(lead) + 3)]
        lines += ["| " + " | ".join([*([row["job"]] if job else []), row["key"], _cell(row["a"]), _cell(row["b"])])
                  + " |" for row in diff["config"]]
    else:
        lines.append("(identical)")
    lines += ["", "## metrics (SI units)", "", "| " + " | ".join([*lead, "metric", "unit", "a", "b", "delta (b − a)"])
              + " |", "|" + "---|" * len(lead) + "---|---|---:|---:|---:|"]
    lines += ["| " + " | ".join([*([row["job"]] if job else []), row["metric"], METRIC_UNITS.get(row["metric"], ""),
                                 _cell(row["a"]), _cell(row["b"]), _cell(row["delta"])]) + " |"
              for row in diff["metrics"]]
    for side in ("only_a", "only_b"):
        if diff.get(side):
            lines += ["", f"jobs only in {side[-1]}: " + ", ".join(f"`{p}`" for p in diff[side])]
    return "\n".join(lines) + "\n"

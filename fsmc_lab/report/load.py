"""Finding run directories and loading them into one pandas table (one row per run).

A run directory is what ``fsmc_lab.store.runs`` writes: ``.hydra/config.yaml`` and ``.hydra/overrides.yaml``
(Hydra), ``run.json`` (provenance), ``timeseries.parquet`` and, written last, ``metrics.json``. A run
without ``metrics.json`` is *incomplete* (still running, killed or crashed): it is listed, never fatal.
A sweep directory (Hydra multirun) holds numbered run directories.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterable, Mapping
from pathlib import Path

import pandas as pd
import yaml

from fsmc_lab.report.common import BOOKKEEPING, GROUP_KEYS, varying_keys
from fsmc_lab.store.catalog import PROVENANCE_COLUMNS, provenance_row
from fsmc_lab.store.catalog import find_run_dirs as catalog_find_run_dirs


def find_run_dirs(paths) -> list[Path]:
    """The run directories at or beneath ``paths`` (a path or an iterable of them), sorted naturally
    (``2`` before ``10``): :func:`fsmc_lab.store.catalog.find_run_dirs`, which also raises ``FileNotFoundError``
    for a path that does not exist or is not a directory."""
    return catalog_find_run_dirs([paths] if isinstance(paths, (str, os.PathLike)) else paths)


def _read_json(path: Path):
    with open(path, encoding="utf-8") as fh:
        return json.load(fh)


#: libyaml's safe loader where PyYAML was built with it (the same documents, ≈ 10× faster than the Python one:
#: a suite's reports read ~3 000 of Hydra's files).
_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def read_yaml(path: Path):
    with open(path, encoding="utf-8") as fh:
        return yaml.load(fh, Loader=_SAFE_LOADER)  # noqa: S506 - a safe loader


def _plain(value):
    """Hydra override values as plain Python (lists and dicts of scalars)."""
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return str(value)


def _parse_overrides(overrides: list) -> dict:
    """``["+experiment=m", "uncertainty.scale=0.3"]`` → ``{"experiment": "m", "uncertainty.scale": 0.3}``.

    Hydra's override parser gives the values Hydra composed (``1e-4`` is a float, which plain YAML 1.1
    would leave a string); YAML is the fallback for anything it refuses. Deletions (``~key``) and
    ``hydra.*`` settings are not configuration of the run and are skipped.
    """
    from hydra.core.override_parser.overrides_parser import OverridesParser

    parser = OverridesParser.create()
    out: dict = {}
    for text in overrides or []:
        text = str(text)
        try:
            (override,) = parser.parse_overrides([text])
        except Exception:  # noqa: BLE001 - a malformed override must not hide the run
            key, _, raw = text.partition("=")
            key = key.lstrip("+~")
            try:
                out[key] = yaml.safe_load(raw) if raw else None
            except yaml.YAMLError:
                out[key] = raw
            continue
        if override.is_delete():
            continue
        key = override.key_or_group + (f"@{override.package}" if override.package else "")
        if key.startswith("hydra.") or key == "hydra":
            continue
        out[key] = _plain(override.value())
    return out


def _load_one(run_dir: Path) -> tuple[dict, list, list, Mapping]:
    """(row, override keys, metric keys, composed config) of one run directory."""
    problems: list[str] = []

    def attempt(path: Path, reader):
        if not path.is_file():
            return None
        try:
            return reader(path)
        except (OSError, ValueError, yaml.YAMLError) as err:
            problems.append(f"{path.name} unreadable ({type(err).__name__})")
            return None

    config = attempt(run_dir / ".hydra" / "config.yaml", read_yaml)
    config = config if isinstance(config, Mapping) else {}
    overrides = attempt(run_dir / ".hydra" / "overrides.yaml", read_yaml)
    overrides = _parse_overrides(overrides if isinstance(overrides, list) else [])
    provenance = attempt(run_dir / "run.json", _read_json)
    provenance = provenance if isinstance(provenance, Mapping) else {}
    metrics = attempt(run_dir / "metrics.json", _read_json)

    row: dict = {"run_dir": str(run_dir)}
    if isinstance(metrics, Mapping):
        row["status"] = str(metrics.get("status") or "ok")
        row["reason"] = metrics.get("reason")
    else:
        row["status"] = "incomplete"
        row["reason"] = "; ".join(problems) if problems else "no metrics.json"
    row.update(overrides)
    for group in GROUP_KEYS:
        section = config.get(group)
        if group not in row and isinstance(section, Mapping) and section.get("name") is not None:
            row[group] = section["name"]
    if "experiment" not in row:
        experiment = config.get("experiment") or provenance.get("experiment")
        if experiment is not None:
            row["experiment"] = experiment
    metric_keys = []
    if isinstance(metrics, Mapping):
        for key, value in metrics.items():
            if key in ("status", "reason"):
                continue
            row[key] = value
            metric_keys.append(key)
    return row, list(overrides), metric_keys, config


def _draw_rows(run_dir: Path, row: dict) -> list[dict]:
    """A Monte Carlo run (``draws.parquet``, ``draws`` > 1) as one row per draw, as a sweep over
    ``uncertainty.seed`` would give: draw 0 is the run's own row (its time series is the run's), draw i > 0 has
    ``run_dir`` ``DIR#draw=i`` (no time series of its own), its seed, status and scalar metrics from the table,
    its warnings from ``draws_warnings``;
    the draws' summary (``draws``, ``*_median``, ...) stays on the run's metrics, not on the draws' rows."""
    path = Path(run_dir) / "draws.parquet"
    if row.get("status") == "incomplete" or not path.is_file():
        return [row]
    import pyarrow.parquet as pq

    from fsmc_lab.core.metrics import DRAW_SUMMARY

    try:
        table = pq.read_table(path).to_pydict()
    except Exception:  # noqa: BLE001 - a damaged table: the run's own row only, as without it
        return [row]
    warned = row.get("draws_warnings") if isinstance(row.get("draws_warnings"), Mapping) else {}
    summary = {"draws", "draws_diverged", "draws_diverged_seeds", "draws_warnings",
               *(f"{name}_{suffix}" for name in DRAW_SUMMARY for suffix in ("median", "p05", "p95", "mean"))}
    base = {key: value for key, value in row.items() if key not in summary}
    scalars = [name for name in table if name not in ("seed", "diverged", "diverged_at")]
    rows = []
    for draw, seed in enumerate(table["seed"]):
        if draw == 0:
            rows.append({**row, "uncertainty.seed": int(seed)})
            continue
        entry = {key: value for key, value in base.items() if not isinstance(value, (list, dict)) or key == "tags"}
        entry.update({"run_dir": f"{run_dir}#draw={draw}", "uncertainty.seed": int(seed),
                      "status": "diverged" if table["diverged"][draw] else "ok",
                      "reason": "diverged (draws.parquet)" if table["diverged"][draw] else None,
                      "diverged_at": table["diverged_at"][draw], "warnings": list(warned.get(str(int(seed)), []))})
        lists: dict[str, list] = {}
        for name in scalars:
            value = table[name][draw]
            value = None if value is None or (isinstance(value, float) and math.isnan(value)) else value
            head, _, index = name.partition("[")
            if index.endswith("]") and index[:-1].isdigit():  # an element of a list metric (per joint, per lap)
                lists.setdefault(head, []).append(value)
            else:
                entry[name] = value
        for name, values in lists.items():
            while values and values[-1] is None:
                values.pop()
            entry[name] = values
        rows.append(entry)
    return rows


def _config_value(config: Mapping, key: str):
    """``uncertainty.scale`` looked up in the composed config; a group (``controller``) gives its name."""
    node = config
    for part in key.split("."):
        if not isinstance(node, Mapping) or part not in node:
            return None
        node = node[part]
    if isinstance(node, Mapping):
        return node.get("name")
    if isinstance(node, str) and "${" in node:  # an interpolation as Hydra saved it: resolve it
        from omegaconf import OmegaConf

        try:
            return OmegaConf.select(OmegaConf.create(dict(config)), key)
        except Exception:  # noqa: BLE001 - an unresolvable value stays as written
            return node
    return node


def _ordered_union(lists: Iterable[Iterable]) -> list:
    seen: dict = {}
    for items in lists:
        for item in items:
            seen.setdefault(item, None)
    return list(seen)


def load_runs(paths) -> pd.DataFrame:
    """One row per run beneath ``paths`` (see :func:`find_run_dirs`).

    Columns: ``run_dir``, ``status`` (``ok``, ``diverged`` or ``incomplete`` when there is no
    ``metrics.json``), ``reason``; the provenance columns ``started`` (ISO 8601, UTC), ``commit``, ``dirty``
    and ``tags`` (``{key: value}``: the config's labels and those added by ``fsmc-lab tag``, see
    :mod:`fsmc_lab.store.catalog`); one column per override key (leading ``+``/``++`` stripped, values typed
    as Hydra parsed them); ``controller``, ``task``, ``robot``, ``uncertainty`` from the composed config
    when no override names them, and ``experiment``; a key that only some runs override is filled from the
    others' composed config; then every metric (list-valued metrics stay lists).

    ``df.attrs``: ``varying`` — the override keys (and config-group names) with more than one value
    among the runs; ``override_keys`` — every configuration column; ``metric_keys`` — every metric column.
    """
    run_dirs = find_run_dirs(paths)
    rows, override_lists, metric_lists, configs = [], [], [], []
    for run_dir in run_dirs:
        row, override_keys, metric_keys, config = _load_one(run_dir)
        row.update(provenance_row(run_dir, config))  # the `tags` override becomes the run's tags (catalog)
        override_keys = [k for k in override_keys if k not in PROVENANCE_COLUMNS]
        for draw_row in _draw_rows(run_dir, row):
            rows.append(draw_row)
            override_lists.append(override_keys + (["uncertainty.seed"] if draw_row is not row else []))
            metric_lists.append(metric_keys)
            configs.append(config)
    config_keys = _ordered_union(override_lists + [[g for g in (*GROUP_KEYS, "experiment")
                                                    if any(g in r for r in rows)]])
    for row, config in zip(rows, configs, strict=True):
        for key in config_keys:  # a key another run overrides: this run's value is in its composed config
            if key not in row:
                value = _config_value(config, key)
                if value is not None:
                    row[key] = _plain(value)
    metric_keys = _ordered_union(metric_lists)
    columns = [*BOOKKEEPING, *PROVENANCE_COLUMNS, *config_keys,
               *[m for m in metric_keys if m not in config_keys and m not in PROVENANCE_COLUMNS]]
    df = pd.DataFrame.from_records(rows, columns=columns) if rows else pd.DataFrame(columns=columns)
    df.attrs["override_keys"] = config_keys
    df.attrs["metric_keys"] = metric_keys
    df.attrs["varying"] = varying_keys(df, config_keys)
    return df


def read_timeseries(run_dir: str, columns: list[str]) -> pd.DataFrame | None:
    path = Path(run_dir) / "timeseries.parquet"
    if not path.is_file():
        return None
    try:
        import pyarrow.parquet as pq

        available = set(pq.read_schema(path).names)
        wanted = [c for c in columns if c in available]
        if "t" not in wanted:
            return None
        return pd.read_parquet(path, columns=wanted)
    except Exception:  # noqa: BLE001 - a damaged time series loses its plot line, not the report
        return None


def run_config(run_dir: str) -> Mapping:
    path = Path(run_dir) / ".hydra" / "config.yaml"
    try:
        config = read_yaml(path) if path.is_file() else {}
    except (OSError, yaml.YAMLError):
        config = {}
    return config if isinstance(config, Mapping) else {}

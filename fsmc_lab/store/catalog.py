"""The run catalog: find, filter, sort, tag and compare the runs under a set of directories.

Outer layer, and light on purpose (standard library and PyYAML only): ``fsmc-lab runs`` lists thousands
of runs in well under a second because it reads three small files per run and nothing else —
``metrics.json`` (status and metrics), ``run.json`` (provenance and the composed config, written by
:mod:`fsmc_lab.store.runs`) and ``tags.json`` (tags added after the run) — and falls back to Hydra's
``.hydra/overrides.yaml`` and ``.hydra/config.yaml`` only for a run without ``run.json``.

Tags are ``key → value`` strings, as in MLflow. A label (``baseline``) is a tag whose value is the empty
string. They come from two places: the run's config (``fsmc-lab run tags=[baseline,v2]``, a list of
labels fixed when the run starts) and ``tags.json`` in the run directory (``fsmc-lab tag RUN key=value``,
any time later; a note is the tag ``note``).

A filter (``--where``) is ``KEY=VALUE`` (also ``!=``, ``<``, ``<=``, ``>``, ``>=``). ``KEY`` is looked up,
in this order, as a field of the run (``status``, ``commit``, ``dirty``, ``started``, ``run_dir``), a tag
(``tags=baseline`` holds when the run has the tag ``baseline``), a metric (``force_sse<60``) and a config
key (``controller.lam=40``; a config group such as ``controller=fsmc1`` means the option's name).
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

METRICS_FILE = "metrics.json"
RUN_FILE = "run.json"
TAGS_FILE = "tags.json"
#: Written by an interrupted run (:data:`fsmc_lab.store.runs.INTERRUPTED_FILE`; the catalog imports no numpy).
INTERRUPTED_FILE = "interrupted.json"
HYDRA_DIR = ".hydra"
#: Where ``fsmc-lab runs`` looks when given no path (Hydra's defaults for runs and sweeps).
DEFAULT_ROOTS = ("outputs", "multirun")
#: The metrics shown by ``runs``' table and the run summary: (metrics.json key, header with unit, factor
#: from the stored SI value to the unit of the header).
MAIN_METRICS = (("force_sse", "force SSE [N²]", 1.0), ("force_error_rms", "force RMS [N]", 1.0),
                ("tangential_error_rms", "tangential RMS [mm]", 1e3),
                ("chattering_index", "chattering [N·m/s]", 1.0), ("wall_time_s", "wall [s]", 1.0))
#: metrics.json entries that describe the outcome rather than measure it.
STATUS_FIELDS = ("status", "reason", "diverged_at", "warnings")
#: Fields of a run (not config, tags or metrics) that a filter or a sort can name.
RUN_FIELDS = ("run_dir", "status", "reason", "started", "commit", "dirty")
OPERATORS = ("<=", ">=", "!=", "=", "<", ">")


class CatalogError(ValueError):
    """Bad input to the catalog (a filter, a sort key, a path): one line naming the value and what is allowed."""


# ------------------------------------------------------------------------------------------ finding runs
def is_run_dir(path: Path) -> bool:
    """A directory holding ``metrics.json``, ``run.json`` or ``.hydra/`` (what a run writes first or last)."""
    return (path / METRICS_FILE).is_file() or (path / RUN_FILE).is_file() or (path / HYDRA_DIR).is_dir()


def _natural_key(path: Path) -> list:
    """Sort key under which ``sweep/2`` comes before ``sweep/10``."""
    parts = re.split(r"(\d+)", str(path))
    return [int(p) if i % 2 else p for i, p in enumerate(parts)]


def find_run_dirs(paths: Iterable[str | os.PathLike]) -> list[Path]:
    """The run directories at or beneath ``paths``, in natural order; the search does not enter a run.

    Raises :class:`FileNotFoundError` naming a path that does not exist or is not a directory.
    """
    found: set[Path] = set()
    for root in map(Path, paths):
        if not root.is_dir():
            what = "no such run or sweep directory" if not root.exists() else "not a directory"
            raise FileNotFoundError(f"{what}: {root}")
        if is_run_dir(root):
            found.add(root)
            continue
        stack = [root]
        while stack:
            here = stack.pop()
            try:
                entries = list(os.scandir(here))
            except OSError:
                continue
            for entry in entries:
                if entry.name.startswith(".") or not entry.is_dir():
                    continue
                sub = Path(entry.path)
                if is_run_dir(sub):
                    found.add(sub)
                else:
                    stack.append(sub)
    return sorted(found, key=_natural_key)


# ------------------------------------------------------------------------------------------ one run
@dataclass
class Run:
    """What the catalog knows of one run directory."""

    run_dir: Path
    status: str                      # ok, diverged, failed, or incomplete (no metrics.json)
    reason: str | None = None        # why a run diverged or failed
    started: str | None = None       # ISO 8601, UTC
    commit: str | None = None
    dirty: bool | None = None
    overrides: list[str] = field(default_factory=list)
    tags: dict[str, str] = field(default_factory=dict)
    metrics: dict = field(default_factory=dict)
    config: dict | None = None       # the composed config (None: not read yet or not available)

    def as_dict(self, *, with_config: bool = False) -> dict:
        out = {"run_dir": str(self.run_dir), "status": self.status, "reason": self.reason,
               "started": self.started, "commit": self.commit, "dirty": self.dirty,
               "overrides": list(self.overrides), "tags": dict(self.tags), "metrics": dict(self.metrics)}
        if with_config:
            out["config"] = self.load_config()
        return out

    def load_config(self) -> dict:
        """The composed config: from ``run.json``, else ``.hydra/config.yaml`` (read once, on demand)."""
        if self.config is None:
            loaded = _read_yaml(self.run_dir / HYDRA_DIR / "config.yaml")
            self.config = loaded if isinstance(loaded, dict) else {}
        return self.config


def _read_json(path: Path):
    try:
        with open(path, encoding="utf-8") as handle:
            return json.load(handle)
    except (OSError, ValueError):
        return None


def _read_yaml(path: Path):
    import yaml

    try:
        with open(path, encoding="utf-8") as handle:
            return yaml.load(handle, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except (OSError, yaml.YAMLError):
        return None


def config_tags(config: Mapping | None) -> dict[str, str]:
    """The labels of a run's config (``tags=[baseline,v2]``) as tags with empty values."""
    labels = (config or {}).get("tags") or []
    if isinstance(labels, str):
        labels = [labels]
    return {str(label): "" for label in labels} if isinstance(labels, (list, tuple)) else {}


def read_tags(run_dir: Path, *, strict: bool = False) -> dict[str, str]:
    """The tags added to a run after it ran (``tags.json``), ``{}`` when there are none.

    ``strict``: a ``tags.json`` that is there but does not parse (or is not an object) raises CatalogError,
    so that it is never overwritten (a hand edit with a trailing comma would otherwise lose every tag)."""
    path = Path(run_dir) / TAGS_FILE
    if strict and path.exists():
        try:
            tags = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, ValueError) as err:
            raise CatalogError(f"{path}: cannot be read as JSON ({getattr(err, 'strerror', None) or err}); "
                               "left as it is: fix it by hand (or remove it) and tag again") from None
        if not isinstance(tags, dict):
            raise CatalogError(f"{path}: not a JSON object of key: value tags; left as it is: fix it by hand "
                               "(or remove it) and tag again")
    else:
        tags = _read_json(path)
    return {str(k): "" if v is None else str(v) for k, v in tags.items()} if isinstance(tags, dict) else {}


def read_run(run_dir: str | os.PathLike) -> Run:
    """Read one run directory (never raises for a missing or unreadable file: the run is then incomplete)."""
    run_dir = Path(run_dir)
    metrics = _read_json(run_dir / METRICS_FILE)
    info = _read_json(run_dir / RUN_FILE)
    info = info if isinstance(info, dict) else {}
    config = info.get("config") if isinstance(info.get("config"), dict) else None
    overrides = info.get("overrides")
    if not isinstance(overrides, list):
        overrides = _read_yaml(run_dir / HYDRA_DIR / "overrides.yaml")
        overrides = overrides if isinstance(overrides, list) else []
    git = info.get("git") if isinstance(info.get("git"), dict) else {}
    if isinstance(metrics, dict):
        status, reason = str(metrics.get("status") or "ok"), metrics.get("reason")
        values = {k: v for k, v in metrics.items() if k not in STATUS_FIELDS}
    elif (run_dir / INTERRUPTED_FILE).is_file() and not (run_dir / METRICS_FILE).exists():
        stamp = _read_json(run_dir / INTERRUPTED_FILE)
        when = stamp.get("interrupted") if isinstance(stamp, dict) else None
        status, reason, values = "interrupted", f"Ctrl-C{f' at {when}' if when else ''}", {}
    else:
        status, reason, values = "incomplete", ("unreadable metrics.json" if (run_dir / METRICS_FILE).exists()
                                                else "no metrics.json"), {}
    run = Run(run_dir=run_dir, status=status, reason=reason, started=info.get("started"),
              commit=git.get("commit"), dirty=git.get("dirty"), overrides=[str(o) for o in overrides],
              metrics=values, config=config)
    run.tags = {**(config_tags(config) if config is not None else config_tags(_labels_from(run.overrides))),
                **read_tags(run_dir)}
    return run


def _labels_from(overrides: Sequence[str]) -> dict:
    """``{"tags": [...]}`` from a ``tags=[a,b]`` override (for a run without ``run.json``)."""
    for text in overrides:
        key, _, value = text.lstrip("+").partition("=")
        if key == "tags":
            return {"tags": [v.strip() for v in value.strip("[]").split(",") if v.strip()]}
    return {}


#: The columns :func:`fsmc_lab.report.load_runs` takes from the catalog for each run.
PROVENANCE_COLUMNS = ("started", "commit", "dirty", "tags")


def provenance_row(run_dir: str | os.PathLike, config: Mapping | None = None) -> dict:
    """``started``, ``commit``, ``dirty`` and ``tags`` (labels of the config and ``tags.json``) of a run.

    ``config`` is the composed config when the caller has read it already (a run without ``run.json``).
    """
    run = read_run(run_dir)
    if run.config is None and config:
        run.tags = {**config_tags(config), **read_tags(Path(run_dir))}
    return {"started": run.started, "commit": run.commit, "dirty": run.dirty, "tags": run.tags}


def load_catalog(paths: Iterable[str | os.PathLike]) -> list[Run]:
    """Every run beneath ``paths`` (see :func:`find_run_dirs`)."""
    return [read_run(run_dir) for run_dir in find_run_dirs(paths)]


# ------------------------------------------------------------------------------------------ tagging
def parse_tag(text: str) -> tuple[str, str]:
    """``key=value`` → (key, value); a bare ``label`` → (label, "")."""
    key, _, value = text.partition("=")
    key = key.strip()
    if not key or not re.fullmatch(r"[\w.\-/]+", key):
        raise CatalogError(f"tag {text!r}: expected key=value or a label of letters, digits, '_', '-', '.', '/'")
    return key, value


def set_tags(run_dir: str | os.PathLike, tags: Mapping[str, str], remove: Iterable[str] = ()) -> dict[str, str]:
    """Add (or overwrite) ``tags`` of a run and drop the keys in ``remove``; returns the tags now stored.

    ``tags.json`` is written atomically (temporary file + rename), so a reader never sees half a file.
    """
    from fsmc_lab.store.runs import write_json_atomic

    run_dir = Path(run_dir)
    stored = read_tags(run_dir, strict=True)
    for key in remove:
        stored.pop(key, None)
    stored.update({str(k): str(v) for k, v in tags.items()})
    write_json_atomic(run_dir / TAGS_FILE, stored)
    return stored


def check_removable(run_dirs: Sequence[Path], remove: Iterable[str]) -> None:
    """Refuse ``tag --remove KEY`` when no run in ``run_dirs`` has ``KEY`` in its ``tags.json`` (a typo would
    otherwise do nothing, silently); a damaged ``tags.json`` is refused too (:func:`read_tags`)."""
    stored: set[str] = set()
    for run_dir in run_dirs:
        stored.update(read_tags(run_dir, strict=True))
    for key in remove:
        if key not in stored:
            raise CatalogError(f"--remove {key}: no run here has the tag {key!r} in tags.json; allowed: "
                               f"{', '.join(sorted(stored)) or '(no tags to remove)'}" + closest(key, stored)
                               + (" (labels given with tags=[...] at run time are part of the config)"
                                  if not stored else ""))


# ------------------------------------------------------------------------------------------ filtering
@dataclass(frozen=True)
class Filter:
    key: str
    op: str
    value: str

    def __str__(self) -> str:
        return f"{self.key}{self.op}{self.value}"


def parse_filter(text: str) -> Filter:
    """``controller=fsmc1``, ``force_sse<60``, ``tags!=baseline``… → :class:`Filter`."""
    match = re.fullmatch(r"\s*([^<>=!\s]+)\s*(<=|>=|!=|=|<|>)(.*)", text)
    if not match:
        raise CatalogError(f"--where {text}: expected KEY=VALUE (or KEY!=, <, <=, >, >= VALUE)")
    key, op, value = match.groups()
    if value.strip()[:1] in ("<", ">", "=", "!"):
        raise CatalogError(f"--where {text}: one operator only (=, !=, <, <=, >, >=)")
    return Filter(key, op, value.strip())


def config_value(config: Mapping | None, key: str):
    """``controller.lam`` in a composed config; a group node (``controller``) gives its option's name.

    Returns :data:`MISSING` when the key is not there.
    """
    node = config
    for part in key.split("."):
        if isinstance(node, Mapping) and part in node:
            node = node[part]
        elif isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        else:
            return MISSING
    if isinstance(node, Mapping):
        return node.get("name", MISSING)
    return node


class _Missing:
    def __repr__(self) -> str:
        return "MISSING"


MISSING = _Missing()


def run_value(run: Run, key: str):
    """The value a filter or a sort means by ``key`` for ``run`` (see the module docstring), or MISSING."""
    if key in RUN_FIELDS:
        value = getattr(run, key)
        return str(value) if isinstance(value, Path) else value
    if key in ("tags", "tag"):
        return list(run.tags)
    if key in run.tags:
        return run.tags[key]
    if key in run.metrics:
        return run.metrics[key]
    return config_value(run.load_config(), key)


def _parse_value(text: str):
    """A filter's value as YAML reads it (``0.3`` a float, ``true`` a bool, ``[40,40]`` a list)."""
    import yaml

    try:
        value = yaml.safe_load(text) if text != "" else ""
    except yaml.YAMLError:
        value = text
    if isinstance(value, str):  # YAML 1.1 reads 1e4 (no dot) as text; a user means the number
        try:
            return float(value)
        except ValueError:
            return value
    return value


def number(value) -> float | None:
    """``value`` as a float if it is an int or a float (not a bool), else None."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value)


def _equal(actual, wanted_text: str) -> bool:
    if isinstance(actual, str):  # text as typed: tag values, names (YAML would read `yes` as true)
        return actual == wanted_text
    wanted = _parse_value(wanted_text)
    if number(actual) is not None and number(wanted) is not None:
        return math.isclose(number(actual), number(wanted), rel_tol=1e-12, abs_tol=0.0)
    if isinstance(actual, (list, tuple)) and isinstance(wanted, list):
        return len(actual) == len(wanted) and all(_equal(a, json.dumps(w)) for a, w in zip(actual, wanted, strict=True))
    if isinstance(actual, bool) or isinstance(wanted, bool) or actual is None or wanted is None:
        return actual == wanted
    return str(actual) == wanted_text


def matches(run: Run, flt: Filter) -> bool:
    """Whether ``run`` passes ``flt``; a run without the key passes only ``!=``."""
    actual = run_value(run, flt.key)
    if flt.key in ("tags", "tag"):  # whether the run has the tag (a label or a key=value tag's key)
        if flt.op not in ("=", "!="):
            raise CatalogError(f"--where {flt}: tags take = or != only")
        return (flt.value in actual) == (flt.op == "=")
    if actual is MISSING:
        return flt.op == "!="
    if flt.op in ("=", "!="):
        if number(actual) is not None and _WITH_UNIT.fullmatch(flt.value.strip()):
            wanted = filter_number(flt)
            equal = wanted is not None and math.isclose(number(actual), wanted, rel_tol=1e-12, abs_tol=0.0)
            return equal == (flt.op == "=")
        return _equal(actual, flt.value) == (flt.op == "=")
    a, b = number(actual), filter_number(flt)
    if b is None:
        raise CatalogError(f"--where {flt}: {flt.op} needs a number, got {flt.value!r}")
    if a is None:
        return False
    return {"<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b}[flt.op]


#: The statuses a run can have (``metrics.json``'s, or ``incomplete``/``interrupted`` without one).
STATUSES = ("ok", "diverged", "failed", "incomplete", "interrupted")
#: The SI unit of each metric metrics.json holds (what ``diff`` prints, and what a ``--where`` suffix must match);
#: a metric not listed is a count or a ratio, or its unit is not known here.
METRIC_UNITS = {"force_sse": "N²", "force_error_rms": "N", "force_error_max": "N", "force_sse_sample_period": "s",
                "tangential_error_rms": "m", "tangential_error_max": "m", "max_penetration": "m",
                "contour_rms_per_lap": "m", "chattering_index": "N·m/s", "peak_torque": "N·m",
                "peak_torque_per_joint": "N·m", "peak_torque_demanded": "N·m", "peak_torque_demanded_per_joint": "N·m",
                "torque_hf_rms": "N·m", "torque_hf_rms_per_joint": "N·m", "torque_hf_window": "s",
                "simulated_time": "s", "wall_time_s": "s", "time_out_of_contact": "s", "steps_per_second": "1/s"}
#: Unit suffixes a filter's number may carry: suffix → (SI unit, factor to it).
UNIT_SUFFIXES = {"m": ("m", 1.0), "cm": ("m", 1e-2), "mm": ("m", 1e-3), "um": ("m", 1e-6), "µm": ("m", 1e-6),
                 "s": ("s", 1.0), "ms": ("s", 1e-3), "N": ("N", 1.0), "mN": ("N", 1e-3), "kN": ("N", 1e3)}
_WITH_UNIT = re.compile(r"([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-zµ]+)")


def closest(word: str, choices: Iterable[str]) -> str:
    """``; did you mean X?`` for the closest of ``choices`` (difflib), or ""."""
    import difflib

    found = difflib.get_close_matches(word, sorted(set(choices)), n=1, cutoff=0.6)
    return f"; did you mean {found[0]}?" if found else ""


def config_keys(config: Mapping | None) -> set[str]:
    """Every key of a composed config a filter can name: leaves and their parents (``controller``)."""
    keys: set[str] = set()
    for leaf in flatten(config or {}):
        parts = leaf.split(".")
        keys.update(".".join(parts[:i]) for i in range(1, len(parts) + 1))
    return keys


def known_keys(runs: Sequence[Run]) -> dict[str, set[str]]:
    """What ``runs`` know by name: metrics, tags and config keys (the run fields are :data:`RUN_FIELDS`)."""
    known: dict[str, set[str]] = {"metric": set(), "tag": set(), "config": set()}
    for run in runs:
        known["metric"].update(run.metrics)
        known["tag"].update(run.tags)
        known["config"].update(config_keys(run.load_config()))
    return known


def check_key(runs: Sequence[Run], key: str, text: str) -> str | None:
    """What ``key`` names for ``runs`` ("field", "tag", "metric", "config"); raises CatalogError for a key that
    no run has (the closest suggested). ``text`` is the option as typed, for the message."""
    if key in RUN_FIELDS or key in ("tags", "tag"):
        return "field"
    known = known_keys(runs)
    for kind in ("tag", "metric", "config"):
        if key in known[kind] or any(k.startswith(f"{key}.") for k in known[kind]):
            return kind
    if key.rsplit(".", 1)[-1].isdigit() and key.rsplit(".", 1)[0] in known["config"]:
        return "config"  # an index into a list (controller.lam.0)
    metrics = sorted(k for k in known["metric"] if isinstance(k, str))
    raise CatalogError(f"{text}: unknown key {key!r} (no run here has it); allowed: a run field "
                       f"({', '.join(RUN_FIELDS)}), a tag, a config key (e.g. controller, controller.lam) or a "
                       f"metric ({', '.join(metrics) or 'none'})"
                       + closest(key, [*RUN_FIELDS, *metrics, *known["tag"], *known["config"]]))


def filter_number(flt: Filter) -> float | None:
    """The number of ``flt``'s value in SI (``0.035mm`` → 3.5e-5), None when it is not a number.

    Raises CatalogError for a unit that is unknown or not the metric's."""
    match = _WITH_UNIT.fullmatch(flt.value.strip())
    if not match:
        return number(_parse_value(flt.value))
    value, suffix = match.groups()
    if suffix in ("e", "E", "nan", "inf"):
        return number(_parse_value(flt.value))
    if suffix not in UNIT_SUFFIXES:
        raise CatalogError(f"--where {flt}: unknown unit {suffix!r}; allowed: {', '.join(UNIT_SUFFIXES)} "
                           "(or a plain number in SI units)")
    unit, factor = UNIT_SUFFIXES[suffix]
    wanted = METRIC_UNITS.get(flt.key)
    if wanted is not None and wanted != unit:
        suffixes = [name for name, (si, _) in UNIT_SUFFIXES.items() if si == wanted]
        raise CatalogError(f"--where {flt}: {flt.key} is in {wanted}, not {unit}; allowed: a plain number in {wanted}"
                           + (f", or one with the suffix {', '.join(suffixes)}" if suffixes else ""))
    return float(value) * factor


def check_filters(runs: Sequence[Run], filters: Iterable[Filter]) -> None:
    """Refuse a filter that cannot mean anything for ``runs``: an unknown key, status or unit, a malformed value."""
    if not runs:
        return
    for flt in filters:
        kind = check_key(runs, flt.key, f"--where {flt}")
        value = flt.value.strip()
        if flt.key == "status" and flt.op in ("=", "!=") and value not in STATUSES:
            raise CatalogError(f"--where {flt}: unknown status {value!r}; allowed: {', '.join(STATUSES)}"
                               + closest(value, STATUSES))
        if value[:1] in "[{" and not isinstance(_parse_value(value), (list, dict)):
            raise CatalogError(f"--where {flt}: malformed value {value!r} (an unclosed list or mapping); allowed: "
                               "a scalar, or a whole list such as [50,50,50]")
        if flt.op in ("<", "<=", ">", ">=") and kind in ("metric", "config"):
            if filter_number(flt) is None:
                raise CatalogError(f"--where {flt}: {flt.op} needs a number, got {flt.value!r}")
        elif kind in ("metric", "config") and _WITH_UNIT.fullmatch(value):
            filter_number(flt)  # a unit suffix is checked against the metric's unit


def select(runs: Iterable[Run], filters: Iterable[Filter]) -> list[Run]:
    """The runs that pass every filter (:func:`check_filters` first)."""
    filters, runs = list(filters), list(runs)
    check_filters(runs, filters)
    return [run for run in runs if all(matches(run, f) for f in filters)]


def sort_runs(runs: list[Run], key: str, *, descending: bool = False) -> list[Run]:
    """Sorted by ``key`` (a metric, a run field or a config key); runs without a value go last. A key that no
    run has is refused (CatalogError, the closest suggested)."""
    if runs:
        check_key(runs, key, f"--sort {key}")
    numbers, texts, missing = [], [], []
    for run in runs:
        value = run_value(run, key)
        as_number = number(value)
        if as_number is not None and not math.isnan(as_number):
            numbers.append((as_number, run))
        elif value is MISSING or value is None or as_number is not None:
            missing.append(run)
        else:
            texts.append((str(value), run))
    numbers.sort(key=lambda item: item[0], reverse=descending)  # stable: ties keep the path order
    texts.sort(key=lambda item: item[0], reverse=descending)
    return [run for _, run in numbers] + [run for _, run in texts] + missing


# ------------------------------------------------------------------------------------------ output
def _display_path(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def describe_commit(run: Run) -> str:
    if not run.commit:
        return ""
    return run.commit[:10] + ("+dirty" if run.dirty else "")


def describe_tags(tags: Mapping[str, str]) -> str:
    return " ".join(k if v == "" else f"{k}={v}" for k, v in tags.items())


def describe_started(started: str | None) -> str:
    return started[:19].replace("T", " ") if started else ""


def user_overrides(overrides: Iterable[str]) -> list[str]:
    """The overrides without Hydra's own settings (``hydra.run.dir=…``, ``hydra/launcher=…``)."""
    return [o for o in overrides if not o.lstrip("+~").startswith(("hydra.", "hydra/"))]


def format_metric(value, factor: float = 1.0) -> str:
    as_number = number(value)
    if as_number is None:
        return "" if value is None else str(value)
    return f"{as_number * factor:.4g}"


def json_safe(value):
    """NaN and infinities to None (strict JSON), recursively."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    return value


def as_json(runs: Sequence[Run]) -> str:
    """A JSON array, one run object a line (json's C encoder: 2000 runs in a few tens of ms); metrics in SI,
    each one's unit under ``units``."""
    if not runs:
        return "[]"
    lines = (json.dumps(json_safe({**run.as_dict(), "units": {k: METRIC_UNITS[k] for k in run.metrics
                                                              if k in METRIC_UNITS}}),
                        allow_nan=False, default=str) for run in runs)
    return "[\n" + ",\n".join(lines) + "\n]"


def as_csv(runs: Sequence[Run]) -> str:
    """One row per run: its fields, overrides and tags (space-separated), then every scalar metric."""
    metric_keys: dict[str, None] = {}
    for run in runs:
        for key, value in run.metrics.items():
            if value is None or isinstance(value, (int, float, str, bool)):
                metric_keys.setdefault(key, None)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow([*RUN_FIELDS, "overrides", "tags", *metric_keys])
    for run in runs:
        writer.writerow([str(run.run_dir), run.status, run.reason or "", run.started or "", run.commit or "",
                         "" if run.dirty is None else str(run.dirty).lower(), " ".join(run.overrides),
                         describe_tags(run.tags),
                         *["" if isinstance(run.metrics.get(k), (list, dict)) or run.metrics.get(k) is None
                           else run.metrics[k] for k in metric_keys]])
    return buffer.getvalue()


#: Widest overrides and status cells of the table (longer ones end in "…"; json and csv keep everything).
MAX_CELL = 60


def _clip(text: str, width: int = MAX_CELL) -> str:
    return text if len(text) <= width else text[: width - 1] + "…"


def format_table(runs: Sequence[Run]) -> str:
    """A plain-text table: run, status, start, commit, overrides, tags and the :data:`MAIN_METRICS`.

    Plain text rather than rich: it renders 2000 rows in milliseconds (rich takes seconds) and pipes
    cleanly into ``grep``, ``less -S`` or a file.
    """
    header = ["run", "status", "started (UTC)", "commit", "overrides", "tags", *[m[1] for m in MAIN_METRICS]]
    rows = []
    for run in runs:
        status = run.status + (f" ({run.reason})" if run.reason and run.status != "ok" else "")
        rows.append([_display_path(run.run_dir), _clip(status), describe_started(run.started), describe_commit(run),
                     _clip(" ".join(user_overrides(run.overrides)) or "(defaults)"), _clip(describe_tags(run.tags)),
                     *[format_metric(run.metrics.get(key), factor) for key, _, factor in MAIN_METRICS]])
    widths = [max([len(h), *(len(r[i]) for r in rows)]) for i, h in enumerate(header)]
    numeric = range(6, len(header))

    def line(cells: list[str]) -> str:
        return "  ".join(c.rjust(w) if i in numeric else c.ljust(w)
                         for i, (c, w) in enumerate(zip(cells, widths, strict=True))).rstrip()
    return "\n".join([line(header), line(["-" * w for w in widths]), *map(line, rows)]) + "\n"


# ------------------------------------------------------------------------------------------ configs
def flatten(config: Mapping, prefix: str = "") -> dict:
    """``{"controller": {"lam": [..]}}`` → ``{"controller.lam": [..]}`` (lists stay values)."""
    flat: dict = {}
    for key, value in config.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            flat.update(flatten(value, f"{name}."))
        else:
            flat[name] = value
    return flat

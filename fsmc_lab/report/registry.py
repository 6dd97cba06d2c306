"""The paper registry: one YAML file per paper under ``reports/papers/`` (format: ``reports/papers/README.md``).

A paper's file holds everything particular to it — the experiments to sweep, the report to write and its
notes, the published figures the report prints beside ours (``published``), the report's choice of columns
and figures (``presentation``) and the claim rows of the index with their checks and verdicts (``rows``).
The report engine (:mod:`fsmc_lab.report`) knows no paper by name: it reads its data from here. This
module only reads and validates files; it imports nothing of the engine, and the orchestration
(:mod:`fsmc_lab.report.papers`) sits above both.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import yaml

from fsmc_lab.locations import EXPERIMENTS_DIR, PROJECT_ROOT, REPORTS_DIR  # noqa: E402,F401

REGISTRY_DIR = REPORTS_DIR / "papers"

#: The verdict of an index row, one per row (``reports/papers/README.md``).
REPRODUCED = "reproduced"
DEVIATION = "reproduced with a deviation"
NOT_REPRODUCED = "not reproduced"
BY_CONSTRUCTION = "by construction"
NOT_STUDIED = "not studied"
VERDICTS = (REPRODUCED, DEVIATION, NOT_REPRODUCED, BY_CONSTRUCTION, NOT_STUDIED)
#: Verdicts a row may declare for a check that passes (``pass``) or fails (``fail``).
OUTCOMES = (REPRODUCED, DEVIATION, NOT_REPRODUCED)

PAPER_KEYS = ("title", "order", "experiments", "report", "notes", "published", "presentation", "rows")
PUBLISHED_KEYS = ("from", "title", "where", "pool", "by", "metric", "unit", "reference", "values", "claims")
ROW_KEYS = ("claim", "source", "published", "check", "target", "unit", "label", "pass", "fail", "deviation",
            "mechanism", "by_construction", "not_studied")
CHECK_KEYS = ("metric", "where", "stat", "ratio", "ordering", "op", "value", "scale")
OPS = ("<", "<=", ">", ">=", "within")
STATS = ("median", "min", "max", "mean")


class RegistryError(ValueError):
    """A registry file that does not follow ``reports/papers/README.md``; the message names file and key."""


def _unknown(where: str, mapping: Mapping, allowed: tuple) -> None:
    extra = [k for k in mapping if k not in allowed]
    if extra:
        raise RegistryError(f"{where}: unknown key {extra[0]!r}; allowed: {', '.join(allowed)}")


def _check_check(where: str, check) -> None:
    if not isinstance(check, Mapping):
        raise RegistryError(f"{where}: must be a mapping with metric/ratio/ordering, op and value")
    _unknown(where, check, CHECK_KEYS)
    kinds = [k for k in ("metric", "ratio", "ordering") if k in check]
    if len(kinds) != 1:
        raise RegistryError(f"{where}: needs exactly one of metric, ratio, ordering (has {kinds or 'none'})")
    op = check.get("op", ">=" if kinds == ["ordering"] else None)
    if op not in OPS:
        raise RegistryError(f"{where}.op: {op!r} is not allowed; allowed: {', '.join(OPS)}")
    if "value" not in check and kinds != ["ordering"]:
        raise RegistryError(f"{where}.value: missing (the target, fixed from the paper)")
    if op == "within" and not (isinstance(check["value"], list) and len(check["value"]) == 2):
        raise RegistryError(f"{where}.value: {check['value']!r}; `within` takes [centre, tolerance]")
    stat = check.get("stat", "median")
    if stat not in STATS:
        raise RegistryError(f"{where}.stat: {stat!r} is not allowed; allowed: {', '.join(STATS)}")
    if kinds == ["ratio"] and not {"metric", "where", "over"} <= set(check["ratio"]):
        raise RegistryError(f"{where}.ratio: needs metric, where and over")
    if kinds == ["ordering"] and not {"metric", "by", "order"} <= set(check["ordering"]):
        raise RegistryError(f"{where}.ordering: needs metric, by and order")


def _check_row(where: str, row) -> None:
    if not isinstance(row, Mapping) or "claim" not in row:
        raise RegistryError(f"{where}: a row is a mapping with at least `claim`")
    _unknown(where, row, ROW_KEYS)
    for key in ("pass", "fail"):
        if key in row and row[key] not in OUTCOMES:
            raise RegistryError(f"{where}.{key}: {row[key]!r} is not allowed; allowed: {', '.join(OUTCOMES)} "
                                f"(`by construction` and `not studied` have keys of their own)")
    if DEVIATION in (row.get("pass"), row.get("fail")) and not row.get("deviation"):
        raise RegistryError(f"{where}.deviation: missing; a row that can be `{DEVIATION}` says what deviates")
    if "check" in row:
        _check_check(f"{where}.check", row["check"])
    elif not row.get("not_studied"):
        raise RegistryError(f"{where}: no `check`; a row without one says why in `not_studied`")


def validate_paper(name: str, entry, *, experiments_dir: Path = EXPERIMENTS_DIR) -> dict:
    """Check one paper's mapping against the format; returns it (``RegistryError`` names file and key)."""
    where = f"reports/papers/{name}.yaml"
    if not isinstance(entry, Mapping):
        raise RegistryError(f"{where}: must be a mapping")
    _unknown(where, entry, PAPER_KEYS)
    for key in ("title", "experiments", "report"):
        if key not in entry:
            raise RegistryError(f"{where}: missing key {key!r}")
    for experiment in entry["experiments"]:
        if not (experiments_dir / f"{experiment}.yaml").is_file():
            raise RegistryError(f"{where}: names experiment {experiment}, but "
                                f"experiments/{experiment}.yaml is missing")
    if "published" in entry:
        _unknown(f"{where}: published", entry["published"], PUBLISHED_KEYS)
    for i, row in enumerate(entry.get("rows") or []):
        _check_row(f"{where}: rows[{i}]", row)
    return dict(entry)


def _resolve_published(registry: dict[str, dict]) -> None:
    """``published: {from: other}`` takes the other paper's published block, then overrides its keys."""
    for name, entry in registry.items():
        published = entry.get("published")
        if published and "from" in published:
            source = registry.get(published["from"])
            if not source or "from" in (source.get("published") or {}):
                raise RegistryError(f"reports/papers/{name}.yaml: published.from {published['from']!r} is not a "
                                    f"paper with a published block of its own; papers: {', '.join(registry)}")
            entry["published"] = {**source["published"], **{k: v for k, v in published.items() if k != "from"}}


def load_registry(directory: Path = REGISTRY_DIR, *, experiments_dir: Path = EXPERIMENTS_DIR) -> dict[str, dict]:
    """Every paper file of ``directory``: paper key (the file's stem) → its mapping, in ``order``.

    Raises ``FileNotFoundError`` when the directory does not exist and :class:`RegistryError` for a file that
    breaks the format.
    """
    directory = Path(directory)
    if not directory.is_dir():
        raise FileNotFoundError(f"no paper registry at {directory}")
    registry = {}
    for path in sorted(directory.glob("*.yaml")):
        try:
            entry = yaml.safe_load(path.read_text(encoding="utf-8"))
        except yaml.YAMLError as err:
            raise RegistryError(f"reports/papers/{path.name}: not valid YAML ({str(err).splitlines()[0]})") from None
        registry[path.stem] = validate_paper(path.stem, entry, experiments_dir=experiments_dir)
    _resolve_published(registry)
    return dict(sorted(registry.items(), key=lambda item: (item[1].get("order", 1000), item[0])))


def find_paper(name: str, directory: Path = REGISTRY_DIR) -> dict | None:
    """The registry entry of paper ``name`` (also an experiment named like the paper), or None.

    None too when there is no registry (an installed wheel without the repository's ``reports/``).
    """
    try:
        registry = load_registry(directory)
    except FileNotFoundError:
        return None
    return registry.get(name)

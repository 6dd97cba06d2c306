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
#: Verdicts a row may declare for a check that passes (``pass``) or fails (``fail``): a failed check is
#: ``not reproduced``; ``with a deviation`` is for a check that holds while a stated secondary figure departs.
OUTCOMES = (REPRODUCED, DEVIATION, NOT_REPRODUCED)
PASS_OUTCOMES = (REPRODUCED, DEVIATION)
FAIL_OUTCOMES = (NOT_REPRODUCED,)

PAPER_KEYS = ("title", "order", "ours", "experiments", "report", "notes", "published", "presentation", "rows")
PUBLISHED_KEYS = ("from", "title", "where", "pool", "by", "metric", "unit", "reference", "values", "claims")
ROW_KEYS = ("claim", "source", "published", "check", "target", "unit", "label", "pass", "fail", "deviation",
            "mechanism", "by_construction", "not_studied", "control", "no_control", "alternative", "short")
#: Words of a row's ``short`` claim (the index's at-a-glance tables).
SHORT_WORDS = 10
#: A row's falsification control (``control``) and a second reading printed beside it (``alternative``).
CONTROL_KEYS = ("off", "where", "over", "check")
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


def control_check(check: Mapping, control: Mapping) -> dict:
    """The check a ``control`` (or ``alternative``) runs: its ``check`` (op and value inherited unless given),
    or the row's check with the control's ``where`` merged over the check's selection (a metric's ``where``, a
    ratio's ``where``, an ordering's ``where``) and its ``over`` over a ratio's ``over``; a key set to null in
    the control drops it from the selection."""
    def merged(base, extra):
        out = {**(base or {}), **(extra or {})}
        return {k: v for k, v in out.items() if v is not None}

    if "check" in control:
        return {**{k: check[k] for k in ("op", "value", "stat") if k in check}, **control["check"]}
    out = dict(check)
    if "ratio" in check:
        out["ratio"] = {**check["ratio"], "where": merged(check["ratio"]["where"], control.get("where")),
                        "over": merged(check["ratio"]["over"], control.get("over"))}
    elif "ordering" in check:
        out["ordering"] = {**check["ordering"], "where": merged(check["ordering"].get("where"), control.get("where"))}
    else:
        out["where"] = merged(check.get("where"), control.get("where"))
    return out


def _selected_experiments(check: Mapping) -> set:
    """The experiments a check names in its selections."""
    spec = check.get("ratio") or check.get("ordering") or check
    names = set()
    for key in ("where", "over"):
        value = (spec.get(key) or {}).get("experiment") if isinstance(spec.get(key), Mapping) else None
        if value is not None:
            names.update(value if isinstance(value, list) else [value])
    return {str(n) for n in names}


def control_off(control: Mapping):
    """A control's ``off`` text: YAML 1.1 reads a bare ``off:`` key as the boolean false, so both count."""
    return control.get("off", control.get(False))


def _check_control(where: str, row: Mapping, key: str, experiments) -> None:
    control = row[key]
    if isinstance(control, dict) and False in control and "off" not in control:
        control["off"] = control.pop(False)
    if not isinstance(control, Mapping) or not isinstance(control.get("off"), str) or not control["off"].strip():
        raise RegistryError(f"{where}.{key}: a mapping with `off` (what is switched off, a few words) and `where`, "
                            f"`over` or `check`")
    _unknown(f"{where}.{key}", control, CONTROL_KEYS)
    if "check" in control and ({"where", "over"} & set(control)):
        raise RegistryError(f"{where}.{key}: `check` replaces the row's check; it takes no `where` or `over`")
    if not {"where", "over", "check"} & set(control):
        raise RegistryError(f"{where}.{key}: needs `where`, `over` or `check` (the control's selection)")
    if "over" in control and "ratio" not in row["check"]:
        raise RegistryError(f"{where}.{key}.over: only a ratio check has an `over`")
    check = control_check(row["check"], control)
    _check_check(f"{where}.{key}", check)
    missing = sorted(_selected_experiments(check) - set(experiments))
    if missing:
        raise RegistryError(f"{where}.{key}: selects experiment {missing[0]}, which is not in the paper's "
                            f"`experiments` (reproduce-papers would not run it)")


def _check_row(where: str, row, experiments=()) -> None:
    if not isinstance(row, Mapping) or "claim" not in row:
        raise RegistryError(f"{where}: a row is a mapping with at least `claim`")
    _unknown(where, row, ROW_KEYS)
    for key, allowed in (("pass", PASS_OUTCOMES), ("fail", FAIL_OUTCOMES)):
        if key in row and row[key] not in allowed:
            raise RegistryError(f"{where}.{key}: {row[key]!r} is not allowed; allowed: {', '.join(allowed)} "
                                f"(a failed check is `{NOT_REPRODUCED}`; `{DEVIATION}` is for a check that holds "
                                f"while a stated secondary figure departs; `by construction` and `not studied` "
                                f"have keys of their own)")
    if DEVIATION == row.get("pass") and not row.get("deviation"):
        raise RegistryError(f"{where}.deviation: missing; a row that can be `{DEVIATION}` says what deviates")
    if "check" in row:
        _check_check(f"{where}.check", row["check"])
    elif not row.get("not_studied"):
        raise RegistryError(f"{where}: no `check`; a row without one says why in `not_studied`")
    if "short" in row and not (isinstance(row["short"], str) and 0 < len(row["short"].split()) <= SHORT_WORDS):
        raise RegistryError(f"{where}.short: {row['short']!r}; the claim in 1 to {SHORT_WORDS} words")
    if "control" in row and "no_control" in row:
        raise RegistryError(f"{where} (claim {_short(row['claim'])!r}): both `control` and `no_control`; one of them")
    evidence = "check" in row and not row.get("by_construction")
    if evidence and "control" not in row and not (isinstance(row.get("no_control"), str) and row["no_control"].strip()):
        raise RegistryError(f"{where} (claim {_short(row['claim'])!r}): an evidence row names its falsification "
                            f"`control` (the set-up with the method's key term off) or says in `no_control` why none "
                            f"exists")
    for key in ("control", "alternative"):
        if key in row:
            if "check" not in row:
                raise RegistryError(f"{where}.{key}: a row without `check` has nothing to control")
            _check_control(where, row, key, experiments)


def _short(text, limit: int = 70) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 1] + "…"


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
    if "ours" in entry and not isinstance(entry["ours"], bool):
        raise RegistryError(f"{where}.ours: {entry['ours']!r}; allowed: true (claims of this project, counted apart), "
                            f"false")
    if "published" in entry:
        _unknown(f"{where}: published", entry["published"], PUBLISHED_KEYS)
    for i, row in enumerate(entry.get("rows") or []):
        _check_row(f"{where}: rows[{i}]", row, entry["experiments"])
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

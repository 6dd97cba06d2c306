"""Claim rows → verdicts, and ``{{ ... }}`` placeholders in notes → numbers, both over a run table.

A paper's registry file (``reports/papers/<paper>.yaml``; format in ``reports/papers/README.md``) lists its
claims as rows. Each row's ``check`` names a metric of the runs a ``where`` mapping selects; the verdict is
one word of :data:`fsmc_lab.report.registry.VERDICTS`:

- ``not studied`` when the row has no check (``not_studied`` says why) or the check finds no value (no ok
  run matches, or the runs lack the metric) — never ``reproduced``;
- ``by construction`` when the row names the reason the setup guarantees the result (``by_construction``),
  whatever the check gives — never counted as evidence;
- when the check holds and the row names a falsification ``control`` (the same check on the set-up with the
  method's key term off): ``not studied`` if the control finds no value, ``by construction`` if it passes too,
  whatever the row declares; the control's figure is printed beside ours either way;
- otherwise the row's ``pass`` verdict (default ``reproduced``) when the check holds, ``not reproduced`` when
  it does not.

Selection: a ``where`` value matches a run's cell by value — numbers as numbers (``controller.d_gain: 2``
matches 2.0), lists element by element (written as a list or as its text ``"[-2.0, 2.0]"``), booleans with
booleans, the rest as strings; a key the runs lack selects nothing. Only ok runs count.

A note placeholder ``{{ force_sse @ controller=fsmc2, experiment=marques1999 }}`` is the median of the metric
over the ok runs it selects; ``{{ max chattering_index @ ... }}`` another statistic (``count``: how many runs,
for prose such as "median of N draws"), ``{{ A / B }}`` a ratio,
``| sig=3`` the significant figures and ``| scale=1000`` a unit factor.
"""

from __future__ import annotations

import math
import numbers
import operator
import re
from collections.abc import Mapping

import numpy as np
import pandas as pd
import yaml

from fsmc_lab.report.common import DASH, format_number, md_table, metric_display
from fsmc_lab.report.registry import (
    BY_CONSTRUCTION,
    DEVIATION,
    NOT_REPRODUCED,
    NOT_STUDIED,
    REPRODUCED,
    VERDICTS,
    control_check,
    control_off,
)

OPS = {"<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge}
STATS = {"median": np.median, "min": np.min, "max": np.max, "mean": np.mean, "count": len}
#: Verdicts that count as evidence about the controller.
EVIDENCE = (REPRODUCED, DEVIATION, NOT_REPRODUCED)
#: A comparison whose both sides clip the actuators longer than this share of the time compares the limits,
#: not the laws: ``not studied``. A share above SATURATION_SHOWN (any clipping) is printed beside our figure.
SATURATION_LIMIT = 0.1
SATURATION_SHOWN = 0.0
_METRIC = re.compile(r"(\w+)(?:\[(\d+)\])?")


# --------------------------------------------------------------------------------------------------
# Selecting runs and reading a metric


def _equal(cell, value) -> bool:
    """A run's cell against a ``where`` value: numbers by value (2 = 2.0), lists element by element, booleans
    only with booleans, anything else as strings."""
    if isinstance(cell, (list, tuple)) and isinstance(value, (list, tuple)):
        return len(cell) == len(value) and all(_equal(c, v) for c, v in zip(cell, value, strict=True))
    if isinstance(cell, (bool, np.bool_)) or isinstance(value, bool):
        return str(cell).lower() == str(value).lower()
    if isinstance(cell, numbers.Number) and isinstance(value, numbers.Number):
        return float(cell) == float(value)
    return str(cell) == str(value)


def _where_value(value):
    """A list written as text in a ``where`` (``"[-2.0, 2.0]"``) is read as the list."""
    if isinstance(value, str) and value.strip().startswith("["):
        try:
            return yaml.safe_load(value)
        except yaml.YAMLError:
            return value
    return value


def select(df: pd.DataFrame, where: Mapping | None) -> pd.DataFrame:
    """The ok runs of ``df`` whose columns equal ``where``'s values (see :func:`_equal`); none if a key is
    missing."""
    ok = df[df["status"] == "ok"] if "status" in df.columns else df
    for key, value in (where or {}).items():
        if key not in ok.columns:
            return ok.iloc[0:0]
        value = _where_value(value)
        ok = ok.loc[np.array([_equal(v, value) for v in ok[key]], dtype=bool)]
    return ok


def metric_values(df: pd.DataFrame, metric: str, where: Mapping | None) -> np.ndarray:
    """Finite values of ``metric`` (``name`` or ``name[i]``, element i of a list metric) over the selected runs."""
    match = _METRIC.fullmatch(metric.strip())
    if match is None:
        raise ValueError(f"metric {metric!r}: expected a name or name[index]")
    name, index = match.group(1), match.group(2)
    rows = select(df, where)
    if name not in rows.columns:
        return np.empty(0)
    values = []
    for value in rows[name]:
        if index is not None:
            value = value[int(index)] if isinstance(value, (list, tuple)) and len(value) > int(index) else None
        if isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool) \
                and math.isfinite(value):
            values.append(float(value))
    return np.asarray(values, dtype=float)


def metric_value(df: pd.DataFrame, metric: str, where: Mapping | None, stat: str = "median") -> float:
    """``stat`` (median, min, max, mean) of :func:`metric_values`; NaN when there is none."""
    values = metric_values(df, metric, where)
    return float(STATS[stat](values)) if values.size else float("nan")


def _describe(metric: str, where: Mapping | None) -> str:
    selection = ", ".join(f"{k}={v}" for k, v in (where or {}).items())
    return f"`{metric}`" + (f" where {selection}" if selection else "")


# --------------------------------------------------------------------------------------------------
# Checks


def _ordering(df: pd.DataFrame, spec: Mapping) -> dict:
    """Medians of ``metric`` per ``by`` value in ``order`` (expected strictly descending) and, with
    ``per_draw``, the share of draws (values of that key) on which the order holds."""
    metric, by, order, where = spec["metric"], spec["by"], list(spec["order"]), dict(spec.get("where") or {})
    medians = [metric_value(df, metric, {**where, by: name}) for name in order]
    text = " / ".join(format_number(m) for m in medians)
    if not all(math.isfinite(m) for m in medians):
        missing = [n for n, m in zip(order, medians, strict=True) if not math.isfinite(m)]
        return {"value": float("nan"), "text": text, "missing": f"no ok run of {', '.join(missing)} with "
                                                                  f"{_describe(metric, where)}"}
    holds = all(a > b for a, b in zip(medians[:-1], medians[1:], strict=True))
    if not spec.get("per_draw"):
        return {"value": float(holds), "text": f"{text} (medians; order {'holds' if holds else 'broken'})"}
    key = spec["per_draw"]
    runs = select(df, where)
    draws = sorted({str(v) for v in runs[key]}) if key in runs.columns else []
    checked = held = 0
    for draw in draws:
        values = [metric_value(df, metric, {**where, by: name, key: draw}) for name in order]
        if all(math.isfinite(v) for v in values):
            checked += 1
            held += all(a > b for a, b in zip(values[:-1], values[1:], strict=True))
    if not checked:
        return {"value": float("nan"), "text": text, "missing": f"no draw of `{key}` with every {by}"}
    share = held / checked if holds else 0.0  # the medians must keep the order too
    return {"value": share, "text": f"{text} (medians); order holds on {held} of {checked} draws of `{key}`"}


def evaluate_check(df: pd.DataFrame, check: Mapping) -> dict:
    """Our value for one check and whether it satisfies ``op value``.

    Returns ``value`` (float, NaN when nothing was found), ``text`` (ours, formatted), ``target`` (text),
    ``holds`` (True, False, or None when there is no value) and ``missing`` (why there is no value, or None).
    """
    stat = check.get("stat", "median")
    missing = None
    if "ordering" in check:
        result = _ordering(df, check["ordering"])
        value, text, missing = result["value"], result["text"], result.get("missing")
        spec = check["ordering"]
        op, target_value = check.get("op", ">="), check.get("value", 1.0)
        target = f"{' > '.join(spec['order'])}, on {op} {format_number(100 * target_value)} % of the draws" \
            if spec.get("per_draw") else f"{' > '.join(spec['order'])}"
    else:
        if "ratio" in check:
            spec = check["ratio"]
            top = metric_value(df, spec["metric"], spec["where"], spec.get("stat", stat))
            bottom = metric_value(df, spec["metric"], spec["over"], spec.get("stat", stat))
            value = top / bottom if math.isfinite(top) and math.isfinite(bottom) and bottom != 0 else float("nan")
            if not math.isfinite(top):
                missing = f"no ok run with {_describe(spec['metric'], spec['where'])}"
            elif not math.isfinite(bottom) or bottom == 0:
                missing = f"no ok run (or a zero) with {_describe(spec['metric'], spec['over'])}"
        else:
            value = metric_value(df, check["metric"], check.get("where"), stat)
            if not math.isfinite(value):
                missing = f"no ok run with {_describe(check['metric'], check.get('where'))}"
        # A metric's value and target in the unit the report's tables show it in (mm, not m); a ratio has none.
        unit, factor = ("", 1.0) if "ratio" in check else metric_display(_METRIC.fullmatch(check["metric"]).group(1))
        shown = (lambda x: f"{format_number(x * factor)} {unit}") if unit else format_number  # noqa: E731
        text = shown(value) if math.isfinite(value) else DASH
        if stat != "median" and "ordering" not in check:
            text = f"{text} ({stat})"
        op, target_value = check["op"], check["value"]
        if not unit:
            target = f"{target_value[0]} ± {target_value[1]}" if op == "within" else f"{op} {target_value}"
        else:
            target = f"{shown(target_value[0])} ± {shown(target_value[1])}" if op == "within" \
                else f"{op} {shown(target_value)}"
    if not math.isfinite(value):
        return {"value": value, "text": text, "target": target, "holds": None, "missing": missing or "no value"}
    if op == "within":
        centre, tolerance = target_value
        holds = abs(value - centre) <= tolerance
    else:
        holds = bool(OPS[op](value, target_value))
    return {"value": value, "text": text, "target": target, "holds": bool(holds), "missing": None}


def _sides(check: Mapping) -> list:
    if "ordering" in check:
        return []
    return [check["ratio"]["where"], check["ratio"]["over"]] if "ratio" in check else [check.get("where")]


def saturated_shares(df: pd.DataFrame, check: Mapping) -> list[float]:
    """The largest ``saturated_fraction`` (share of samples with any actuator clipped) over the runs of each side
    of ``check`` — one value for a metric check, two (``where``, ``over``) for a ratio; NaN for a side whose runs
    lack the metric (no actuator limits). Empty for an ordering."""
    return [metric_value(df, "saturated_fraction", where, "max") for where in _sides(check)]


def _saturation_text(df: pd.DataFrame, check: Mapping, shares: list[float]) -> str:
    """"actuators clip 0 % / 52 % of the time", "≤ 34 %" for a side of several runs (its largest)."""
    shown = []
    for where, value in zip(_sides(check), shares, strict=True):
        several = metric_values(df, "saturated_fraction", where).size > 1
        shown.append(f"{'≤ ' if several else ''}{format_number(100 * value, 2)} %" if math.isfinite(value) else DASH)
    return f"actuators clip {' / '.join(shown)} of the time"


def evaluate_control(df: pd.DataFrame, row: Mapping, key: str = "control") -> dict | None:
    """The row's check on its control's (or ``alternative``'s) selection: ``holds`` (None: no value) and
    ``text`` ("E = 0 → 0.0015, passes"); None when the row has no such key."""
    control = row.get(key)
    if not control or "check" not in row:
        return None
    result = evaluate_check(df, control_check(row["check"], control))
    off = fill_template(str(control_off(control)), df)[0]
    word = {True: "passes", False: "fails", None: "no runs"}[result["holds"]]
    figure = f"{result['text']}, {word}" if result["holds"] is not None else word
    return {**result, "off": off, "figure": figure, "text": f"{off} → {figure}"}


def evaluate_row(df: pd.DataFrame, row: Mapping) -> dict:
    """One registry row → its verdict over ``df`` (see the module docstring for the rules).

    Returns the row's texts (``claim``, ``source``, ``published``, ``label``; placeholders filled from ``df``),
    ``ours``, ``target``, ``holds``, ``control`` (the control's figure and whether it passes, its reason when
    none exists, or ""), ``verdict`` (one of :data:`~fsmc_lab.report.registry.VERDICTS`), ``why`` (the deviation,
    mechanism or reason, or "") and ``evidence`` (whether the verdict says something about the controller:
    never for ``by construction`` or ``not studied``).
    """
    fill = lambda text: fill_template(str(text), df)[0] if text else ""  # noqa: E731
    out = {"claim": fill(row["claim"]), "source": fill(row.get("source")), "published": fill(row.get("published")),
           "label": fill(row.get("label")), "ours": DASH, "target": fill(row.get("target")), "holds": None,
           "control": "", "control_holds": None}
    if "check" not in row:
        return {**out, "verdict": NOT_STUDIED, "why": fill(row.get("not_studied")), "evidence": False}
    result = evaluate_check(df, row["check"])
    out.update(ours=result["text"], target=out["target"] or result["target"], holds=result["holds"])
    control = evaluate_control(df, row)
    alternative = evaluate_control(df, row, "alternative")
    texts = []
    if control is not None:
        texts.append(control["text"])
        out["control_holds"] = control["holds"]
    elif row.get("no_control"):
        texts.append(f"none: {fill(row['no_control'])}")
    if alternative is not None:
        texts.append(f"alternative: {alternative['text']}")
    out["control"] = "; ".join(texts)
    if result["holds"] is None:
        why = result["missing"] + (f"; {fill(row['not_studied'])}" if row.get("not_studied") else "")
        return {**out, "verdict": NOT_STUDIED, "why": why, "evidence": False}
    shares = saturated_shares(df, row["check"])
    if any(math.isfinite(v) and v > SATURATION_SHOWN for v in shares):
        out["ours"] = f"{out['ours']} ({_saturation_text(df, row['check'], shares)})"
    if len(shares) == 2 and all(math.isfinite(v) and v > SATURATION_LIMIT for v in shares):
        why = (f"both laws clip the actuators more than {format_number(100 * SATURATION_LIMIT)} % of the time "
               f"({_saturation_text(df, row['check'], shares)}): the comparison measures the torque limits, "
               "not the laws")
        return {**out, "verdict": NOT_STUDIED, "why": why, "evidence": False}
    if row.get("by_construction"):
        check_word = "check holds" if result["holds"] else "check fails"
        return {**out, "verdict": BY_CONSTRUCTION, "why": f"{fill(row['by_construction'])} ({check_word})",
                "evidence": False}
    if result["holds"] and control is not None and control["holds"] is None:
        return {**out, "verdict": NOT_STUDIED, "evidence": False,
                "why": f"its control has no runs ({control['off']}: {control['missing']})"}
    if result["holds"] and control is not None and control["holds"]:
        return {**out, "verdict": BY_CONSTRUCTION, "evidence": False,
                "why": f"the control passes too ({control['off']} → {control['figure']}): the check cannot tell "
                       f"the method from its control"}
    verdict = row.get("pass", REPRODUCED) if result["holds"] else row.get("fail", NOT_REPRODUCED)
    if verdict == DEVIATION:
        why = fill(row.get("deviation"))
    elif verdict == NOT_REPRODUCED:
        why = fill(row.get("mechanism")) or "mechanism not yet found"
    else:
        why = ""
    return {**out, "verdict": verdict, "why": why, "evidence": verdict in EVIDENCE}


def evaluate_rows(df: pd.DataFrame, rows) -> list[dict]:
    """:func:`evaluate_row` for each registry row."""
    return [evaluate_row(df, row) for row in rows or ()]


def verdict_counts(results: list[dict]) -> dict[str, int]:
    """Rows per verdict, in the order of :data:`~fsmc_lab.report.registry.VERDICTS`."""
    return {verdict: sum(r["verdict"] == verdict for r in results) for verdict in VERDICTS}


def verdict_summary(results: list[dict]) -> str:
    """One line: the rows that are evidence about the method, and those that are not."""
    counts = verdict_counts(results)
    evidence = ", ".join(f"{counts[v]} {v}" for v in EVIDENCE if counts[v])
    other = ", ".join(f"{counts[v]} {v}" for v in (BY_CONSTRUCTION, NOT_STUDIED) if counts[v])
    return (f"{len(results)} claim{'' if len(results) == 1 else 's'}. Evidence about the method: "
            f"{evidence or 'none'}." + (f" Not evidence: {other}." if other else ""))


def claims_table(results: list[dict]) -> str:
    """The rows as a Markdown table: claim (with its label), source, published, ours (target), control, verdict,
    why."""
    table = []
    for r in results:
        claim = r["claim"] + (f" — *{r['label']}*" if r["label"] else "")
        ours = r["ours"] + (f" (target {r['target']})" if r["target"] else "")
        table.append([claim, r["source"] or DASH, r["published"] or DASH, ours, r.get("control") or DASH,
                      r["verdict"], r["why"] or DASH])
    return md_table(["claim", "source", "published", "ours", "control", "verdict", "deviation, mechanism or reason"],
                    table)


# --------------------------------------------------------------------------------------------------
# Note templates


_PLACEHOLDER = re.compile(r"\{\{(.*?)\}\}", re.S)
_TERM = re.compile(r"\s*(?:(median|min|max|mean|count)\s+)?(\w+(?:\[\d+\])?)\s*(?:@\s*(.*?))?\s*")


def _split_top_level(text: str) -> list[str]:
    """``text`` split at the commas outside brackets (``a=1, b=[1, 2]`` → two parts)."""
    parts, depth, current = [], 0, ""
    for char in text:
        depth += char in "[(" and 1 or (-1 if char in "])" else 0)
        if char == "," and depth == 0:
            parts.append(current)
            current = ""
        else:
            current += char
    return [p.strip() for p in [*parts, current] if p.strip()]


def _parse_where(text: str | None) -> dict:
    """``key=value, ...`` → mapping; a list value stays its text (``[-2.0, 2.0]``), compared as a string."""
    where = {}
    for part in _split_top_level(text or ""):
        key, sep, raw = part.partition("=")
        if not sep:
            raise ValueError(f"expected key=value, got {part!r}")
        raw = raw.strip()
        if raw.startswith(("[", "(")):
            where[key.strip()] = raw
            continue
        try:
            where[key.strip()] = yaml.safe_load(raw)
        except yaml.YAMLError:
            raise ValueError(f"value of {key.strip()!r} is not a YAML scalar: {raw!r}") from None
    return where


def _term(df: pd.DataFrame, text: str) -> float:
    match = _TERM.fullmatch(text)
    if match is None:
        raise ValueError(f"expected [stat] metric[@ key=value, ...], got {text.strip()!r}")
    stat, metric, where = match.group(1) or "median", match.group(2), _parse_where(match.group(3))
    return metric_value(df, metric, where, stat)


def template_value(df: pd.DataFrame, expression: str) -> tuple[float, int]:
    """(value, significant figures) of one placeholder's expression (without the braces)."""
    expression, *options = expression.split("|")
    settings = dict(_parse_where(",".join(options)))
    terms = expression.split(" / ")
    if len(terms) > 2:
        raise ValueError(f"at most one ' / ' in {expression.strip()!r}")
    value = _term(df, terms[0])
    if len(terms) == 2:
        bottom = _term(df, terms[1])
        value = value / bottom if bottom else float("nan")
    unknown = set(settings) - {"sig", "scale"}
    if unknown:
        raise ValueError(f"unknown option {sorted(unknown)[0]!r}; allowed: sig, scale")
    return value * float(settings.get("scale", 1.0)), int(settings.get("sig", 4))


def fill_template(text: str, df: pd.DataFrame) -> tuple[str, list[str]]:
    """``text`` with every ``{{ ... }}`` replaced by its value over ``df``; (text, problems).

    A placeholder without a value (no matching ok run, or a metric the runs lack) becomes ``—`` and is named
    in ``problems``; a malformed one raises ``ValueError`` naming it.
    """
    problems: list[str] = []

    def replace(match: re.Match) -> str:
        try:
            value, sig = template_value(df, match.group(1))
        except ValueError as err:
            raise ValueError(f"note placeholder {match.group(0)!r}: {err}") from None
        if not math.isfinite(value):
            problems.append(f"{match.group(0)} has no value in these runs")
            return DASH
        return format_number(value, sig)

    return _PLACEHOLDER.sub(replace, text), problems

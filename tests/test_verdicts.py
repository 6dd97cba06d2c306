"""Verdict logic of the index (fsmc_lab.report.checks, fsmc_lab.report.registry, fsmc_lab.report.papers) on synthetic metric
tables: no simulation. A check that must fail fails, `by construction` never counts as evidence, a missing
metric is `not studied` and never `reproduced`, labels are printed; plus the robustness pairing by draw and the
note placeholders.
"""

from __future__ import annotations

import re
from pathlib import Path

import pandas as pd
import pytest
import yaml

from fsmc_lab.report import compare_published, evaluate_check, evaluate_row, fill_template, robustness_table
from fsmc_lab.report.checks import claims_table, evaluate_rows, verdict_counts, verdict_summary
from fsmc_lab.report.papers import index_section
from fsmc_lab.report.registry import (
    BY_CONSTRUCTION,
    DEVIATION,
    NOT_REPRODUCED,
    NOT_STUDIED,
    REGISTRY_DIR,
    REPORTS_DIR,
    REPRODUCED,
    VERDICTS,
    RegistryError,
    load_registry,
    validate_paper,
)


def table(rows: list[dict]) -> pd.DataFrame:
    """A run table as load_runs gives it: one dict per run (status ok unless given)."""
    return pd.DataFrame([{"run_dir": f"run/{i}", "status": "ok", **row} for i, row in enumerate(rows)])


@pytest.fixture
def m99() -> pd.DataFrame:
    """Three controllers on two draws, fsmc2 with a d_gain of its own, one diverged fsmc2 run."""
    sse = {("smc", 0): 100.0, ("fsmc1", 0): 81.0, ("fsmc2", 0): 43.0,
           ("smc", 1): 120.0, ("fsmc1", 1): 97.2, ("fsmc2", 1): 60.0}
    rows = [{"experiment": "m", "controller": c, "uncertainty.seed": s, "controller.d_gain": 1.0 if c == "fsmc2"
             else None, "force_sse": v, "chattering_index": 4000.0 if c == "fsmc2" else 120.0,
             "force_rms_per_lap": [3.0, 1.0, 0.5]} for (c, s), v in sse.items()]
    rows.append({"experiment": "m", "controller": "fsmc2", "uncertainty.seed": 2, "controller.d_gain": 1.0,
                 "force_sse": 1.0, "status": "diverged"})
    return table(rows)


RATIO = {"ratio": {"metric": "force_sse", "where": {"controller": "fsmc1"}, "over": {"controller": "smc"}}}


# ------------------------------------------------------------------------------------------ checks
def test_ratio_check_is_the_ratio_of_medians_over_ok_runs(m99):
    result = evaluate_check(m99, {**RATIO, "op": "within", "value": [0.81, 0.01]})
    assert result["value"] == pytest.approx(89.1 / 110.0)  # medians (81, 97.2) and (100, 120)
    assert result["holds"] is True and result["target"] == "0.81 ± 0.01"


def test_a_check_that_must_fail_fails_and_the_row_is_not_reproduced(m99):
    # fsmc1/smc is 0.81 here; a paper figure of 0.5 must not be "hit".
    row = {"claim": "FSMC1/SMC", "check": {**RATIO, "op": "within", "value": [0.5, 0.05]},
           "mechanism": "F1's slope 1/0.9 sets the ratio to 0.81"}
    result = evaluate_row(m99, row)
    assert result["holds"] is False
    assert result["verdict"] == NOT_REPRODUCED and result["evidence"] is True
    assert result["why"] == "F1's slope 1/0.9 sets the ratio to 0.81"
    # the same row with a target it meets is reproduced: the check, not the row, decides
    assert evaluate_row(m99, {**row, "check": {**RATIO, "op": "<", "value": 0.9}})["verdict"] == REPRODUCED


def test_a_failing_row_without_a_mechanism_says_so(m99):
    result = evaluate_row(m99, {"claim": "x", "check": {"metric": "force_sse", "op": "<", "value": 1.0}})
    assert result["verdict"] == NOT_REPRODUCED and result["why"] == "mechanism not yet found"


def test_stat_max_exposes_the_run_a_median_hides(m99):
    check = {"metric": "chattering_index", "where": {"uncertainty.seed": 0}, "op": "<", "value": 1000.0}
    assert evaluate_check(m99, check)["holds"] is True  # median of 120, 120, 4000
    assert evaluate_check(m99, {**check, "stat": "max"})["holds"] is False


def test_list_metric_element_is_selected_by_index(m99):
    result = evaluate_check(m99, {"metric": "force_rms_per_lap[2]", "op": "<", "value": 0.6})
    assert result["value"] == 0.5 and result["holds"] is True


def test_ordering_check_counts_the_draws_and_fails_when_the_medians_break_it(m99):
    spec = {"metric": "force_sse", "by": "controller", "order": ["smc", "fsmc1", "fsmc2"],
            "per_draw": "uncertainty.seed"}
    result = evaluate_check(m99, {"ordering": spec})
    assert result["holds"] is True and result["value"] == 1.0
    assert "holds on 2 of 2 draws" in result["text"]  # the diverged draw 2 has no smc or fsmc1: not counted
    swapped = m99.copy()
    swapped.loc[swapped["controller"] == "fsmc1", "force_sse"] = 30.0  # fsmc1 now below fsmc2 on every draw
    broken = evaluate_check(swapped, {"ordering": spec})
    assert broken["holds"] is False and broken["value"] == 0.0


# ---------------------------------------------------------------------------- by construction
def test_by_construction_row_is_never_evidence_whether_its_check_holds_or_not(m99):
    for value in (1.0, 0.1):  # a check that holds, one that fails
        row = {"claim": "lap-1 error", "check": {**RATIO, "op": "<", "value": value},
               "by_construction": "geometry of the initial contour"}
        result = evaluate_row(m99, row)
        assert result["verdict"] == BY_CONSTRUCTION and result["evidence"] is False
        assert result["why"].startswith("geometry of the initial contour (check ")
    results = evaluate_rows(m99, [row, {"claim": "ok", "check": {**RATIO, "op": "<", "value": 1.0}}])
    assert verdict_counts(results)[REPRODUCED] == 1
    assert verdict_summary(results) == ("2 claims. Evidence about the method: 1 reproduced. "
                                        "Not evidence: 1 by construction.")


# ------------------------------------------------------------------------------- not studied
@pytest.mark.parametrize("check", [
    {"metric": "impact_time", "op": "<", "value": 1.0},                                     # metric absent
    {"metric": "force_sse", "where": {"controller": "afcf"}, "op": "<", "value": 1e9},      # no such run
    {"metric": "force_sse", "where": {"task.semi_axes": "[1, 2]"}, "op": "<", "value": 1e9},  # key absent
    {"metric": "force_sse", "where": {"uncertainty.seed": 2}, "op": "<", "value": 1e9},     # only diverged
    {"metric": "force_rms_per_lap[7]", "op": "<", "value": 1e9},                            # no lap 8
    {"ratio": {"metric": "force_sse", "where": {"controller": "smc"}, "over": {"controller": "afcf"}},
     "op": "<", "value": 1e9},                                                              # no denominator
])
def test_a_missing_metric_or_run_is_not_studied_never_reproduced(m99, check):
    for extra in ({}, {"pass": REPRODUCED}, {"by_construction": "set by the start height"}):
        result = evaluate_row(m99, {"claim": "c", "check": check, **extra})
        assert result["holds"] is None
        assert result["verdict"] == NOT_STUDIED and result["evidence"] is False
        assert result["why"].startswith("no ok run")


def test_a_row_without_check_is_not_studied_with_its_reason(m99):
    result = evaluate_row(m99, {"claim": "robust terms of the full law", "not_studied": "not implemented"})
    assert (result["verdict"], result["why"], result["ours"]) == (NOT_STUDIED, "not implemented", "—")


# ---------------------------------------------------------------------------- labels, deviation
def test_chosen_after_sweep_label_and_deviation_are_printed_in_the_index(m99):
    entry = {"title": "Paper", "report": "paper.md", "rows": [
        {"claim": "FSMC2/SMC force SSE ratio", "source": "M99 §5", "published": "0.43",
         "label": "chosen after a sweep: G_d = 2",
         "check": {"ratio": {"metric": "force_sse", "where": {"controller": "fsmc2"}, "over": {"controller": "smc"}},
                   "op": "within", "value": [0.43, 0.06]},
         "pass": DEVIATION, "deviation": "on the defaults it is {{ chattering_index @ controller=smc }}"}]}
    text = "\n".join(index_section(entry, m99))
    assert text.startswith("## [Paper](paper.md)")
    row = next(line for line in text.splitlines() if line.startswith("| FSMC2/SMC"))
    assert "FSMC2/SMC force SSE ratio — *chosen after a sweep: G_d = 2*" in row
    assert "| reproduced with a deviation | on the defaults it is 120 |" in row  # placeholder filled
    assert "0.4682 (target 0.43 ± 0.06)" in row  # median fsmc2 (43, 60) / median smc (100, 120)


def test_claims_table_has_one_verdict_word_per_row(m99):
    rows = [{"claim": "a", "check": {**RATIO, "op": "<", "value": 1.0}},
            {"claim": "b", "not_studied": "no experiment yet"}]
    lines = claims_table(evaluate_rows(m99, rows)).splitlines()[2:]
    assert [line.split(" | ")[5] for line in lines] == [REPRODUCED, NOT_STUDIED]


# --------------------------------------------------------------------------------- registry
def test_registry_refuses_a_verdict_outside_the_vocabulary(tmp_path: Path):
    (tmp_path / "e.yaml").write_text("{}\n")
    paper = {"title": "t", "experiments": ["e"], "report": "t.md",
             "rows": [{"claim": "c", "check": {"metric": "m", "op": "<", "value": 1}, "pass": "yes"}]}
    with pytest.raises(RegistryError, match=r"rows\[0\]\.pass: 'yes' is not allowed; allowed: reproduced"):
        validate_paper("t", paper, experiments_dir=tmp_path)
    paper["rows"][0]["pass"] = DEVIATION
    with pytest.raises(RegistryError, match=r"rows\[0\]\.deviation: missing"):
        validate_paper("t", paper, experiments_dir=tmp_path)
    paper["rows"][0] = {"claim": "c"}
    with pytest.raises(RegistryError, match="no `check`; a row without one says why in `not_studied`"):
        validate_paper("t", paper, experiments_dir=tmp_path)
    paper["rows"][0] = {"claim": "c", "check": {"metric": "m", "op": "==", "value": 1}}
    with pytest.raises(RegistryError, match=r"check\.op: '==' is not allowed"):
        validate_paper("t", paper, experiments_dir=tmp_path)
    with pytest.raises(RegistryError, match="names experiment nope"):
        validate_paper("t", {**paper, "experiments": ["nope"], "rows": []}, experiments_dir=tmp_path)


def test_committed_registry_loads_and_uses_only_the_vocabulary():
    registry = load_registry()
    assert {"marques1999", "robustness", "jafari", "hsufu1995", "hsufu1996"} <= set(registry)
    for entry in registry.values():
        for row in entry.get("rows") or ():
            assert {row.get("pass", REPRODUCED), row.get("fail", NOT_REPRODUCED)} <= set(VERDICTS)
    # robustness takes M99's published figures and compares its own runs
    assert registry["robustness"]["published"]["values"] == registry["marques1999"]["published"]["values"]
    assert registry["robustness"]["published"]["where"] == {"experiment": ["robustness"]}


def test_registry_errors_name_the_file(tmp_path: Path):
    (tmp_path / "bad.yaml").write_text("title: [unclosed\n")
    with pytest.raises(RegistryError, match=r"reports/papers/bad\.yaml: not valid YAML"):
        load_registry(tmp_path)


# ------------------------------------------------------------------ published comparison, pairing
def test_robustness_published_comparison_selects_its_own_runs():
    # The robustness sweep's runs are named `robustness`; the comparison must find them (it printed 0/0).
    rows = [{"experiment": "robustness", "controller": c, "uncertainty.seed": s, "force_sse": v * (1 + s / 10)}
            for s in range(3) for c, v in (("smc", 100.0), ("fsmc1", 81.0), ("fsmc2", 66.0))]
    published = load_registry()["robustness"]["published"]
    (block,) = compare_published(table(rows), published)
    counts = {r["name"]: (r["n_ok"], r["n_runs"]) for r in block["rows"]}
    assert counts == {name: (3, 3) for name in ("smc", "fsmc1", "fsmc2")}
    assert block["holds"] is True and block["per_draw"][:2] == (3, 3)


def test_beats_reference_pairs_by_draw_ignoring_keys_only_one_controller_has(m99):
    extra = [{"experiment": "m", "controller": c, "uncertainty.seed": s, "controller.d_gain": 1.0 if c == "fsmc2"
              else None, "force_sse": v + s} for s in range(3, 6) for c, v in (("smc", 100.0), ("fsmc2", 99.0))]
    df = pd.concat([m99, table(extra)], ignore_index=True)
    rows = {r["controller"]: r for r in robustness_table(df, "controller", ["controller", "controller.d_gain"],
                                                         "uncertainty.seed")}
    # fsmc2 has a d_gain, smc none: still paired on the 5 draws both have (0, 1, 3, 4, 5), and beats smc on each
    assert rows["fsmc2"]["beats_reference"] == (5, 5)
    assert "beats_reference" not in rows["smc"]


def test_beats_reference_does_not_pair_different_settings_both_controllers_have():
    rows = [{"controller": c, "uncertainty.seed": s, "robot.coulomb_smoothing": w, "force_sse": v}
            for s in range(5) for c, w, v in (("smc", 0.01, 100.0), ("fsmc1", 0.01, 81.0), ("smc", 0.1, 20.0))]
    result = robustness_table(table(rows), "controller", ["controller", "robot.coulomb_smoothing"], "uncertainty.seed")
    fsmc1 = next(r for r in result if r["controller"] == "fsmc1")
    assert fsmc1["beats_reference"] == (5, 5)  # against smc at 0.01 (100), not at 0.1 (20)


# ----------------------------------------------------------------------------------- notes
def test_note_placeholders_are_filled_from_the_runs(m99):
    text, problems = fill_template(
        "SMC {{ force_sse @ controller=smc }} N², FSMC1/SMC {{ force_sse @ controller=fsmc1 / force_sse @ "
        "controller=smc | sig=3 }}, worst FSMC2 chattering {{ max chattering_index @ controller=fsmc2 }}, "
        "lap 3 {{ force_rms_per_lap[2] @ controller=smc, uncertainty.seed=1 | scale=1000 }} mN, "
        "d_gain {{ force_sse @ controller=fsmc2, controller.d_gain=1.0 }}.", m99)
    assert text == "SMC 110 N², FSMC1/SMC 0.81, worst FSMC2 chattering 4000, lap 3 500 mN, d_gain 51.5."
    assert problems == []


def test_a_placeholder_without_value_prints_a_dash_and_is_reported(m99):
    text, problems = fill_template("x {{ force_sse @ controller=afcf }} y", m99)
    assert text == "x — y" and problems == ["{{ force_sse @ controller=afcf }} has no value in these runs"]
    with pytest.raises(ValueError, match="note placeholder '{{ force_sse @ controller }}'"):
        fill_template("{{ force_sse @ controller }}", m99)
    with pytest.raises(ValueError, match="unknown option 'digits'"):
        fill_template("{{ force_sse | digits=3 }}", m99)


def _placeholders(text: str) -> list[str]:
    return re.findall(r"\{\{.*?\}\}", text, re.S)


def _strings(node) -> list[str]:
    if isinstance(node, str):
        return [node]
    if isinstance(node, dict):
        node = list(node.values())
    return [s for item in node for s in _strings(item)] if isinstance(node, list) else []


def test_every_placeholder_of_the_committed_notes_and_rows_parses():
    # A malformed placeholder raises; on an empty table each one is only "without value".
    empty = table([])
    texts = [p.read_text() for p in sorted((REPORTS_DIR / "notes").glob("*.md"))]
    texts += [s for p in sorted(REGISTRY_DIR.glob("*.yaml")) for s in _strings(yaml.safe_load(p.read_text()))]
    count = 0
    for text in texts:
        for placeholder in _placeholders(text):
            _, problems = fill_template(placeholder, empty)
            assert len(problems) == 1
            count += 1
    assert count > 0


def test_index_overview_counts_each_verdict_of_each_section(m99):
    from fsmc_lab.report.papers import overview

    rows = [{"claim": "a", "check": {**RATIO, "op": "<", "value": 1.0}},
            {"claim": "b", "check": {**RATIO, "op": "<", "value": 0.5}, "mechanism": "m"},
            {"claim": "c", "check": {**RATIO, "op": "<", "value": 1.0}, "by_construction": "geometry"},
            {"claim": "d", "not_studied": "no experiment"}]
    section = index_section({"title": "P", "report": "p.md", "rows": rows}, m99)
    table_lines = overview([section])
    assert table_lines[0] == ("| report | reproduced | reproduced with a deviation | not reproduced | by construction "
                              "| not studied |")
    assert table_lines[2] == "| [P](p.md) | 1 | 0 | 1 | 1 | 1 |"
    # a committed section is one block of text; one from before the verdicts has nothing to count
    assert overview([["\n".join(section)]])[2] == table_lines[2]
    assert overview([["## [Old](old.md)\n\n| claim | published | ours | reproduced |"]])[2] == \
        "| [Old](old.md) | — | — | — | — | — |"


def test_where_on_a_selection_that_is_already_empty_keeps_the_columns(m99):
    from fsmc_lab.report.common import where_runs

    empty = where_runs(m99, {"controller": ["afcf"], "uncertainty.seed": [0]})
    assert len(empty) == 0 and list(empty.columns) == list(m99.columns)
    assert evaluate_check(m99, {"metric": "force_sse", "where": {"controller": "afcf", "uncertainty.seed": 0},
                                "op": "<", "value": 1.0})["holds"] is None


def test_run_warnings_are_listed_per_setting_and_kind(m99):
    from fsmc_lab.report.sections import warnings_section

    df = m99.copy()
    df["warnings"] = [["sampling: K_d*T = 2.2 is above 2", "actuator limits: 3 %"] if c == "fsmc2" else []
                      for c in df["controller"]]
    text = warnings_section(df, ["controller"])
    rows = [line.split(" | ") for line in text.splitlines() if line.startswith("| fsmc2")]
    assert [(r[1], r[2]) for r in rows] == [("sampling", "3 of 3"), ("actuator limits", "3 of 3")]
    assert warnings_section(m99, ["controller"]) == ""  # no warnings column: no section


def test_a_malformed_note_placeholder_stops_the_report_before_anything_is_written(m99, tmp_path: Path):
    from fsmc_lab.report import write_report

    with pytest.raises(ValueError, match="note placeholder"):
        write_report(m99, tmp_path / "out" / "r.md", notes="SSE {{ force_sse @ controller }}")
    assert not (tmp_path / "out").exists()
    with pytest.warns(UserWarning, match=r"r\.md notes: \{\{ force_sse @ controller=afcf \}\} has no value"):
        text = write_report(m99, tmp_path / "r.md", notes="SSE {{ force_sse @ controller=afcf }}").read_text()
    assert text.rstrip().endswith("SSE —")


def test_layers_registry_below_the_engine_below_the_orchestration():
    import ast

    import fsmc_lab

    root = Path(fsmc_lab.__file__).parent
    engine_files = [p for p in (root / "report").glob("*.py") if p.name not in ("registry.py", "papers.py")]

    def imports(path: Path) -> set[str]:
        names = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module:
                names.add(node.module)
            elif isinstance(node, ast.Import):
                names.update(alias.name for alias in node.names)
        return {n for n in names if n.startswith("fsmc_lab")}

    assert imports(root / "report" / "registry.py") <= {"fsmc_lab.locations"}
    engine = set().union(*(imports(p) for p in engine_files))
    assert not engine & {"fsmc_lab.report.papers", "fsmc_lab.cli.commands"}
    assert "fsmc_lab.report.registry" in engine
    # and no engine code names a paper (docstring examples may)
    for path in engine_files:
        tree = ast.parse(path.read_text())
        docstrings = {id(node.body[0].value) for node in ast.walk(tree)
                      if isinstance(node, (ast.Module, ast.FunctionDef, ast.ClassDef)) and node.body
                      and isinstance(node.body[0], ast.Expr) and isinstance(node.body[0].value, ast.Constant)}
        names = [node.value for node in ast.walk(tree) if isinstance(node, ast.Constant)
                 and isinstance(node.value, str) and id(node) not in docstrings]
        assert not [n for n in names if re.search(r"marques1999|hsufu199[56]|jafari", n)], path.name


@pytest.mark.parametrize(("where", "n"), [
    ({"controller.d_gain": 1}, 2), ({"controller.d_gain": 1.0}, 2), ({"controller.d_gain": "1.0"}, 2),
    ({"uncertainty.seed": 0.0}, 3), ({"controller": "fsmc2", "uncertainty.seed": 1}, 1),
    ({"gains": "[1, 2.5]"}, 6), ({"gains": [1.0, 2.5]}, 6), ({"gains": "[1, 2]"}, 0),
    ({"flag": True}, 6), ({"flag": "true"}, 6), ({"flag": 1}, 0),
])
def test_where_matches_settings_by_value(m99, where, n):
    from fsmc_lab.report.checks import select

    df = m99.assign(gains=[[1, 2.5]] * len(m99), flag=True)
    assert len(select(df, where)) == n  # 6 ok runs (the diverged fsmc2 run never counts), fsmc2 has d_gain 1


# ------------------------------------------------------------------------- falsification controls
CONTROLLED = {"claim": "FSMC1 beats SMC", "check": {**RATIO, "op": "<", "value": 0.9}}  # 0.81 on m99


def test_a_control_that_passes_too_demotes_the_row_to_by_construction(m99):
    # fsmc2/smc is 0.468 < 0.9: the check cannot tell fsmc1 from this "control"
    row = {**CONTROLLED, "pass": DEVIATION, "deviation": "d",
           "control": {"off": "fuzzy term off", "where": {"controller": "fsmc2"}}}
    result = evaluate_row(m99, row)
    assert result["holds"] is True
    assert (result["verdict"], result["evidence"], result["control_holds"]) == (BY_CONSTRUCTION, False, True)
    assert result["control"] == "fuzzy term off → 0.4682, passes"
    assert "the control passes too (fuzzy term off → 0.4682, passes)" in result["why"]
    text = "\n".join(index_section({"title": "P", "report": "p.md", "rows": [row]}, m99))
    line = next(x for x in text.splitlines() if x.startswith("| FSMC1 beats SMC"))
    assert "| 0.81 (target < 0.9) | fuzzy term off → 0.4682, passes | by construction |" in line


def test_a_control_that_fails_keeps_the_row_and_prints_its_figure(m99):
    row = {**CONTROLLED, "control": {"off": "fuzzy term off", "where": {"controller": "smc"}}}  # smc/smc = 1
    result = evaluate_row(m99, row)
    assert (result["verdict"], result["evidence"]) == (REPRODUCED, True)
    assert result["control"] == "fuzzy term off → 1, fails"
    # a replacement check inherits op and value: smc over fsmc1 is 1.23, not < 0.9
    row["control"] = {"off": "swapped", "check": {"ratio": {"metric": "force_sse", "where": {"controller": "smc"},
                                                           "over": {"controller": "fsmc1"}}}}
    assert evaluate_row(m99, row)["control"] == "swapped → 1.235, fails"
    # a failed check stays not reproduced whatever its control gives
    failing = {**row, "check": {**RATIO, "op": "<", "value": 0.5}, "control": {"off": "x", "where": {"controller": "fsmc2"}}}
    assert evaluate_row(m99, failing)["verdict"] == NOT_REPRODUCED


def test_a_control_without_runs_leaves_the_row_not_studied_never_reproduced(m99):
    row = {**CONTROLLED, "control": {"off": "E = 0", "where": {"controller": "afcf"}}}
    result = evaluate_row(m99, row)
    assert (result["verdict"], result["evidence"]) == (NOT_STUDIED, False)
    assert result["why"].startswith("its control has no runs (E = 0: no ok run")
    assert result["control"] == "E = 0 → no runs"


def test_the_control_merges_over_the_selection_and_null_drops_a_key(m99):
    from fsmc_lab.report.registry import control_check

    check = {"ratio": {"metric": "m", "where": {"controller": "fsmc2", "controller.d_gain": 2.0},
                       "over": {"controller": "smc"}}, "op": "<", "value": 1}
    merged = control_check(check, {"off": "x", "where": {"controller": "smc", "controller.d_gain": None},
                                   "over": {"experiment": "e"}})
    assert merged["ratio"]["where"] == {"controller": "smc"}
    assert merged["ratio"]["over"] == {"controller": "smc", "experiment": "e"}
    assert (merged["op"], merged["value"]) == ("<", 1)


def _paper_file(tmp_path: Path, rows: list) -> Path:
    (tmp_path / "exp").mkdir(exist_ok=True)
    (tmp_path / "exp" / "e.yaml").write_text("{}\n")
    (tmp_path / "papers").mkdir(exist_ok=True)
    (tmp_path / "papers" / "p.yaml").write_text(yaml.safe_dump(
        {"title": "t", "experiments": ["e"], "report": "t.md", "rows": rows}, allow_unicode=True))
    return tmp_path / "papers"


def test_an_evidence_row_without_control_or_reason_is_refused_naming_file_and_claim(tmp_path: Path):
    check = {"metric": "m", "op": "<", "value": 1}
    directory = _paper_file(tmp_path, [{"claim": "the fuzzy law lowers the error", "check": check}])
    with pytest.raises(RegistryError) as error:
        load_registry(directory, experiments_dir=tmp_path / "exp")
    message = str(error.value)
    assert "\n" not in message
    assert message.startswith("reports/papers/p.yaml: rows[0] (claim 'the fuzzy law lowers the error'): an evidence "
                              "row names its falsification `control`")
    # by construction, not studied (no check) and a stated reason need none; a bare YAML `off:` key is read
    (directory / "p.yaml").write_text(
        "title: t\nexperiments: [e]\nreport: t.md\nrows:\n"
        "- {claim: a, check: {metric: m, op: <, value: 1}, by_construction: geometry}\n"
        "- {claim: b, not_studied: not built}\n"
        "- {claim: c, check: {metric: m, op: <, value: 1}, no_control: an absolute level}\n"
        "- claim: d\n  check: {metric: m, op: <, value: 1}\n  control:\n    off: E = 0\n    where: {experiment: e}\n")
    rows = load_registry(directory, experiments_dir=tmp_path / "exp")["p"]["rows"]
    assert rows[3]["control"]["off"] == "E = 0"
    # a control that selects an experiment the paper does not run is refused
    (directory / "p.yaml").write_text(
        "title: t\nexperiments: [e]\nreport: t.md\nrows:\n"
        "- claim: d\n  check: {metric: m, op: <, value: 1}\n  control: {'off': E = 0, where: {experiment: other}}\n")
    with pytest.raises(RegistryError, match=r"rows\[0\]\.control: selects experiment other, which is not in"):
        load_registry(directory, experiments_dir=tmp_path / "exp")


def test_a_failed_check_cannot_be_declared_a_reproduction(tmp_path: Path):
    row = {"claim": "absolute SSE of SMC", "check": {"metric": "m", "op": "<", "value": 1}, "fail": DEVIATION,
           "deviation": "the level is the friction's", "no_control": "an absolute level"}
    with pytest.raises(RegistryError) as error:
        load_registry(_paper_file(tmp_path, [row]), experiments_dir=tmp_path / "exp")
    assert str(error.value).startswith("reports/papers/p.yaml: rows[0].fail: 'reproduced with a deviation' is not "
                                       "allowed; allowed: not reproduced")


def test_our_own_claims_are_counted_apart_from_the_papers(m99):
    from fsmc_lab.report.papers import overview, paper_index, verdict_matrix_figure

    paper = index_section({"title": "P", "report": "p.md", "rows": [
        {**CONTROLLED, "control": {"off": "off", "where": {"controller": "smc"}}}]}, m99)
    mine = index_section({"title": "Bench", "report": "b.md", "rows": [
        {**CONTROLLED, "no_control": "tuning rows"}, {**CONTROLLED, "no_control": "tuning rows"}]}, m99)
    lines = overview([paper, mine], ours=[False, True])
    first, second = lines.index("| [P](p.md) | 1 | 0 | 0 | 0 | 0 |"), lines.index("| [Bench](b.md) | 2 | 0 | 0 | 0 | 0 |")
    assert first < lines.index("Ours — claims of this project (tuning, baselines), in no paper's tally:") < second
    assert not any(line.startswith("| **the papers**") for line in lines)  # one paper: no total row
    fig = verdict_matrix_figure([paper, mine], [False, True])
    assert [t.get_text() for t in fig.axes[0].get_yticklabels()] == ["P", "Bench (ours)"]
    glance, _ = paper_index({"title": "P — long subtitle", "report": "p.md", "rows": [
        {**CONTROLLED, "claim": "one two three four five six seven eight nine ten eleven (aside)",
         "published": "0.81", "control": {"off": "fuzzy term off", "where": {"controller": "smc"}}}]}, m99)
    assert glance[0] == "### [P](p.md)"
    assert "\n".join(glance).splitlines()[4] == ("| one two three four five six seven eight nine ten… | reproduced | 0.81 vs 0.81 "
                         "| fuzzy term off → 1, fails |")

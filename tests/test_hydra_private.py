"""Hydra's private APIs are used in one module (fsmc_lab/experiment/hydra_private.py), for a pinned range."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from fsmc_lab.experiment import hydra_private

ROOT = Path(__file__).resolve().parents[1]
PRIVATE_PREFIXES = ("hydra._internal", "hydra_plugins.hydra_joblib_launcher._core")


def test_installed_versions_are_the_ones_the_private_uses_were_written_for():
    problem = hydra_private.version_problem()
    assert problem is None, problem


def test_every_private_name_resolves():
    for name in hydra_private._PRIVATE:
        assert getattr(hydra_private, name) is not None, name


def test_a_version_outside_the_pin_is_named_in_one_line(monkeypatch):
    monkeypatch.setitem(hydra_private.PINNED, "hydra-core", ("1.2", "1.3"))
    problem = hydra_private.version_problem()
    assert problem is not None and "\n" not in problem
    assert "hydra-core" in problem and "outside >=1.2,<1.3" in problem and "hydra_private.py" in problem


@pytest.mark.parametrize("text, release", [("1.3.2", (1, 3, 2)), ("1.4.0rc1", (1, 4, 0)), ("1.2", (1, 2))])
def test_release_numbers(text, release):
    assert hydra_private._release(text) == release


def test_no_other_module_imports_a_private_api():
    offenders = []
    for path in [*(ROOT / "fsmc_lab").rglob("*.py"), *(ROOT / "hydra_plugins").rglob("*.py")]:
        if path.name == "hydra_private.py":
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            if isinstance(node, ast.ImportFrom) and node.module == "hydra_plugins.hydra_joblib_launcher":
                names += [f"{node.module}.{a.name}" for a in node.names]
            offenders += [f"{path.relative_to(ROOT)}: {n}" for n in names if n.startswith(PRIVATE_PREFIXES)]
    assert not offenders, offenders

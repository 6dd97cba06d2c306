"""Every link into ``docs/`` — from code, configs, tests, examples and the docs themselves — names a page
that exists and a section heading that page has (GitHub's anchor rules), so a clone can follow them."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
#: ``docs/page.md#anchor`` in code and configs; ``(page.md#anchor)`` Markdown links inside docs/.
CODE_LINK = re.compile(r"docs/([\w-]+\.md)(?:#([\w-]+))?")
DOC_LINK = re.compile(r"\]\(([\w-]+\.md)(?:#([\w-]+))?\)")


def anchors(page: Path) -> set[str]:
    """GitHub's heading anchors: lower case, punctuation dropped except - and _, spaces to hyphens."""
    out = set()
    in_code = False
    for line in page.read_text(encoding="utf-8").splitlines():
        if line.startswith("```"):
            in_code = not in_code
        if in_code or not line.startswith("#"):
            continue
        title = line.lstrip("#").strip().lower()
        out.add(re.sub(r"[^\w\- ]", "", title).replace(" ", "-"))
    return out


def sources():
    for base in ("fsmc_lab", "tests", "examples", "benchmarks"):
        for path in sorted((ROOT / base).rglob("*")):
            if path.suffix in (".py", ".yaml") and "__pycache__" not in path.parts and path != Path(__file__):
                yield path, CODE_LINK
    for path in sorted(DOCS.glob("*.md")):
        yield path, DOC_LINK
    yield ROOT / "README.md", CODE_LINK


def links():
    for path, pattern in sources():
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
            for match in pattern.finditer(line):
                yield f"{path.relative_to(ROOT)}:{number}", match.group(1), match.group(2)


def test_the_anchor_rule_matches_githubs():
    page = DOCS / "tasks.md"
    assert {"plane", "tilted_plane", "implicit-force-control"} <= anchors(page)


@pytest.mark.parametrize("where, page, anchor", list(links()))
def test_docs_link_resolves(where, page, anchor):
    target = DOCS / page
    assert target.exists(), f"{where}: no page docs/{page}"
    if anchor:
        assert anchor in anchors(target), f"{where}: docs/{page} has no section #{anchor}"


def test_every_docs_page_is_linked_from_the_index():
    index = (DOCS / "README.md").read_text(encoding="utf-8")
    for page in DOCS.glob("*.md"):
        if page.name != "README.md":
            assert f"({page.name})" in index, page.name


#: A file path into the package, or a dotted module (then perhaps an attribute), as the docs cite code.
CODE_PATH = re.compile(r"(?<![\w/.])((?:fsmc_lab|conf|experiments|benchmarks|hydra_plugins)/[\w/.\-]*\w)")
CODE_MODULE = re.compile(r"(?<![\w.])(fsmc_lab(?:\.\w+)+)")


def _module_or_attribute_exists(dotted: str) -> bool:
    import importlib
    import importlib.util

    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        name = ".".join(parts[:cut])
        try:
            if importlib.util.find_spec(name) is None:
                continue
        except (ImportError, ValueError):  # a parent that is a module, not a package
            continue
        target = importlib.import_module(name)
        for attribute in parts[cut:]:
            if not hasattr(target, attribute):
                return False
            target = getattr(target, attribute)
        return True
    return False


def cited_code():
    pages = [ROOT / "README.md", ROOT / "benchmarks" / "README.md", ROOT / "reports" / "papers" / "README.md",
             *sorted(DOCS.glob("*.md"))]
    for page in pages:
        in_code = False
        for number, line in enumerate(page.read_text(encoding="utf-8").splitlines(), start=1):
            if line.lstrip().startswith("```"):
                in_code = not in_code
            if in_code:  # an example of what a user writes (a new controller's module, say)
                continue
            for match in CODE_PATH.finditer(line):
                yield f"{page.relative_to(ROOT)}:{number}", "path", match.group(1)
            for match in CODE_MODULE.finditer(line):
                yield f"{page.relative_to(ROOT)}:{number}", "module", match.group(1)


@pytest.mark.parametrize("where, kind, cited", list(cited_code()))
def test_code_cited_by_the_docs_exists(where, kind, cited):
    """The docs are true of the code's layout: every file and module they name is there."""
    if kind == "path":
        path = cited.rstrip(".")
        if any(part.isupper() for part in re.split(r"[/._]", path)):
            pytest.skip("a placeholder (CONTROLLER_TASK, SET, ...)")
        assert (ROOT / path).exists() or any(ROOT.glob(path)), f"{where}: no {path}"
    else:
        assert _module_or_attribute_exists(cited), f"{where}: no module {cited}"

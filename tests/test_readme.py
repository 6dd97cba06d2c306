"""The README's console examples, run as printed in a fresh directory: every line the README shows is in the
command's output, once what cannot repeat (wall times, dates, commits, table padding) is masked."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"

#: Lines printed only when a step takes long enough to be worth a word ("validated 3 jobs in 1.1 s").
TIMED_LINES = ("validated ",)
#: What differs from one run of the same command to the next.
MASKS = [
    (re.compile(r"\[\d{4}-\d\d-\d\d \d\d:\d\d:\d\d,\d+\]"), "[TIME]"),    # Hydra's log prefix
    (re.compile(r"\d{4}-\d\d-\d\d \d\d:\d\d:\d\d"), "DATE"),             # started (UTC)
    (re.compile(r"\b[0-9a-f]{10}(\+dirty)?\b"), "COMMIT"),
    (re.compile(r"\bin \d+(\.\d+)? s\b"), "in N s"),                    # "validated 3 jobs in 1.0 s"
]


def examples() -> list[tuple[str, list[str]]]:
    """(command, the lines the README prints after it) of every ``$ `` line of the console blocks."""
    found, block = [], None
    for line in README.read_text(encoding="utf-8").splitlines():
        if line.startswith("```console"):
            block = []
            continue
        if block is not None and line.startswith("```"):
            block = None
            continue
        if block is None:
            continue
        if line.startswith("$ "):
            found.append((line[2:], []))
        elif found:
            found[-1][1].append(line)
    return found


def normalized(line: str, *, wall_column: bool) -> str:
    if re.fullmatch(r"[-\s]+", line) and "-" in line:
        return "---"  # a plain table's rule: its widths follow the cells (a commit with or without +dirty)
    for pattern, replacement in MASKS:
        line = pattern.sub(replacement, line)
    cells = re.split(r"[│┃]", line) if ("│" in line or "┃" in line) else None
    if cells is not None and wall_column and len(cells) > 2:
        line = "│".join(cells[:-2])  # the last cell is the wall time
    elif wall_column and re.match(r"^\S+\s{2,}(ok|diverged|failed)\s", line):
        line = re.sub(r"\s+\S+\s*$", "", line)  # `fsmc-lab runs`: wall time last
    line = re.sub(r"[━─═]+", "─", line)
    return re.sub(r"\s+", "", line)


@pytest.mark.slow
def test_the_readme_examples_print_what_the_readme_shows(tmp_path):
    """Each command runs in one fresh directory, in the README's order (later ones read the earlier runs)."""
    cases = examples()
    assert len(cases) >= 6, "the README lost its console examples"
    env = {**os.environ, "COLUMNS": "240", "TERM": "dumb"}
    fsmc = shutil.which("fsmc-lab") or f"{sys.executable} -m fsmc_lab.cli"
    for command, shown in cases:
        run = command.replace("fsmc-lab", fsmc, 1) if command.startswith("fsmc-lab") else command
        done = subprocess.run(["bash", "-c", run], cwd=tmp_path, env=env, capture_output=True, text=True,
                              timeout=600)
        printed = done.stdout + done.stderr
        wall = any("wall" in line for line in shown)
        got = {normalized(line, wall_column=wall) for line in printed.splitlines()}
        for line in shown:
            if line.strip() and not line.startswith(TIMED_LINES):
                assert normalized(line, wall_column=wall) in got, \
                    f"`{command}` no longer prints:\n{line}\nit printed:\n{printed}"


def test_the_readme_starts_with_the_two_commands():
    text = README.read_text(encoding="utf-8")
    first_block = text.split("```bash", 1)[1].split("```", 1)[0]
    assert 'pip install -e ".[dev]"' in first_block and "fsmc-lab run" in first_block
    assert re.search(r"^pytest\b", first_block, re.M)
    assert "session" not in text.lower(), "the README speaks of the product, not of how it was built"

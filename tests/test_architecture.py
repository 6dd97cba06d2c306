"""The layers of docs/architecture.md, read from the source: every import of every module (those inside
functions too) points down, never up or sideways, and the module graph has no cycle."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: Bottom to top. A module may import its own layer and the layers below it (the two leaves nothing of
#: fsmc-lab: see FORBIDDEN).
LAYERS = (
    ("fsmc_lab.locations", "fsmc_lab.kernels"),  # leaves: the standard library, numpy, numba
    ("fsmc_lab.core",),
    ("fsmc_lab.config",),
    ("fsmc_lab.store",),
    ("fsmc_lab.experiment", "hydra_plugins"),
    ("fsmc_lab.report",),
    ("fsmc_lab.cli",),
)

#: Third-party packages a layer may not import (at any depth below the layer that first may).
FORBIDDEN = {
    "fsmc_lab.kernels": {"pinocchio", "pandas", "hydra", "omegaconf", "typer", "rerun", "rich", "yaml",
                         "matplotlib", "fsmc_lab"},
    "fsmc_lab.locations": {"numpy", "fsmc_lab"},
    "fsmc_lab.core": {"hydra", "omegaconf", "typer", "rerun", "rich", "yaml", "matplotlib"},
    "fsmc_lab.config": {"typer", "rerun", "rich", "matplotlib"},
    "fsmc_lab.store": {"typer"},
    "fsmc_lab.experiment": {"typer", "matplotlib"},
    "fsmc_lab.report": {"typer"},
}


def modules() -> dict[str, Path]:
    found = {}
    for top in ("fsmc_lab", "hydra_plugins"):
        for path in (ROOT / top).rglob("*.py"):
            name = ".".join(path.relative_to(ROOT).with_suffix("").parts)
            found[name.removesuffix(".__init__")] = path
    return found


def imports(name: str, path: Path, known: dict[str, Path]) -> set[str]:
    """Every module ``name`` imports (absolute names, resolved to a known module or left as given)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(parts + ([node.module] if node.module else []))
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names]
        else:
            continue
        for target in targets:
            while target not in known and "." in target and target.startswith(("fsmc_lab", "hydra_plugins")):
                target = target.rpartition(".")[0]
            found.add(target)
    found.discard(name)
    return found


def layer_of(name: str) -> tuple[int, str] | None:
    for level, packages in enumerate(LAYERS):
        for package in packages:
            if name == package or name.startswith(package + "."):
                return level, package
    return None


def graph() -> dict[str, set[str]]:
    known = modules()
    return {name: imports(name, path, known) for name, path in known.items()}


def test_every_module_is_in_a_layer():
    # The package root is the core's facade (``from fsmc_lab import simulate``), loaded lazily.
    unplaced = [name for name in graph() if name != "fsmc_lab" and layer_of(name) is None]
    assert not unplaced, f"modules outside every layer of docs/architecture.md: {unplaced}"


def test_imports_point_down():
    wrong = []
    for name, targets in graph().items():
        if name == "fsmc_lab":
            continue
        level, _ = layer_of(name)
        for target in targets:
            placed = layer_of(target)
            if placed is None:
                continue  # a third-party or standard-library module: see the next test
            target_level, _ = placed
            if target_level > level:
                wrong.append(f"{name} -> {target}")
    assert not wrong, "imports that point up or sideways:\n" + "\n".join(sorted(wrong))


def test_layers_keep_to_their_libraries():
    wrong = []
    for name, targets in graph().items():
        placed = layer_of(name)
        if placed is None:
            continue
        banned = FORBIDDEN.get(placed[1], set())
        for target in targets:
            top = target.partition(".")[0]
            if top in banned and not (top == "fsmc_lab" and target.startswith(placed[1])):
                wrong.append(f"{name} imports {target}")
    assert not wrong, "\n".join(sorted(wrong))


def test_no_import_cycles():
    full = graph()
    edges = {name: {t for t in targets if t in full} for name, targets in full.items()}
    # Tarjan's strongly connected components; a component of more than one module is a cycle.
    index, low, stack, on_stack, cycles, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    assert not cycles, f"import cycles: {cycles}"


def test_the_checker_sees_an_upward_import(tmp_path):
    """The direction test is not vacuous: a core module importing the CLI (inside a function) is caught."""
    path = tmp_path / "probe.py"
    path.write_text("def f():\n    from fsmc_lab.cli import commands\n", encoding="utf-8")
    targets = imports("fsmc_lab.core.probe", path, modules())
    assert "fsmc_lab.cli.commands" in targets
    assert layer_of("fsmc_lab.cli.commands")[0] > layer_of("fsmc_lab.core.probe")[0]

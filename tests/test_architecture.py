"""The dependency rules of the README's Layout (revision 2), held by reading the source.

Expected values come from the README's Layout "Dependency direction": each layer may import
only the layers listed for it; ``hydraulics`` imports only ``constants``; the report
never imports the workbook package; no ``bopreport`` import inside a function outside
the ``cli`` package (any of its modules); no import cycle; only the ``cli`` package
prints. The last tests run the same checker on a small synthetic
package with a forbidden import, so a checker that finds nothing is itself caught.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "bopreport"

# layer -> the layers it may import (its own layer is always allowed). A layer is the
# first dotted part below bopreport ("simulation" for bopreport.simulation.model), except
# the two simulation modules the report may import without the rest of simulation:
# results (what a run produced), scenarios (the scenario ids and titles, defined once) and
# findings (the typed records the text package says in words).
PUBLIC = {"simulation.results", "simulation.scenarios", "simulation.findings"}
BASE = {"constants", "errors"}
ALLOWED: dict[str, set[str]] = {
    "constants": set(),
    "errors": set(),
    "units": BASE,
    "hydraulics": {"constants"},
    "parameters": BASE | {"units"},
    "inputs": BASE | {"parameters"},
    "outputs": BASE | {"output_folder"},
    "output_folder": BASE,  # the folder swap, lock and manifest behind outputs.OutputSet
    # hydraulics (pure, imports only constants): the shear constants' table that
    # validation checks a cameron_eb702d pipe against (workbook/oem.py, issue 13)
    "workbook": BASE | {"inputs", "parameters", "units", "hydraulics"},
    "simulation": BASE | {"hydraulics", "parameters"},
    "outcome": BASE | {"inputs", "parameters", "simulation"},
    # text: compliance and studies quote a run's outcome (text.outcome) in their own SI
    # sentences, from the formatter results.json and the report use, never a copy
    "compliance": BASE | {"simulation", "hydraulics", "parameters", "outcome", "units", "text"},
    # units: a study's messages name pressures in the workbook's units, as compliance's do
    "studies": BASE
    | {"simulation", "compliance", "parameters", "outcome", "hydraulics", "units", "text"},
    # text: the one place sentences are made (findings and answers in the user's units);
    # it reads result records and unit tables, never the stages that computed them
    "text": BASE | {"units", "parameters", "outcome"} | PUBLIC,
    "results_json": BASE
    | {"outcome", "inputs", "parameters", "simulation", "compliance"}
    | {"text"},
    "report": BASE
    | {"outcome", "inputs", "simulation.results", "simulation.scenarios", "parameters"}
    | {"hydraulics", "outputs"}
    | {"compliance", "units", "text"},
    "pipeline": BASE
    | {"workbook", "simulation", "compliance", "studies", "report", "results_json"}
    | {"outputs", "output_folder", "outcome", "inputs", "parameters", "units", "hydraulics"}
    | {"text"},
    "cli": {"*"},
    "__init__": set(),
    "data": set(),  # package data (limits.csv)
    "__main__": {"cli"},
}


# the layers that may import inside a function and print: the cli package, and the
# console script's entry point bopreport/__main__.py, which imports the CLI inside a
# guard so that a Ctrl-C during that import gets the CLI's one line, not a traceback
LAZY_AND_PRINTING = {"cli", "__main__"}


def module_name(path: Path, root: Path) -> str:
    rel = path.relative_to(root.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def layer_of(module: str) -> str:
    parts = module.split(".")[1:]
    if not parts:
        return "__init__"
    if parts[0] == "simulation" and len(parts) > 1 and f"simulation.{parts[1]}" in PUBLIC:
        return f"simulation.{parts[1]}"
    return parts[0]


def _is_module(root: Path, dotted: str) -> bool:
    rel = Path(*dotted.split(".")[1:])
    return (root / rel).with_suffix(".py").exists() or (root / rel / "__init__.py").exists()


def _imports(tree: ast.AST, module: str, is_package: bool, root: Path) -> list[tuple[str, ast.AST]]:
    """(imported bopreport module, node) for every import in the tree."""
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(a.name, node) for a in node.names if a.name.split(".")[0] == "bopreport"]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = module.split(".")
                anchor = anchor if is_package else anchor[:-1]
                anchor = anchor[: len(anchor) - (node.level - 1)]
                base = ".".join([*anchor, base] if base else anchor)
            if base.split(".")[0] != "bopreport":
                continue
            for a in node.names:
                # "from bopreport import model" imports the module bopreport.model;
                # "from bopreport import __version__" only the package itself
                sub = f"{base}.{a.name}"
                out.append((sub if _is_module(root, sub) else base, node))
    return out


def _inside_function(tree: ast.AST) -> set[int]:
    ids: set[int] = set()
    for fn in ast.walk(tree):
        if isinstance(fn, ast.FunctionDef | ast.AsyncFunctionDef):
            ids |= {id(n) for n in ast.walk(fn) if n is not fn}
    return ids


def _allowed(src_layer: str, dst_layer: str) -> bool:
    if dst_layer == "__init__" or src_layer.split(".")[0] == dst_layer.split(".")[0]:
        return True  # one package (simulation.results is a layer only for the report)
    rule = ALLOWED.get(src_layer.split(".")[0])
    if rule is None:
        return False
    if "*" in rule or dst_layer in rule:
        return True
    return dst_layer in PUBLIC and "simulation" in rule


def check_package(root: Path) -> tuple[list[str], dict[str, set[str]]]:
    """(violations, module graph) of the package at ``root``."""
    problems: list[str] = []
    graph: dict[str, set[str]] = {}
    for path in sorted(root.rglob("*.py")):
        module = module_name(path, root)
        tree = ast.parse(path.read_text(), str(path))
        in_function = _inside_function(tree)
        src = layer_of(module)
        if src.split(".")[0] not in ALLOWED:
            problems.append(f"{module}: layer {src!r} is not in the README's Layout")
        graph.setdefault(module, set())
        for target, node in _imports(tree, module, path.name == "__init__.py", root):
            where = f"{path.relative_to(root.parent)}:{node.lineno}"
            # the cli package (bopreport.cli and every module under it) imports lazily,
            # and so does the entry point (it guards the CLI's import against Ctrl-C)
            if id(node) in in_function and src not in LAZY_AND_PRINTING:
                problems.append(f"{where}: import of {target} inside a function")
            dst = layer_of(target)
            if not _allowed(src, dst):
                problems.append(f"{where}: {src} may not import {dst} ({target})")
            graph[module].add(target)
    return problems, graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle among the package's modules, or None (iterative DFS)."""
    nodes = set(graph)

    def resolve(name: str) -> str | None:
        # "from bopreport.x import y" may name a function y; fall back to the module
        return name if name in nodes else (name.rsplit(".", 1)[0] if "." in name else None)

    state: dict[str, int] = {}
    for start in sorted(nodes):
        if state.get(start):
            continue
        stack = [(start, iter(sorted(graph[start])))]
        path = [start]
        state[start] = 1
        while stack:
            node, children = stack[-1]
            for child in children:
                child = resolve(child)
                if child is None or child not in nodes or child == node:
                    continue
                if state.get(child) == 1:
                    return [*path[path.index(child) :], child]
                if not state.get(child):
                    state[child] = 1
                    path.append(child)
                    stack.append((child, iter(sorted(graph[child]))))
                    break
            else:
                state[node] = 2
                stack.pop()
                path.pop()
    return None


def test_dependency_rules_hold() -> None:
    problems, _ = check_package(PACKAGE)
    assert not problems, "\n".join(problems)


def test_no_import_cycle() -> None:
    _, graph = check_package(PACKAGE)
    cycle = find_cycle(graph)
    assert cycle is None, " -> ".join(cycle or [])


# ------------------------------------------------------------ the checker catches faults


def _fake_package(tmp_path: Path, files: dict[str, str]) -> Path:
    root = tmp_path / "bopreport"
    for name, text in {"__init__.py": "", **files}.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return root


@pytest.mark.parametrize(
    ("files", "expected"),
    [
        (
            {
                "hydraulics/__init__.py": "",
                "hydraulics/f.py": "from bopreport.parameters import X\n",
            },
            "hydraulics may not import parameters",
        ),
        (
            {"report/__init__.py": "from bopreport.workbook.validate import load\n"},
            "report may not import workbook",
        ),
        (
            {
                "simulation/__init__.py": "",
                "simulation/model.py": "def f():\n    import bopreport.constants\n",
            },
            "inside a function",
        ),
        ({"gadgets.py": "x = 1\n"}, "layer 'gadgets' is not in the README's Layout"),
    ],
)
def test_checker_reports_a_forbidden_import(tmp_path: Path, files: dict, expected: str) -> None:
    problems, _ = check_package(_fake_package(tmp_path, files))
    assert any(expected in p for p in problems), problems


def test_checker_finds_a_cycle(tmp_path: Path) -> None:
    root = _fake_package(
        tmp_path,
        {
            # within one layer every import is allowed, so only the cycle check sees it
            "compliance/__init__.py": "",
            "compliance/a.py": "from bopreport.compliance.b import T\n",
            "compliance/b.py": "from bopreport.compliance.a import U\n",
        },
    )
    problems, graph = check_package(root)
    assert not problems
    assert find_cycle(graph) is not None


# ------------------------------------------------- the cli package (split from cli.py)


def printing_outside_cli(root: Path) -> list[str]:
    """Where a module outside the cli package prints: a print() call, an import of click
    or rich, or a use of sys.stdout / sys.stderr (the README's Layout: the CLI is the only
    part that prints; the library returns what it found)."""
    problems = []
    for path in sorted(root.rglob("*.py")):
        if layer_of(module_name(path, root)) in LAZY_AND_PRINTING:
            continue
        where = path.relative_to(root.parent)
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "print":
                problems.append(f"{where}:{node.lineno}: print()")
            elif isinstance(node, ast.Import | ast.ImportFrom):
                names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
                names += [node.module or ""] if isinstance(node, ast.ImportFrom) else []
                for name in names:
                    if name.split(".")[0] in ("click", "rich"):
                        problems.append(f"{where}:{node.lineno}: imports {name}")
            elif (
                isinstance(node, ast.Attribute)
                and node.attr in ("stdout", "stderr")
                and getattr(node.value, "id", None) == "sys"
            ):
                problems.append(f"{where}:{node.lineno}: sys.{node.attr}")
    return problems


def test_only_the_cli_package_prints() -> None:
    problems = printing_outside_cli(PACKAGE)
    assert not problems, "\n".join(problems)


def test_the_cli_package_is_a_package_of_several_modules() -> None:
    """The exemptions below are meant for bopreport/cli/ as a whole; if it became one
    module again, or moved, the checks would silently exempt nothing or the wrong file."""
    modules = sorted(p.name for p in (PACKAGE / "cli").glob("*.py"))
    assert "__init__.py" in modules and len(modules) > 2, modules
    assert not (PACKAGE / "cli.py").exists()


def test_the_exemptions_cover_every_cli_module_and_nothing_else(tmp_path: Path) -> None:
    lazy = "def f():\n    import bopreport.constants\n    print('x')\n"
    root = _fake_package(
        tmp_path,
        {
            "cli/__init__.py": lazy,
            "cli/console.py": lazy,
            "cli_extra.py": lazy,  # a sibling module named like it is no part of it
            "outputs.py": "import click\nimport sys\nsys.stderr.write('x')\n",
        },
    )
    problems, _ = check_package(root)
    assert not any("bopreport/cli/" in p for p in problems), problems
    assert any(p.startswith("bopreport/cli_extra.py") for p in problems), problems
    printing = printing_outside_cli(root)
    assert not any("bopreport/cli/" in p for p in printing), printing
    assert any("cli_extra.py" in p and "print()" in p for p in printing), printing
    assert any("outputs.py" in p and "imports click" in p for p in printing), printing
    assert any("outputs.py" in p and "sys.stderr" in p for p in printing), printing

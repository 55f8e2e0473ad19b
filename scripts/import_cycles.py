#!/usr/bin/env python3
"""The import graph of the Python package (python/pddo), read with ast, and its rules:

1. no circle: no module imports, directly or through others, one that imports it back;
2. nothing outside ``pddo.checks`` imports ``pddo.checks`` (the checks sit on top of the models,
   writers and bindings, never under them);
3. ``pddo.checks.report`` is imported by modules of ``pddo.checks`` only, and imports none of
   them.

Every ``import`` / ``from ... import`` counts, also those inside functions (the lazy imports of
the checks are circles all the same once both modules have run). Imports under
``if TYPE_CHECKING:`` are not executed: they are reported apart, as typing-only circles, and fail
the check only with ``--typing``. A relative import resolves as Python does (``from . import x``
is the module ``x`` where there is one, else the package); importing ``a.b.c`` also runs
``a.b``'s ``__init__``, so it counts as importing every package above it that the importer is
not itself inside. The native module ``pddo._pddo`` (python/src) is a leaf.

    python3 scripts/import_cycles.py [--typing] [--graph] [PACKAGE_DIR]

prints the circles and rule breaks (exit status 1) or a one-line summary (exit status 0);
``--graph`` also prints every edge. PACKAGE_DIR defaults to python/pddo of this repository.
"""

from __future__ import annotations

import argparse
import ast
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def module_names(root: Path) -> dict[str, Path]:
    """{dotted name: file} of every .py file under the package directory ``root``."""
    names = {}
    for path in sorted(root.rglob("*.py")):
        parts = [root.name, *path.relative_to(root).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts.pop()
        names[".".join(parts)] = path
    return names


def is_package(name: str, names: dict[str, Path]) -> bool:
    return names[name].name == "__init__.py"


def under_type_checking(tree: ast.Module) -> set[int]:
    """ids of the import nodes inside ``if TYPE_CHECKING:`` blocks."""
    hidden = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If):
            test = node.test
            name = test.id if isinstance(test, ast.Name) else test.attr if isinstance(test, ast.Attribute) else None
            if name == "TYPE_CHECKING":
                for inner in node.body:
                    for sub in ast.walk(inner):
                        if isinstance(sub, (ast.Import, ast.ImportFrom)):
                            hidden.add(id(sub))
    return hidden


def targets(node: ast.AST, importer: str, names: dict[str, Path], top: str) -> list[str]:
    """The modules of the package an import node runs (leaving out those outside it)."""
    found = []
    if isinstance(node, ast.Import):
        found = [alias.name for alias in node.names]
    elif isinstance(node, ast.ImportFrom):
        if node.level:
            package = importer if is_package(importer, names) else importer.rpartition(".")[0]
            for _ in range(node.level - 1):
                package = package.rpartition(".")[0]
            base = f"{package}.{node.module}" if node.module else package
        else:
            base = node.module or ""
        found = [base]
        for alias in node.names:
            if f"{base}.{alias.name}" in names or f"{base}.{alias.name}" == f"{top}._pddo":
                found.append(f"{base}.{alias.name}")
    out = []
    for target in found:
        if target != top and not target.startswith(top + "."):
            continue
        parts = target.split(".")
        for i in range(1, len(parts) + 1):
            ancestor = ".".join(parts[:i])
            # a package above the importer has run before it; the importer itself is no edge
            if ancestor == importer or importer.startswith(ancestor + "."):
                continue
            if ancestor in names or ancestor == f"{top}._pddo":
                out.append(ancestor)
    return out


def graph(root: Path) -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    """({module: modules it imports at run time}, {module: modules it imports for typing only})."""
    names = module_names(root)
    top = root.name
    runtime = {name: set() for name in names}
    typing = {name: set() for name in names}
    runtime[f"{top}._pddo"] = set()
    typing[f"{top}._pddo"] = set()
    for name, path in names.items():
        tree = ast.parse(path.read_text(), filename=str(path))
        hidden = under_type_checking(tree)
        for node in ast.walk(tree):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                edges = typing if id(node) in hidden else runtime
                edges[name].update(t for t in targets(node, name, names, top) if t != name)
    return runtime, typing


def circles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan), each sorted."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges.get(v, ())):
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
                out.append(sorted(component))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return sorted(out)


def rule_breaks(edges: dict[str, set[str]], top: str) -> list[str]:
    checks, report = f"{top}.checks", f"{top}.checks.report"

    def inside(name: str) -> bool:
        return name == checks or name.startswith(checks + ".")

    out = []
    for importer, imported in sorted(edges.items()):
        for target in sorted(imported):
            if inside(target) and not inside(importer):
                out.append(f"{importer} imports {target}: only pddo.checks may import the checks")
            if target == report and not importer.startswith(checks + "."):
                out.append(f"{importer} imports {report}: the report is for the checks only")
            if importer == report and inside(target):
                out.append(f"{report} imports {target}: the shared report imports no check")
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="scripts/import_cycles.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("package", nargs="?", type=Path, default=REPO / "python/pddo")
    parser.add_argument("--typing", action="store_true", help="typing-only circles fail the check too")
    parser.add_argument("--graph", action="store_true", help="print every edge")
    args = parser.parse_args(argv)
    root = args.package.resolve()
    runtime, typing = graph(root)
    both = {k: runtime[k] | typing[k] for k in runtime}
    if args.graph:
        for importer in sorted(runtime):
            for target in sorted(both[importer]):
                note = "" if target in runtime[importer] else "  (typing only)"
                print(f"{importer} -> {target}{note}")
    failures = [f"circle: {' <-> '.join(c)}" for c in circles(runtime)]
    failures += rule_breaks(both, root.name)
    typing_only = [c for c in circles(both) if c not in circles(runtime)]
    for c in typing_only:
        line = f"typing-only circle (if TYPE_CHECKING imports): {' <-> '.join(c)}"
        (failures.append(line) if args.typing else print(f"note: {line}", file=sys.stderr))
    for line in failures:
        print(line, file=sys.stderr)
    modules = len(runtime)
    count = sum(len(v) for v in runtime.values())
    if failures:
        print(f"{root}: {len(failures)} problem(s) in {modules} modules, {count} run-time imports", file=sys.stderr)
        return 1
    print(f"{root}: {modules} modules, {count} run-time imports, no circle, the checks on top")
    return 0


if __name__ == "__main__":
    sys.exit(main())

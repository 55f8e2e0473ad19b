#!/usr/bin/env python3
"""The module graph of a Rust crate (default crates/pddo/src), read from its `crate::` and
`super::` paths, and its rules:

1. no circle: no module uses, directly or through others, one that uses it back (a module and
   its own parent or child do not count);
2. with ``--layers A,B,C``: a module of a top-level layer uses only its own layer and the
   layers before it in the list.

    python3 scripts/rust_import_cycles.py [--layers scene,kernels,...] [SRC_DIR]

prints the circles and layer breaks (exit status 1) or a one-line summary (exit status 0).
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from import_cycles import circles  # noqa: E402  (the same Tarjan search as the Python check)

REPO = Path(__file__).resolve().parents[1]
PATH = r"((?:[a-z_0-9]+::)*[a-z_0-9]+)"


def module_of(root: Path, path: Path) -> tuple[str, ...]:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] in ("mod", "lib", "main"):
        parts.pop()
    return tuple(parts)


def longest_module(parts: list[str], modules: set[tuple[str, ...]]) -> tuple[str, ...] | None:
    for k in range(len(parts), 0, -1):
        if tuple(parts[:k]) in modules:
            return tuple(parts[:k])
    return None


def graph(root: Path) -> dict[tuple[str, ...], set[tuple[str, ...]]]:
    files = {module_of(root, p): p for p in sorted(root.rglob("*.rs"))}
    modules = set(files)
    edges: dict[tuple[str, ...], set[tuple[str, ...]]] = {}
    for module, path in files.items():
        text = "\n".join(line for line in path.read_text().splitlines() if not line.lstrip().startswith("//"))
        targets = set()
        for ref in re.findall(r"\bcrate::" + PATH, text):
            targets.add(longest_module(ref.split("::"), modules))
        for ref in re.findall(r"\bsuper::" + PATH, text):
            targets.add(longest_module(list(module[:-1]) + ref.split("::"), modules))
        edges[module] = {
            t
            for t in targets
            if t and t != module and t[: len(module)] != module and module[: len(t)] != t
        }
    return edges


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("src", type=Path, nargs="?", default=REPO / "crates/pddo/src")
    parser.add_argument("--layers", default="", help="top-level modules, lowest first")
    args = parser.parse_args()
    edges = graph(args.src)
    named = {"::".join(m): {"::".join(t) for t in targets} for m, targets in edges.items()}
    problems = ["circle: " + " <-> ".join(component) for component in circles(named)]
    layers = [name for name in args.layers.split(",") if name]
    rank = {name: i for i, name in enumerate(layers)}
    for module, targets in sorted(edges.items()):
        for target in sorted(targets):
            a, b = module[:1], target[:1]
            if a and b and a[0] in rank and b[0] in rank and rank[b[0]] > rank[a[0]]:
                problems.append(f"layer: {'::'.join(module)} uses {'::'.join(target)}")
    for line in problems:
        print(line)
    if problems:
        return 1
    n_edges = sum(len(t) for t in edges.values())
    print(f"{args.src}: {len(edges)} modules, {n_edges} uses, no circle, layers hold")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Module and function sizes of the streamface package, against the project's limits.

    python tools/code_sizes.py [--max-module 400] [--max-function 80]

Prints the largest modules and functions and exits 1 if any is over its limit.
A function's size is its lines from `def` to its last line, docstring included.
"""
from __future__ import annotations

import argparse
import ast
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "streamface"


def module_sizes(root: Path = PACKAGE) -> dict[str, int]:
    """Lines per module, {path relative to the package's parent: lines}."""
    return {str(p.relative_to(root.parent)): len(p.read_text().splitlines()) for p in sorted(root.rglob("*.py"))}


def function_sizes(root: Path = PACKAGE) -> dict[str, int]:
    """Lines per function or method, {"module.py:qualified.name": lines}."""
    out = {}
    for p in sorted(root.rglob("*.py")):
        tree = ast.parse(p.read_text())
        rel = str(p.relative_to(root.parent))

        def visit(node, prefix=""):
            for child in ast.iter_child_nodes(node):
                if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    name = prefix + child.name
                    out[f"{rel}:{name}"] = child.end_lineno - child.lineno + 1
                    visit(child, name + ".")
                elif isinstance(child, ast.ClassDef):
                    visit(child, prefix + child.name + ".")
        visit(tree)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max-module", type=int, default=400)
    ap.add_argument("--max-function", type=int, default=80)
    ap.add_argument("--top", type=int, default=5)
    a = ap.parse_args(argv)
    bad = 0
    for title, sizes, limit in (("modules", module_sizes(), a.max_module),
                                ("functions", function_sizes(), a.max_function)):
        ranked = sorted(sizes.items(), key=lambda kv: -kv[1])
        over = [kv for kv in ranked if kv[1] > limit]
        bad += len(over)
        print(f"largest {title} (limit {limit} lines):")
        for name, n in ranked[:max(a.top, len(over))]:
            print(f"  {n:5d}  {name}" + ("   OVER" if n > limit else ""))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

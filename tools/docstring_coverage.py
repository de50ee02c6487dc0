"""How much of streamface's public API has a docstring, and how much of it NumPy style.

    python tools/docstring_coverage.py [--list] [--min 95]

Public: classes, functions and methods whose names (and their class's) do not start
with "_", in modules whose names do not start with "_" (the numba `_kernels` and the
test oracles `_reference` are internal). Methods include properties, not dunders.
NumPy style: a docstring with a "Parameters" or "Returns" section (counted among the
documented callables that take arguments or return something). Exits 1 below --min.
"""
from __future__ import annotations

import argparse
import ast
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "streamface"
SECTIONS = ("Parameters\n", "Returns\n", "Yields\n", "Attributes\n")


def public_api(root: Path = PACKAGE):
    """Yield (name, node) for every public class, function and method of the package."""
    for path in sorted(root.rglob("*.py")):
        if path.stem.startswith("_") and path.stem != "__init__":
            continue
        module = ".".join(path.relative_to(root.parent).with_suffix("").parts)
        tree = ast.parse(path.read_text())
        for node in tree.body:
            if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and not node.name.startswith("_"):
                yield f"{module}.{node.name}", node
                if isinstance(node, ast.ClassDef):
                    for item in node.body:
                        if isinstance(item, ast.FunctionDef) and not item.name.startswith("_"):
                            yield f"{module}.{node.name}.{item.name}", item


def numpy_style(node) -> bool:
    """Whether the docstring has a NumPy-style section (Parameters, Returns, ...)."""
    doc = ast.get_docstring(node) or ""
    return any(s in doc for s in SECTIONS)


def takes_or_gives(node) -> bool:
    """A class or a function with arguments (besides self) or a return annotation other than None."""
    if isinstance(node, ast.ClassDef):
        return True
    args = [a.arg for a in node.args.args + node.args.kwonlyargs if a.arg not in ("self", "cls")]
    returns = node.returns is not None and not (isinstance(node.returns, ast.Constant) and node.returns.value is None)
    return bool(args) or returns


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--list", action="store_true", help="list the undocumented ones")
    ap.add_argument("--min", type=float, default=0.0, help="fail below this percentage documented")
    a = ap.parse_args(argv)
    api = list(public_api())
    missing = [name for name, node in api if not ast.get_docstring(node)]
    documented = len(api) - len(missing)
    styled = [name for name, node in api if ast.get_docstring(node) and takes_or_gives(node) and numpy_style(node)]
    eligible = [name for name, node in api if ast.get_docstring(node) and takes_or_gives(node)]
    pct = 100.0 * documented / max(len(api), 1)
    print(f"public classes and functions: {len(api)}, documented {documented} ({pct:.1f}%); "
          f"NumPy sections in {len(styled)} of the {len(eligible)} documented ones with parameters or results")
    if a.list:
        for name in missing:
            print("  undocumented:", name)
    return 1 if pct < a.min else 0


if __name__ == "__main__":
    sys.exit(main())

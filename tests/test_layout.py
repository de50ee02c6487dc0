"""The package layout's rules: commands sit on top, and only the CLI imports them."""
import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "streamface"


def imported_modules(path: Path) -> set[str]:
    """Every `streamface...` module a file imports, at the top or inside functions."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module)
            out.update(f"{node.module}.{a.name}" for a in node.names)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return {m for m in out if m.startswith("streamface")}


def test_only_the_cli_imports_commands_and_commands_do_not_import_each_other():
    offenders = []
    for path in PACKAGE.rglob("*.py"):
        rel = path.relative_to(PACKAGE.parent).with_suffix("")
        me = ".".join(rel.parts)
        for m in imported_modules(path):
            if not m.startswith("streamface.commands.") or m == me:
                continue
            if me != "streamface.cli":
                offenders.append(f"{me} imports {m}")
    assert offenders == []
    # the rule has something to check: the CLI does import every command module
    commands = {p.stem for p in (PACKAGE / "commands").glob("*.py") if p.stem != "__init__"}
    cli = {m.split(".")[2] for m in imported_modules(PACKAGE / "cli.py") if m.startswith("streamface.commands.")}
    assert commands == cli and len(commands) >= 8


def test_no_command_modules_left_at_the_top_level():
    assert not list(PACKAGE.glob("*_cmd.py"))


def test_no_library_module_imports_a_test_oracle():
    offenders = [f"{p.relative_to(PACKAGE)} imports {m}" for p in PACKAGE.rglob("*.py") if p.stem != "_reference"
                 for m in imported_modules(p) if m.endswith("._reference") or m.endswith("import _reference")
                 or m.split(".")[-1] == "_reference"]
    assert offenders == []


def test_the_runtime_loads_no_oracle():
    import subprocess
    import sys
    code = ("import sys; from streamface.model.face import load_generic; load_generic('overlap'); "
            "import streamface.pipeline.loop, streamface.render.target_renderer, streamface.target; "
            "print(sorted(m for m in sys.modules if m.endswith('_reference')))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "[]"


def test_at_least_95_percent_of_the_public_api_is_documented():
    import runpy
    tool = runpy.run_path(str(PACKAGE.parent / "tools" / "docstring_coverage.py"), run_name="docstring_coverage")
    api = list(tool["public_api"]())
    documented = sum(1 for _, node in api if ast.get_docstring(node))
    assert len(api) > 150 and documented >= 0.95 * len(api)


def test_no_module_over_400_lines_and_no_function_over_80():
    import runpy
    tool = runpy.run_path(str(PACKAGE.parent / "tools" / "code_sizes.py"), run_name="code_sizes")
    over = [m for m, n in tool["module_sizes"]().items() if n > 400]
    over += [f for f, n in tool["function_sizes"]().items() if n > 80]
    assert over == []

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

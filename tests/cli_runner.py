"""Running the `streamface` command line from tests, in a fresh interpreter."""
import subprocess
import sys


def cli_argv(*args) -> list[str]:
    """The argv of `python -m streamface ARGS` with this interpreter (for Popen)."""
    return [sys.executable, "-m", "streamface", *map(str, args)]


def run_cli(*args, timeout: float = 600, **kw) -> subprocess.CompletedProcess:
    """Run `python -m streamface ARGS` to its end; text stdout/stderr captured.

    Extra keywords (cwd, env) go to subprocess.run.
    """
    return subprocess.run(cli_argv(*args), capture_output=True, text=True, timeout=timeout, **kw)

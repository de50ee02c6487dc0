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


def synth_actor(folder, seq, size: int = 384):
    """A synthetic actor: the parameter rows `seq` (one a frame, 25 fps) rendered on the
    shaded generic model by `streamface synth` into folder/actor.mp4; returns its path."""
    from streamface.io.params_csv import ParamsCsvWriter

    params = folder / "p.csv"
    with ParamsCsvWriter(params) as w:
        for i, p in enumerate(seq):
            w.write(i, i / 25, True, p)
    video = folder / "actor.mp4"
    res = run_cli("synth", str(params), "--out", str(video), "--size", str(size))
    assert res.returncode == 0, res.stderr
    return video

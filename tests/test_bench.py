import json

import pytest

from streamface import expressions as E
from streamface import params as P
from streamface.io.params_csv import ParamsCsvWriter
from cli_runner import run_cli

STAGE_KEYS = {"p50_ms", "p95_ms", "p99_ms", "max_ms", "mean_ms", "count"}


@pytest.fixture(scope="module")
def clip(tmp_path_factory):
    d = tmp_path_factory.mktemp("bench")
    params = d / "p.csv"
    with ParamsCsvWriter(params) as w:
        for i in range(90):
            w.write(i, i / 25, True, E.interpolate(P.zeros(), E.preset("surprise"), (i % 30) / 30))
    video = d / "actor.mp4"
    assert run_cli("synth", str(params), "--out", str(video), "--size", "320").returncode == 0
    return video


def test_bench_json_is_complete_for_both_configurations(tmp_path, clip):
    out = tmp_path / "b.json"
    res = run_cli("bench", str(clip), "--frames", "50", "--warmup", "20", "--json", str(out), "--compare", "solver=thesis")
    assert res.returncode == 0, res.stderr
    assert "end_to_end" in res.stdout and "throughput" in res.stdout
    r = json.loads(out.read_text())
    for stage in ("decode", "extract", "fit", "solve", "smooth", "deform", "render", "readback", "encode", "end_to_end"):
        assert set(r["stages"][stage]) == STAGE_KEYS, stage
        assert r["stages"][stage]["count"] == 50
    for stage, s in r["stages"].items():
        assert 0 <= s["p50_ms"] <= s["p95_ms"] <= s["p99_ms"] <= s["max_ms"], stage
    # start-up is reported apart from the per-frame figures
    assert {"import_ms", "model_load_ms", "numba_cache", "time_to_first_output_ms"} <= set(r["startup"])
    assert r["machine"]["cores"] >= 1 and r["machine"]["opengl"]
    assert r["versions"]["numba"] and r["throughput_fps"] > 0
    assert r["compare"]["config"] == "solver=thesis"
    assert all(r["compare"]["stages"][k]["count"] == 50 for k in r["stages"])
    assert set(r["compare"]["ratio_p50"]) <= set(r["stages"]) and "solve" in r["compare"]["ratio_p50"]
    # (how decode, push and sink add up to end_to_end: test_loop.py, on a fake clock)


def test_realtime_bench_reports_latency_and_dropped_frames(tmp_path, clip):
    out = tmp_path / "slow.json"
    # a 3.6 s clip paced in real time: even on a loaded machine more than 2 frames get through
    res = run_cli("bench", str(clip), "--frames", "20", "--warmup", "2", "--realtime", "--sink-delay-ms", "60",
                  "--json", str(out))
    assert res.returncode == 0, res.stderr
    r = json.loads(out.read_text())
    lat = r["latency"]
    assert 0 < lat["p50_ms"] <= lat["p99_ms"] <= lat["max_ms"]
    assert isinstance(lat["dropped"], int) and lat["dropped"] >= 0
    # (that a slow consumer gets the newest frame and the rest are dropped: test_loop.py)


def test_bench_bad_arguments(tmp_path, clip):
    res = run_cli("bench", str(clip), "--compare", "solver=fast")
    assert res.returncode == 2 and "--compare takes" in res.stderr
    res = run_cli("bench", str(clip), "--frames", "500", "--warmup", "20")
    assert res.returncode == 0                               # a short clip measures what it has ...
    assert "ran out after 70 measured frames of the 500" in res.stderr, res.stderr     # ... and says so
    res = run_cli("bench", str(clip), "--frames", "10", "--warmup", "200")
    assert res.returncode == 2 and "warm-up" in res.stderr


def test_compare_takes_the_zone_variant():
    from streamface.commands.bench import parse_compare
    from streamface.errors import StreamfaceError
    assert parse_compare("zones=overlap") == ("zones", "overlap")
    with pytest.raises(StreamfaceError, match="zones=shared\\|exclusive\\|overlap"):
        parse_compare("zones=sideways")


def test_bench_json_into_a_missing_folder_is_refused_before_the_run(tmp_path, clip):
    res = run_cli("bench", str(clip), "--frames", "10", "--json", str(tmp_path / "nodir" / "b.json"))
    assert res.returncode == 2 and "Traceback" not in res.stderr
    assert "folder" in res.stderr and "does not exist" in res.stderr and "extract" not in res.stdout
    res = run_cli("bench", str(clip), "--frames", "10", "--json", str(tmp_path))
    assert res.returncode == 2 and "is a folder" in res.stderr


class _CtrlCAfter:
    """StopOnSigint stand-in: Ctrl-C "pressed" once the loop has asked `reads` times."""
    reads = 45

    def __init__(self):
        self.n = 0

    @property
    def requested(self):
        self.n += 1
        return self.n > self.reads

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return None


def test_bench_interrupted_reports_the_frames_measured_and_exits_130(tmp_path, clip, monkeypatch, capsys):
    import streamface.pipeline.loop as loop
    from streamface.cli import main

    monkeypatch.setattr(loop, "StopOnSigint", _CtrlCAfter)
    out = tmp_path / "b.json"
    assert main(["bench", str(clip), "--frames", "80", "--warmup", "20", "--json", str(out)]) == 130
    err = capsys.readouterr().err
    assert "interrupted after 25 measured frames" in err and "ran out" not in err
    report = json.loads(out.read_text())
    assert report["interrupted"] and report["frames"] == 25
    _CtrlCAfter.reads = 10                                   # within the warm-up: nothing measured
    try:
        assert main(["bench", str(clip), "--frames", "80", "--warmup", "20"]) == 130
    finally:
        _CtrlCAfter.reads = 45
    assert "streamface: interrupted" in capsys.readouterr().err

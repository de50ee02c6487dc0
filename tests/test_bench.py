import json
import subprocess
import sys

import pytest

from streamface import expressions as E
from streamface import params as P
from streamface.io.params_csv import ParamsCsvWriter

STAGE_KEYS = {"p50_ms", "p95_ms", "p99_ms", "max_ms", "mean_ms", "count"}


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "streamface", *args], capture_output=True, text=True, timeout=600)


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


def test_bench_json_is_complete_and_the_stages_add_up(tmp_path, clip):
    out = tmp_path / "b.json"
    res = run_cli("bench", str(clip), "--frames", "50", "--warmup", "20", "--json", str(out), "--compare", "solver=thesis")
    assert res.returncode == 0, res.stderr
    assert "end_to_end" in res.stdout and "throughput" in res.stdout
    r = json.loads(out.read_text())
    for stage in ("decode", "extract", "fit", "solve", "smooth", "deform", "render", "readback", "encode", "end_to_end"):
        assert set(r["stages"][stage]) == STAGE_KEYS, stage
        assert r["stages"][stage]["count"] == 50
    parts = sum(s["mean_ms"] for k, s in r["stages"].items() if k not in ("end_to_end", "acquire"))
    assert abs(parts - r["stages"]["end_to_end"]["mean_ms"]) < 0.1 * r["stages"]["end_to_end"]["mean_ms"]
    # start-up is reported apart from the per-frame figures
    assert {"import_ms", "model_load_ms", "numba_cache", "time_to_first_output_ms"} <= set(r["startup"])
    assert r["machine"]["cores"] >= 1 and r["machine"]["opengl"]
    assert r["versions"]["numba"] and r["throughput_fps"] > 0
    assert r["compare"]["ratio_p50"]["solve"] < 1.0          # the thesis solver is the cheaper one


def test_dropped_frames_are_counted_under_a_slow_sink(tmp_path, clip):
    out = tmp_path / "slow.json"
    res = run_cli("bench", str(clip), "--frames", "20", "--warmup", "10", "--realtime", "--sink-delay-ms", "90",
                  "--json", str(out))
    assert res.returncode == 0, res.stderr
    r = json.loads(out.read_text())
    assert r["latency"]["dropped"] > 10                      # 25 fps in, about 10 fps out
    assert r["latency"]["p50_ms"] > 80


def test_bench_bad_arguments(tmp_path, clip):
    res = run_cli("bench", str(clip), "--compare", "solver=fast")
    assert res.returncode == 2 and "--compare takes" in res.stderr
    res = run_cli("bench", str(clip), "--frames", "500", "--warmup", "20")
    assert res.returncode == 0                               # a short clip measures what it has
    res = run_cli("bench", str(clip), "--frames", "10", "--warmup", "200")
    assert res.returncode == 2 and "warm-up" in res.stderr


def test_compare_takes_the_zone_variant():
    from streamface.commands.bench import parse_compare
    from streamface.errors import StreamfaceError
    assert parse_compare("zones=overlap") == ("zones", "overlap")
    with pytest.raises(StreamfaceError, match="zones=exclusive\\|overlap"):
        parse_compare("zones=sideways")

"""`streamface bench`: where every millisecond of a frame goes.

Runs the retargeting pipeline on SOURCE into the null sink and reports, per stage,
p50/p95/p99/max/mean (ms) and the count, the throughput, the machine and the
versions, and, apart from the per-frame figures, the start-up costs. With
`--realtime` the file is paced at its own frame rate through the live path (only
the newest frame is processed), and the capture-to-output latency and the dropped
frames are reported. `--compare KEY=VALUE` runs a second configuration in the same
process, alternating frame by frame, and gives the ratio per stage.
"""
from __future__ import annotations

import json
import os
import platform
import time
from pathlib import Path

import numpy as np

from streamface import __version__
from streamface.errors import StreamfaceError

COMPARE_KEYS = {"solver": ("lsq", "lsq-vshift", "lsq-anchored", "thesis"), "smooth": ("on", "off"), "msaa": ("0", "2", "4", "8"),
                "zones": ("shared", "exclusive", "overlap"), "lids": ("window", "blob"), "pose": ("on", "off"),
                "pose_normalise": ("3d", "2d"), "brows": ("track", "band"),
                "pose_points": ("unfiltered", "filtered"), "published": ("on",), "neutral_frame": ("head", "image"),
                "rest_gate": ("on", "off")}


def machine_info(gl_renderer: str) -> dict:
    """The CPU model, core count, OpenGL renderer and platform, as a dict of strings."""
    cpu = platform.processor() or ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "opengl": gl_renderer, "platform": platform.platform()}


def versions() -> dict:
    """The versions of streamface, Python and the libraries that set its speed."""
    import cv2
    import moderngl
    import numba

    return {"streamface": __version__, "python": platform.python_version(), "numpy": np.__version__,
            "numba": numba.__version__, "opencv": cv2.__version__, "moderngl": moderngl.__version__}


def _numba_cache_warm() -> bool:
    """Whether numba has cached kernels for streamface (else the first calls compile)."""
    root = Path(__file__).resolve().parent.parent          # the streamface package
    cache_dir = os.environ.get("NUMBA_CACHE_DIR")
    dirs = [Path(cache_dir)] if cache_dir else [root / sub / "__pycache__" for sub in ("model", "vision", "solve")]
    return any(any(d.rglob("*.nbi")) for d in dirs if d.exists())


def parse_compare(text: str) -> tuple[str, str]:
    """A --compare KEY=VALUE as (key, value); a `StreamfaceError` naming the options otherwise."""
    key, _, value = text.partition("=")
    if key not in COMPARE_KEYS or value not in COMPARE_KEYS[key]:
        options = "; ".join(f"{k}={'|'.join(v)}" for k, v in COMPARE_KEYS.items())
        raise StreamfaceError(f"--compare takes one of {options}, got {text!r}")
    return key, value


def run_bench(source: str, target_photo: Path | None = None, frames: int = 300, warmup: int = 30,
              json_out: Path | None = None, realtime: bool = False, compare: str | None = None,
              sink_delay_ms: float = 0.0, size=(512, 512), msaa: int = 0, solver: str = "lsq", pose: bool = True,
              pose_normalise: str = "3d", read_ahead: int | None = None, pose_points: str = "unfiltered",
              neutral_frame: str = "head", rest_gate: bool = False) -> dict:
    """Run the pipeline on a source into a null sink and measure every stage.

    Parameters
    ----------
    source : str
        A video file, folder, image or camera index.
    target_photo : Path or None
        The target's photo (None: the generic model).
    frames, warmup : int
        Frames measured, after `warmup` frames run and not measured.
    json_out : Path or None
        Also write the report as JSON.
    realtime : bool
        Pace the file at its frame rate through the newest-frame grabber and report
        the capture-to-output latency and the dropped frames.
    compare : str or None
        A second configuration ("solver=thesis", ...; see `COMPARE_KEYS`), run on
        the same frames, alternating which goes first.
    sink_delay_ms : float
        A deliberately slow sink (tests of the live path).
    size : (int, int)
        Output frame size.
    msaa : int
        Multisampling of the render.
    solver : str
        One of solve.solvers.METHODS ("lsq", "lsq-vshift", "lsq-anchored", "thesis").
    pose : bool
        Render the target with the source's head pose (False: its head stays still).
    pose_normalise, pose_points, neutral_frame : str; rest_gate : bool
        "3d" or "2d" (thesis §4.3), see `FrameSolver`; the others see `Retargeter`.
    read_ahead : int or None
        Frames decoded ahead in a thread, as `io.decode_gate` lets it (0: in the loop; None: `READ_AHEAD`).

    Returns
    -------
    dict
        source, frames, warmup, realtime, machine, versions, startup (ms figures),
        stages ({stage: {p50_ms, p95_ms, p99_ms, max_ms, mean_ms, count}}),
        throughput_fps, interrupted (Ctrl-C ended the run: the figures are over the frames
        before it), and latency / compare when asked for.
    """
    check_json_out(json_out)
    t_start = time.perf_counter()
    defaults = {"pose": "on" if pose else "off", "pose_normalise": pose_normalise, "pose_points": pose_points,
                "neutral_frame": neutral_frame, "rest_gate": "on" if rest_gate else "off"}
    startup, warm, configs = _set_up(target_photo, compare, size, msaa, solver, warmup, realtime, defaults)
    from streamface.io.live import LatestFrameSource
    from streamface.io.sources import open_source
    from streamface.pipeline.loop import READ_AHEAD, Lane, file_arrivals, live_arrivals, run_loop
    from streamface.render.context import renderer_string

    gl = renderer_string(configs["A"].renderer.renderer.ctx)

    def slow_sink(results, arrival) -> None:
        if sink_delay_ms:
            time.sleep(sink_delay_ms / 1000)             # a deliberately slow sink

    with open_source(source) as src:
        live = LatestFrameSource(src, pace=True) if realtime else None
        arrivals = live_arrivals(live) if live is not None else \
            file_arrivals(src, ahead=READ_AHEAD if read_ahead is None else read_ahead)
        loop = run_loop(arrivals, [Lane(rt, slow_sink) for rt in configs.values()],
                        max_frames=warmup + frames, warmup_frames=warmup)
    _check_measured(loop, warmup, source, realtime)
    _first_frames(startup, warm, loop, t_start)
    report = {"source": str(source), "frames": loop.frames - warmup, "warmup": warmup, "realtime": realtime,
              "interrupted": loop.interrupted, "machine": machine_info(gl), "versions": versions(),
              "startup": startup, "stages": configs["A"].timings.summary()}
    _add_rates(report, loop.latencies_s, live.dropped if live is not None else None)
    if "B" in configs:
        _add_comparison(report, compare, configs["B"].timings.summary())
    if json_out is not None:
        _write_json(json_out, report)
    return report


def _check_measured(loop, warmup: int, source, realtime: bool) -> None:
    """KeyboardInterrupt if Ctrl-C came before any frame was measured; StreamfaceError if the
    source ran out (or, paced, dropped all) before the warm-up was over."""
    if loop.interrupted and loop.frames <= warmup:
        raise KeyboardInterrupt                          # ("interrupted", 130)
    if loop.frames <= warmup:
        got = f"delivered {loop.frames} frames in real time (the others were dropped)" if realtime \
            else f"has {loop.frames} frames"
        raise StreamfaceError(f"{source} {got}, not more than the {warmup} warm-up frames")


def _write_json(json_out: Path, report: dict) -> None:
    """The report as JSON at `json_out` (StreamfaceError if it cannot be written)."""
    try:
        Path(json_out).write_text(json.dumps(report, indent=2))
    except OSError as e:
        raise StreamfaceError(f"cannot write {json_out}: {e.strerror or e}") from None


def check_json_out(json_out: Path | None) -> None:
    """StreamfaceError before the run if the report could not be written at `json_out`."""
    if json_out is None:
        return
    path = Path(json_out)
    if path.is_dir():
        raise StreamfaceError(f"cannot write {path}: it is a folder; name the report's file, e.g. {path / 'bench.json'}")
    if not path.parent.is_dir():
        raise StreamfaceError(f"cannot write {path}: folder {path.parent} does not exist")


def _set_up(target_photo, compare, size, msaa, solver, warmup, realtime, defaults):
    """The retargeters of configuration A (and B with --compare), with the start-up
    costs timed apart: (startup {name: ms}, numba cache warm?, {"A": Retargeter, ...}).
    defaults: of the keys a --compare may change where the command's options set them."""
    startup = {}
    t = time.perf_counter()
    from streamface.model.face import load_generic
    from streamface.pipeline.retargeter import Retargeter, Smoothing
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target
    from streamface.vision.extract import Extractor
    startup["import_ms"] = 1000 * (time.perf_counter() - t)

    warm = _numba_cache_warm()
    t = time.perf_counter()
    load_generic()
    startup["model_load_ms"] = 1000 * (time.perf_counter() - t)
    t = time.perf_counter()
    target = load_target(target_photo) if target_photo else None
    startup["target_ms"] = 1000 * (time.perf_counter() - t)

    def configure(overrides: dict):
        s = overrides.get("smooth", "on")
        if overrides.get("published") == "on":
            return _published_config(target_photo, size, msaa, warmup, realtime)
        overrides = {**defaults, **overrides}
        zones = overrides.get("zones", "shared")
        tgt = target if zones == "shared" or target_photo is None else load_target(target_photo, zones)
        renderer = TargetRenderer(size, tgt, samples=int(overrides.get("msaa", msaa)), zones=zones)
        rt = Retargeter(renderer, overrides.get("solver", solver), Smoothing() if s == "on" else
                        Smoothing(None, None, None), calibration_frames=max(1, warmup // 2), live=realtime,
                        pose=overrides["pose"] == "on", pose_normalise=overrides["pose_normalise"],
                        pose_points=overrides["pose_points"], neutral_frame=overrides["neutral_frame"],
                        rest_gate=overrides["rest_gate"] == "on")
        if "lids" in overrides or "brows" in overrides:   # the eyes' own windows or the patch finder's
            rt.extractor = Extractor(lids=overrides.get("lids", "window"),          # lids; the tracked
                                     brows=overrides.get("brows", "track"))         # brows or the band
        return rt

    t = time.perf_counter()
    configs = {"A": configure({})}
    if compare:
        key, value = parse_compare(compare)
        configs["B"] = configure({key: value})
    startup["pipeline_setup_ms"] = 1000 * (time.perf_counter() - t)
    return startup, warm, configs


def _published_config(target_photo, size, msaa: int, warmup: int, realtime: bool):
    """The Retargeter of --compare published=on: the published method (`streamface.published`)."""
    from streamface import published as pub
    from streamface.pipeline.retargeter import Retargeter, Smoothing
    from streamface.render.target_renderer import TargetRenderer

    renderer = TargetRenderer(size, pub.load_published_target(target_photo), samples=msaa, **pub.renderer_options())
    return Retargeter(renderer, smoothing=Smoothing(), calibration_frames=max(1, warmup // 2), live=realtime,
                      **pub.retargeter_kwargs())


def _first_frames(startup: dict, warm: bool, loop, t_start: float) -> None:
    """Add the numba cache state, the first frame's kernels and the time to the first
    output (ms, from `t_start`, a perf_counter time) of a `LoopReport` to `startup`."""
    startup["numba_cache"] = "warm" if warm else "cold (kernels compiled on first use)"
    startup["first_frame_kernels_ms"] = None if loop.first_frame_s is None else 1000 * loop.first_frame_s
    startup["time_to_first_output_ms"] = \
        None if loop.first_output_at is None else 1000 * (loop.first_output_at - t_start)


def _add_rates(report: dict, latencies_s: list[float], dropped: int | None) -> None:
    """The throughput (1 / mean end-to-end) and, on the live path (dropped not None), the latency."""
    e2e = report["stages"].get("end_to_end")
    if e2e:
        report["throughput_fps"] = 1000.0 / e2e["mean_ms"]
    if dropped is not None:
        lat = np.array(latencies_s) * 1000 if latencies_s else np.zeros(1)
        report["latency"] = {"p50_ms": float(np.percentile(lat, 50)), "p99_ms": float(np.percentile(lat, 99)),
                             "max_ms": float(lat.max()), "dropped": dropped}


def _add_comparison(report: dict, compare: str, stages_b: dict) -> None:
    """The second configuration's stages and, per stage, its p50 over the first's."""
    report["compare"] = {"config": compare, "stages": stages_b}
    report["compare"]["ratio_p50"] = {
        k: stages_b[k]["p50_ms"] / v["p50_ms"] for k, v in report["stages"].items() if k in stages_b and v["p50_ms"] > 0}


def format_report(r: dict) -> str:
    """The report of `run_bench` as the table `streamface bench` prints."""
    lines = [f"streamface bench: {r['source']}, {r['frames']} frames after {r['warmup']} warm-up"
             + (", paced in real time" if r["realtime"] else "")]
    m, v = r["machine"], r["versions"]
    lines.append(f"machine: {m['cpu']}, {m['cores']} cores, {m['opengl']}")
    lines.append("versions: " + ", ".join(f"{k} {x}" for k, x in v.items()))
    st = r["startup"]
    lines.append(f"start-up: import {st['import_ms']:.0f} ms, model {st['model_load_ms']:.0f} ms, target "
                 f"{st['target_ms']:.0f} ms, pipeline {st['pipeline_setup_ms']:.0f} ms, first frame's kernels "
                 f"{st['first_frame_kernels_ms']:.0f} ms (numba cache {st['numba_cache']}), first output "
                 f"{st['time_to_first_output_ms']:.0f} ms")
    cmp = r.get("compare")
    hdr = f"{'stage':<12}{'p50':>8}{'p95':>8}{'p99':>8}{'max':>8}{'mean':>8}{'count':>7}"
    if cmp:
        hdr += f"   {cmp['config']} p50   ratio"
    lines += [hdr, "-" * len(hdr)]
    for name, s in r["stages"].items():
        row = (f"{name:<12}{s['p50_ms']:>8.3f}{s['p95_ms']:>8.3f}{s['p99_ms']:>8.3f}{s['max_ms']:>8.3f}"
               f"{s['mean_ms']:>8.3f}{s['count']:>7}")
        if cmp and name in cmp["stages"]:
            row += f"   {cmp['stages'][name]['p50_ms']:>10.3f}{cmp['ratio_p50'].get(name, float('nan')):>8.2f}"
        lines.append(row)
    lines.append("(ms; render = drawing commands, readback = waiting for the frame and copying it back)")
    if "throughput_fps" in r:
        lines.append(f"throughput: {r['throughput_fps']:.1f} frames per second (1 / mean end-to-end)")
    if "latency" in r:
        lat = r["latency"]
        lines.append(f"capture to output: p50 {lat['p50_ms']:.1f} ms, p99 {lat['p99_ms']:.1f} ms, "
                     f"max {lat['max_ms']:.1f} ms; {lat['dropped']} frames dropped")
    return "\n".join(lines)

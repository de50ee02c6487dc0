"""`benchmarks/fidelity.py`'s printed tables: every run's stages as r / slope per measure
with the mean r of the five the issue's target is set on, and each clip's neutral."""
from __future__ import annotations

import numpy as np

#: The columns of the printed table (measure, show the slope too).
TABLE = [("mouth_open", True), ("mouth_width", True), ("corner_lift", True), ("brow_r", True),
         ("brow_l", True), ("eye_open_r", False), ("eye_open_l", False)]
#: The five measures whose mean r the issue's target is set on.
FIVE = ("mouth_open", "mouth_width", "corner_lift", "brow_r", "brow_l")
#: The stages' rows: label, key in a run's scores ("target_scores": the observer's (c)).
STAGES = (("(a) extract", "extract"), ("(b) solve", "solve"), ("(b*) solve vs observer", "solve_vs_observer"),
          ("(c') target model", "target_model"), ("(c'*) target model vs observer", "target_model_vs_observer"),
          ("(c) target", "target_scores"))


def cells(scores: dict) -> list[str]:
    """Table cells 'r / slope' (or 'r') per TABLE column, then the mean r of FIVE."""
    row = []
    for m, with_slope in TABLE:
        s = scores.get(m, {})
        r, k = s.get("r", float("nan")), s.get("slope", float("nan"))
        row.append(f"{r:.2f} / {k:.2f}" if with_slope else f"{r:.2f}")
    rs = [scores.get(m, {}).get("r", float("nan")) for m in FIVE]
    row.append(f"{np.nanmean(rs):.2f}" if np.isfinite(rs).any() else "nan")
    return row


def print_table(results: dict) -> None:
    """Print run name -> scores (`fidelity.run_clip`'s) as two markdown tables: the stages, the neutrals."""
    head = ["run", "stage", *[m for m, _ in TABLE], "mean r (5)"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for name, res in results.items():
        for stage, key in STAGES:
            scores = res.get(key)
            if scores is None:
                continue
            if "error" in scores or "skipped" in scores:
                print(f"| {name} | {stage} | {scores.get('error') or scores.get('skipped')} |")
                continue
            print("| " + " | ".join([name, stage, *cells(scores)]) + " |")
    print()
    print("| clip | angular_depressor_l median | rest frames (reference) | read as expression (a mouth or "
          "brow channel > 0.3) | strongest such channel at rest, median | pipeline s |")
    print("|---|---|---|---|---|---|")
    seen = set()
    for res in results.values():
        if res["clip"] in seen:
            continue
        seen.add(res["clip"])
        nz = res["neutral"]
        print(f"| {res['clip']} | {nz['angular_depressor_l_median']:.2f} | {nz['rest_frames']} | "
              f"{100 * nz['rest_read_as_expression']:.1f}% | {nz['largest_at_rest_median']:.2f} | "
              f"{res['pipeline_s']:.0f} |")

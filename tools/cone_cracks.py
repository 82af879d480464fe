#!/usr/bin/env python3
"""The cracks of a ball-plane run where the paper's cone stands, by load stage.

    tools/cone_cracks.py RUN_DIR [--radius MM] [--depth MM] [--markdown]

Reads RUN_DIR/cracks.csv and RUN_DIR/summary.json of a `crushlab run` ball-plane test (the sphere centred
at the origin, the top plate moving down) and splits its element breaks into those within --radius of the
loading axis and --depth under the top plate at the moment each formed (the cone's region; default 6 and
12 mm, the experiment's 11 x 12 mm cone) and the rest of the sphere. For each load stage (the load as a
share of the peak force; after the peak) it prints the breaks, their tension share, the share of tension
breaks with a near-vertical joint normal (|n_z| > 0.5: a horizontal crack plane, axial tension), and how
much of the breaking stress came from the joint's bending: the median of sigma_bending_pa / sigma_pa and the
share of breaks whose bending part exceeds the uniform part (|sigma_b| > |sigma - sigma_b|). Needs a crack
log with the sigma_bending_pa column (written since 2026-12-18).
"""
import argparse
import csv
import json
import math
import os
import statistics
import sys

STAGES = [(0.0, 0.2), (0.2, 0.5), (0.5, 0.8), (0.8, 1.0001)]


def stage_name(lo, hi):
    return f"{lo * 100:.0f}–{min(hi, 1.0) * 100:.0f} % of the peak"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("--radius", type=float, default=6.0, help="distance from the axis [mm] (default 6)")
    ap.add_argument("--depth", type=float, default=12.0, help="depth under the top plate [mm] (default 12)")
    ap.add_argument("--markdown", action="store_true", help="a Markdown table")
    a = ap.parse_args()
    try:
        summary = json.load(open(os.path.join(a.run, "summary.json")))
        rows = list(csv.DictReader(open(os.path.join(a.run, "cracks.csv"))))
    except OSError as e:
        sys.exit(f"cone_cracks: {e}")
    if summary.get("test") != "ball_plane":
        sys.exit(f"cone_cracks: {a.run} is not a ball-plane run (test {summary.get('test')!r})")
    if rows and "sigma_bending_pa" not in rows[0]:
        sys.exit(f"cone_cracks: {a.run}/cracks.csv has no sigma_bending_pa column (written before 2026-12-18)")
    peak = summary["peak_force_n"]
    peak_step = None
    half = summary["initial_length_m"] / 2.0
    # The step of the peak: the last crack row logged at or below the peak's displacement.
    d_peak = summary["displacement_at_peak_m"]
    groups = {}
    for r in rows:
        x, y, z = float(r["x_m"]), float(r["y_m"]), float(r["z_m"])
        d = float(r["load_displacement_m"])
        in_cone = math.hypot(x, y) <= a.radius * 1e-3 and (half - d) - z <= a.depth * 1e-3
        f = float(r["load_force_n"]) / peak
        if d > d_peak:
            stage = "after the peak"
        else:
            stage = next(stage_name(lo, hi) for lo, hi in STAGES if lo <= f < hi)
        groups.setdefault((stage, in_cone), []).append(r)

    def describe(rs):
        tension = [r for r in rs if r["mode"] == "tension"]
        vertical = sum(1 for r in tension if abs(float(r["normal_z"])) > 0.5)
        ratio = [float(r["sigma_bending_pa"]) / float(r["sigma_pa"]) for r in tension if float(r["sigma_pa"]) != 0]
        dominated = sum(1 for r in tension
                        if abs(float(r["sigma_bending_pa"])) > abs(float(r["sigma_pa"]) - float(r["sigma_bending_pa"])))
        n, nt = len(rs), len(tension)
        return [f"{n:,}", f"{nt / n:.1%}" if n else "–", f"{vertical / nt:.1%}" if nt else "–",
                f"{statistics.median(ratio):.2f}" if ratio else "–", f"{dominated / nt:.1%}" if nt else "–"]

    order = [stage_name(lo, hi) for lo, hi in STAGES] + ["after the peak"]
    head = ["stage", "region", "breaks", "tension", "tension with |n_z| > 0.5", "median σ_b/σ (tension)",
            "bending > uniform (tension)"]
    table = []
    for stage in order:
        for in_cone, name in ((True, f"cone region ({a.radius:g} × {a.depth:g} mm)"), (False, "rest of the sphere")):
            rs = groups.get((stage, in_cone), [])
            if rs:
                table.append([stage, name] + describe(rs))
    print(f"{a.run}: peak {peak / 1e3:.3f} kN at {d_peak * 1e3:.3f} mm; {len(rows):,} breaks")
    if a.markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for row in table:
            print("| " + " | ".join(row) + " |")
    else:
        widths = [max(len(h), *(len(r[i]) for r in table)) for i, h in enumerate(head)]
        print("  ".join(h.ljust(w) for h, w in zip(head, widths)))
        for row in table:
            print("  ".join(c.ljust(w) for c, w in zip(row, widths)))


if __name__ == "__main__":
    main()

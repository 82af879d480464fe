#!/usr/bin/env python3
"""Prints where lab runs' wall time went (summary.json's `profile`, docs/manual.md) as Markdown: one
column per run and phase (to the peak, after it), one row per stage with its seconds and share, then the
counts. Usage:
  tools/profile_table.py RUN_DIR [RUN_DIR...] [--phases to_peak after_peak whole]"""
import argparse, json, os, sys

STAGES = ["neighbours", "time_step", "pack", "contact_forces", "joints", "joint_events", "walls", "gather",
          "integrate", "test_control", "crack_log", "history", "snapshots", "checkpoints", "unaccounted"]

def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--phases", nargs="+", default=["to_peak", "after_peak"])
    a = ap.parse_args()
    cols = []
    for run in a.runs:
        path = os.path.join(run, "summary.json")
        j = json.load(open(path))
        if "profile" not in j:
            sys.exit("%s has no profile (a run of an older crushlab, or not complete)" % path)
        for ph in a.phases:
            cols.append(("%s %s" % (j["test"], ph.replace("_", " ")), j["profile"][ph], j))
    out = ["| stage | " + " | ".join(c[0] for c in cols) + " |", "|---|" + "---|" * len(cols)]
    for st in STAGES:
        cells = []
        for _, p, _ in cols:
            s = p["seconds"].get(st, 0.0)
            cells.append("%.1f s (%.1f %%)" % (s, 100 * s / p["wall_s"]) if p["wall_s"] > 0 else "—")
        out.append("| %s | %s |" % (st.replace("_", " "), " | ".join(cells)))
    def row(name, f):
        out.append("| **%s** | %s |" % (name, " | ".join(f(p, j) for _, p, j in cols)))
    row("wall time", lambda p, j: "%.1f s" % p["wall_s"])
    row("steps", lambda p, j: "%d" % p["steps"])
    row("ball-steps/s", lambda p, j: "%.3g" % p["ball_steps_per_second"])
    row("joints per step", lambda p, j: "%.0f" % p["joints_per_step"])
    row("joint time per joint-step", lambda p, j: "%.1f ns" % (1e9 * p["seconds"]["joints"] / max(1, p["joint_steps"]["all"])))
    row("joint-steps: whole / broken-element kernel / one by one",
        lambda p, j: "%.1f / %.1f / %.2f %%" % tuple(100 * p["joint_steps"][k] / max(1, p["joint_steps"]["all"])
                                                  for k in ("intact_kernel", "unbonded_kernel", "reference")))
    row("rebuilds / deletions / cracks", lambda p, j: "%d / %d / %d" % (p["neighbour_rebuilds"], p["deletions"], p["cracks"]))
    row("threads", lambda p, j: "%d" % j["threads"])
    print("\n".join(out))

if __name__ == "__main__":
    main()

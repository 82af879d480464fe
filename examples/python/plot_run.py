#!/usr/bin/python3
"""A finished run read into NumPy and plotted with matplotlib: the force-displacement curve of a lab test
and its cracks as they accumulate. Runs the ball-plane test first when no run directory is given.

    examples/python/plot_run.py [RUN_DIR] [--small]

Writes RUN_DIR/python_plot.png.
"""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import crushlab
from _common import out_dir, small

args = [a for a in sys.argv[1:] if not a.startswith("--")]
if args and os.path.exists(os.path.join(args[0], "summary.json")):
    run = crushlab.read_run(args[0])
else:
    case = crushlab.paper_case("ball_plane", quick=True)
    if small():
        case = case.with_values({"genesis.diameter_m": 0.008, "genesis.seed": 3, "output.plots": False})
    run = crushlab.ball_plane(os.path.join(out_dir("plot_run"), "ball_plane"), case=case, existing="replace")

h, c, s = run.history, run.cracks, run.summary
crack_steps = np.sort(np.asarray(c.get("step", []), dtype=float))
cracks_so_far = np.searchsorted(crack_steps, h["step"], side="right")  # cracks up to each sample
fig, ax = plt.subplots(figsize=(6.5, 4))
ax.plot(h["displacement_m"] * 1e3, h["force_n"], label="force")
ax.axhline(s["peak_force_n"], ls=":", c="grey", label="peak %.4g N" % s["peak_force_n"])
ax.set_xlabel("displacement [mm]")
ax.set_ylabel("force [N]")
ax2 = ax.twinx()
ax2.plot(h["displacement_m"] * 1e3, cracks_so_far, c="tab:red", lw=1, label="cracks")
ax2.set_ylabel("cracks")
ax.legend(loc="upper left")
ax.set_title("%s: %s" % (s["test"], s["stop_reason"]))
fig.tight_layout()
png = os.path.join(run.path, "python_plot.png")
fig.savefig(png, dpi=100)
print("%s: %d samples, peak %.4g N at %.4g mm, %d cracks -> %s" % (
    run.path, len(h["step"]), s["peak_force_n"], s["displacement_at_peak_m"] * 1e3, len(crack_steps), png))

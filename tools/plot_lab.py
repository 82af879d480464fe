#!/usr/bin/python3
"""Plots of a lab-test run directory (docs/lab-tests.md), from its history.csv and summary.json only.

  tools/plot_lab.py RUN_DIR [RUN_DIR ...]

Writes RUN_DIR/plots/curve.png (ball-plane and Brazilian: force against displacement; UCS: axial
stress against axial and radial strain) with the peak and the fitted stiffness or modulus lines, and
RUN_DIR/plots/cracks.png (tension and shear cracks against displacement, with the load on a second
axis). Needs Debian's python3-matplotlib (use /usr/bin/python3). Exit status 2 when a run directory
lacks its inputs."""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def fail(message):
    print("plot_lab.py: error: " + message, file=sys.stderr)
    sys.exit(2)


def read(run):
    history, summary = os.path.join(run, "history.csv"), os.path.join(run, "summary.json")
    for path in (history, summary):
        if not os.path.isfile(path):
            fail("%s is missing (is %s a lab-test run directory?)" % (path, run))
    with open(history) as f:
        rows = list(csv.DictReader(f))
    if not rows or "force_n" not in rows[0]:
        fail("%s has no lab-test columns (force_n ...)" % history)
    cols = {k: [float(r[k]) for r in rows] for k in rows[0]}
    with open(summary) as f:
        return cols, json.load(f)


def curve(run, h, s):
    test = s["test"]
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    if test == "ucs":
        strain = [100 * e for e in h["axial_strain"]]
        stress = [p * 1e-6 for p in h["stress_pa"]]
        ax.plot(strain, stress, color="C0", label="axial strain (platens)")
        ax.plot([100 * e for e in h["radial_strain"]], stress, color="C1", label="radial strain (measurement spheres)")
        e50 = s.get("young_modulus_pa", 0)
        peak = s["ucs_pa"] * 1e-6
        if e50 > 0:
            x = [0, 100 * 0.5 * s["ucs_pa"] / e50 * 1.6]
            ax.plot(x, [0, x[1] / 100 * e50 * 1e-6], "k--", lw=0.8, label="secant E at 50 %%: %.3g GPa" % (e50 * 1e-9))
        ax.axhline(peak, color="grey", lw=0.6, ls=":")
        ax.set_xlabel("strain (%)")
        ax.set_ylabel("axial stress (MPa)")
        ax.set_title("UCS: peak %.4g MPa, E %.3g GPa, nu %.3f" % (peak, e50 * 1e-9, s.get("poisson_ratio", 0)))
    else:
        d = [1e3 * x for x in h["displacement_m"]]
        f = [1e-3 * x for x in h["force_n"]]
        ax.plot(d, f, color="C0", label="load")
        peak = s["peak_force_n"] * 1e-3
        dp = s.get("displacement_at_peak_m", 0) * 1e3
        ax.plot([dp], [peak], "o", color="C3", label="peak %.4g kN at %.3g mm" % (peak, dp))
        if test == "ball_plane":
            k = s.get("stiffness_n_per_m", 0) * 1e-6  # kN/mm
            if k > 0:
                # The fitted main-stage line, drawn through the 30–80 % band.
                pts = [(x, y) for x, y in zip(d, f) if 0.3 * peak <= y <= 0.8 * peak and x <= dp]
                if pts:
                    mx = sum(p[0] for p in pts) / len(pts)
                    my = sum(p[1] for p in pts) / len(pts)
                    xs = [mx - 0.6 * my / k, mx + 0.6 * my / k]
                    ax.plot(xs, [my + k * (x - mx) for x in xs], "k--", lw=0.8,
                            label="main stage %.4g kN/mm" % k)
            for st in s.get("stages", []):
                if st["reached"]:
                    ax.axhline(st["force_n"] * 1e-3, color="grey", lw=0.5, ls=":")
            ax.set_title("Ball-plane: peak %.4g kN, stiffness %.4g kN/mm" % (peak, k))
        else:
            ax.set_title("Brazilian: sigma_t %.4g MPa" % (s["tensile_strength_pa"] * 1e-6))
        ax.set_xlabel("platen displacement (mm)")
        ax.set_ylabel("force (kN)")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "plots", "curve.png"))
    plt.close(fig)


def cracks(run, h, s):
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    d = [1e3 * x for x in h["displacement_m"]]
    ax.plot(d, h["cracks_tension"], color="C0", label="tension")
    ax.plot(d, h["cracks_shear"], color="C3", label="shear")
    ax.set_xlabel("platen displacement (mm)")
    ax.set_ylabel("broken elements")
    ax.grid(alpha=0.3)
    ax2 = ax.twinx()
    ax2.plot(d, [1e-3 * f for f in h["force_n"]], color="grey", lw=0.8, label="load")
    ax2.set_ylabel("load (kN)")
    lines = ax.get_lines() + ax2.get_lines()
    ax.legend(lines, [l.get_label() for l in lines], loc="upper left", fontsize=8)
    t, sh = s["cracks"]["tension"], s["cracks"]["shear"]
    ax.set_title("%s: %d tension, %d shear cracks (%.1f %% tension)" % (s["test"], t, sh, 100.0 * t / max(1, t + sh)))
    fig.tight_layout()
    fig.savefig(os.path.join(run, "plots", "cracks.png"))
    plt.close(fig)


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    for run in sys.argv[1:]:
        h, s = read(run)
        os.makedirs(os.path.join(run, "plots"), exist_ok=True)
        curve(run, h, s)
        cracks(run, h, s)
        print("wrote %s/plots/curve.png and cracks.png" % run, file=sys.stderr)


if __name__ == "__main__":
    main()

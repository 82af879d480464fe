#!/usr/bin/python3
"""Plots of a calibration's ANOVA (docs/calibration.md), from the anova.json that `crushlab calibrate` and
`crushlab anova` write beside runs.csv.

  tools/plot_calibration.py DIR

Writes DIR/plots/anova_f.png (per response, the F value of every factor as a bar, with the critical F at
the significance level as a dashed line: the paper's Figure 10) and DIR/plots/main_effects.png (per
response and factor, the mean response at each level against the level's value). Needs Debian's
python3-matplotlib (use /usr/bin/python3). Exit status 2 when DIR has no anova.json."""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Short names of the flat joint's keys (others keep their last key part).
LABELS = {
    "effective_modulus_pa": ("E*", 1e-9, "GPa"),
    "stiffness_ratio": ("κ*", 1.0, ""),
    "friction": ("μ", 1.0, ""),
    "bond_tensile_strength_pa": ("σc", 1e-6, "MPa"),
    "bond_cohesion_pa": ("c", 1e-6, "MPa"),
    "bond_friction_angle_deg": ("φ", 1.0, "°"),
}
RESPONSES = {
    "ucs_pa": ("UCS", 1e-6, "MPa"),
    "young_modulus_pa": ("Young's modulus E", 1e-9, "GPa"),
    "poisson_ratio": ("Poisson's ratio ν", 1.0, ""),
    "tensile_strength_pa": ("tensile strength σt", 1e-6, "MPa"),
}


def factor_label(key):
    last = key.split(".")[-1]
    return LABELS.get(last, (last, 1.0, ""))


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    d = sys.argv[1]
    path = os.path.join(d, "anova.json")
    if not os.path.isfile(path):
        print("plot_calibration.py: error: %s is missing (run crushlab anova or calibrate first)" % path, file=sys.stderr)
        sys.exit(2)
    with open(path) as f:
        a = json.load(f)
    responses = a["responses"]
    if not responses:
        print("plot_calibration.py: error: %s holds no analysed response" % path, file=sys.stderr)
        sys.exit(2)
    os.makedirs(os.path.join(d, "plots"), exist_ok=True)
    n = len(responses)

    # The F values with the critical F (Figure 10 of the paper).
    fig, axes = plt.subplots(1, n, figsize=(3.6 * n, 4.0), squeeze=False)
    for ax, r in zip(axes[0], responses):
        name = RESPONSES.get(r["response"], (r["response"], 1, ""))[0]
        labels = [factor_label(f["factor"])[0] for f in r["factors"]]
        values = [f["f"] if f["f"] is not None else 0.0 for f in r["factors"]]
        colours = ["tab:red" if f["significant"] else "tab:gray" for f in r["factors"]]
        ax.bar(labels, values, color=colours)
        title = name
        if r["f_critical"] is not None:
            ax.axhline(r["f_critical"], color="k", ls="--", lw=1)
            title += "\n(dashed: critical F = %.2f at α = %g)" % (r["f_critical"], r["alpha"])
        if max(values + [1.0]) / max(min([v for v in values if v > 0] + [1.0]), 1e-12) > 100:
            ax.set_yscale("log")
        ax.set_title(title, fontsize=9)
        ax.set_ylabel("F value")
        ax.set_xlabel("factor (red: significant)")
    fig.suptitle("ANOVA of the calibration: %d runs × %d seed(s)" % (a["runs"], a["seeds"]), fontsize=11)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "plots", "anova_f.png"), dpi=110)
    plt.close(fig)

    # Main effects: level means against level values.
    factors = a["factors"]
    m = len(factors)
    fig, axes = plt.subplots(n, m, figsize=(2.4 * m, 2.2 * n), squeeze=False)
    for i, r in enumerate(responses):
        rname, rscale, runit = RESPONSES.get(r["response"], (r["response"], 1.0, ""))
        means = [v * rscale for f in r["factors"] for v in f["level_means"]]
        lo, hi = min(means), max(means)
        pad = 0.08 * (hi - lo if hi > lo else abs(hi) + 1e-12)
        for j, f in enumerate(r["factors"]):
            ax = axes[i][j]
            label, scale, unit = factor_label(f["factor"])
            xs = [v * scale for v in a["level_values"][f["factor"]]]
            ys = [v * rscale for v in f["level_means"]]
            ax.plot(xs, ys, "o-", color="tab:red" if f["significant"] else "tab:gray")
            ax.axhline(r["grand_mean"] * rscale, color="k", lw=0.6, ls=":")
            ax.set_ylim(lo - pad, hi + pad)
            if i == n - 1:
                ax.set_xlabel(label + (" [%s]" % unit if unit else ""))
            if j == 0:
                ax.set_ylabel(rname.split(" ")[-1] + (" [%s]" % runit if runit else ""))
            else:
                ax.tick_params(labelleft=False)
            ax.tick_params(labelsize=7)
    fig.suptitle("Main effects: mean response per level (red: significant at α = %g)" % responses[0]["alpha"], fontsize=11)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "plots", "main_effects.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Plots of a lab-test run directory (docs/lab-tests.md), from its history.csv and summary.json only.

  tools/plot_lab.py RUN_DIR [RUN_DIR ...]

Writes RUN_DIR/plots/curve.png (ball-plane and Brazilian: force against displacement; UCS: axial
stress against axial and radial strain) with the peak and the fitted stiffness or modulus lines, and
RUN_DIR/plots/cracks.png (tension and shear cracks against displacement, with the load on a second
axis) and RUN_DIR/plots/sections.png: the cross-section through the loading axis (a slab three mean
ball radii thick) at each load stage the run reached and after failure, the balls of the latest snapshot
(snapshots/*.csv) and the cracks so far (cracks.csv) in two colours, tension and shear; after failure the
balls are coloured by fragment; and for the ball-plane test RUN_DIR/plots/velocity.png: the velocity field
in that slab just after failure relative to the sphere's mean, with both cone rules' regions marked (the
kinematic core in orange, the bonded cone with black rims, also in the sections' after-failure panel), and
RUN_DIR/plots/intact_bonds.png: the whole joints per ball against distance from the loading axis and
depth under the top plate, after failure and at the end (the cone of intact bonds looked at directly). Needs Debian's python3-matplotlib (use /usr/bin/python3). Exit status 2 when a run directory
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
        ax.plot(strain, stress, color="C0", lw=0.8, ls="--", label="axial strain (platens)")
        if "axial_strain_spheres" in h:
            ax.plot([100 * e for e in h["axial_strain_spheres"]], stress, color="C0", label="axial strain (measurement spheres)")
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
            E, nu = s.get("hertz_young_modulus_pa", 0), s.get("hertz_poisson_ratio", 0)
            if E > 0 and dp > 0:
                # An elastic sphere of the material's E and nu between rigid plates (two contacts at delta/2).
                D = s.get("specimen", {}).get("diameter_m", 0) or s.get("initial_length_m", 0)
                xs = [dp * 1.2 * i / 100 for i in range(101)]
                hz = [1e-3 * (2 ** 0.5 / 3) * E / (1 - nu * nu) * (D / 2) ** 0.5 * (1e-3 * x) ** 1.5 for x in xs]
                keep = [(x, y) for x, y in zip(xs, hz) if y <= 1.3 * peak]
                ax.plot([p[0] for p in keep], [p[1] for p in keep], color="C2", lw=1.0,
                        label="Hertz, elastic sphere (E %.3g GPa, nu %.2f)" % (E * 1e-9, nu))
            ks = s.get("secant_stiffness_n_per_m", 0) * 1e-6
            ax.set_title("Ball-plane: peak %.4g kN, main stage %.4g kN/mm, secant %.4g kN/mm" % (peak, k, ks))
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


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return rows


def sections(run, s):
    """The paper's Figures 14 and 16: cracks in a slab through the loading axis, stage by stage."""
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle

    snaps = [x for x in s.get("outputs", {}).get("snapshots", []) if "csv" in x]
    if not snaps or not os.path.isfile(os.path.join(run, "cracks.csv")):
        return False
    balls = {x["label"]: read_csv(os.path.join(run, x["csv"])) for x in snaps
             if os.path.isfile(os.path.join(run, x["csv"]))}
    cracks = read_csv(os.path.join(run, "cracks.csv"))
    # In-plane axes (a, b) and the slab's normal: the disk's face for the Brazilian test, else x-z.
    a, b, n = ("x_m", "y_m", "z_m") if s["test"] == "brazilian" else ("x_m", "z_m", "y_m")
    first = balls[snaps[0]["label"]]
    radius = sum(float(r["radius_m"]) for r in first) / len(first)
    centre = sum(float(r[n]) for r in first) / len(first)
    half = 1.5 * radius
    stages = [st for st in s.get("stages", []) if st["reached"]]
    final = snaps[-1]
    # The bonded cone (bonded_cone.csv, found in the failure snapshot) outlined in the after-failure panel.
    bonded = set()
    if s.get("bonded_cone", {}).get("balls", 0) and os.path.isfile(os.path.join(run, "bonded_cone.csv")):
        bonded = {r["id"] for r in read_csv(os.path.join(run, "bonded_cone.csv"))}
    panels = [(st["label"], st["step"], st["force_n"]) for st in stages] + [("after failure", final["step"], final["force_n"])]
    cols = min(3, len(panels))
    rows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 4.2 * rows + 0.4), dpi=110, squeeze=False)
    palette = ["#4c72b0", "#dd8452", "#55a868", "#8172b3", "#937860", "#da8bc3", "#8c8c8c", "#ccb974"]
    for ax, (label, step, force) in zip(axes.flat, panels):
        snap = [x for x in snaps if x["step"] <= step][-1]
        circles, colours, edges = [], [], []
        for r in balls[snap["label"]]:
            d = float(r[n]) - centre
            rr = float(r["radius_m"])
            if abs(d) >= rr or abs(d) > half + rr:
                continue
            circles.append(Circle((1e3 * float(r[a]), 1e3 * float(r[b])), 1e3 * (rr * rr - d * d) ** 0.5))
            frag = int(r.get("fragment", -1) or -1) if label == "after failure" else -1
            colours.append(palette[frag % len(palette)] if 0 <= frag < 8 else "#d9d9d9")
            edges.append("black" if label == "after failure" and r["id"] in bonded else "white")
        ax.add_collection(PatchCollection(circles, facecolors=colours, edgecolors=edges,
                                          linewidths=[0.9 if e == "black" else 0.2 for e in edges]))
        if label == "after failure" and bonded:
            bc = s["bonded_cone"]
            ax.text(0.02, 0.98, "bonded cone (black rims): %s, %d balls, %.1f x %.1f mm"
                    % ("found" if bc.get("found") else "not found", bc["balls"], 1e3 * bc["diameter_m"], 1e3 * bc["depth_m"]),
                    transform=ax.transAxes, fontsize=7, va="top")
        for mode, colour in (("tension", "#d62728"), ("shear", "#1f77b4")):
            pts = [(1e3 * float(c[a]), 1e3 * float(c[b])) for c in cracks
                   if c["mode"] == mode and int(c["step"]) <= step and abs(float(c[n]) - centre) <= half]
            if pts:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], ".", ms=2.5, color=colour,
                        label="%s (%d in slab)" % (mode, len(pts)))
        ax.set_aspect("equal")
        ax.autoscale_view()
        ax.set_xlabel(a[0] + " (mm)")
        ax.set_ylabel(b[0] + " (mm)")
        ax.set_title("%s: %.3g kN" % (label.replace("_", " "), 1e-3 * force), fontsize=9)
        ax.legend(loc="lower right", fontsize=7, markerscale=3)
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    fig.suptitle("%s: cracks in a %.1f mm slab through the loading axis (red tension, blue shear)"
                 % (s["test"], 2e3 * half), fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "plots", "sections.png"))
    plt.close(fig)
    return True


def velocity(run, s):
    """The paper's Figure 15: the velocity field just after failure in the slab through the loading axis,
    relative to the sphere's mean velocity, with the cone core (cone_core.csv) marked."""
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle

    snap = [x for x in s.get("outputs", {}).get("snapshots", []) if x.get("label") == "failure"]
    if s.get("test") != "ball_plane" or not snap or not os.path.isfile(os.path.join(run, snap[0]["csv"])):
        return False
    rows = read_csv(os.path.join(run, snap[0]["csv"]))
    core, bonded = set(), set()
    if os.path.isfile(os.path.join(run, "cone_core.csv")):
        core = {r["id"] for r in read_csv(os.path.join(run, "cone_core.csv"))}
    if os.path.isfile(os.path.join(run, "bonded_cone.csv")):
        bonded = {r["id"] for r in read_csv(os.path.join(run, "bonded_cone.csv"))}
    n = len(rows)
    mean = [sum(float(r[k]) for r in rows) / n for k in ("vx_m_per_s", "vy_m_per_s", "vz_m_per_s")]
    radius = sum(float(r["radius_m"]) for r in rows) / n
    centre = sum(float(r["y_m"]) for r in rows) / n
    circles, colours, edges, arrows = [], [], [], []
    for r in rows:
        d = float(r["y_m"]) - centre
        rr = float(r["radius_m"])
        if abs(d) >= rr or abs(d) > 1.5 * radius + rr:
            continue
        x, z = 1e3 * float(r["x_m"]), 1e3 * float(r["z_m"])
        circles.append(Circle((x, z), 1e3 * (rr * rr - d * d) ** 0.5))
        colours.append("#f4a582" if r["id"] in core else "#e0e0e0")
        edges.append("black" if r["id"] in bonded else "white")
        arrows.append((x, z, float(r["vx_m_per_s"]) - mean[0], float(r["vz_m_per_s"]) - mean[2]))
    fig, ax = plt.subplots(figsize=(6.4, 6.4), dpi=110)
    ax.add_collection(PatchCollection(circles, facecolors=colours, edgecolors=edges,
                                      linewidths=[0.9 if e == "black" else 0.2 for e in edges]))
    if arrows:
        q = ax.quiver([a[0] for a in arrows], [a[1] for a in arrows], [a[2] for a in arrows], [a[3] for a in arrows],
                      color="#333333", width=0.0025, angles="xy")
        speed = max((a[2] ** 2 + a[3] ** 2) ** 0.5 for a in arrows)
        ax.quiverkey(q, 0.80, 0.03, speed, "%.3g m/s" % speed, labelpos="E", coordinates="axes", fontproperties={"size": 8})
    cc = s.get("cone_core", {})
    note = ("cone core (orange): %d balls, %.1f mm across, %.1f mm deep" % (cc["balls"], 1e3 * cc["diameter_m"], 1e3 * cc["depth_m"])
            if cc.get("found") else "no cone core found: " + cc.get("note", ""))
    bc = s.get("bonded_cone", {})
    if bc:
        note += "\nbonded cone (black rims): " + ("%d balls, %.1f mm across, %.1f mm deep" % (bc["balls"], 1e3 * bc["diameter_m"], 1e3 * bc["depth_m"])
                                                 if bc.get("found") else "not found: " + bc.get("note", ""))
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm)")
    ax.set_title("velocity relative to the sphere's mean just after failure (step %d, %.3g kN)\n%s"
                 % (snap[0]["step"], 1e-3 * snap[0]["force_n"], note), fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "plots", "velocity.png"))
    plt.close(fig)
    return True


def intact_bonds(run, s):
    """The cone of intact bonds under the plate (the paper's Figure 17), looked at directly: for each
    snapshot with a joint table (after failure, final), the whole joints (every element bonded) per ball,
    averaged over rings around the loading axis, against the distance from the axis and the depth under
    the top plate, for the upper half of the sphere. A cone of intact material shows as a bright region
    under the plate with a dark rim."""
    import numpy as np

    snaps = [x for x in s.get("outputs", {}).get("snapshots", []) if x.get("label") in ("failure", "final")]
    panels = []
    for snap in snaps:
        joints_csv = os.path.join(run, os.path.dirname(snap["csv"]), "joints_%s.csv" % snap["label"])
        if s.get("test") != "ball_plane" or not os.path.isfile(joints_csv):
            continue
        balls = read_csv(os.path.join(run, snap["csv"]))
        index = {r["id"]: k for k, r in enumerate(balls)}
        x = np.array([[float(r["x_m"]), float(r["y_m"]), float(r["z_m"]), float(r["radius_m"])] for r in balls])
        whole = np.zeros(len(balls))
        for j in read_csv(joints_csv):
            if j["bonded_elements"] == j["elements"]:
                whole[index[j["ball1_id"]]] += 1
                whole[index[j["ball2_id"]]] += 1
        centre = x[:, :2].mean(axis=0)
        r = 1e3 * np.hypot(x[:, 0] - centre[0], x[:, 1] - centre[1])
        depth = 1e3 * ((x[:, 2] + x[:, 3]).max() - x[:, 2])
        panels.append((snap, r, depth, whole))
    if not panels:
        return False
    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 4.5), dpi=110, squeeze=False)
    # Both panels span the sphere's own radius: a ball flung off after the split would otherwise stretch the
    # final panel's axis (balls beyond it are left out of the rings).
    radius_mm = 500.0 * s.get("specimen", {}).get("diameter_m", 0.0)
    for ax, (snap, r, depth, whole) in zip(axes.flat, panels):
        half = 0.5 * depth.max()
        edges_r = np.arange(0.0, (radius_mm if radius_mm > 0.0 else r.max()) + 1.0, 1.0)
        edges_d = np.arange(0.0, half + 1.0, 1.0)
        total, _, _ = np.histogram2d(depth, r, bins=(edges_d, edges_r), weights=whole)
        count, _, _ = np.histogram2d(depth, r, bins=(edges_d, edges_r))
        mean = np.where(count >= 3, total / np.maximum(count, 1), np.nan)
        image = ax.pcolormesh(edges_r, edges_d, mean, cmap="viridis", vmin=0.0, shading="flat")
        fig.colorbar(image, ax=ax, label="whole joints per ball")
        ax.invert_yaxis()
        ax.set_aspect("equal")
        ax.set_xlabel("distance from the loading axis (mm)")
        ax.set_ylabel("depth under the top plate (mm)")
        ax.set_title("%s: step %d, %.3g kN\nwhole joints per ball, mean over the sphere %.2f"
                     % (snap["label"], snap["step"], 1e-3 * snap["force_n"], whole.mean()), fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "plots", "intact_bonds.png"))
    plt.close(fig)
    return True


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    for run in sys.argv[1:]:
        h, s = read(run)
        os.makedirs(os.path.join(run, "plots"), exist_ok=True)
        curve(run, h, s)
        cracks(run, h, s)
        extra = ", sections.png" if sections(run, s) else ""
        extra += ", velocity.png" if velocity(run, s) else ""
        extra += ", intact_bonds.png" if intact_bonds(run, s) else ""
        print("wrote %s/plots/curve.png, cracks.png%s" % (run, extra), file=sys.stderr)


if __name__ == "__main__":
    main()

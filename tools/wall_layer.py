#!/usr/bin/env python3
"""The layers along a UCS cylinder's side (docs/validation.md, "UCS: the other half is the cylinder's
skin"): how the packing and its joints change towards the lateral surface, from a run's initial balls and
its joint table.

  tools/wall_layer.py [--bin MM] [--core MM] [--end MM] RUN_DIR [RUN_DIR ...]

The cylinder's axis is z, its radius R the largest distance of a ball's surface from the axis, its ends the
lowest and highest ball surfaces. Balls whose centres lie within --end mm (default 5) of an end are left
out (the platens' own layers). The rest are binned by the depth of their centre below the lateral surface,
d = R - sqrt(x^2 + y^2), in bins of --bin mm (default 0.5) down to --core mm (default 5); deeper is the core.
For each bin: the balls whose centres lie in it and their joints per ball (every joint installed, counted
at both of its balls), the solid fraction (each ball's volume shared among the bins it spans, the surface
taken as flat across a ball) and the joints per unit volume, each joint at its contact point, against the
core's.

The last line is the share of the cross-section inside --core mm of the side and the bonded cross-section's
deficit: 1 - sum over bins of (area share x joints per volume / the core's), the core counted at 1. If the
cylinder's strength went with the joints per unit area of its cross-section, that deficit would be its
strength deficit against a cylinder of the core's packing.

Reads snapshots/balls_initial.csv and snapshots/joints_final.csv (every installed joint, deleted ones
included). Prints Markdown.

  tools/wall_layer.py --load STRESS_MPA [--size quick|full] [--seed N] [--bin MM] [--core MM]

instead loads the paper's UCS cylinder (`crushlab paper`'s case; the Python module, build/python on
PYTHONPATH) at its closing speed, half at each platen, until the top platen's stress reaches STRESS_MPA, and
gives the axial load its joints carry across the mid-height plane by the depth of their contact points
below the side: each bin's share of the joints' load against its share of the cross-section, and their
ratio (the bin's mean axial stress against the cylinder's)."""
import argparse
import csv
import math
import os
import re
import sys


def read_run(run):
    balls = {}
    with open(os.path.join(run, "snapshots", "balls_initial.csv")) as f:
        for row in csv.DictReader(f):
            balls[int(row["id"])] = (float(row["x_m"]), float(row["y_m"]), float(row["z_m"]), float(row["radius_m"]))
    with open(os.path.join(run, "snapshots", "joints_final.csv")) as f:
        pairs = [(int(row["ball1_id"]), int(row["ball2_id"])) for row in csv.DictReader(f)]
    return balls, pairs


def slab_volume(r, centre, lo, hi):
    """The volume of a ball of radius r centred at depth `centre` that lies between depths lo and hi, the
    surface taken as flat across the ball (r much smaller than the cylinder's radius)."""
    a, b = max(lo, centre - r), min(hi, centre + r)
    if b <= a:
        return 0.0
    cap = lambda t: r * r * (t - centre) - (t - centre) ** 3 / 3.0
    return math.pi * (cap(b) - cap(a))


def contact_point(a, b):
    """The contact point of two balls (x, y, z, r): on the line of centres, half the gap past a's surface."""
    (xa, ya, za, ra), (xb, yb, zb, rb) = a, b
    d = math.dist((xa, ya, za), (xb, yb, zb))
    t = (ra + 0.5 * (d - ra - rb)) / d
    return xa + t * (xb - xa), ya + t * (yb - ya), za + t * (zb - za)


class Bins:
    """Depths below the side of a cylinder of this radius, in bins of bin_m down to core_m, then the core."""

    def __init__(self, radius, bin_m, core_m):
        self.radius, self.bin_m = radius, bin_m
        self.count = int(round(core_m / bin_m))
        self.edges = [k * bin_m for k in range(self.count + 1)] + [radius]

    def depth_of(self, x, y):
        return self.radius - math.hypot(x, y)

    def of(self, x, y):
        """The bin of the point (x, y) by its depth below the side (the core past the last edge)."""
        return min(max(int(self.depth_of(x, y) / self.bin_m), 0), self.count)

    def rows(self):
        """(index, depth from, depth to or None for the core, share of the cross-section)."""
        for k in range(self.count + 1):
            outer, inner = self.radius - self.edges[k], self.radius - self.edges[k + 1]
            yield (k, self.edges[k], self.edges[k + 1] if k < self.count else None,
                   (outer * outer - inner * inner) / (self.radius * self.radius))


def label(lo, hi):
    return "%.2f–%.2f mm" % (lo * 1e3, hi * 1e3) if hi is not None else "core (> %.2f mm)" % (lo * 1e3)


def profile(balls, pairs, bin_m, core_m, end_m):
    """Rows (depth from, depth to, share of the cross-section, balls, joints per ball, solid fraction,
    joints per m^3), the core last (depth to = None), and the cylinder's radius and slice height. A ball is
    in the bin of its centre's depth (balls, joints per ball); its volume is shared among the bins it spans
    (solid fraction); a joint is in the bin of its contact point (joints per volume)."""
    radius = max(math.hypot(x, y) + r for x, y, z, r in balls.values())
    z_lo = min(z - r for x, y, z, r in balls.values()) + end_m
    z_hi = max(z + r for x, y, z, r in balls.values()) - end_m
    height = z_hi - z_lo
    bins = Bins(radius, bin_m, core_m)
    n = bins.count + 1
    count, per_ball, volume, located = [0] * n, [0] * n, [0.0] * n, [0] * n
    joints = {i: 0 for i in balls}
    for i, j in pairs:
        joints[i] += 1
        joints[j] += 1
    inside = lambda z: z_lo <= z <= z_hi
    for i, (x, y, z, r) in balls.items():
        if not inside(z):
            continue
        k = bins.of(x, y)
        count[k] += 1
        per_ball[k] += joints[i]
        depth = bins.depth_of(x, y)
        for b in range(n):
            volume[b] += slab_volume(r, depth, bins.edges[b], bins.edges[b + 1])
    for i, j in pairs:
        cx, cy, cz = contact_point(balls[i], balls[j])
        if inside(cz):
            located[bins.of(cx, cy)] += 1
    section = math.pi * radius * radius * height
    rows = [(lo, hi, share, count[k], per_ball[k] / count[k] if count[k] else 0.0, volume[k] / (share * section),
             located[k] / (share * section)) for k, lo, hi, share in bins.rows()]
    return rows, radius, height


def deficit(rows):
    """The share of the cross-section outside the core and the bonded cross-section's deficit (see the
    module's text)."""
    core_density = rows[-1][6]
    layer = sum(row[2] for row in rows if row[1] is not None)
    return layer, 1.0 - sum(row[2] * row[6] / core_density for row in rows)


def load_profile(positions, joints, radius, z_plane, bin_m, core_m):
    """Rows (depth from, depth to, share of the cross-section, share of the joints' axial load) for the
    joints that cross the plane z = z_plane, the core last (depth to = None), and the joints' load [N].
    positions: ball index -> (x, y, z) and radius; joints: (ball1 index, ball2 index, force on ball2 (3)).
    A joint carries across the plane the z-force on its upper ball; it is binned at its contact point."""
    bins = Bins(radius, bin_m, core_m)
    load = [0.0] * (bins.count + 1)
    for i, j, f in joints:
        zi, zj = positions[i][2], positions[j][2]
        if not (min(zi, zj) < z_plane <= max(zi, zj)):
            continue
        cx, cy, _ = contact_point(positions[i], positions[j])
        load[bins.of(cx, cy)] += f[2] if zj > zi else -f[2]
    total = sum(load)
    return [(lo, hi, share, load[k] / total if total else 0.0) for k, lo, hi, share in bins.rows()], total


def loaded_cylinder(size, seed, stress_pa):
    """The paper's UCS cylinder loaded to a platen stress, as (positions, joints, radius, z_plane, platen
    force, steps)."""
    import crushlab
    case = crushlab.paper_case("ucs", quick=size == "quick", seed=seed)
    speed = float(re.search(r"^closing_speed_m_per_s\s*=\s*([0-9.eE+-]+)", case.text, re.M).group(1))
    sim = crushlab.Simulation(case)
    top, bottom = sim.wall("top"), sim.wall("bottom")
    top.velocity_m_per_s = [0.0, 0.0, -0.5 * speed]
    bottom.velocity_m_per_s = [0.0, 0.0, 0.5 * speed]
    xyz, r = sim.positions, sim.radii
    radius = float(max(math.hypot(p[0], p[1]) + q for p, q in zip(xyz, r)))
    area = math.pi * radius * radius
    sim.step(10_000_000, callback=lambda s: abs(top.normal_force_n) >= stress_pa * area, every=20)
    xyz = sim.positions
    positions = [(float(p[0]), float(p[1]), float(p[2]), float(q)) for p, q in zip(xyz, r)]
    z_plane = 0.5 * (float(top.position_m[2]) + float(bottom.position_m[2]))
    t = sim.joints()
    joints = [(sim.index_of(int(a)), sim.index_of(int(b)), f) for a, b, f, on in
              zip(t["ball1_id"], t["ball2_id"], t["force_n"], t["active"]) if on]
    return positions, joints, radius, z_plane, abs(top.normal_force_n), sim.step_count


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="*")
    ap.add_argument("--load", type=float, help="load the paper's UCS cylinder to this platen stress [MPa]")
    ap.add_argument("--size", choices=["quick", "full"], default="quick", help="--load: the cylinder")
    ap.add_argument("--seed", type=int, default=1, help="--load: the genesis seed")
    ap.add_argument("--bin", type=float, default=0.5, help="bin width [mm]")
    ap.add_argument("--core", type=float, default=5.0, help="depth below the side where the core starts [mm]")
    ap.add_argument("--end", type=float, default=5.0, help="slice left out at each end [mm]")
    a = ap.parse_args()
    if not a.bin > 0 or not a.core >= a.bin or not a.end >= 0:
        sys.exit("wall_layer.py: need --bin > 0, --core >= --bin and --end >= 0")
    if a.load is not None:
        if not a.load > 0 or a.runs:
            sys.exit("wall_layer.py: --load takes a stress > 0 and no run directory")
        positions, joints, radius, z_plane, force, steps = loaded_cylinder(a.size, a.seed, a.load * 1e6)
        rows, total = load_profile(positions, joints, radius, z_plane, a.bin * 1e-3, a.core * 1e-3)
        print("%s cylinder, seed %d, loaded to %.1f MPa (%d steps): platen force %.1f N, the joints across "
              "mid-height %.1f N\n" % (a.size, a.seed, a.load, steps, force, total))
        print("| depth below the side | share of the cross-section | share of the joints' axial load | mean stress / the cylinder's |")
        print("|---|---|---|---|")
        for lo, hi, area, share in rows:
            print("| %s | %.4f | %.4f | %.3f |" % (label(lo, hi), area, share, share / area))
        return
    if not a.runs:
        sys.exit("wall_layer.py: name a run directory, or --load")
    for run in a.runs:
        try:
            balls, pairs = read_run(run)
        except (OSError, KeyError, ValueError) as e:
            sys.exit("wall_layer.py: %s: %s" % (run, e))
        rows, radius, height = profile(balls, pairs, a.bin * 1e-3, a.core * 1e-3, a.end * 1e-3)
        if rows[-1][3] == 0:
            sys.exit("wall_layer.py: %s: no ball deeper than %g mm below the side" % (run, a.core))
        print("%s: radius %.2f mm, slice %.1f mm high\n" % (run, radius * 1e3, height * 1e3))
        print("| depth below the side | balls | joints per ball | solid fraction | joints per volume / the core's |")
        print("|---|---|---|---|---|")
        core = rows[-1][6]
        for lo, hi, share, n, per_ball, solid, density in rows:
            print("| %s | %d | %.2f | %.3f | %.3f |" % (label(lo, hi), n, per_ball, solid, density / core))
        layer, short = deficit(rows)
        print("\nlayer within %.1f mm of the side: %.1f %% of the cross-section; bonded cross-section %.1f %% "
              "below a core-packed one\n" % (a.core, 100.0 * layer, 100.0 * short))


if __name__ == "__main__":
    main()

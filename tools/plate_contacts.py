#!/usr/bin/env python3
"""What the plates of a ball-plane run touch (docs/validation.md, "Ball-plane: what the plates' contacts carry"):
for each force-level snapshot of RUN_DIR, the balls in contact with each plate, the force their overlaps carry
(k_n = pi r E_plate, the plate's linear contact: docs/lab-tests.md), the largest overlap, and how much of the
plate travel is left for the sphere itself once the two largest overlaps are taken out.

  tools/plate_contacts.py RUN_DIR [RUN_DIR ...]

The plates start touching the topmost and the bottommost ball (loading starts at first contact); the bottom
plate stays, the top one has moved down by the history's displacement at the first row whose force reaches
the snapshot's level. Reads summary.json (the plate modulus, `choices.platen_modulus_pa`), history.csv and
snapshots/balls_initial.csv, balls_force_<F>_n.csv. Prints one Markdown row per snapshot."""
import csv
import glob
import json
import math
import os
import re
import sys


def balls(path):
    with open(path) as f:
        return [(float(r["x_m"]), float(r["y_m"]), float(r["z_m"]), float(r["radius_m"])) for r in csv.DictReader(f)]


def displacement_at(history, level):
    for row in history:
        if float(row["force_n"]) >= level:
            return float(row["displacement_m"]), float(row["force_n"])
    return None, None


def report(run):
    summary = json.load(open(os.path.join(run, "summary.json")))
    if summary.get("test") != "ball_plane":
        raise SystemExit("plate_contacts.py: %s is not a ball-plane run" % run)
    modulus = summary["choices"]["platen_modulus_pa"]
    with open(os.path.join(run, "history.csv")) as f:
        history = list(csv.DictReader(f))
    initial = balls(os.path.join(run, "snapshots", "balls_initial.csv"))
    top0 = max(z + r for x, y, z, r in initial)
    bottom = min(z - r for x, y, z, r in initial)
    rows = []
    snaps = glob.glob(os.path.join(run, "snapshots", "balls_force_*_n.csv"))
    for path in sorted(snaps, key=lambda p: float(re.search(r"force_([0-9.]+)_n", p).group(1))):
        level = float(re.search(r"force_([0-9.]+)_n", path).group(1))
        d, force = displacement_at(history, level)
        if d is None:
            continue
        plate = top0 - d
        b = balls(path)
        top = [(z + r - plate, r, math.hypot(x, y)) for x, y, z, r in b if z + r > plate]
        bot = [(bottom - (z - r), r) for x, y, z, r in b if z - r < bottom]
        carried = sum(math.pi * r * modulus * o for o, r, _ in top)
        biggest = max((o for o, _, _ in top), default=0.0) + max((o for o, _ in bot), default=0.0)
        rows.append("| %s | %.0f N | %.3f mm | %d / %d | %.0f N | %.2f mm | %.3f / %.3f mm | %.3f mm (%.0f %%) |" % (
            os.path.basename(os.path.normpath(run)), level, d * 1e3, len(top), len(bot), carried,
            max((c for _, _, c in top), default=0.0) * 1e3, max((o for o, _, _ in top), default=0.0) * 1e3,
            max((o for o, _ in bot), default=0.0) * 1e3, (d - biggest) * 1e3, 100.0 * (d - biggest) / d if d > 0 else 0.0))
    return rows


def main(argv):
    if not argv:
        print(__doc__, file=sys.stderr)
        return 2
    print("| run | force level | plate travel | balls touching top / bottom | force of the top contacts | "
          "contact radius, top | largest overlap, top / bottom | travel left for the sphere |")
    print("|---|---|---|---|---|---|---|---|")
    for run in argv:
        for row in report(run):
            print(row)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

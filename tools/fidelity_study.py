#!/usr/bin/env python3
"""Sensitivity study of the modelling choices the paper does not state (docs/validation.md, "The modelling
choices, measured"): runs the paper's UCS, Brazilian and ball-plane cases (examples/gypsum/) once per
choice and genesis seed, with one key changed from the defaults each time, and tabulates what the
paper reports beside the cone of intact bonds.

  tools/fidelity_study.py [--size quick|full] [--seeds 1 2] [--variants NAME ...] [--tests ucs brazilian ball_plane]
                          [--jobs 2] [--threads 1] [--out runs/fidelity_quick]

Each run is `crushlab run` on a case written into OUT/cases/ (the specimen cache is shared, so each seed's
specimen is built once). A run whose summary.json says complete is not run again: the study resumes. Writes
OUT/study.json (every run's figures) and OUT/study.md (one row per choice: means over the seeds, and the
seed-to-seed scatter of the defaults' row)."""
import argparse
import concurrent.futures
import json
import os
import re
import statistics
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)

# name -> {(table, key): TOML value}; "defaults" changes nothing.
VARIANTS = {
    "defaults": {},
    "plate_friction_0.577": {("test", "platen_friction"): "0.577"},
    "plate_modulus_3gpa": {("test", "platen_modulus_pa"): "3.0e9"},
    "deletion_pfc": {("flat_joint", "deletion_rule"): '"pfc"'},
    "deletion_gap": {("flat_joint", "deletion_rule"): '"gap"'},
    # The paper's own statement: a joint goes once its pieces have moved apart by more than its diameter.
    "deletion_diameter": {("flat_joint", "deletion_rule"): '"diameter"'},
    "origin_random": {("flat_joint", "element_origin"): '"random"'},
    # The paper's 2650 kg/m3 as the balls' own density (PFC's cm_densityCode 0) instead of the bulk one.
    "grain_density_2650": {("genesis", "bulk_density_kg_per_m3"): None, ("genesis", "grain_density_kg_per_m3"): "2650.0"},
    # PFC's vessels are faceted, 12 facets round (docs/genesis.md): a vertex at the sphere's poles and, for
    # the disk, at the Brazilian test's loading axis (x); rotated by half a facet, a flat faces the platens.
    "vessel_facets_12": {("genesis", "vessel_facets"): "12"},
    "vessel_facets_12_flat": {("genesis", "vessel_facets"): "12", ("genesis", "vessel_facet_rotation_deg"): "15.0"},
    # Each specimen carved by ball centres from a box packing (PFC's range deletion) instead of packed in its
    # own vessel: a rough surface cut through the packing in place of a vessel's wall layer.
    # The load counts as past its peak only above 300 N: the few balls a carve leaves loosely held at the poles
    # are pushed aside under 0.2 kN first, a drop that is not the sphere's failure (both sizes peak above 1 kN).
    "packing_block": {("genesis", "packing"): '"block"', ("test", "stop_min_peak_force_n"): "300.0"},
}
# Variants that apply to some tests only (the others' cells stay empty). PFC's material package packs its
# compression and diametral-compression specimens in vessels of their own shapes, and a carved specimen's
# rough ends make a platen test of its surface (docs/validation.md): the sphere alone is carved.
VARIANT_TESTS = {"packing_block": ["ball_plane"]}
# The quick sizes of `crushlab paper --quick` (src/session/paper.cpp).
QUICK = {"ucs": {"diameter_m": "0.016", "height_m": "0.032"},
         "brazilian": {"diameter_m": "0.02", "height_m": "0.01"},
         "ball_plane": {"diameter_m": "0.02"}}


def set_key(text, table, key, value):
    """Replaces `key = ...` inside [table], or adds it at the table's end; value None removes the key."""
    head = re.search(r"(?m)^\[%s\]\s*$" % re.escape(table), text)
    if not head:
        raise SystemExit("fidelity_study.py: the case has no [%s] table" % table)
    nxt = re.search(r"(?m)^\[", text[head.end():])
    end = head.end() + (nxt.start() if nxt else len(text) - head.end())
    body = text[head.end():end]
    if value is None:
        body = re.sub(r"(?m)^%s = .*\n" % re.escape(key), "", body)
        return text[:head.end()] + body + text[end:]
    body, n = re.subn(r"(?m)^%s = .*$" % re.escape(key), "%s = %s" % (key, value), body)
    if n == 0:
        body = body.rstrip("\n") + "\n%s = %s\n\n" % (key, value)
    return text[:head.end()] + body + text[end:]


def case_text(test, size, seed, changes):
    text = open(os.path.join(root, "examples", "gypsum", test + ".toml")).read()
    text = set_key(text, "genesis", "seed", str(seed))
    if size == "quick":
        for key, value in QUICK[test].items():
            text = set_key(text, "genesis", key, value)
    for (table, key), value in changes.items():
        text = set_key(text, table, key, value)
    return text


def run_one(exe, out, name, test, size, seed, changes, threads):
    tag = "%s_%s_seed%d" % (name, test, seed)
    run_dir = os.path.join(out, tag)
    summary = os.path.join(run_dir, "summary.json")
    if os.path.isfile(summary):
        s = json.load(open(summary))
        if s.get("status") == "complete":
            return tag, s
    case = os.path.join(out, "cases", tag + ".toml")
    open(case, "w").write(case_text(test, size, seed, changes))
    cmd = [exe, "run", case, "--out", run_dir, "--force", "--quiet", "--threads", str(threads)]
    print("running", " ".join(cmd), file=sys.stderr, flush=True)
    subprocess.run(cmd, check=True)
    return tag, json.load(open(summary))


def figures(test, s):
    if test == "ucs":
        return {"ucs_mpa": 1e-6 * s["ucs_pa"], "e_gpa": 1e-9 * s["young_modulus_pa"], "nu": s["poisson_ratio"],
                "ucs_imbalance": s["force_imbalance_to_peak"]}
    if test == "brazilian":
        return {"sigma_t_mpa": 1e-6 * s["tensile_strength_pa"], "bz_imbalance": s["force_imbalance_to_peak"]}
    t, sh = s["cracks"]["tension"], s["cracks"]["shear"]
    out = {"peak_kn": 1e-3 * s["peak_force_n"], "k_main": 1e-6 * s["stiffness_n_per_m"],
           "k_secant": 1e-6 * s.get("secant_stiffness_n_per_m", 0.0), "tension_share": t / max(1, t + sh),
           "largest": s["fragments"]["largest_mass_fraction"], "second": s["fragments"]["second_mass_fraction"]}
    for key, short in (("cone_core", "kin"), ("bonded_cone", "bond")):
        c = s.get(key, {})
        out[short + "_found"] = bool(c.get("found"))
        out[short + "_d_mm"] = 1e3 * c.get("diameter_m", 0.0)
        out[short + "_h_mm"] = 1e3 * c.get("depth_m", 0.0)
        out[short + "_shear"] = c.get("boundary_shear_share", 0.0)
        out[short + "_note"] = c.get("note", "")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--size", choices=["quick", "full"], default="quick")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    ap.add_argument("--tests", nargs="+", default=["ucs", "brazilian", "ball_plane"])
    ap.add_argument("--jobs", type=int, default=2, help="runs at once")
    ap.add_argument("--threads", type=int, default=1, help="threads of each run")
    ap.add_argument("--exe", default=os.path.join(root, "build", "crushlab"))
    ap.add_argument("--out")
    a = ap.parse_args()
    out = a.out or os.path.join(root, "runs", "fidelity_" + a.size)
    os.makedirs(os.path.join(out, "cases"), exist_ok=True)
    jobs = [(name, test, seed) for name in a.variants for seed in a.seeds for test in a.tests
            if test in VARIANT_TESTS.get(name, a.tests)]
    rows = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = {pool.submit(run_one, a.exe, out, name, test, a.size, seed, VARIANTS[name], a.threads): (name, test, seed)
                   for name, test, seed in jobs}
        for f in concurrent.futures.as_completed(futures):
            name, test, seed = futures[f]
            tag, s = f.result()
            rows.setdefault(name, {}).setdefault(seed, {}).update(figures(test, s))
            rows[name][seed]["wall_s_" + test] = s["wall_seconds"]
    json.dump(rows, open(os.path.join(out, "study.json"), "w"), indent=2, sort_keys=True)

    cols = [("ucs_mpa", "UCS MPa", "%.1f"), ("e_gpa", "E GPa", "%.2f"), ("nu", "ν", "%.3f"), ("sigma_t_mpa", "σ_t MPa", "%.2f"),
            ("peak_kn", "peak kN", "%.3f"), ("k_main", "k 30–80 % kN/mm", "%.2f"), ("k_secant", "k secant kN/mm", "%.2f"),
            ("tension_share", "tension", "%.3f"), ("second", "2nd piece", "%.2f")]
    lines = ["Size: %s; seeds %s; each cell the mean over the seeds (the defaults' row also gives the seed-to-seed "
             "range)." % (a.size, ", ".join(map(str, a.seeds))), "",
             "| choice | " + " | ".join(c[1] for c in cols) + " | cone, kinematic | cone, bonded |",
             "|---" * (len(cols) + 3) + "|"]
    for name in a.variants:
        per = rows.get(name, {})
        cells = []
        for key, _, f in cols:
            vals = [per[s][key] for s in per if key in per[s]]
            if not vals:
                cells.append("—")
                continue
            cell = f % statistics.mean(vals)
            if name == "defaults" and len(vals) > 1:
                cell += " (±%s)" % (f % (0.5 * (max(vals) - min(vals))))
            cells.append(cell)
        for short in ("kin", "bond"):
            parts = []
            for seed in sorted(per):
                r = per[seed]
                if short + "_found" not in r:
                    continue
                parts.append("%s %.0f×%.0f mm, %.0f %% shear" % ("found" if r[short + "_found"] else "not found",
                                                               r[short + "_d_mm"], r[short + "_h_mm"], 100 * r[short + "_shear"]))
            cells.append("; ".join(parts) or "—")
        lines.append("| %s | %s |" % (name, " | ".join(cells)))
    open(os.path.join(out, "study.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()

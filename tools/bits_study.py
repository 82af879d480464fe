#!/usr/bin/env python3
"""Before/after check of a change that moves bits (docs/performance.md, "Changes that move bits"): runs
`crushlab paper --quick` with several genesis seeds for two executables and compares
- the pre-peak figures seed by seed: E and ν of the UCS test, the ball-plane initial stiffness, and each
  test's force at half the baseline's displacement at peak (read from history.csv), which must agree
  within a tolerance (default 0.5 %);
- the peaks (UCS, σ_t, the ball-plane peak): the mean must move by less than half the seed-to-seed
  standard deviation.
Usage:
  tools/bits_study.py --before OLD_EXE --after NEW_EXE [--seeds 1 2 3] [--out runs/bits_study]
Runs already complete are reused (resumable). Writes <out>/study.md and <out>/study.json; exits 1 when
a check fails."""
import argparse, csv, json, os, statistics, subprocess, sys

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
PEAKS = {"ucs": "ucs_pa", "brazilian": "tensile_strength_pa", "ball_plane": "peak_force_n"}

def run_paper(exe, out, seed, threads):
    if not os.path.exists(os.path.join(out, "report.md")):
        cmd = [exe, "paper", "--quick", "--seed", str(seed), "--out", out, "--resume", "--quiet"]
        if threads:
            cmd += ["--threads", str(threads)]
        print("running", " ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)
    return {t: json.load(open(os.path.join(out, t, "summary.json"))) for t in PEAKS}

def force_at(run_dir, displacement):
    """The load force at a closing displacement, linear between the history's samples."""
    prev = None
    with open(os.path.join(run_dir, "history.csv")) as f:
        for row in csv.DictReader(f):
            d, F = float(row["displacement_m"]), float(row["force_n"])
            if d >= displacement:
                if prev is None or d == prev[0]:
                    return F
                return prev[1] + (F - prev[1]) * (displacement - prev[0]) / (d - prev[0])
            prev = (d, F)
    raise ValueError("%s never reaches %g m" % (run_dir, displacement))

def displacement_at_peak(run_dir):
    best = (-1.0, 0.0)
    with open(os.path.join(run_dir, "history.csv")) as f:
        for row in csv.DictReader(f):
            F = float(row["force_n"])
            if F > best[0]:
                best = (F, float(row["displacement_m"]))
    return best[1]

def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--before", required=True, help="the baseline executable")
    ap.add_argument("--after", required=True, help="the changed executable")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--out", default=os.path.join(root, "runs", "bits_study"))
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--tolerance", type=float, default=0.005, help="pre-peak figures' relative tolerance")
    a = ap.parse_args()
    runs = {}
    for label, exe in (("before", a.before), ("after", a.after)):
        for s in a.seeds:
            out = os.path.join(a.out, "%s_seed%d" % (label, s))
            runs[label, s] = (out, run_paper(os.path.abspath(exe), out, s, a.threads))
    lines = ["# Before/after: %s → %s" % (a.before, a.after), "",
             "Pre-peak figures, seed by seed (tolerance %.2g %%):" % (100 * a.tolerance), "",
             "| seed | figure | before | after | change |", "|---|---|---|---|---|"]
    ok = True
    result = {"pre_peak": [], "peaks": []}
    for s in a.seeds:
        (db, b), (da, af) = runs["before", s], runs["after", s]
        figures = [("UCS E [GPa]", b["ucs"]["young_modulus_pa"] / 1e9, af["ucs"]["young_modulus_pa"] / 1e9),
                   ("UCS ν", b["ucs"]["poisson_ratio"], af["ucs"]["poisson_ratio"]),
                   ("ball-plane initial stiffness [kN/mm]", b["ball_plane"]["initial_stiffness_n_per_m"] / 1e6,
                    af["ball_plane"]["initial_stiffness_n_per_m"] / 1e6)]
        for t in PEAKS:
            half = 0.5 * displacement_at_peak(os.path.join(db, t))
            figures.append(("%s force at half the peak displacement [N]" % t,
                            force_at(os.path.join(db, t), half), force_at(os.path.join(da, t), half)))
        for name, x, y in figures:
            change = (y - x) / x
            passed = abs(change) <= a.tolerance
            ok &= passed
            lines.append("| %d | %s | %.6g | %.6g | %+.3f %%%s |" % (s, name, x, y, 100 * change, "" if passed else " ✗"))
            result["pre_peak"].append({"seed": s, "figure": name, "before": x, "after": y, "passed": passed})
    lines += ["", "Peaks: the mean's move against half the seed-to-seed standard deviation:", "",
              "| test | before mean | after mean | move | ½ sd (before) | passed |", "|---|---|---|---|---|---|"]
    for t, key in PEAKS.items():
        xb = [runs["before", s][1][t][key] for s in a.seeds]
        xa = [runs["after", s][1][t][key] for s in a.seeds]
        mb, ma = statistics.mean(xb), statistics.mean(xa)
        half_sd = 0.5 * statistics.stdev(xb) if len(xb) > 1 else 0.0
        passed = abs(ma - mb) < half_sd
        ok &= passed
        lines.append("| %s | %.5g | %.5g | %+.3g | %.3g | %s |" % (t, mb, ma, ma - mb, half_sd, "yes" if passed else "no"))
        result["peaks"].append({"test": t, "before": xb, "after": xa, "half_sd": half_sd, "passed": passed})
    lines += ["", "Wall time, seed by seed [s] (before → after; one machine, one session):", ""]
    for s in a.seeds:
        parts = []
        for t in PEAKS:
            wb, wa = runs["before", s][1][t]["wall_seconds"], runs["after", s][1][t]["wall_seconds"]
            sb, sa = runs["before", s][1][t]["steps"], runs["after", s][1][t]["steps"]
            parts.append("%s %.1f → %.1f (%d → %d steps)" % (t, wb, wa, sb, sa))
        lines.append("- seed %d: %s" % (s, "; ".join(parts)))
    result["passed"] = ok
    lines += ["", "All checks passed." if ok else "**A check failed.**"]
    os.makedirs(a.out, exist_ok=True)
    open(os.path.join(a.out, "study.md"), "w").write("\n".join(lines) + "\n")
    json.dump(result, open(os.path.join(a.out, "study.json"), "w"), indent=1)
    print("\n".join(lines))
    sys.exit(0 if ok else 1)

if __name__ == "__main__":
    main()

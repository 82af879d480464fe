#!/usr/bin/env python3
"""Quasi-static loading-speed study (docs/validation.md, "Loading speed: the quasi-static checks"): runs one
paper test at several closing speeds and genesis seeds on a chosen specimen size, or reads runs made
already, and tabulates the result, its seed scatter, the force balance and the two checks' verdicts.

  tools/speed_study.py ball_plane --speeds 0.4 0.2 0.1 0.05 --seeds 1 2 --size 0.02 [--height 0.01]
  tools/speed_study.py --runs RUN_DIR ... [--scatter S] [--plot curves.png]

The checks: (1) the force balance, max |F_top - F_bottom| up to the peak below 2 % of the peak
(`force_imbalance_to_peak`), at every seed; (2) halving the speed moves the result by less than the
yardstick (the shift is the mean over the seeds run at both speeds, or the difference of the means where
no seed was): `--scatter` (in the result's own unit: MPa, MPa, kN) when given, else the seed range at the
faster speed (which needs two seeds there). With three or more speeds in a chain of halvings whose last
two shifts have the same sign and shrink, the shifts are extrapolated as a geometric series (each halving
moves the result by r times the one before, r = last shift / the one before it; the result is then
U(v) = U0 + c v^p with p = log2(1/r)): the slow limit U0, and the fastest speed whose own halving the
series puts below the yardstick, with the steps that check would take (a run there and one at half of
it; the steps grow as 1/v from the slowest run's). `--plot` draws the runs' load curves in one picture
(UCS: axial stress against axial strain; Brazilian and ball-plane: force against displacement), each
run's peak marked. `--secant-at S ...` (UCS only) reads the pre-peak response of each run at the given
axial stresses [MPa] (or `half`, half the run's own peak): secant E = S / ε_a and ν = ε_r / ε_a, both strains
from the measurement spheres at the first crossing of S, by the summary's own definitions (so `half` gives
the summary's `young_modulus_pa` and `poisson_ratio`), with each speed's mean over its seeds and each
halving's shift.

Writes OUT/study.md and OUT/study.json (default OUT: runs/speed_study/<test>; with --runs, the tables go to
stdout only unless --out is given). Exit status 2 on unreadable or mixed runs."""
import argparse, csv, json, math, os, re, subprocess, sys, statistics

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)

# What each test reports as its result, the unit the tables print it in, and its load curve.
RESULT = {"ucs": ("ucs_pa", 1e6, "MPa"), "brazilian": ("tensile_strength_pa", 1e6, "MPa"),
          "ball_plane": ("peak_force_n", 1e3, "kN")}
CURVE = {"ucs": ("axial_strain", 100.0, "axial strain (%)", "stress_pa", 1e6, "axial stress (MPa)"),
         "brazilian": ("displacement_m", 1e3, "displacement (mm)", "force_n", 1e3, "force (kN)"),
         "ball_plane": ("displacement_m", 1e3, "displacement (mm)", "force_n", 1e3, "force (kN)")}
BALANCE_LIMIT = 0.02


def fail(message):
    print("speed_study.py: error: " + message, file=sys.stderr)
    sys.exit(2)


def case_text(test, speed, seed, size, height):
    text = open(os.path.join(root, "examples", "gypsum", test + ".toml")).read()
    def sub(key, value):
        nonlocal text
        text, n = re.subn(r"(?m)^%s = .*$" % re.escape(key), "%s = %s" % (key, value), text)
        assert n == 1, key
    sub("closing_speed_m_per_s", repr(speed))
    sub("seed", str(seed))
    sub("diameter_m", repr(size))
    if height is not None:
        sub("height_m", repr(height))
    return text


def read_run(run_dir):
    """One row of the study from a finished lab run's summary.json."""
    path = os.path.join(run_dir, "summary.json")
    try:
        s = json.load(open(path))
    except (OSError, ValueError) as e:
        fail("%s: %s (is %s a finished lab-test run directory?)" % (path, e, run_dir))
    test = s.get("test")
    if test not in RESULT:
        fail("%s: \"test\" is %r; allowed: %s" % (path, test, ", ".join(sorted(RESULT))))
    for key in ("closing_speed_m_per_s", "force_imbalance_to_peak", RESULT[test][0]):
        if not isinstance(s.get(key), (int, float)):
            fail("%s: the number \"%s\" is missing" % (path, key))
    seed = (s.get("specimen") or {}).get("seed", s.get("seed"))
    return {"dir": run_dir, "test": test, "speed": s["closing_speed_m_per_s"], "seed": seed,
            "value": s[RESULT[test][0]], "imbalance": s["force_imbalance_to_peak"], "steps": s.get("steps", 0),
            "wall_seconds": s.get("wall_seconds", 0.0), "balls": s.get("balls"),
            "young_modulus_pa": s.get("young_modulus_pa"), "poisson_ratio": s.get("poisson_ratio"),
            "stiffness_n_per_m": s.get("stiffness_n_per_m")}


def is_halving(fast, slow):
    return abs(slow - fast / 2) <= 1e-9 * fast


def analyse(rows, scatter=None):
    """The checks' verdicts and the extrapolation, from rows of one test (read_run's). `scatter` is the
    yardstick of check (2) in the result's own unit [Pa or N]; None: the seed range at the faster speed."""
    speeds = sorted({r["speed"] for r in rows}, reverse=True)
    per = {}
    for v in speeds:
        r = [x for x in rows if x["speed"] == v]
        values = [x["value"] for x in r]
        per[v] = {"speed": v, "values": values, "seeds": [x["seed"] for x in r], "mean": statistics.mean(values),
                  "by_seed": {x["seed"]: x["value"] for x in r if x["seed"] is not None},
                  "range": max(values) - min(values) if len(values) > 1 else None,
                  "imbalance": max(x["imbalance"] for x in r),
                  "balance_passes": all(x["imbalance"] < BALANCE_LIMIT for x in r),
                  "steps": max(x["steps"] for x in r)}
    halvings = []
    for fast, slow in zip(speeds, speeds[1:]):
        if not is_halving(fast, slow):
            continue
        # Paired over the seeds run at both speeds where there are any (the seed scatter then stays out of
        # the shift), else the difference of the means.
        a, b = per[fast]["by_seed"], per[slow]["by_seed"]
        common = sorted(set(a) & set(b))
        if common:
            shift = statistics.mean(b[k] - a[k] for k in common)
        else:
            shift = per[slow]["mean"] - per[fast]["mean"]
        yardstick = scatter if scatter is not None else per[fast]["range"]
        halvings.append({"fast": fast, "slow": slow, "shift": shift, "paired_seeds": common,
                         "reference": statistics.mean(a[k] for k in common) if common else per[fast]["mean"],
                         "yardstick": yardstick, "passes": None if yardstick is None else abs(shift) < yardstick})
    out = {"speeds": [per[v] for v in speeds], "halvings": halvings, "extrapolation": None}
    # The geometric series of the last two halvings of one chain.
    if len(halvings) >= 2 and halvings[-2]["slow"] == halvings[-1]["fast"]:
        d1, d2 = halvings[-2]["shift"], halvings[-1]["shift"]
        if d1 != 0 and 0 < d2 / d1 < 1:
            r = d2 / d1
            last = halvings[-1]["slow"]
            limit = per[last]["mean"] + d2 * r / (1 - r)
            e = {"ratio": r, "exponent": math.log2(1 / r), "limit": limit, "from_speed": last}
            yardstick = halvings[-1]["yardstick"]
            if yardstick:
                # The halving of last/2^j moves the result by d2·r^(j+1): the first j where that is below the yardstick.
                j = 0
                while abs(d2) * r ** (j + 1) >= yardstick and j < 60:
                    j += 1
                v = last / 2 ** j
                e["fastest_passing_speed"] = v
                e["its_shift"] = d2 * r ** (j + 1)
                # Its check: a run at v and one at v/2, the steps ∝ 1/v from the slowest run's.
                e["steps_for_its_check"] = per[last]["steps"] * (last / v) * 3
            out["extrapolation"] = e
    return out


def report_lines(test, analysis):
    name, scale, unit = RESULT[test]
    f = lambda x: "%.5g" % (x / scale)
    lines = ["| speed (m/s) | %s per seed (%s) | mean | seed range | max imbalance to peak | check (1) | steps of the run |" % (name, unit),
             "|---|---|---|---|---|---|---|"]
    for s in analysis["speeds"]:
        lines.append("| %g | %s | %s | %s | %.2f %% | %s | %d |" % (
            s["speed"], ", ".join(f(v) for v in s["values"]), f(s["mean"]), "—" if s["range"] is None else f(s["range"]),
            100 * s["imbalance"], "passes" if s["balance_passes"] else "fails", s["steps"]))
    lines.append("")
    for h in analysis["halvings"]:
        verdict = ("no yardstick (one seed at %g m/s; give --scatter)" % h["fast"] if h["passes"] is None else
                   "check (2) %s for %g m/s" % ("passes" if h["passes"] else "fails", h["fast"]))
        against = "" if h["yardstick"] is None else " against %s %s (%.1f ×)" % (f(h["yardstick"]), unit, abs(h["shift"]) / h["yardstick"])
        paired = ("seed %s" % ", ".join(str(k) for k in h["paired_seeds"]) if h["paired_seeds"] else "the mean")
        lines.append("halving %g -> %g m/s moves %s by %s %s (%+.2f %%)%s: %s" % (
            h["fast"], h["slow"], paired, f(h["shift"]), unit, 100 * h["shift"] / h["reference"], against, verdict))
    e = analysis["extrapolation"]
    if e:
        lines.append("each halving moves it by %.3f × the one before (U = U0 + c·v^%.2f): slow limit %s %s" % (
            e["ratio"], e["exponent"], f(e["limit"]), unit))
        if "fastest_passing_speed" in e:
            lines.append("the fastest speed the series puts through check (2): %g m/s (its halving %s %s); checking it "
                         "takes about %.3g steps (a run there and one at half of it)" % (
                             e["fastest_passing_speed"], f(e["its_shift"]), unit, e["steps_for_its_check"]))
    return lines


def history_columns(run_dir, names):
    """The named columns of a run's history.csv as float lists, or None when it has no history."""
    path = os.path.join(run_dir, "history.csv")
    if not os.path.isfile(path):
        return None
    with open(path) as h:
        data = list(csv.DictReader(h))
    missing = [n for n in names if data and n not in data[0]]
    if missing:
        fail("%s: no column %s" % (path, ", ".join(missing)))
    return {n: [float(d[n]) for d in data] for n in names}


def value_at_first_crossing(y, level, last, v):
    """v where y first reaches level (at or before index last), linear between the two samples: the
    summary's own reading (src/lab/curves.cpp). None when y stays below it."""
    for i in range(min(last + 1, len(y))):
        if y[i] >= level:
            if i == 0 or y[i] == y[i - 1]:
                return v[i]
            t = (level - y[i - 1]) / (y[i] - y[i - 1])
            return v[i - 1] + t * (v[i] - v[i - 1])
    return None


def secants(rows, levels):
    """Secant E and ν of each UCS run at each level ('half' or a stress in Pa), by speed, with each
    halving's shift of the means."""
    out = {"levels": [], "speeds": [], "halvings": []}
    speeds = sorted({r["speed"] for r in rows}, reverse=True)
    readings = {}
    for r in rows:
        c = history_columns(r["dir"], ["stress_pa", "axial_strain_spheres", "radial_strain"])
        if c is None:
            print("speed_study.py: %s has no history.csv: left out of the secant table" % r["dir"], file=sys.stderr)
            continue
        stress = c["stress_pa"]
        peak = max(range(len(stress)), key=stress.__getitem__) if stress else 0
        for level in levels:
            s = 0.5 * stress[peak] if level == "half" else level
            ea = value_at_first_crossing(stress, s, peak, c["axial_strain_spheres"])
            er = value_at_first_crossing(stress, s, peak, c["radial_strain"])
            if ea and ea > 0:
                readings.setdefault(level, {}).setdefault(r["speed"], []).append((r["seed"], s / ea, er / ea))
    for level in levels:
        by_speed = readings.get(level, {})
        row = {"level": level, "cells": []}
        for v in speeds:
            got = by_speed.get(v)
            row["cells"].append(None if not got else {
                "speed": v, "seeds": [g[0] for g in got], "young_modulus_pa": statistics.mean(g[1] for g in got),
                "poisson_ratio": statistics.mean(g[2] for g in got)})
        row["shifts"] = []
        for a, b in zip(row["cells"], row["cells"][1:]):
            if a and b and is_halving(a["speed"], b["speed"]):
                row["shifts"].append({"fast": a["speed"], "slow": b["speed"],
                                      "young_modulus": b["young_modulus_pa"] / a["young_modulus_pa"] - 1,
                                      "poisson_ratio": b["poisson_ratio"] - a["poisson_ratio"]})
        out["levels"].append(row)
    out["speeds"] = speeds
    return out


def secant_lines(table):
    speeds = table["speeds"]
    shifts = [(a, b) for a, b in zip(speeds, speeds[1:]) if is_halving(a, b)]
    head = ["secant at"] + ["%g m/s" % v for v in speeds] + ["shift %g → %g" % s for s in shifts]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in table["levels"]:
        label = "half the peak" if row["level"] == "half" else "%.4g MPa" % (row["level"] / 1e6)
        cells = []
        for c in row["cells"]:
            cells.append("—" if c is None else "%.4g GPa, %.3f (seed %s)" % (
                c["young_modulus_pa"] / 1e9, c["poisson_ratio"], ", ".join(str(k) for k in c["seeds"])))
        found = {(h["fast"], h["slow"]): h for h in row["shifts"]}
        for s in shifts:
            h = found.get(s)
            cells.append("—" if h is None else "%+.1f %%, %+.3f" % (100 * h["young_modulus"], h["poisson_ratio"]))
        lines.append("| %s: E, ν | %s |" % (label, " | ".join(cells)))
    return lines


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    test = rows[0]["test"]
    xk, xs, xl, yk, ys, yl = CURVE[test]
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    for r in sorted(rows, key=lambda x: (-x["speed"], x["seed"] or 0)):
        c = history_columns(r["dir"], [xk, yk])
        if c is None:
            print("speed_study.py: %s has no history.csv: left out of the picture" % r["dir"], file=sys.stderr)
            continue
        x = [v * xs for v in c[xk]]
        y = [v / ys for v in c[yk]]
        label = "%g m/s" % r["speed"] + ("" if r["seed"] is None else ", seed %s" % r["seed"])
        line, = ax.plot(x, y, lw=1.2, label=label)
        k = max(range(len(y)), key=y.__getitem__)
        ax.plot([x[k]], [y[k]], "o", color=line.get_color(), ms=4)
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    ax.set_title("%s: load curves by closing speed" % test.replace("_", "–"))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)


def write_outputs(out, rows, analysis, lines):
    os.makedirs(out, exist_ok=True)
    json.dump({"runs": rows, "analysis": analysis}, open(os.path.join(out, "study.json"), "w"), indent=2)
    open(os.path.join(out, "study.md"), "w").write("\n".join(lines) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("test", nargs="?", choices=sorted(RESULT))
    ap.add_argument("--speeds", type=float, nargs="+")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--size", type=float, help="specimen diameter [m]")
    ap.add_argument("--height", type=float, help="cylinder height [m] (UCS, Brazilian)")
    ap.add_argument("--runs", nargs="+", metavar="RUN_DIR", help="tabulate these finished runs instead of running")
    ap.add_argument("--scatter", type=float, help="check (2)'s yardstick in MPa (UCS, Brazilian) or kN (ball-plane)")
    ap.add_argument("--plot", metavar="PNG", help="the runs' load curves in one picture")
    ap.add_argument("--secant-at", nargs="+", metavar="S",
                    help="UCS: secant E and ν of each run at these axial stresses [MPa], or 'half' (half its own peak)")
    ap.add_argument("--exe", default=os.path.join(root, "build", "crushlab"))
    ap.add_argument("--out")
    ap.add_argument("--threads", type=int, default=0)
    a = ap.parse_args()
    if a.runs:
        rows = [read_run(d) for d in a.runs]
        tests = {r["test"] for r in rows}
        if len(tests) != 1:
            fail("the runs are of different tests (%s); a study is of one" % ", ".join(sorted(tests)))
        test = tests.pop()
    else:
        if a.test is None or not a.speeds or a.size is None:
            fail("give TEST --speeds ... --size D to run a study, or --runs RUN_DIR ... to read one")
        test = a.test
        a.out = a.out or os.path.join(root, "runs", "speed_study", test)
        os.makedirs(a.out, exist_ok=True)
        rows = []
        for speed in a.speeds:
            for seed in a.seeds:
                name = "v%g_seed%d" % (speed, seed)
                case = os.path.join(a.out, name + ".toml")
                open(case, "w").write(case_text(test, speed, seed, a.size, a.height))
                cmd = [a.exe, "run", case, "--out", os.path.join(a.out, name), "--force", "--quiet"]
                if a.threads:
                    cmd += ["--threads", str(a.threads)]
                print("running", " ".join(cmd), file=sys.stderr, flush=True)
                subprocess.run(cmd, check=True)
                rows.append(read_run(os.path.join(a.out, name)))
    scatter = None if a.scatter is None else a.scatter * RESULT[test][1]
    analysis = analyse(rows, scatter)
    lines = report_lines(test, analysis)
    if a.secant_at:
        if test != "ucs":
            fail("--secant-at reads the UCS test's pre-peak response; these runs are of the %s test" % test)
        levels = []
        for text in a.secant_at:
            try:
                levels.append("half" if text == "half" else float(text) * 1e6)
            except ValueError:
                fail("--secant-at: %r is neither a stress in MPa nor 'half'" % text)
            if levels[-1] != "half" and not levels[-1] > 0:
                fail("--secant-at: %r must be a stress above 0 MPa" % text)
        analysis["secants"] = secants(rows, levels)
        lines += [""] + secant_lines(analysis["secants"])
    if a.out:
        write_outputs(a.out, rows, analysis, lines)
    if a.plot:
        plot(rows, a.plot)
    print("\n".join(lines))


if __name__ == "__main__":
    main()

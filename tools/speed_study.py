#!/usr/bin/env python3
"""Quasi-static loading-speed study (docs/validation.md): runs one paper test at several closing speeds
and genesis seeds on a chosen specimen size and tabulates the peak, its seed scatter and the force
balance. Usage:
  tools/speed_study.py ball_plane --speeds 0.4 0.2 0.1 0.05 --seeds 1 2 --size 0.02 [--height 0.01]
Writes <out>/study.md and <out>/study.json (default out: runs/speed_study/<test>)."""
import argparse, json, os, re, subprocess, sys, statistics

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)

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

def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("test", choices=["ucs", "brazilian", "ball_plane"])
    ap.add_argument("--speeds", type=float, nargs="+", required=True)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--size", type=float, required=True, help="specimen diameter [m]")
    ap.add_argument("--height", type=float, help="cylinder height [m] (UCS, Brazilian)")
    ap.add_argument("--exe", default=os.path.join(root, "build", "crushlab"))
    ap.add_argument("--out")
    ap.add_argument("--threads", type=int, default=0)
    a = ap.parse_args()
    out = a.out or os.path.join(root, "runs", "speed_study", a.test)
    os.makedirs(out, exist_ok=True)
    key = {"ucs": "ucs_pa", "brazilian": "tensile_strength_pa", "ball_plane": "peak_force_n"}[a.test]
    rows = []
    for speed in a.speeds:
        for seed in a.seeds:
            name = "v%g_seed%d" % (speed, seed)
            case = os.path.join(out, name + ".toml")
            open(case, "w").write(case_text(a.test, speed, seed, a.size, a.height))
            cmd = [a.exe, "run", case, "--out", os.path.join(out, name), "--force", "--quiet"]
            if a.threads:
                cmd += ["--threads", str(a.threads)]
            print("running", " ".join(cmd), file=sys.stderr, flush=True)
            subprocess.run(cmd, check=True)
            s = json.load(open(os.path.join(out, name, "summary.json")))
            rows.append({"speed": speed, "seed": seed, "value": s[key], "imbalance": s["force_imbalance_to_peak"],
                         "steps": s["steps"], "wall_seconds": s["wall_seconds"], "balls": s["balls"],
                         "young_modulus_pa": s.get("young_modulus_pa"), "poisson_ratio": s.get("poisson_ratio"),
                         "stiffness_n_per_m": s.get("stiffness_n_per_m")})
    json.dump(rows, open(os.path.join(out, "study.json"), "w"), indent=2)
    lines = ["| speed (m/s) | %s per seed | mean | seed scatter | max imbalance to peak | steps | wall s |" % key,
             "|---|---|---|---|---|---|---|"]
    means = {}
    for speed in a.speeds:
        r = [x for x in rows if x["speed"] == speed]
        vals = [x["value"] for x in r]
        means[speed] = statistics.mean(vals)
        lines.append("| %g | %s | %.5g | %.5g | %.2f %% | %d | %.0f |" % (
            speed, ", ".join("%.5g" % v for v in vals), means[speed], max(vals) - min(vals),
            100 * max(x["imbalance"] for x in r), r[0]["steps"], sum(x["wall_seconds"] for x in r)))
    lines.append("")
    for fast, slow in zip(a.speeds, a.speeds[1:]):
        if abs(slow - fast / 2) < 1e-12 * fast:
            lines.append("halving %g -> %g m/s moves the mean by %.5g" % (fast, slow, means[slow] - means[fast]))
    open(os.path.join(out, "study.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))

if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The report of bench/run.sh: JSON of every run, a Markdown table with the targets of
docs/performance.md, and the scaling plot (time per joint-step and peak RSS against the ball count).

    tools/bench_report.py OUT.json "MACHINE" RUNS.jsonl
"""
import json
import statistics
import sys

# Peer record, used when LAMMPS did not run in this benchmark (bench/peers: LAMMPS gran/hooke/history on the
# 30,087-ball cylinder, 3.05 pairs per ball): contact-steps per second on 1 core and on 2 MPI ranks.
LAMMPS_CONTACT_STEPS = {1: 7.34e6 * 3.05, 2: 1.23e7 * 3.05}


def best(runs, **match):
    hits = [r for r in runs if all(r.get(k) == v for k, v in match.items())]
    return max(hits, key=lambda r: r["ball_steps_per_second"]) if hits else None


def spread(runs, **match):
    values = [r["ball_steps_per_second"] for r in runs if all(r.get(k) == v for k, v in match.items())]
    return (statistics.median(values), len(values)) if values else (None, 0)


def main():
    path, machine, runs_path = sys.argv[1:4]
    runs = [json.loads(line) for line in open(runs_path) if line.strip()]
    with open(path, "w") as f:
        json.dump({"machine": machine, "runs": runs}, f, indent=2)
    timed = [r for r in runs if r["set"] != "micro"]
    md = [f"Machine: {machine}. Each row: the best of the repeats (median beside it).", "",
          "| set | model | balls | threads | steps | ball-steps/s (best) | median | runs | pair-steps/s | per ball | peak RSS |",
          "|---|---|---|---|---|---|---|---|---|---|---|"]
    keys = []
    for r in timed:
        key = (r["set"], r["model"], r["balls"], r["threads"])
        if key not in keys:
            keys.append(key)
    for s, model, balls, threads in keys:
        r = best(timed, set=s, model=model, balls=balls, threads=threads)
        median, count = spread(timed, set=s, model=model, balls=balls, threads=threads)
        if model in ("linear", "lammps_gran_hooke_history"):
            pairs, per = f"{r['contact_steps_per_second']:.3g}", f"{r['contacts_per_ball']:.2f} contacts"
        elif model == "yade_jcfpm":
            pairs, per = f"{r['ball_steps_per_second'] * r['joints'] / r['balls']:.3g}", f"{r['joints'] / r['balls']:.2f} bonds"
        else:
            pairs, per = f"{r['joint_steps_per_second']:.3g}", f"{r['joints_per_ball']:.2f} joints"
        rss = f"{r['peak_rss_kb'] / 1024:.0f} MB" if "peak_rss_kb" in r else "—"
        md.append(f"| {s} | {model} | {balls} | {threads} | {r['steps']} | {r['ball_steps_per_second']:.3g} | "
                  f"{median:.3g} | {count} | {pairs} | {per} | {rss} |")

    md += ["", "| target | measured | |", "|---|---|---|"]
    for t in (1, 2):
        ours, yade = best(timed, set="peer", threads=t), best(timed, set="yade", threads=t)
        if ours and yade:
            ratio = ours["ball_steps_per_second"] / yade["ball_steps_per_second"]
            md.append(f"| flat joint ≥ 10 × Yade JCFpm, {t} thread(s) ({ours['joints_per_ball'] * ours['balls']:.0f} joints "
                      f"against {yade['joints']} bonds) | {ratio:.2f} × | {'met' if ratio >= 10 else 'missed'} |")
    for t in (1, 2):
        lab, yade = best(timed, set="lab-window", threads=t), best(timed, set="yade", threads=t)
        if lab and yade:
            ratio = lab["ball_steps_per_second"] / yade["ball_steps_per_second"]
            md.append(f"| lab window (quick ball-plane over its peak, {lab['window']['cracks']} cracks, "
                      f"{lab['window']['deletions']} deletions) ≥ 10 × Yade JCFpm's bench rate, {t} thread(s) | "
                      f"{ratio:.2f} × | {'met' if ratio >= 10 else 'missed'} |")
    for model, s in (("flat_joint", "peer"), ("linear", "linear"), ("lab window", "lab-window")):
        one, two = best(timed, set=s, threads=1), best(timed, set=s, threads=2)
        if one and two:
            ratio = two["ball_steps_per_second"] / one["ball_steps_per_second"]
            md.append(f"| {model}: 2 threads ≥ 1.8 × 1 thread | {ratio:.2f} | {'met' if ratio >= 1.8 else 'missed'} |")
    for t in (1, 2):
        lin, lmp = best(timed, set="linear", threads=t), best(timed, set="lammps", threads=t)
        if lin:
            if lmp:
                ref, said = lmp["contact_steps_per_second"], f"{lmp['contact_steps_per_second']:.3g} in this run, {lmp['contacts_per_ball']:.2f} contacts per ball"
            else:
                ref, said = LAMMPS_CONTACT_STEPS[t], f"{LAMMPS_CONTACT_STEPS[t]:.3g}, peer record"
            ratio = lin["contact_steps_per_second"] / ref
            md.append(f"| linear contact-steps/s ≥ LAMMPS gran/hooke/history ({said}), {t} thread(s) against {t} "
                      f"{'core' if t == 1 else 'ranks'} | {lin['contact_steps_per_second']:.3g} ({lin['contacts_per_ball']:.2f} "
                      f"contacts per ball; {ratio:.2f} ×) | {'met' if ratio >= 1 else 'missed'} |")

    series = sorted((r for r in timed if r["set"] == "series"), key=lambda r: r["balls"])
    if len(series) >= 2:
        ns = [1e9 / r["joint_steps_per_second"] for r in series]
        mean = statistics.mean(ns)
        worst = max(abs(v / mean - 1) for v in ns)
        md.append(f"| time per joint-step within 30 % from {series[0]['balls']:,} to {series[-1]['balls']:,} balls "
                  f"(2 threads) | {min(ns):.1f}–{max(ns):.1f} ns, at most {100 * worst:.0f} % from the mean | "
                  f"{'met' if worst <= 0.3 else 'missed'} |")
        x = [r["balls"] for r in series]
        y = [r["peak_rss_kb"] * 1024 for r in series]
        xm, ym = statistics.mean(x), statistics.mean(y)
        slope = sum((a - xm) * (b - ym) for a, b in zip(x, y)) / sum((a - xm) ** 2 for a in x)
        md.append(f"| memory ≤ 2 KB per ball (slope of peak RSS, least squares over the series) | {slope:.0f} bytes per ball "
                  f"(intercept {(ym - slope * xm) / 2**20:.0f} MiB); the engine's own count: "
                  f"{series[-1]['bytes_per_ball']:.0f} | {'met' if slope <= 2048 else 'missed'} |")
        md += ["", "| balls | joints per ball | steps | ns per joint-step | ns per ball-step | peak RSS |", "|---|---|---|---|---|---|"]
        for r, v in zip(series, ns):
            md.append(f"| {r['balls']:,} | {r['joints_per_ball']:.3f} | {r['steps']} | {v:.1f} | "
                      f"{1e9 / r['ball_steps_per_second']:.0f} | {r['peak_rss_kb'] / 1024:.0f} MB |")
        plot_series(series, ns, path[:-5] + "-scaling.png", machine)

    micro = next((r for r in runs if r["set"] == "micro"), None)
    if micro:
        md += ["", "| micro-benchmark | threads | result |", "|---|---|---|"]
        for b in micro["benchmarks"]:
            parts = b["name"].split("/")
            name = parts[0]
            threads = parts[1] if len(parts) > 1 and parts[1].isdigit() else "1"
            if "elements_per_second" in b:
                md.append(f"| {name} (paper's layout, hinge line inside) | {threads} | "
                          f"{b['elements_per_second']:.3g} elements/s |")
            elif "bytes_per_second" in b:
                md.append(f"| {name} | {threads} | {b['bytes_per_second'] / 1e9:.1f} GB/s |")
            elif "joint_steps_per_second" in b:
                md.append(f"| {name} (8,000 bonded balls) | {threads} | {b['joint_steps_per_second']:.3g} joint-steps/s, "
                          f"{b['ball_steps_per_second']:.3g} ball-steps/s |")
    with open(path[:-5] + ".md", "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))


def plot_series(series, ns, png, machine):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("bench_report: matplotlib is missing; no scaling plot", file=sys.stderr)
        return
    balls = [r["balls"] for r in series]
    mean = statistics.mean(ns)
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    a.plot(balls, ns, "o-", color="C0", label="crushlab flat joint, 2 threads")
    a.axhspan(0.7 * mean, 1.3 * mean, color="C0", alpha=0.12, label="mean ± 30 %")
    a.set_xscale("log")
    a.set_ylim(0, 1.6 * max(ns))
    a.set_xlabel("balls (a dense packing of 8,000, tiled)")
    a.set_ylabel("wall time per joint-step [ns]")
    a.legend(loc="lower right")
    a.grid(alpha=0.3)
    b.plot(balls, [r["peak_rss_kb"] / 1024 for r in series], "s-", color="C1")
    b.set_xlabel("balls")
    b.set_ylabel("peak RSS [MiB]")
    b.grid(alpha=0.3)
    fig.suptitle(f"Bonded step against size — {machine}", fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    main()

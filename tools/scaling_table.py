#!/usr/bin/env python3
"""The thread-scaling table of bench/scaling.sh: reads the `crushlab bench --lab` JSON lines it wrote (one
per window and thread count) and the STREAM triad's Google Benchmark JSON, writes PREFIX.json and PREFIX.md.
Per window (the run's step it starts from): ball-steps/s, the speed-up over the same window on 1 thread,
the parallel efficiency (speed-up / threads), the shares of the joint kernels and the gather, and the triad's
bandwidth and speed-up at the same thread count. Usage:
  tools/scaling_table.py RUNS.jsonl TRIAD.json PREFIX"""
import json, os, platform, sys
from datetime import datetime, timezone


def triad_by_threads(path):
    out = {}
    for b in json.load(open(path)).get("benchmarks", []):
        parts = b["name"].split("/")
        if parts[0] == "BM_StreamTriad" and len(parts) > 1 and parts[1].isdigit() and "bytes_per_second" in b:
            out[int(parts[1])] = max(out.get(int(parts[1]), 0.0), b["bytes_per_second"])
    return out


def windows(runs):
    """Runs grouped by where their window starts, in the order first seen."""
    groups = {}
    for r in runs:
        groups.setdefault((r.get("from_run_dir", ""), r["start_step"]), []).append(r)
    return groups


def table(runs, triad):
    md = []
    for (run_dir, start), rs in windows(runs).items():
        rs = sorted(rs, key=lambda r: r["threads"])
        one = next((r for r in rs if r["threads"] == 1), None)
        first = rs[0]
        where = f"from the checkpoint of `{run_dir}`" if run_dir else "from the beginning"
        md += ["", f"**Window at step {start:,}** ({where}, {first['steps']:,} steps; {first['balls']:,} balls, "
                   f"{first['window']['joints_per_step']:,.0f} joints a step, {first['window']['cracks']:,} cracks and "
                   f"{first['window']['deletions']:,} deletions in it; peak force {first['peak_force_n']['before_window']:.1f} N "
                   f"before it, {first['peak_force_n']['after_window']:.1f} N after it)", "",
               "| threads | wall time | ball-steps/s | speed-up | efficiency | joint kernels | gather | triad | triad speed-up |",
               "|---|---|---|---|---|---|---|---|---|"]
        for r in rs:
            t = r["threads"]
            rate = r["ball_steps_per_second"]
            sec = r["window"]["seconds"]
            wall = r["window"]["wall_s"]
            up = f"{rate / one['ball_steps_per_second']:.2f} ×" if one else "—"
            eff = f"{rate / one['ball_steps_per_second'] / t:.0%}" if one else "—"
            tri = f"{triad[t] / 1e9:.1f} GB/s" if t in triad else "—"
            tri_up = f"{triad[t] / triad[1]:.2f} ×" if t in triad and 1 in triad else "—"
            md.append(f"| {t} | {wall:.2f} s | {rate:.3g} | {up} | {eff} | {sec['joints'] / wall:.0%} | "
                      f"{sec['gather'] / wall:.0%} | {tri} | {tri_up} |")
    return md


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    runs = [json.loads(line) for line in open(sys.argv[1]) if line.strip()]
    if not runs:
        sys.exit(f"{sys.argv[1]}: no bench runs in it")
    triad = triad_by_threads(sys.argv[2])
    prefix = sys.argv[3]
    stamp = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    machine = f"{platform.node()}, {os.cpu_count()} cores, {platform.processor() or platform.machine()}"
    with open(prefix + ".json", "w") as f:
        json.dump({"date": stamp, "machine": machine, "runs": runs,
                   "triad_bytes_per_second": {str(k): v for k, v in sorted(triad.items())}}, f, indent=1)
    md = [f"# Thread scaling of `{runs[0]['case']}` ({stamp})", "", f"Machine: {machine}; kernels: {runs[0]['kernel_isa']}."]
    md += table(runs, triad)
    with open(prefix + ".md", "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Stepping from Python against the command line (issue 24: at most 2 % over the CLI for chunks of 100
steps or more). Interleaved runs, each in a fresh process, on one lab case and its cached specimen:

  cli      crushlab bench --lab CASE --warmup-steps W --steps S   (LabTest::step in C++: the engine and the
           test's measurements)
  chunks   crushlab.Simulation(CASE), W steps untimed, then S steps as sim.step(CHUNK) calls, timed
  whole    the same as one sim.step(S) call (the engine alone, the module's own loop)

    bench/python_chunks.py [--case CASE] [--steps S] [--warmup W] [--chunk C] [--repeats R] [--threads T]

Prints one JSON line per run and a summary (medians, chunks/cli and chunks/whole). Run it on an otherwise
idle machine, with build/python on PYTHONPATH (./dev python bench/python_chunks.py). Not run by the test
suite.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

PY_RUN = r"""
import json, sys, time
import crushlab
case, warmup, steps, chunk, threads = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
crushlab.set_threads(threads)
sim = crushlab.Simulation(case)
sim.step(warmup)
t0 = time.perf_counter()
if chunk > 0:
    for _ in range(steps // chunk):
        sim.step(chunk)
else:
    sim.step(steps)
wall = time.perf_counter() - t0
print(json.dumps({"wall_s": wall, "ball_steps_per_second": sim.ball_count * steps / wall}))
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--case", default=os.path.join(ROOT, "examples", "gypsum", "ball_plane.toml"))
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--warmup", type=int, default=500)
    ap.add_argument("--chunk", type=int, default=100)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "crushlab"))
    a = ap.parse_args()
    env = dict(os.environ)
    env["PYTHONPATH"] = os.path.join(ROOT, "build", "python") + (":" + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    results = {"cli": [], "chunks": [], "whole": []}
    for rep in range(a.repeats):
        for kind in results:  # interleaved: one of each per repeat
            if kind == "cli":
                cmd = [a.exe, "bench", "--lab", a.case, "--warmup-steps", str(a.warmup), "--steps", str(a.steps),
                       "--threads", str(a.threads)]
            else:
                chunk = a.chunk if kind == "chunks" else 0
                cmd = [sys.executable, "-c", PY_RUN, a.case, str(a.warmup), str(a.steps), str(chunk), str(a.threads)]
            r = subprocess.run(cmd, capture_output=True, text=True, env=env)
            if r.returncode != 0:
                sys.exit("%s failed:\n%s" % (kind, r.stderr))
            j = json.loads(r.stdout)
            results[kind].append(j["wall_s"])
            print(json.dumps({"repeat": rep, "kind": kind, "wall_s": j["wall_s"]}), flush=True)
    med = {k: statistics.median(v) for k, v in results.items()}
    print(json.dumps({"median_wall_s": med, "chunks_over_cli": med["chunks"] / med["cli"],
                      "chunks_over_whole": med["chunks"] / med["whole"], "steps": a.steps, "chunk": a.chunk,
                      "threads": a.threads, "case": a.case}))


if __name__ == "__main__":
    main()

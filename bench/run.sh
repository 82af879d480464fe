#!/usr/bin/env bash
# The standard benchmark set: the linear model on a 30,000-ball dense packing at 1 and 2 threads, and a
# size series on 2 threads. Writes bench/results/<date>.json and .md. Run one benchmark at a time on a
# quiet machine (nothing else building).
#   bench/run.sh [--balls N] [--steps S]
set -euo pipefail
cd "$(dirname "$0")/.."
balls=30000
steps=1000
while [ $# -gt 0 ]; do
  case "$1" in
    --balls) balls=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    *) echo "usage: bench/run.sh [--balls N] [--steps S]" >&2; exit 2 ;;
  esac
done
exe=build/crushlab
out=bench/results
mkdir -p "$out"
stamp=$(date -u +%Y-%m-%d)
json="$out/$stamp.json"
runs=()
for t in 1 2; do
  echo "bench: linear, $balls balls, $steps steps, $t thread(s)" >&2
  runs+=("$("$exe" bench --model linear --balls "$balls" --steps "$steps" --threads "$t")")
done
for n in 3000 10000; do
  echo "bench: linear, $n balls, $steps steps, 2 threads" >&2
  runs+=("$("$exe" bench --model linear --balls "$n" --steps "$steps" --threads 2)")
done
machine="$(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores, $(free -g | awk '/Mem:/ {print $2}') GiB"
python3 - "$json" "$machine" "${runs[@]}" <<'PY'
import json, sys
path, machine, *runs = sys.argv[1:]
runs = [json.loads(r) for r in runs]
doc = {"machine": machine, "runs": runs}
with open(path, "w") as f:
    json.dump(doc, f, indent=2)
md = [f"Machine: {machine}", "",
      "| model | balls | threads | steps | ball-steps/s | contact-steps/s | contacts/ball | bytes/ball |",
      "|---|---|---|---|---|---|---|---|"]
for r in runs:
    md.append(f"| {r['model']} | {r['balls']} | {r['threads']} | {r['steps']} | {r['ball_steps_per_second']:.3g} | "
              f"{r['contact_steps_per_second']:.3g} | {r['contacts_per_ball']:.2f} | {r['bytes_per_ball']:.0f} |")
one = next((r for r in runs if r["threads"] == 1), None)
two = next((r for r in runs if r["threads"] == 2 and one and r["balls"] == one["balls"]), None)
if one and two:
    md += ["", f"2 threads / 1 thread: {two['ball_steps_per_second'] / one['ball_steps_per_second']:.2f}"]
with open(path[:-5] + ".md", "w") as f:
    f.write("\n".join(md) + "\n")
print("\n".join(md))
PY

#!/usr/bin/env bash
# Thread scaling of a lab run (docs/performance.md, "Scaling and memory"): fixed step windows of one lab-test
# case, from the beginning or from the checkpoints of runs of it (before and after the peak), stepped at each
# thread count, with the STREAM triad at the same thread counts in the same run. The prepared script for a
# machine with more cores than this one: it needs only build/crushlab (and build/crushlab_microbench for the
# triad), the case's specimen in the cache or time for its genesis, and the run directories named.
#   bench/scaling.sh [--case CASE.toml] [--from-run DIR]... [--threads "1 2 4 8 16"] [--steps S]
#                    [--warmup-steps W] [--out PREFIX]
# Defaults: the main job's case (examples/gypsum/ball_plane.toml), a window from the beginning after W = 2,000
# untimed steps when no --from-run is given, 2,000 timed steps, threads 1, 2, 4, 8, 16 up to the machine's
# cores (nproc). Writes PREFIX.json (every bench JSON, tagged) and PREFIX.md (a table per window: ball-steps/s,
# the speed-up over 1 thread, the parallel efficiency, the stages' shares and the triad's bandwidth and
# speed-up); PREFIX defaults to bench/results/<date>-threads.
# A checkpoint to start from: `crushlab run CASE --out DIR --stop-at-step N` stops with one at step N, and a copy
# of DIR resumed with a later --stop-at-step gives another; `crushlab bench --lab --from-run DIR` starts from it
# to the bit (docs/manual.md).
set -euo pipefail
cd "$(dirname "$0")/.."
case_file=examples/gypsum/ball_plane.toml
runs=()
threads="1 2 4 8 16"
steps=2000
warmup=2000
prefix="bench/results/$(date -u +%Y-%m-%d)-threads"
usage='usage: bench/scaling.sh [--case CASE.toml] [--from-run DIR]... [--threads "1 2 ..."] [--steps S] [--warmup-steps W] [--out PREFIX]'
while [ $# -gt 0 ]; do
  case "$1" in
    --case) case_file=$2; shift 2 ;;
    --from-run) runs+=("$2"); shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --warmup-steps) warmup=$2; shift 2 ;;
    --out) prefix=$2; shift 2 ;;
    *) echo "$usage" >&2; exit 2 ;;
  esac
done
exe=build/crushlab
[ -x "$exe" ] || { echo "bench/scaling.sh: $exe is missing; run ./dev build first" >&2; exit 2; }
[ -f "$case_file" ] || { echo "bench/scaling.sh: --case $case_file: no such file" >&2; exit 2; }
for d in "${runs[@]}"; do
  [ -f "$d/checkpoint.clc" ] || { echo "bench/scaling.sh: --from-run $d: no checkpoint (checkpoint.clc) in it" >&2; exit 2; }
done
cores=$(nproc)
counts=()
for t in $threads; do
  case "$t" in ''|*[!0-9]*|0) echo "bench/scaling.sh: --threads \"$threads\": each count a whole number ≥ 1" >&2; exit 2 ;; esac
  if [ "$t" -le "$cores" ]; then counts+=("$t"); else echo "bench/scaling.sh: skipping $t threads (this machine has $cores cores)" >&2; fi
done
mkdir -p "$(dirname "$prefix")"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
: > "$work/all.jsonl"
windows=("${runs[@]}")
[ ${#windows[@]} -eq 0 ] && windows=("")
for d in "${windows[@]}"; do
  from=(); [ -n "$d" ] && from=(--from-run "$d")
  for t in "${counts[@]}"; do
    echo "bench/scaling.sh: ${d:-from the beginning}: $steps steps after $warmup, $t thread(s)" >&2
    "$exe" bench --lab "$case_file" "${from[@]}" --warmup-steps "$warmup" --steps "$steps" --threads "$t" > "$work/run.json"
    python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); j["from_run_dir"]=sys.argv[2]; print(json.dumps(j))' \
      "$work/run.json" "$d" >> "$work/all.jsonl"
  done
done
if [ -x build/crushlab_microbench ]; then
  echo "bench/scaling.sh: STREAM triad" >&2
  build/crushlab_microbench --benchmark_filter='BM_StreamTriad' --benchmark_format=json \
    --benchmark_out="$work/triad.json" --benchmark_out_format=json > /dev/null
else
  echo '{"benchmarks": []}' > "$work/triad.json"
fi
python3 tools/scaling_table.py "$work/all.jsonl" "$work/triad.json" "$prefix"
echo "bench/scaling.sh: wrote $prefix.json and $prefix.md" >&2

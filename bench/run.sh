#!/usr/bin/env bash
# The standard benchmark set (docs/performance.md), one benchmark at a time; run it on a quiet machine.
#   - flat joints on the peer packing (bench/peers/cylinder_30087.xyzr.gz, 30,087 balls) bonded at
#     g_i = 0.2 mm, at 1 and 2 threads, and Yade JCFpm on the very same packing at intR = 1.154 (the same
#     bond count) in the same run when `yade` is installed;
#   - linear contacts on the peer packing compressed by 0.5 % with a frozen 2.4 mm shell (the LAMMPS reference
#     deck's set-up, bench/peers/lammps_granular_bench.in), at 1 and 2 threads, and LAMMPS gran/hooke/history on
#     the very same balls (1 core, 2 MPI ranks) in the same run when `lmp` is installed; and linear contacts on a
#     dense random packing of 30,000 balls in a box (linear-box);
#   - a window of a lab run that breaks (lab-window): the quick ball-plane case bench/cases/ball_plane_quick.toml,
#     steps 30,001-40,000 (over its peak, with walls, cracks and deletions; the first 30,000 untimed), 1 and 2 threads;
#   - flat joints on the 50 mm ball-plane sphere when a specimen file is given (--specimen);
#   - the peer packing on 1 thread with the intact-joint kernel's AVX2 and SSE2 instances (peer-v3,
#     peer-base), where this CPU runs them;
#   - the scaling series: a bonded dense packing of 8,000 balls tiled 1³ … 5³ times (8,000 to 1,000,000
#     balls) on 2 threads, with the peak RSS of each run (the memory slope) and a plot;
#   - the micro-benchmarks (Google Benchmark): the STREAM triad (memory bandwidth) and the bonded step with
#     the intact-joint kernel against the reference path.
# Every crushlab and Yade measurement is repeated (--repeat, default 2) and the best run is compared: the
# machine is a virtual one whose speed moves between runs. Writes bench/results/<date>.json, .md and
# <date>-scaling.png (<date>-2 and so on for later runs of the same day).
#   bench/run.sh [--steps S] [--yade-steps S] [--repeat R] [--specimen FILE.clb] [--tiles "1 2 3 4 5"]
#                [--tile-balls N] [--no-yade] [--no-lammps] [--lammps-steps S]
set -euo pipefail
cd "$(dirname "$0")/.."
steps=1000
yade_steps=1000
repeat=2
specimen=""
tiles="1 2 3 4 5"
tile_balls=8000
use_yade=1
use_lammps=1
lammps_steps=5000
usage='usage: bench/run.sh [--steps S] [--yade-steps S] [--repeat R] [--specimen FILE.clb] [--tiles "1 2 ..."] [--tile-balls N] [--no-yade] [--no-lammps] [--lammps-steps S]'
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --yade-steps) yade_steps=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --specimen) specimen=$2; shift 2 ;;
    --tiles) tiles=$2; shift 2 ;;
    --tile-balls) tile_balls=$2; shift 2 ;;
    --no-yade) use_yade=0; shift ;;
    --no-lammps) use_lammps=0; shift ;;
    --lammps-steps) lammps_steps=$2; shift 2 ;;
    *) echo "$usage" >&2; exit 2 ;;
  esac
done
exe=build/crushlab
[ -x "$exe" ] || { echo "bench/run.sh: $exe is missing; run ./dev build first" >&2; exit 2; }
out=bench/results
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
gunzip -c bench/peers/cylinder_30087.xyzr.gz > "$work/cylinder_30087.xyzr"
stamp=$(date -u +%Y-%m-%d)
# A second run on the same day keeps the first: <date>-2, -3, ...
if [ -e "$out/$stamp.json" ]; then
  k=2
  while [ -e "$out/$stamp-$k.json" ]; do k=$((k + 1)); done
  stamp="$stamp-$k"
fi
json="$out/$stamp.json"
runs=()
# bench <set> <crushlab bench arguments...>: one run, its JSON tagged with the set and the peak RSS.
bench() {
  local set=$1; shift
  echo "bench: $set: $*" >&2
  /usr/bin/time -f '%M' -o "$work/rss" "$exe" bench "$@" > "$work/run.json"
  runs+=("$(python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); j["peak_rss_kb"]=int(open(sys.argv[2]).read().split()[-1]); j["set"]=sys.argv[3]; print(json.dumps(j))' "$work/run.json" "$work/rss" "$set")")
}
for r in $(seq "$repeat"); do
  for t in 1 2; do bench peer --model flat_joint --packing "$work/cylinder_30087.xyzr" --steps "$steps" --threads "$t"; done
  for t in 1 2; do bench linear --model linear --packing "$work/cylinder_30087.xyzr" --frozen-shell 2.4e-3 --steps "$steps" --threads "$t"; done
  for t in 1 2; do bench linear-box --model linear --balls 30000 --steps "$steps" --threads "$t"; done
  # A window of a lab run that breaks: the quick ball-plane test over its peak (walls, cracks, deletions).
  for t in 1 2; do bench lab-window --lab bench/cases/ball_plane_quick.toml --warmup-steps 30000 --steps 10000 --threads "$t"; done
  [ -n "$specimen" ] && bench specimen --model flat_joint --specimen "$specimen" --steps "$steps" --threads 2
  # The intact-joint kernel's narrower instances (AVX2, SSE2) on the same packing, where the CPU runs them.
  for isa in v3 base; do
    if "$exe" bench --model flat_joint --balls 200 --steps 1 --kernel-isa "$isa" > /dev/null 2>&1; then
      bench "peer-$isa" --model flat_joint --packing "$work/cylinder_30087.xyzr" --steps "$steps" --threads 1 --kernel-isa "$isa"
    fi
  done
done
for k in $tiles; do
  # About 4e7 ball-steps a run: 1,000 steps at 8,000 balls, 50 at a million.
  n=$((tile_balls * k * k * k))
  s=$((40000000 / n)); [ "$s" -gt "$steps" ] && s=$steps; [ "$s" -lt 50 ] && s=50
  bench series --model flat_joint --balls "$tile_balls" --tile "$k" --steps "$s" --threads 2
done
if [ -x build/crushlab_microbench ]; then
  echo "bench: micro-benchmarks (STREAM triad, bonded step by kernel)" >&2
  build/crushlab_microbench --benchmark_format=json --benchmark_out="$work/micro.json" --benchmark_out_format=json > /dev/null
  runs+=("$(python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); print(json.dumps({"set": "micro", "model": "micro", "benchmarks": j["benchmarks"], "context": j["context"]}))' "$work/micro.json")")
fi
if [ "$use_yade" = 1 ] && command -v yade > /dev/null; then
  cp bench/peers/yade_jcfpm_bench.py bench/peers/*.genesis.txt "$work/"
  gunzip -c bench/peers/pack_peri_D34.2_H68.4_n4000_s1.spheres.gz > "$work/pack_peri_D34.2_H68.4_n4000_s1.spheres"
  for r in $(seq "$repeat"); do
    for t in 1 2; do
      echo "bench: yade JCFpm, intR 1.154, $yade_steps steps, $t thread(s)" >&2
      line=$(cd "$work" && yade -j"$t" -n -x yade_jcfpm_bench.py --intR 1.154 --nsteps "$yade_steps" 2>&1 | grep '^RESULT' || true)
      [ -n "$line" ] && runs+=("$(python3 - "$line" <<'PY'
import json, re, sys
line = sys.argv[1]
get = lambda key: re.search(re.escape(key) + r"=([0-9.e+-]+)", line).group(1)
print(json.dumps({"set": "yade", "model": "yade_jcfpm", "balls": int(get("balls")), "threads": int(get("threads")),
                  "steps": int(get("steps")), "joints": int(get("bonds")), "wall_s": float(get("wall")),
                  "ball_steps_per_second": float(get("ball-steps/s")), "line": line}))
PY
)")
    done
  done
fi
if [ "$use_lammps" = 1 ] && command -v lmp > /dev/null; then
  # The reference deck on the same balls, enlarged by 0.5 % (bench/peers/xyzr_to_lammps_data.py prints the
  # bounds the deck takes); its timed window is the "Loop time" after the TIMED line.
  vars=$(python3 bench/peers/xyzr_to_lammps_data.py "$work/cylinder_30087.xyzr" "$work/cyl.data" 2650 1.005)
  get() { printf '%s\n' "$vars" | tr ' ' '\n' | sed -n "s/^$1=//p"; }
  deck=(-log none -var data "$work/cyl.data" -var rcyl "$(get rcyl)" -var zlo "$(get zlo)" -var zhi "$(get zhi)"
        -var pair classic -var nsteps "$lammps_steps" -in "$PWD/bench/peers/lammps_granular_bench.in")
  asroot=(); [ "$(id -u)" = 0 ] && asroot=(--allow-run-as-root)
  for r in $(seq "$repeat"); do
    for t in 1 2; do
      echo "bench: LAMMPS gran/hooke/history, $lammps_steps steps, $t rank(s)" >&2
      if [ "$t" = 1 ]; then (cd "$work" && lmp "${deck[@]}" > lammps.txt 2>&1 || true)
      else (cd "$work" && mpirun "${asroot[@]}" -np "$t" lmp "${deck[@]}" > lammps.txt 2>&1 || true); fi
      line=$(python3 - "$t" "$work/lammps.txt" <<'PY'
import json, re, sys
text = open(sys.argv[2]).read()
timed = text[text.index("TIMED"):]
loop = re.search(r"Loop time of ([0-9.e+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", timed)
res = re.search(r"RESULT .*contacts\(start/end\)=(\d+)/(\d+)", text)
wall, steps, balls = float(loop.group(1)), int(loop.group(2)), int(loop.group(3))
pairs = 0.5 * (int(res.group(1)) + int(res.group(2)))
print(json.dumps({"set": "lammps", "model": "lammps_gran_hooke_history", "balls": balls, "threads": int(sys.argv[1]),
                  "steps": steps, "wall_s": wall, "ball_steps_per_second": balls * steps / wall,
                  "contact_steps_per_second": pairs * steps / wall, "contacts_per_ball": pairs / balls}))
PY
) || line=""
      [ -n "$line" ] && runs+=("$line")
    done
  done
fi
machine="$(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores, $(free -g | awk '/Mem:/ {print $2}') GiB"
printf '%s\n' "${runs[@]}" > "$work/runs.jsonl"
py=python3; [ -x /usr/bin/python3 ] && py=/usr/bin/python3  # the Debian one has matplotlib (tools/install-deps.sh)
"$py" tools/bench_report.py "$json" "$machine" "$work/runs.jsonl"

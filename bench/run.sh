#!/usr/bin/env bash
# The standard benchmark set (docs/performance.md), one benchmark at a time; run it on a quiet machine.
#   - flat joints on the peer packing (bench/peers/cylinder_30087.xyzr.gz, 30,087 balls) bonded at
#     g_i = 0.2 mm, at 1 and 2 threads, and Yade JCFpm on the very same packing at intR = 1.154 (the same
#     bond count) in the same run when `yade` is installed;
#   - linear contacts on a dense random packing of 30,000 balls in a box at 1 and 2 threads (the peer
#     cylinder has no side wall here, so compressed it would fly apart);
#   - flat joints on the 50 mm ball-plane sphere when a specimen file is given (--specimen);
#   - a size series of bonded dense random packings on 2 threads (--series).
# Writes bench/results/<date>.json and .md.
#   bench/run.sh [--steps S] [--yade-steps S] [--specimen FILE.clb] [--series "N1 N2 ..."] [--no-yade]
set -euo pipefail
cd "$(dirname "$0")/.."
steps=1000
yade_steps=1000
specimen=""
series=""
use_yade=1
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --yade-steps) yade_steps=$2; shift 2 ;;
    --specimen) specimen=$2; shift 2 ;;
    --series) series=$2; shift 2 ;;
    --no-yade) use_yade=0; shift ;;
    *) echo "usage: bench/run.sh [--steps S] [--yade-steps S] [--specimen FILE.clb] [--series \"N1 N2 ...\"] [--no-yade]" >&2; exit 2 ;;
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
json="$out/$stamp.json"
runs=()
bench() {
  echo "bench: $*" >&2
  /usr/bin/time -f '%M' -o "$work/rss" "$exe" bench "$@" > "$work/run.json"
  runs+=("$(python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); j["peak_rss_kb"]=int(open(sys.argv[2]).read().split()[-1]); print(json.dumps(j))' "$work/run.json" "$work/rss")")
}
for t in 1 2; do bench --model flat_joint --packing "$work/cylinder_30087.xyzr" --steps "$steps" --threads "$t"; done
for t in 1 2; do bench --model linear --balls 30000 --steps "$steps" --threads "$t"; done
[ -n "$specimen" ] && bench --model flat_joint --specimen "$specimen" --steps "$steps" --threads 2
for n in $series; do bench --model flat_joint --balls "$n" --steps "$steps" --threads 2; done
if [ "$use_yade" = 1 ] && command -v yade > /dev/null; then
  cp bench/peers/yade_jcfpm_bench.py bench/peers/*.genesis.txt "$work/"
  gunzip -c bench/peers/pack_peri_D34.2_H68.4_n4000_s1.spheres.gz > "$work/pack_peri_D34.2_H68.4_n4000_s1.spheres"
  for t in 1 2; do
    echo "bench: yade JCFpm, intR 1.154, $yade_steps steps, $t thread(s)" >&2
    line=$(cd "$work" && yade -j"$t" -n -x yade_jcfpm_bench.py --intR 1.154 --nsteps "$yade_steps" 2>&1 | grep '^RESULT' || true)
    [ -n "$line" ] && runs+=("$(python3 - "$line" <<'PY'
import json, re, sys
line = sys.argv[1]
get = lambda key: re.search(re.escape(key) + r"=([0-9.e+-]+)", line).group(1)
print(json.dumps({"model": "yade_jcfpm", "balls": int(get("balls")), "threads": int(get("threads")),
                  "steps": int(get("steps")), "joints": int(get("bonds")), "wall_s": float(get("wall")),
                  "ball_steps_per_second": float(get("ball-steps/s")), "line": line}))
PY
)")
  done
fi
machine="$(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores, $(free -g | awk '/Mem:/ {print $2}') GiB"
python3 - "$json" "$machine" "${runs[@]}" <<'PY'
import json, sys
path, machine, *runs = sys.argv[1:]
runs = [json.loads(r) for r in runs]
with open(path, "w") as f:
    json.dump({"machine": machine, "runs": runs}, f, indent=2)
md = [f"Machine: {machine}", "",
      "| model | input | balls | threads | steps | ball-steps/s | contact- or joint-steps/s | per ball | peak RSS |",
      "|---|---|---|---|---|---|---|---|---|"]
for r in runs:
    src = "peer cylinder" if "cylinder" in r.get("packing", "") else ("specimen" if "specimen" in r else
          ("peer cylinder, intR 1.154" if r["model"] == "yade_jcfpm" else "dense random packing"))
    if r["model"] == "linear":
        pairs, per = f"{r['contact_steps_per_second']:.3g}", f"{r['contacts_per_ball']:.2f} contacts"
    elif r["model"] == "yade_jcfpm":
        pairs, per = f"{r['ball_steps_per_second'] * r['joints'] / r['balls']:.3g}", f"{r['joints'] / r['balls']:.2f} bonds"
    else:
        pairs, per = f"{r['joint_steps_per_second']:.3g}", f"{r['joints_per_ball']:.2f} joints"
    rss = f"{r['peak_rss_kb'] / 1024:.0f} MB" if "peak_rss_kb" in r else "—"
    md.append(f"| {r['model']} | {src} | {r['balls']} | {r['threads']} | {r['steps']} | {r['ball_steps_per_second']:.3g} | {pairs} | {per} | {rss} |")
def find(model, threads):
    return next((r for r in runs if r["model"] == model and r["threads"] == threads and
                 ("cylinder" in r.get("packing", "") or model != "flat_joint") and "specimen" not in r), None)
md.append("")
for t in (1, 2):
    ours, yade = find("flat_joint", t), find("yade_jcfpm", t)
    if ours and yade:
        md.append(f"- flat joint / Yade JCFpm, {t} thread(s): **{ours['ball_steps_per_second'] / yade['ball_steps_per_second']:.2f}×** "
                  f"({ours['joints_per_ball'] * ours['balls']:.0f} joints against {yade['joints']} bonds)")
for model in ("flat_joint", "linear"):
    one, two = find(model, 1), find(model, 2)
    if one and two:
        md.append(f"- {model}: 2 threads / 1 thread = {two['ball_steps_per_second'] / one['ball_steps_per_second']:.2f}")
with open(path[:-5] + ".md", "w") as f:
    f.write("\n".join(md) + "\n")
print("\n".join(md))
PY

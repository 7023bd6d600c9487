#!/usr/bin/env bash
# The 1→2-thread gain of a whole `sag_dem run` (docs/performance.md): the same short run of a
# config on 1 and on 2 threads, alternated --runs times (so that the host's drift hits both
# alike), each process timed by GNU time; then a table of medians from each run's
# summary.json `timings` (the rotation by pass, the fill) and the process's wall time. With
# --bed, each round also times the settled 10k bed (bench_dem, pure pair work) on 1 and 2
# threads, the host's own 2-core gain in the same window.
#
#   scripts/bench/whole_run_scaling.sh [--config data/sag_dem.toml] [--max-time 4]
#       [--average 2] [--runs 3] [--bed] [--out out/whole-run] [--build build]
#
# Needs an otherwise idle machine: one other busy process ruins a 2-thread run.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
config="$here/data/sag_dem.toml"
max_time=4
average=2
runs=3
bed=0
out="$here/out/whole-run"
build="$here/build"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --config) config="$2"; shift 2 ;;
    --max-time) max_time="$2"; shift 2 ;;
    --average) average="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --bed) bed=1; shift ;;
    --out) out="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "whole_run_scaling.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
app="$build/apps/sag_dem"
[[ -x "$app" ]] || { echo "whole_run_scaling.sh: $app missing (build first)" >&2; exit 2; }
mkdir -p "$out"
out="$(cd "$out" && pwd)"
raw="$out/raw.txt"
echo "# whole_run_scaling.sh $(date -u +%FT%TZ) config=$config max_time=$max_time average=$average runs=$runs" > "$raw.tmp"
for ((r = 1; r <= runs; r++)); do
  for t in 1 2; do
    dir="$out/run-t$t-r$r"
    wall=$( { /usr/bin/time -f "WALL %e" "$app" run "$config" --threads "$t" --max-time "$max_time" \
              --average "$average" --out "$dir" --force --quiet > /dev/null; } 2>&1 | sed -n 's/^WALL //p')
    echo "RUN threads=$t run=$r wall_s=$wall dir=$dir" | tee -a "$raw.tmp"
    if ((bed)); then
      bed_out=$( { OMP_NUM_THREADS=$t /usr/bin/time -f "WALL %e" "$build/tests/bench/bench_dem" \
                   --state_hash=cdt; } 2>&1)
      echo "BED threads=$t run=$r wall_s=$(echo "$bed_out" | sed -n 's/^WALL //p')" \
           "hash=$(echo "$bed_out" | sed -n 's/.*state hash \([0-9a-f]*\).*/\1/p')" | tee -a "$raw.tmp"
    fi
  done
done
mv "$raw.tmp" "$raw"
/usr/bin/python3 - "$raw" <<'PY' | tee "$out/table.md"
import json, statistics, sys
runs = [dict(f.split("=", 1) for f in l.split()[1:] if "=" in f)
        for l in open(sys.argv[1]) if l.startswith("RUN ")]
keys = [("engine_pair_s", "pair pass (with the fused integration)"),
        ("engine_wall_s", "gather: wall (mesh) contacts, sums"),
        ("engine_rebuild_s", "rebuild: neighbour list, mesh caches"),
        ("engine_rebuild_list_s", "… of which the neighbour list"),
        ("engine_rebuild_walls_s", "… of which the walls' caches"),
        ("engine_bookkeeping_s", "bookkeeping"),
        ("sampling_s", "sampling (probes, impacts, steady state)"),
        ("vtk_s", "VTK frames")]
def summary(r):
    return json.load(open(r["dir"] + "/summary.json"))["timings"]
def med(t, get):
    return statistics.median(get(r) for r in runs if r["threads"] == t)
print("| pass | 1 thread (s) | 2 threads (s) | 1→2 |")
print("|---|---|---|---|")
# (.get: a summary of a build before the rebuild's parts were timed has no such key.)
rows = [(label, lambda r, k=k: summary(r)["profile"].get(k, 0.0)) for k, label in keys]
rows += [("rotation, total", lambda r: summary(r)["rotate_wall_s"]),
         ("fill", lambda r: summary(r)["fill_wall_s"]),
         ("whole process (GNU time)", lambda r: float(r["wall_s"]))]
beds = [dict(f.split("=", 1) for f in l.split()[1:] if "=" in f)
        for l in open(sys.argv[1]) if l.startswith("BED ")]
if beds:
    rows.append(("the settled 10k bed alone (bench_dem, 4000 steps)",
                 lambda r: None))
for label, get in rows:
    if label.startswith("the settled"):
        a = statistics.median(float(b["wall_s"]) for b in beds if b["threads"] == "1")
        c = statistics.median(float(b["wall_s"]) for b in beds if b["threads"] == "2")
        print(f"| {label} | {a:.2f} | {c:.2f} | {a / c:.2f}× |")
        continue
    a, b = med("1", get), med("2", get)
    print(f"| {label} | {a:.2f} | {b:.2f} | {a / b:.2f}× |" if b > 0 else f"| {label} | {a:.2f} | {b:.2f} | – |")
PY

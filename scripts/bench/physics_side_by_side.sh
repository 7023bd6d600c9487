#!/usr/bin/env bash
# The physics half of the side-by-side with LIGGGHTS 3.8 (docs/validation.md): for each drum
# speed and rolling model, sagmill fills and spins up the drum once
# (tests/bench/bench_side_by_side.cpp, `liggghts` mode: the state checkpoint and the
# LIGGGHTS case with in.physics), then both codes continue from that one state for
# --settle + --average simulated seconds, sampled at the config's probe interval:
#   sagmill:  bench_side_by_side measure          -> CASE/sagmill.json, sagmill.csv
#   LIGGGHTS: liggghts -in in.physics (dump.txt, torque.txt), then
#             bench_side_by_side measure-liggghts -> CASE/liggghts.json, liggghts.csv
# (the LIGGGHTS frames go through sagmill's own probe, batch-means and steady-state code).
# The dump is deleted once measured unless --keep-dumps. Finally prints the table of
# scripts/bench/physics_table.py and writes it to OUT/table.md.
#
#   scripts/bench/physics_side_by_side.sh [--config data/sag_dem.toml] [--speeds "1.3 1.5 1.6"]
#       [--rolling "none cdt"] [--count 10000] [--size 75] [--spinup 3] [--settle 1]
#       [--average 4] [--out out/physics] [--build build] [--keep-dumps]
#
# Runs one process at a time on one core (OMP_NUM_THREADS=1, serial LIGGGHTS). On a shared
# machine run it in the idle class: chrt -i 0 nice -n 19 scripts/bench/physics_side_by_side.sh
# (children inherit the class). Finished cases (both JSON files present) are skipped, so
# an interrupted table resumes where it stopped.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
config="$here/data/sag_dem.toml"
speeds="1.3 1.5 1.6"
rollings="none cdt"
count=10000
size=75
spinup=3
settle=1
average=4
out="$here/out/physics"
build="$here/build"
keep=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --config) config="$2"; shift 2 ;;
    --speeds) speeds="$2"; shift 2 ;;
    --rolling) rollings="$2"; shift 2 ;;
    --count) count="$2"; shift 2 ;;
    --size) size="$2"; shift 2 ;;
    --spinup) spinup="$2"; shift 2 ;;
    --settle) settle="$2"; shift 2 ;;
    --average) average="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --keep-dumps) keep=1; shift ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "physics_side_by_side.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
tool="$build/tests/bench/bench_side_by_side"
[[ -x "$tool" ]] || { echo "physics_side_by_side.sh: $tool missing (build with -DSAGMILL_BUILD_BENCHMARKS=ON)" >&2; exit 2; }
command -v liggghts >/dev/null || { echo "physics_side_by_side.sh: liggghts missing (apt-get install liggghts)" >&2; exit 2; }
export OMP_NUM_THREADS=1
mkdir -p "$out"
log="$out/run.log"
echo "# physics_side_by_side.sh $(date -u +%FT%TZ) config=$config speeds='$speeds' rolling='$rollings' count=$count size=$size spinup=$spinup settle=$settle average=$average" >> "$log"
echo "# host: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | xargs); $(liggghts -h 2>/dev/null | grep -m1 -i 'LIGGGHTS' || echo liggghts)" >> "$log"

stamp() { echo "$(date -u +%T) $*" | tee -a "$log"; }
for rolling in $rollings; do
  for speed in $speeds; do
    case_dir="$out/w${speed}-${rolling}"
    if [[ -f "$case_dir/sagmill.json" && -f "$case_dir/liggghts.json" ]]; then
      stamp "skip $case_dir (done)"; continue
    fi
    opts=(--ore-count "$count" --ore-size-mm "$size" --rolling "$rolling" --speed "$speed"
          --spinup "$spinup" --settle "$settle" --average "$average" --state "$case_dir/state.sgck")
    if [[ ! -f "$case_dir/in.physics" || ! -f "$case_dir/state.sgck" ]]; then
      rm -rf "$case_dir"
      stamp "fill + spin-up $case_dir"
      "$tool" liggghts "$config" "$case_dir" "${opts[@]}" >> "$log"
    fi
    if [[ ! -f "$case_dir/sagmill.json" ]]; then
      stamp "sagmill $case_dir"
      s0=$(date +%s)
      "$tool" measure "$config" "$case_dir/sagmill.json" "${opts[@]}" >> "$log"
      stamp "sagmill done in $(( $(date +%s) - s0 )) s wall"
    fi
    if [[ ! -f "$case_dir/liggghts.json" ]]; then
      stamp "liggghts $case_dir"
      s0=$(date +%s)
      rm -f "$case_dir/dump.txt" "$case_dir/torque.txt"
      (cd "$case_dir" && liggghts -in in.physics -var pz 1 -echo none -log log.physics > stdout.physics 2>&1) ||
        { echo "physics_side_by_side.sh: LIGGGHTS failed, see $case_dir/stdout.physics" >&2; exit 1; }
      stamp "liggghts done in $(( $(date +%s) - s0 )) s wall ($(grep '^Loop time' "$case_dir/log.physics" | tail -1))"
      "$tool" measure-liggghts "$config" "$case_dir" "$case_dir/liggghts.json" "${opts[@]}" >> "$log"
      [[ $keep == 1 ]] || rm -f "$case_dir/dump.txt"
    fi
  done
done
/usr/bin/python3 "$here/scripts/bench/physics_table.py" "$out" | tee "$out/table.md.tmp"
mv "$out/table.md.tmp" "$out/table.md"

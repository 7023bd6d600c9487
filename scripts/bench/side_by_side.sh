#!/usr/bin/env bash
# sagmill and LIGGGHTS 3.8 on the same drum, charge, contact law and step, timed in one
# window, interleaved: for each case (ore count × size) the spun-up sagmill state is
# written once as a LIGGGHTS case (tests/bench/bench_side_by_side.cpp), then every run
# round times sagmill on 1 and 2 threads and LIGGGHTS on 1 and 2 MPI ranks (split along the
# drum axis), one after the other, so that the host's drift hits all four alike. Each
# RESULT line also holds the code's own split of the timed steps: pair_s (sagmill's pair
# pass, LIGGGHTS' Pair), neigh_s (the neighbour list, Neigh) and rest_s (walls,
# integration, the rest). Prints the tables of scripts/bench/side_by_side_table.py and
# writes them, with every raw line, to OUT/.
#
#   scripts/bench/side_by_side.sh [--config data/sag_dem.toml] [--counts "5000 10000 15000"]
#       [--sizes "75 50"] [--rolling cdt] [--speed 1.5] [--runs 3] [--steps 1000]
#       [--warm 500] [--spinup 3] [--out out/side-by-side] [--build build]
#
# Needs a build with -DSAGMILL_BUILD_BENCHMARKS=ON (bench_side_by_side), the Debian
# packages liggghts and openmpi-bin, and an otherwise idle machine (timings only compare
# within one window; see docs/performance.md).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
config="$here/data/sag_dem.toml"
counts="5000 10000 15000"
sizes="75 50"
rolling="cdt"
speed="1.5"
runs=3
steps=1000
warm=500
spinup=3
out="$here/out/side-by-side"
build="$here/build"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --config) config="$2"; shift 2 ;;
    --counts) counts="$2"; shift 2 ;;
    --sizes) sizes="$2"; shift 2 ;;
    --rolling) rolling="$2"; shift 2 ;;
    --speed) speed="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --warm) warm="$2"; shift 2 ;;
    --spinup) spinup="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) echo "side_by_side.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
tool="$build/tests/bench/bench_side_by_side"
[[ -x "$tool" ]] || { echo "side_by_side.sh: $tool missing (build with -DSAGMILL_BUILD_BENCHMARKS=ON)" >&2; exit 2; }
command -v liggghts >/dev/null || { echo "side_by_side.sh: liggghts missing (apt-get install liggghts)" >&2; exit 2; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$out"
out="$(cd "$out" && pwd)"  # the LIGGGHTS runs cd into the case folders
config="$(cd "$(dirname "$config")" && pwd)/$(basename "$config")"
raw="$out/raw.txt"
: > "$raw.tmp"
echo "# side_by_side.sh $(date -u +%FT%TZ) config=$config counts='$counts' sizes='$sizes' rolling=$rolling speed=$speed runs=$runs steps=$steps warm=$warm spinup=$spinup" >> "$raw.tmp"
echo "# host: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | xargs)" >> "$raw.tmp"

for size in $sizes; do
  for n in $counts; do
    case_dir="$out/case-${n}x${size}mm-$rolling"
    opts=(--ore-count "$n" --ore-size-mm "$size" --rolling "$rolling" --speed "$speed"
          --spinup "$spinup" --state "$case_dir/state.sgck")
    if [[ ! -f "$case_dir/in.drum" || ! -f "$case_dir/state.sgck" ]]; then
      rm -rf "$case_dir"
      OMP_NUM_THREADS=2 "$tool" liggghts "$config" "$case_dir" "${opts[@]}"
    fi
    for ((r = 1; r <= runs; r++)); do
      for t in 1 2; do
        line=$(OMP_NUM_THREADS=$t "$tool" time "$config" "${opts[@]}" --steps "$steps" | grep '^RESULT')
        echo "$line case=${n}x${size} run=$r" | tee -a "$raw.tmp"
      done
      for p in 1 2; do
        log="$case_dir/log.np$p.run$r"
        (cd "$case_dir" && OMP_NUM_THREADS=1 mpirun --oversubscribe -np "$p" liggghts -in in.drum \
          -var pz "$p" -var warm "$warm" -var steps "$steps" -echo none -log none > "$log" 2>&1) ||
          { echo "side_by_side.sh: LIGGGHTS failed, see $log" >&2; exit 1; }
        loop=$(grep '^Loop time' "$log" | tail -1)
        # "Loop time of X on P procs for N steps with M atoms"
        read -r secs procs nsteps atoms < <(echo "$loop" | awk '{print $4, $6, $9, $12}')
        rate=$(awk -v n="$atoms" -v s="$nsteps" -v t="$secs" 'BEGIN{printf "%.5g", n*s/t}')
        # Its own split of that last run ("Pair  time (%) = X (P)", averaged over the ranks):
        # the pair style, the neighbour lists, and the rest (the mesh wall, integration,
        # communication, output: what LIGGGHTS calls Other, Comm and Outpt).
        split=$(awk -v t="$secs" '/^Loop time/ {p = n = 0} /^Pair  time/ {p = $5} /^Neigh time/ {n = $5}
                     END {printf "pair_s=%.4f neigh_s=%.4f rest_s=%.4f", p, n, t - p - n}' "$log")
        echo "RESULT code=liggghts threads=$procs particles=$atoms steps=$nsteps seconds=$secs rate=$rate $split case=${n}x${size} run=$r" | tee -a "$raw.tmp"
      done
    done
  done
done
mv "$raw.tmp" "$raw"
/usr/bin/python3 "$here/scripts/bench/side_by_side_table.py" "$raw" | tee "$out/table.md.tmp"
mv "$out/table.md.tmp" "$out/table.md"

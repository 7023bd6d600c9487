#!/usr/bin/env bash
# Cost per particle-step against the particle count, in the drum (docs/performance.md):
# the default drum and charge made longer in proportion to N (length 4 m × N / 10,000, the
# axial mesh segments with it), so that the fill fraction, the charge's depth and motion
# and the wall contacts per particle stay those of the default 10,000-particle case (the
# config's limit of 1000 m of drum makes 2.5 million the largest count). For each N the drum is
# filled and spun up once (--spinup s at 1.5 rad/s, checkpointed); then each of --runs
# rounds times --steps steps of every N on 1 and on 2 threads, interleaved; the peak
# resident memory of each timed process is recorded (GNU time). Prints a table of medians:
# particle-steps/s, ns per particle-step, the peak memory and its growth per particle.
#
# With --ore-sizes "A B" the ore has a size distribution from A to B mm instead (docs/drum.md
# §10, Schuhmann modulus --ore-exponent, default 1) and the drum's length is scaled by the
# distribution's mean sphere volume against a 75 mm sphere's, so that the solid fill per
# metre stays the default's.
#
#   scripts/bench/scale_study.sh [--counts "10000 30000 100000 250000"] [--runs 3]
#       [--steps 300] [--spinup 1] [--ore-sizes "50 100"] [--ore-exponent 1]
#       [--prep-threads 2] [--out out/scale] [--build build]
#
# --runs 0 only makes the drums and their spun-up states (which need no quiet machine).
#
# Needs a build with -DSAGMILL_BUILD_BENCHMARKS=ON and an otherwise idle machine.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
counts="10000 30000 100000 250000"
runs=3
steps=300
spinup=1
out="$here/out/scale"
build="$here/build"
ore_sizes=""
ore_exponent=1
prep_threads=2
while [[ $# -gt 0 ]]; do
  case "$1" in
    --counts) counts="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --spinup) spinup="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --ore-sizes) ore_sizes="$2"; shift 2 ;;
    --ore-exponent) ore_exponent="$2"; shift 2 ;;
    --prep-threads) prep_threads="$2"; shift 2 ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "scale_study.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
tool="$build/tests/bench/bench_side_by_side"
[[ -x "$tool" ]] || { echo "scale_study.sh: $tool missing (build with -DSAGMILL_BUILD_BENCHMARKS=ON)" >&2; exit 2; }
# The drum length per 10,000 spheres: 4 m for 75 mm ore; for a distribution on [a, b] mm of
# modulus m, 4 m × E[d³] / 75³, with E[d³] = ∫ d^(m−1) / ∫ d^(m−4) over [a, b].
length_per_10k=4.0
ore_lines=""
if [[ -n "$ore_sizes" ]]; then
  read -r ore_min ore_max <<< "$ore_sizes"
  length_per_10k=$(awk -v a="$ore_min" -v b="$ore_max" -v m="$ore_exponent" 'BEGIN{
    num = (b^m - a^m) / m
    den = (m == 3) ? log(b / a) : (b^(m - 3) - a^(m - 3)) / (m - 3)
    printf "%.6g", 4.0 * (num / den) / 75^3 }')
  ore_lines="ore_size_mm = $ore_min\\nore_size_max_mm = $ore_max\\nore_size_exponent = $ore_exponent"
fi
mkdir -p "$out"
out="$(cd "$out" && pwd)"
raw="$out/raw.txt"
{
  echo "# scale_study.sh $(date -u +%FT%TZ) counts='$counts' runs=$runs steps=$steps spinup=$spinup ore_sizes='$ore_sizes' ore_exponent=$ore_exponent length_per_10k=$length_per_10k"
  echo "# host: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | xargs)"
} > "$raw.tmp"
config_of() { echo "$out/drum-$1.toml"; }
opts_of() { echo "--speed 1.5 --rolling cdt --spinup $spinup --state $out/state-$1.sgck"; }
# The drums and their spun-up states first; then every timing round runs each N on 1 and 2
# threads, so that the host's drift hits every N alike.
for n in $counts; do
  length=$(awk -v n="$n" -v l="$length_per_10k" 'BEGIN{printf "%.6g", l * n / 10000}')
  axial=$(awk -v n="$n" -v l="$length_per_10k" 'BEGIN{a = int(4 * l * n / 10000 + 0.5); print (a < 1 ? 1 : a)}')
  sed -e "s/^length_m = .*/length_m = $length/" -e "s/^axial_segments = .*/axial_segments = $axial/" \
      -e "s/^ore_count = .*/ore_count = $n/" \
      -e "${ore_lines:+s/^ore_size_mm = .*/$ore_lines/}" \
      -e "s|^materials_file = \"materials/|materials_file = \"$here/data/materials/|" \
      "$here/data/sag_dem.toml" > "$(config_of "$n")"
  # shellcheck disable=SC2046
  [[ -f "$out/state-$n.sgck" ]] ||
    OMP_NUM_THREADS=$prep_threads "$tool" time "$(config_of "$n")" $(opts_of "$n") --steps 1 > /dev/null
done
if ((runs == 0)); then
  rm -f "$raw.tmp"
  echo "scale_study.sh: drums and states ready in $out"
  exit 0
fi
for ((r = 1; r <= runs; r++)); do
  for n in $counts; do
    length=$(awk -v n="$n" -v l="$length_per_10k" 'BEGIN{printf "%.6g", l * n / 10000}')
    for t in 1 2; do
      # shellcheck disable=SC2046
      line=$( { OMP_NUM_THREADS=$t /usr/bin/time -f "MAXRSS_KB %M" "$tool" time "$(config_of "$n")" \
                $(opts_of "$n") --steps "$steps"; } 2>&1 | grep -E '^(RESULT|MAXRSS_KB)' | tr '\n' ' ')
      rss=$(echo "$line" | sed -n 's/.*MAXRSS_KB \([0-9]*\).*/\1/p')
      echo "$(echo "$line" | sed 's/ MAXRSS_KB [0-9]*//') maxrss_kb=$rss length_m=$length run=$r" | tee -a "$raw.tmp"
    done
  done
done
mv "$raw.tmp" "$raw"
/usr/bin/python3 - "$raw" <<'PY' | tee "$out/table.md"
import statistics, sys
rows = [dict(f.split("=", 1) for f in l.split()[1:] if "=" in f)
        for l in open(sys.argv[1]) if l.startswith("RESULT")]
ns = sorted({int(r["particles"]) for r in rows})
print("| particles | drum length (m) | 1 thread (particle-steps/s) | ns per particle-step | "
      "2 threads | ns per particle-step | 1→2 | peak memory, 1 thread (MB) | bytes per particle (growth) |")
print("|---|---|---|---|---|---|---|---|---|")
prev = None
for n in ns:
    def med(t, key):
        return statistics.median(float(r[key]) for r in rows
                                 if int(r["particles"]) == n and r["threads"] == t)
    r1, r2 = med("1", "rate"), med("2", "rate")
    rss = med("1", "maxrss_kb") * 1024
    length = next(r["length_m"] for r in rows if int(r["particles"]) == n)
    growth = "–" if prev is None else f"{(rss - prev[1]) / (n - prev[0]):.0f}"
    print(f"| {n} | {length} | {r1:.3g} | {1e9 / r1:.0f} | {r2:.3g} | {1e9 / r2:.0f} | "
          f"{r2 / r1:.2f}× | {rss / 2**20:.0f} | {growth} |")
    prev = (n, rss)
PY

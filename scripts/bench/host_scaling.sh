#!/usr/bin/env bash
# What this host gives a second thread on work that needs nothing from the first
# (arithmetic, L2, memory latency; not everything the engine's gain depends on:
# docs/performance.md). Runs each probe of
# tests/bench/bench_host.cpp on 1 and 2 threads, interleaved, --runs times, and prints the
# median gain per probe (work per second on 2 threads / on 1 thread; 2.0 is ideal; for the
# fork probe, the cost of one parallel region in µs instead), and what reading data the
# other core has just written costs against the same core (handoff, on 2 threads), with
# every raw line, to OUT/.
#
#   scripts/bench/host_scaling.sh [--runs 3] [--walk "2 8 32"] [--handoff "256 4096 16384"]
#       [--out out/host-scaling] [--build build]
#
# Needs a build with -DSAGMILL_BUILD_BENCHMARKS=ON and an otherwise idle machine.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
runs=3
walk="2 8 32"
handoff="256 4096 16384"
out="$here/out/host-scaling"
build="$here/build"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --walk) walk="$2"; shift 2 ;;
    --handoff) handoff="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "host_scaling.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
tool="$build/tests/bench/bench_host"
[[ -x "$tool" ]] || { echo "host_scaling.sh: $tool missing (build with -DSAGMILL_BUILD_BENCHMARKS=ON)" >&2; exit 2; }
mkdir -p "$out"
raw="$out/raw.txt"
{
  echo "# host_scaling.sh $(date -u +%FT%TZ) runs=$runs walk='$walk' handoff='$handoff'"
  echo "# host: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | xargs)"
} > "$raw.tmp"
probes=("alu" "l2")
for m in $walk; do probes+=("walk $m"); done
probes+=("fork")
for ((r = 1; r <= runs; r++)); do
  for p in "${probes[@]}"; do
    for t in 1 2; do
      # shellcheck disable=SC2086  # "walk 8" is two words on purpose
      echo "$(OMP_NUM_THREADS=$t "$tool" $p) run=$r" | tee -a "$raw.tmp"
    done
  done
  for kib in $handoff; do
    echo "$(OMP_NUM_THREADS=2 "$tool" handoff "$kib") run=$r" | tee -a "$raw.tmp"
  done
done
mv "$raw.tmp" "$raw"
/usr/bin/python3 - "$raw" <<'PY' | tee "$out/table.md.tmp"
import statistics, sys
rows = [dict(f.split("=", 1) for f in l.split()[1:] if "=" in f)
        for l in open(sys.argv[1]) if l.startswith("HOST ")]
probes = list(dict.fromkeys(r["probe"] for r in rows if not r["probe"].startswith("handoff")))
names = {"alu": "floating-point chain, same work per thread (weak)",
         "l2": "1 MiB sweep per thread (weak)",
         "fork": "one empty parallel region (µs)"}
print("| probe | 1 thread | 2 threads | gain 1→2 (median, range) |")
print("|---|---|---|---|")
for p in probes:
    by_run = {}
    for r in rows:
        if r["probe"] == p:
            by_run.setdefault(r["run"], {})[r["threads"]] = r
    name = names.get(p, f"random walk over one shared {p[4:]} MiB array (strong)")
    if p == "fork":
        one = [float(v["1"]["us_per_region"]) for v in by_run.values()]
        two = [float(v["2"]["us_per_region"]) for v in by_run.values()]
        print(f"| {name} | {statistics.median(one):.2f} | {statistics.median(two):.2f} | — |")
        continue
    gains, one, two = [], [], []
    for v in by_run.values():
        r1, r2 = v["1"], v["2"]
        rate1 = float(r1["work"]) / float(r1["seconds"])
        rate2 = float(r2["work"]) / float(r2["seconds"])
        gains.append(rate2 / rate1)
        one.append(float(r1["seconds"]))
        two.append(float(r2["seconds"]))
    print(f"| {name} | {statistics.median(one):.3f} s | {statistics.median(two):.3f} s | "
          f"{statistics.median(gains):.2f}× ({min(gains):.2f}–{max(gains):.2f}) |")
handoffs = list(dict.fromkeys(r["probe"] for r in rows if r["probe"].startswith("handoff")))
if handoffs:
    print()
    print("| data just written by thread 0, read by | " +
          " | ".join(f"{p[7:]} KiB" for p in handoffs) + " |")
    print("|---|" + "---|" * len(handoffs))
    for key, name in (("same_core_ns_per_line", "thread 0 (same core), ns per line"),
                      ("other_core_ns_per_line", "thread 1 (other core), ns per line")):
        cells = [statistics.median(float(r[key]) for r in rows if r["probe"] == p)
                 for p in handoffs]
        print(f"| {name} | " + " | ".join(f"{c:.2f}" for c in cells) + " |")
PY
mv "$out/table.md.tmp" "$out/table.md"

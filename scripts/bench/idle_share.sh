#!/usr/bin/env bash
# Where the threads of one run spend their CPU time: samples per thread (perf, software
# clock, so it works where the hardware counters are "not supported"), the share of each in
# libgomp (waiting at a barrier or for work: idle time, not work), the top functions, and
# what the other thread ran while one waited (scripts/bench/idle_share.py). Writes
# OUT/perf.data and OUT/table.md.
#
#   scripts/bench/idle_share.sh [--threads 2] [--out out/idle-share] [--top 12] -- COMMAND...
#   e.g. scripts/bench/idle_share.sh -- build/tests/bench/bench_drum \
#          --run_state=out/bench/drum-steady3.ckpt --steps=1500
#
# Needs perf (Debian's linux-perf) and an otherwise idle machine.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
threads=2
out="$here/out/idle-share"
top=12
while [[ $# -gt 0 ]]; do
  case "$1" in
    --threads) threads="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --top) top="$2"; shift 2 ;;
    --) shift; break ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "idle_share.sh: unknown option $1 (the command goes after --)" >&2; exit 2 ;;
  esac
done
[[ $# -gt 0 ]] || { echo "idle_share.sh: no command given (after --)" >&2; exit 2; }
command -v perf >/dev/null || { echo "idle_share.sh: perf missing (apt-get install linux-perf)" >&2; exit 2; }
mkdir -p "$out"
OMP_NUM_THREADS=$threads perf record -q -e cpu-clock -o "$out/perf.data.tmp" -- "$@" | tee "$out/stdout.txt"
mv "$out/perf.data.tmp" "$out/perf.data"
perf script -i "$out/perf.data" -F tid,time,ip,sym,dso 2>/dev/null |
  /usr/bin/python3 "$here/scripts/bench/idle_share.py" --top "$top" | tee "$out/table.md.tmp"
mv "$out/table.md.tmp" "$out/table.md"

#!/usr/bin/env bash
# Where the threads of one run spend their CPU time: samples per thread (perf, software
# clock, so it works where the hardware counters are "not supported"), the share of each in
# libgomp (waiting at a barrier or for work: idle time, not work) and the top functions of
# the rest. Writes OUT/perf.data and OUT/table.md.
#
#   scripts/bench/idle_share.sh [--threads 2] [--out out/idle-share] [--top 12] -- COMMAND...
#   e.g. scripts/bench/idle_share.sh -- build/tests/bench/bench_drum \
#          --run_state=out/bench/drum-steady3.ckpt --steps=1500
#
# Needs perf (Debian's linux-perf) and an otherwise idle machine.
set -euo pipefail
threads=2
out="out/idle-share"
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
# shellcheck disable=SC2016  # the Python program is literal
perf script -i "$out/perf.data" -F tid,ip,sym,dso 2>/dev/null |
  /usr/bin/python3 -c '
import collections, re, sys
top = int(sys.argv[1])
per = collections.defaultdict(collections.Counter)
for line in sys.stdin:
    m = re.match(r"\s*(\d+)\s+[0-9a-f]+\s+(.*)\s+\((.*)\)\s*$", line)
    if not m:
        continue
    tid, sym, dso = m.groups()
    # Template arguments dropped: one row per function.
    sym = re.sub(r"\(.*", "", sym.strip())[:80] or "[unknown]"
    if "libgomp" in dso:
        sym = "(libgomp: waiting)"
    elif sym == "[unknown]":
        sym = "[unknown] (" + dso.split("/")[-1] + ")"
    per[tid][sym] += 1
tids = sorted(per, key=lambda t: -sum(per[t].values()))
total = sum(sum(c.values()) for c in per.values())
print(f"{total} samples (4 kHz software clock) over {len(tids)} threads\n")
print("| thread | samples | share of all | in libgomp (waiting) |")
print("|---|---|---|---|")
for t in tids:
    n = sum(per[t].values())
    w = per[t]["(libgomp: waiting)"]
    print(f"| {t} | {n} | {100 * n / total:.1f} % | {100 * w / n:.1f} % |")
waiting = sum(per[t]["(libgomp: waiting)"] for t in tids)
print(f"\nAll threads: {100 * waiting / total:.1f} % of the samples in libgomp.\n")
for t in tids:
    n = sum(per[t].values())
    print(f"Thread {t}, top functions:\n")
    print("| function | share of the thread |")
    print("|---|---|")
    for sym, c in per[t].most_common(top):
        print(f"| `{sym}` | {100 * c / n:.1f} % |")
    print()
' "$top" | tee "$out/table.md.tmp"
mv "$out/table.md.tmp" "$out/table.md"

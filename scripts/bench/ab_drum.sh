#!/usr/bin/env bash
# Interleaved A/B timing of two builds on the steady default drum: the two bench_drum
# binaries run alternately (A B A B ...) from one checkpoint, under an exclusive lock so
# that no other benchmark of this script overlaps, and the medians and their ratio are
# printed. Alternation is what makes a comparison survive this host's drift (1.5x between
# hours): both builds see the same windows. Also checks that both end in the same state
# hash (the same trajectory bit for bit).
#
#   scripts/bench/ab_drum.sh A/bench_drum B/bench_drum [--state FILE] [--runs 5]
#       [--steps 1500] [--threads 2]
#
# --state: the checkpoint both restore (default out/bench/drum-steady3.ckpt, made by A with
# SAGMILL_BENCH_SPINUP_S=3 --save_state when missing: fill, settle, 3 s at 1.5 rad/s).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
[[ $# -ge 2 ]] || { sed -n '2,13p' "$0"; exit 2; }
a="$1"; b="$2"; shift 2
state="$here/out/bench/drum-steady3.ckpt"
runs=5; steps=1500; threads=2
while [[ $# -gt 0 ]]; do
  case "$1" in
    --state) state="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    *) echo "ab_drum.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
if [[ ! -f "$state" ]]; then
  mkdir -p "$(dirname "$state")"
  SAGMILL_BENCH_SPINUP_S=3 "$a" --save_state="$state"
fi
exec 9>"${TMPDIR:-/tmp}/sagmill-bench.lock"
flock 9
declare -a ra rb
ha=""; hb=""
for ((k = 1; k <= runs; k++)); do
  for which in a b; do
    bin=$([[ $which == a ]] && echo "$a" || echo "$b")
    line=$(OMP_NUM_THREADS=$threads "$bin" --run_state="$state" --steps="$steps")
    rate=$(echo "$line" | sed -n 's/.*: \([0-9.e+]*\) particle-steps\/s.*/\1/p')
    hash=$(echo "$line" | sed -n 's/.*state hash \([0-9a-f]*\).*/\1/p')
    echo "$which run $k: $rate particle-steps/s, hash $hash"
    if [[ $which == a ]]; then ra+=("$rate"); ha=$hash; else rb+=("$rate"); hb=$hash; fi
  done
done
/usr/bin/python3 - "${ra[*]}" "${rb[*]}" "$ha" "$hb" "$threads" <<'PY'
import statistics, sys
a = [float(x) for x in sys.argv[1].split()]
b = [float(x) for x in sys.argv[2].split()]
ma, mb = statistics.median(a), statistics.median(b)
print(f"A median {ma:.4g} ({min(a):.4g}-{max(a):.4g}), B median {mb:.4g} ({min(b):.4g}-{max(b):.4g}) "
      f"particle-steps/s on {sys.argv[5]} threads; B/A = {mb / ma:.3f}")
print("same final state" if sys.argv[3] == sys.argv[4] else f"DIFFERENT final states: {sys.argv[3]} vs {sys.argv[4]}")
PY

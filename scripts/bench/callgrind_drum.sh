#!/usr/bin/env bash
# Instruction count of the engine step in the steady default drum, which unlike seconds
# does not drift with the host: `valgrind --tool=callgrind` on one thread over --steps
# steps restored from a checkpoint (the restore is counted too, the same for every build).
# Prints the total, the count per particle-step and the ten costliest functions.
#
#   scripts/bench/callgrind_drum.sh build/tests/bench/bench_drum [--state FILE] [--steps 200]
#
# --state: as in ab_drum.sh (default out/bench/drum-steady3.ckpt, made when missing).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
[[ $# -ge 1 ]] || { sed -n '2,9p' "$0"; exit 2; }
bin="$1"; shift
state="$here/out/bench/drum-steady3.ckpt"
steps=200
while [[ $# -gt 0 ]]; do
  case "$1" in
    --state) state="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    *) echo "callgrind_drum.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
if [[ ! -f "$state" ]]; then
  mkdir -p "$(dirname "$state")"
  SAGMILL_BENCH_SPINUP_S=3 "$bin" --save_state="$state"
fi
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
OMP_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file="$out/cg" "$bin" \
  --run_state="$state" --steps="$steps" > "$out/log" 2>&1
grep 'state hash' "$out/log"
total=$(grep -o 'Collected : [0-9]*' "$out/log" | awk '{print $3}')
particles=$(sed -n 's/.* steps of \([0-9]*\) particles.*/\1/p' "$out/log")
if [[ -n "$particles" ]]; then
  echo "total $total instructions; $(( total / (steps * particles) )) per particle-step ($particles particles x $steps steps, restore included)"
else  # a bench_drum older than its particle count
  echo "total $total instructions ($steps steps, restore included)"
fi
callgrind_annotate "$out/cg" 2>/dev/null | sed -n '/^Ir/,$p' | sed -n '1,14p'

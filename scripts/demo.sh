#!/usr/bin/env bash
# Installs the dependencies, builds sagmill and runs the main job on the shipped
# defaults (data/). Outputs go to out/ (override with SAGMILL_OUT_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build="${SAGMILL_BUILD_DIR:-build}"
out="${SAGMILL_OUT_DIR:-out}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DSAGMILL_BUILD_TESTS=OFF \
  -DSAGMILL_BUILD_BENCHMARKS=OFF
cmake --build "$build" -j "${SAGMILL_JOBS:-2}"
mkdir -p "$out"

echo "== Stage 0: the paper's §2 ball-trajectory model on its 6 m drum (sag_theory)"
"$build/apps/sag_theory" | tee "$out/theory.txt"
"$build/apps/sag_theory" --json > "$out/theory.json"
echo "demo: outputs in $out/"

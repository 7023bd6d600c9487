#!/usr/bin/env bash
# The README's main job: installs the dependencies, builds sagmill and runs the whole study
# on the shipped defaults, DEM to drive (scripts/pipeline.sh): one DEM run of the default
# charge, the cross-over test of data/sweeps/quick.toml, the response surface fitted to its
# optimal speeds, the drive scenarios with targets from the fit and from the paper's
# Eq. (13), and out/index.html with every table and figure. About 8 minutes on 2 cores
# after the build; run it again and the finished DEM run and sweep cases are reused.
# Outputs go to out/ (override with SAGMILL_OUT_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build="${SAGMILL_BUILD_DIR:-build}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DSAGMILL_BUILD_TESTS=OFF \
  -DSAGMILL_BUILD_BENCHMARKS=OFF
cmake --build "$build" -j "${SAGMILL_JOBS:-2}"
echo "== Stage 0: the paper's §2 ball-trajectory model on its 6 m drum (sag_theory)"
mkdir -p "${SAGMILL_OUT_DIR:-out}"
"$build/apps/sag_theory" > "${SAGMILL_OUT_DIR:-out}/theory.txt"
"$build/apps/sag_theory" --json > "${SAGMILL_OUT_DIR:-out}/theory.json"
head -12 "${SAGMILL_OUT_DIR:-out}/theory.txt" | sed 's/^/   /'
SAGMILL_BUILD_DIR="$build" bash scripts/pipeline.sh

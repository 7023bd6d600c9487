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

echo "== Stage 1: one DEM run of the default charge in the paper's drum at 1.5 rad/s (sag_dem)"
echo "   (10,000 x 75 mm ore, 24 lifters; about 1.5 minutes on 2 cores)"
"$build/apps/sag_dem" run data/sag_dem.toml --out "$out/dem" --quiet
/usr/bin/python3 - "$out/dem/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
p = s["probes"]
print("   NZ (dropping zone) %.0f +- %.0f, power %.1f +- %.1f kW, shoulder %.0f deg, toe %.0f deg"
      % (p["dropping_zone"]["nz_all"]["mean"], p["dropping_zone"]["nz_all"]["standard_error"],
         p["power_kw"]["mean"], p["power_kw"]["standard_error"], p["shoulder_deg"], p["toe_deg"]))
print("   steady state reached:", s["steady_state"]["reached"], "| outputs in", sys.argv[1].rsplit("/", 1)[0])
PY

echo "== Stage 2: the paper's response surface, Eq. (13), at the paper's three cases (sag_fit)"
for point in "number=7000,size_mm=65" "number=9000,size_mm=60" "number=7500,size_mm=90"; do
  "$build/apps/sag_fit" predict --model data/models/paper-eq13.json --set "$point"
done | tee "$out/eq13.txt"
/usr/bin/python3 scripts/plot_rsm.py data/models/paper-eq13.json --out-dir "$out/rsm"

echo "== Stage 3: the mill drive under sliding mode control, the paper's scenarios (sag_control)"
for scenario in data/scenarios/paper-*.toml; do
  name=$(basename "$scenario" .toml)
  "$build/apps/sag_control" run "$scenario" --out "$out/control/$name"
  /usr/bin/python3 scripts/plot_control.py "$out/control/$name"
done

echo "demo: outputs in $out/"

#!/usr/bin/env bash
# The whole study, DEM to drive, on the shipped defaults (the README's main job):
#   1. one DEM run of the default charge: the drum with its dropping zone (sag_dem)
#   2. the cross-over test, data/sweeps/quick.toml (sag_sweep; resumes its journal)
#   3. the response surface fitted to the sweep's own optimal speeds, ANOVA (sag_fit)
#   4. the drive: every scenario with its target from the fitted model and, side by side,
#      from the paper's Eq. (13) (sag_control)
#   5. out/index.html: every table and figure on one page
# Each stage prints its wall time. Run it again with the same inputs and finished work is
# reused: the DEM run when its config is unchanged, the sweep's finished cases (journal).
#
#   bash scripts/pipeline.sh            (after a build: scripts/demo.sh does both)
# Environment: SAGMILL_BUILD_DIR (build), SAGMILL_OUT_DIR (out), SAGMILL_JOBS (2),
# SAGMILL_DEM_CONFIG, SAGMILL_SWEEP_CONFIG, SAGMILL_SCENARIOS (space-separated),
# SAGMILL_FIT_MODEL (quadratic), SAGMILL_DEM_ARGS (extra sag_dem run options).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${SAGMILL_BUILD_DIR:-build}"
out="${SAGMILL_OUT_DIR:-out}"
jobs="${SAGMILL_JOBS:-2}"
dem_cfg="${SAGMILL_DEM_CONFIG:-data/sag_dem.toml}"
sweep_cfg="${SAGMILL_SWEEP_CONFIG:-data/sweeps/quick.toml}"
scenarios="${SAGMILL_SCENARIOS:-data/scenarios/mill-comparison.toml data/scenarios/mill-drive.toml \
data/scenarios/paper-low-speed.toml data/scenarios/paper-high-speed.toml \
data/scenarios/paper-start.toml data/scenarios/paper-disturbance.toml \
data/scenarios/paper-comparison.toml}"
fit_model="${SAGMILL_FIT_MODEL:-quadratic}"
py=/usr/bin/python3
mkdir -p "$out"
times="$out/stage_times.tsv"
: > "$times"
seconds_since() {  # wall seconds since a `date +%s%N` stamp, with one decimal
  local ds=$((($(date +%s%N) - $1) / 100000000))
  echo "$((ds / 10)).$((ds % 10))"
}
t_all=$(date +%s%N)
stage_start() { echo "== Stage $1: $2"; t0=$(date +%s%N); }
stage_end() {
  local dt
  dt=$(seconds_since "$t0")
  printf '%s\t%s\t%s\n' "$1" "$2" "$dt" >> "$times"
  echo "   stage $1 took $dt s"
}

stage_start 1 "one DEM run of the default charge at its configured speed (sag_dem)"
if [[ -f "$out/dem/summary.json" && -f "$out/dem/config.toml" ]] && cmp -s "$dem_cfg" "$out/dem/config.toml"; then
  echo "   reused: $out/dem (same config)"
else
  rm -rf "$out/dem"
  # shellcheck disable=SC2086 # extra options
  "$build/apps/sag_dem" run "$dem_cfg" --out "$out/dem" --quiet ${SAGMILL_DEM_ARGS:-}
  cp "$dem_cfg" "$out/dem/config.toml"
fi
stage_end 1 "DEM run (sag_dem)"

stage_start 2 "the cross-over test, $sweep_cfg (sag_sweep)"
"$build/apps/sag_sweep" run "$sweep_cfg" --out "$out/sweep" --jobs "$jobs" --quiet
"$build/apps/sag_sweep" status "$out/sweep"
stage_end 2 "cross-over sweep (sag_sweep)"

stage_start 3 "the response surface of the sweep's optimal speeds (sag_fit)"
mkdir -p "$out/fit"
"$build/apps/sag_fit" fit "$out/sweep/optimal_speeds.csv" --factors size_mm,number \
  --response optimal_speed_rad_s --model "$fit_model" --out "$out/fit/model.json" \
  --report "$out/fit/anova.txt" > /dev/null
sed -n '/^Final equation/,/^F-statistic/p' "$out/fit/anova.txt" | sed 's/^/   /'
$py scripts/plot_rsm.py "$out/fit/model.json" --out-dir "$out/fit" --data "$out/sweep/optimal_speeds.csv" \
  --prefix fitted > /dev/null
$py scripts/plot_rsm.py data/models/paper-eq13.json --out-dir "$out/fit" --prefix eq13 > /dev/null
stage_end 3 "response surface (sag_fit)"

stage_start 4 "the drive under sliding mode control, targets from the fit and from Eq. (13) (sag_control)"
for source in fitted eq13; do
  # A fresh folder each time: sag_control refuses to mix its outputs with an earlier run's.
  rm -rf "$out/control/$source"
  mkdir -p "$out/control/$source"
  for scenario in $scenarios; do
    if [[ $source == fitted ]]; then
      "$build/apps/sag_control" run "$scenario" --model "$out/fit/model.json" --out "$out/control/$source" > /dev/null
    else
      "$build/apps/sag_control" run "$scenario" --out "$out/control/$source" > /dev/null
    fi
  done
  $py scripts/plot_control.py "$out/control/$source" > /dev/null
done
stage_end 4 "drive scenarios (sag_control)"

stage_start 5 "the report page"
$py scripts/make_index.py "$out"
stage_end 5 "index page"
echo "pipeline: $(seconds_since "$t_all") s in all; open $out/index.html"

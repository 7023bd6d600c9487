#!/usr/bin/env bash
# The sweep's strategies side by side on one case (data/sweeps/compare-strategies.toml: the
# default charge, 10,000 × 75 mm, in the periodic slice, the paper's 73 speeds), and the
# search with longer refinement averages, to show what averaging an uncertainty of
# 0.005 rad/s takes. Prints one table: DEM-seconds, wall, speeds run and the optimum of each.
#
#   bash scripts/sweep/compare-strategies.sh [OUT_DIR]      (default out/compare-strategies)
#
# Two lanes run at once, one thread each (the slice's 1,250 particles gain nothing from a
# second thread): the grid in one, the ladder and the searches in the other.
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-out/compare-strategies}"
bin="${SAGMILL_BUILD_DIR:-build}/apps/sag_sweep"
cfg=data/sweeps/compare-strategies.toml
mkdir -p "$out"
# The search variants: the same config with longer refinement averages (and the base config
# reachable from $out).
for avg in 20 80; do
  sed -e "s|^refine_average_s = .*|refine_average_s = $avg.0|" \
      -e "s|^config = \"dem-slice.toml\"|config = \"$(pwd)/data/sweeps/dem-slice.toml\"|" \
      "$cfg" > "$out/search-avg$avg.toml"
done
run() { "$bin" run "$@" --threads 1 --quiet --no-plots > /dev/null; }
( run "$cfg" --strategy grid --out "$out/grid" ) &
grid=$!
run "$cfg" --strategy ladder --out "$out/ladder"
run "$cfg" --strategy search --out "$out/search"
for avg in 20 80; do run "$out/search-avg$avg.toml" --out "$out/search-avg$avg"; done
wait $grid
/usr/bin/python3 - "$out" <<'PY'
import json, sys, os
out = sys.argv[1]
rows = []
for name in ["grid", "ladder", "search", "search-avg20", "search-avg80"]:
    for line in open(os.path.join(out, name, "journal.jsonl")):
        j = json.loads(line)
        if j.get("kind") != "case":
            continue
        o = j["optimum"]
        rows.append((name, j["status"], len(j["points"]), j["dem_seconds"], j["wall_s"],
                     o["omega_rad_s"], o["omega_err_rad_s"], o["nz_max"], o["nz_max_err"]))
grid_dem = rows[0][3]
print("%-13s %-6s %6s %10s %8s %10s %9s %8s %12s %8s" % ("strategy", "status", "speeds",
      "DEM-s", "wall s", "core-h", "optimum", "+-", "NZ max", "grid/it"))
for r in rows:  # one thread per case: core-hours = wall / 3600
    print("%-13s %-6s %6d %10.1f %8.0f %10.4f %9.4f %8.4f %6.1f +- %4.1f %8.1f" % (r[0], r[1],
          r[2], r[3], r[4], r[4] / 3600.0, r[5], r[6], r[7], r[8], grid_dem / r[3]))
PY

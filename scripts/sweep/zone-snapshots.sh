#!/usr/bin/env bash
# Where the sweep's dropping zone sits for the smallest and the largest charge of the
# paper's grid (5,000 × 50 mm and 15,000 × 100 mm), at the optimal speed quick.toml found
# for each (or the speed of its largest NZ): one sag_dem run each in the periodic slice of
# data/sweeps/dem-slice.toml with the zone `sag_sweep` places for that case, and a PNG
# snapshot of the final cross-section with the zone and its sub-bins drawn (docs/sweep.md).
#
#   bash scripts/sweep/zone-snapshots.sh [OUT_DIR] [SPEED_SMALL] [SPEED_LARGE]
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-out/zone-snapshots}"
w_small="${2:-1.40}"
w_large="${3:-1.49}"
bin="${SAGMILL_BUILD_DIR:-build}/apps/sag_dem"
mkdir -p "$out"
snap() {  # name count size_mm omega
  local cfg="$out/$1.toml"
  sed -e "s|^ore_count = .*|ore_count = $2|" -e "s|^ore_size_mm = .*|ore_size_mm = $3|" \
      -e "s|^materials_file = \"../|materials_file = \"$(pwd)/data/|" \
      -e "s|^png = false|png = true|" data/sweeps/dem-slice.toml > "$cfg"
  "$bin" run "$cfg" --speed "$4" --max-time 12 --average 4 --threads 2 --quiet --out "$out/$1" \
    > "$out/$1.txt"
  /usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); z=s['probes']['dropping_zone']
print(sys.argv[2] + ': NZ %.1f (free flight %.1f), zone y >= %.3f R' % (z['nz_all']['mean'], z['nz_free_flight']['mean'], z['region_r']['y_min']))" "$out/$1/summary.json" "$1"
}
snap smallest 5000 50 "$w_small"
snap largest 15000 100 "$w_large"
echo "snapshots: $out/smallest/snapshot.png $out/largest/snapshot.png"

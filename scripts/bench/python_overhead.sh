#!/usr/bin/env bash
# The Python path against the app for one small DEM run (docs/python.md): the same run of
# data/sag_dem/small-drum.toml as `sag_dem run` and as `sagmill.Mill(...).run()` in a fresh
# interpreter, alternated --runs times; each timed as a whole process (GNU time: start-up
# and import included) and by the run's own clock (summary.json timings.total_wall_s). Also
# checks that both give the same probes.
#
#   scripts/bench/python_overhead.sh [--build build] [--runs 5] [--out out/py-overhead]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$here/build"
runs=5
out="$here/out/py-overhead"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "python_overhead.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
cfg="$here/data/sag_dem/small-drum.toml"
mkdir -p "$out"
export SAGMILL_DATA_DIR="$here/data"
for ((r = 1; r <= runs; r++)); do
  app=$( { /usr/bin/time -f "%e" "$build/apps/sag_dem" run "$cfg" --out "$out/app" --force --quiet \
           --threads 1 --max-time 6 --average 2 > /dev/null; } 2>&1 | tail -1)
  py=$( { PYTHONPATH="$build/python" /usr/bin/time -f "%e" /usr/bin/python3 -c "
import sagmill
sagmill.Mill('$cfg', out='$out/py', max_time_s=6.0, average_s=2.0, force=True).run(threads=1)
" > /dev/null; } 2>&1 | tail -1)
  /usr/bin/python3 - "$out" "$r" "$app" "$py" <<'PY'
import json, sys
out, r, app, py = sys.argv[1:]
a = json.load(open(f"{out}/app/summary.json"))
p = json.load(open(f"{out}/py/summary.json"))
same = a["probes"] == p["probes"]
print(f"run {r}: app process {float(app):.2f} s, run {a['timings']['total_wall_s']:.3f} s; "
      f"python process {float(py):.2f} s, run {p['timings']['total_wall_s']:.3f} s; "
      f"probes {'equal' if same else 'DIFFER'}")
PY
done

#!/usr/bin/env bash
# The edge test of docs/validation.md: one ore sphere launched across the top of the lowest
# lifter of the drum at rest, over the lifter's edge, onto its face and the shell; sagmill
# (bench_side_by_side edge) and LIGGGHTS 3.8 (in.edge, the same mesh, sphere, materials,
# contact law and step) from the same start, compared step by step: whether each code has
# a wall contact, the wall force on the sphere, and the sphere's path.
#
#   scripts/bench/edge_contact.sh [--config data/sag_dem.toml] [--speed 0.5] [--steps 1500]
#       [--rolling none] [--out out/edge] [--build build]
#
# Prints the steps where the two codes disagree on contact, the largest force difference
# and each code's contact periods (steps, where, peak force); OUT/sagmill-edge.csv and OUT/edge.txt hold the series.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
config="$here/data/sag_dem.toml"
speed=0.5
steps=1500
rolling=none
out="$here/out/edge"
build="$here/build"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --config) config="$2"; shift 2 ;;
    --speed) speed="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --rolling) rolling="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "edge_contact.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
tool="$build/tests/bench/bench_side_by_side"
[[ -x "$tool" ]] || { echo "edge_contact.sh: $tool missing (build with -DSAGMILL_BUILD_BENCHMARKS=ON)" >&2; exit 2; }
command -v liggghts >/dev/null || { echo "edge_contact.sh: liggghts missing (apt-get install liggghts)" >&2; exit 2; }
rm -rf "$out"
OMP_NUM_THREADS=1 "$tool" edge "$config" "$out" --rolling "$rolling" --steps "$steps" --edge-speed "$speed"
(cd "$out" && liggghts -in in.edge -var pz 1 -echo none -log log.edge > stdout.edge 2>&1) ||
  { echo "edge_contact.sh: LIGGGHTS failed, see $out/stdout.edge" >&2; exit 1; }
/usr/bin/python3 - "$out" <<'PY'
import csv, math, sys
out = sys.argv[1]
s = list(csv.DictReader(open(f"{out}/sagmill-edge.csv")))
# edge.txt: LAMMPS dump frames; step 0 is the start, then one frame per step.
frames, lines = {}, open(f"{out}/edge.txt").read().split("\n")
k = 0
while k < len(lines):
    if lines[k].startswith("ITEM: TIMESTEP"):
        step = int(lines[k + 1])
        v = [float(x) for x in lines[k + 9].split()]
        frames[step] = v  # id x y z vx vy vz wx wy wz fx fy fz
        k += 10
    else:
        k += 1
def fmag(f): return math.sqrt(f[0] ** 2 + f[1] ** 2 + f[2] ** 2)
disagree, worst, worst_step = [], 0.0, 0
rows = []
for r in s:
    n = int(r["step"])
    if n not in frames:
        continue
    lv = frames[n]
    fs_ = [float(r["fx_wall"]), float(r["fy_wall"]), float(r["fz_wall"])]
    fl = lv[10:13]
    cs, cl = fmag(fs_) > 0, fmag(fl) > 0
    if cs != cl:
        disagree.append((n, cs, cl, fmag(fs_), fmag(fl)))
    d = fmag([a - b for a, b in zip(fs_, fl)])
    if d > worst:
        worst, worst_step = d, n
    rows.append((n, float(r["t_s"]), float(r["x"]), float(r["y"]), lv[1], lv[2], fmag(fs_), fmag(fl), cs, cl))
print(f"steps compared: {len(rows)}; steps with a wall contact: sagmill {sum(r[8] for r in rows)}, "
      f"LIGGGHTS {sum(r[9] for r in rows)}; steps where only one code has one: {len(disagree)}")
for n, cs, cl, a, b in disagree[:20]:
    print(f"  step {n}: sagmill {'contact' if cs else 'none'} ({a:.4g} N), LIGGGHTS {'contact' if cl else 'none'} ({b:.4g} N)")
print(f"largest |F_sagmill - F_LIGGGHTS| on the sphere: {worst:.4g} N at step {worst_step}")
# Each code's contact periods: first and last step, where it began (rho: distance from the
# axis; a sphere on the shell is at R - r), and the peak force on the sphere.
def periods(flag, get):
    out, start = [], None
    for n, f in flag:
        if f and start is None:
            start = n
        if not f and start is not None:
            out.append((start, n - 1)); start = None
    if start is not None:
        out.append((start, flag[-1][0]))
    return [(a, b, get(a), max(get(n)[2] for n in range(a, b + 1))) for a, b in out]
sm = {int(r["step"]): r for r in s}
get_s = lambda n: (float(sm[n]["x"]), float(sm[n]["y"]),
                   fmag([float(sm[n]["fx_wall"]), float(sm[n]["fy_wall"]), float(sm[n]["fz_wall"])]))
get_l = lambda n: (frames[n][1], frames[n][2], fmag(frames[n][10:13]))
ps = periods([(r[0], r[8]) for r in rows], get_s)
pl = periods([(r[0], r[9]) for r in rows], get_l)
print("| contact | sagmill steps (count) | LIGGGHTS steps (count) | rho at start, sagmill / LIGGGHTS (m) | peak force, sagmill / LIGGGHTS (N) |")
print("|---|---|---|---|---|")
for k in range(max(len(ps), len(pl))):
    a = ps[k] if k < len(ps) else None
    b = pl[k] if k < len(pl) else None
    cell = lambda p: f"{p[0]}–{p[1]} ({p[1] - p[0] + 1})" if p else "—"
    rho = lambda p: f"{math.hypot(p[2][0], p[2][1]):.4f}" if p else "—"
    peak = lambda p: f"{p[3]:.1f}" if p else "—"
    print(f"| {k + 1} | {cell(a)} | {cell(b)} | {rho(a)} / {rho(b)} | {peak(a)} / {peak(b)} |")
# The roll over the edge: the second half of the first contact (after the landing's
# transient has died away), each code's largest force, against the sphere's weight.
if ps and pl:
    a, b = (ps[0][0] + ps[0][1]) // 2, min(ps[0][1], pl[0][1])
    peak_s = max(get_s(n)[2] for n in range(a, b + 1))
    peak_l = max(get_l(n)[2] for n in range(a, b + 1))
    at_l = max(range(a, b + 1), key=lambda n: get_l(n)[2])
    print(f"over the edge (steps {a}-{b}): peak {peak_s:.3f} N (sagmill), {peak_l:.3f} N "
          f"(LIGGGHTS, at step {at_l}, x = {get_l(at_l)[0]:.5f} m); the weight on the top "
          f"{get_s(a)[2]:.3f} N")
PY

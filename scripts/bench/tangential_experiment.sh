#!/usr/bin/env bash
# The test of a cause (docs/validation.md, "Free flight without rolling resistance"): does
# one of LIGGGHTS 3.8's choices explain a difference between the two codes? Builds sagmill
# with a patch of scripts/bench/patches/ applied in a git worktree of HEAD, and runs the
# physics side by side (scripts/bench/physics_side_by_side.sh) with that build. The engine
# of the repository is not changed: a patch is an experiment only.
#   liggghts-tangential-history.patch (the default): the spring advanced, then projected
#     onto the tangent plane; the spring alone capped at mu |F_n|, with no dashpot while
#     sliding and an uncapped dashpot otherwise (LIGGGHTS' tangential_model_history.h);
#   liggghts-wall-history-per-patch.patch: a wall contact's tangential history keyed by its
#     planar patch instead of its smooth group, so that it is lost where a sphere slides
#     across a crease of the faceted shell (LIGGGHTS keys it by triangle);
#   liggghts-edge-double-contact.patch: rule c of the mesh contact off, so that a sphere at
#     a convex edge keeps both its face and its edge contact, as LIGGGHTS 3.8 does
#     (scripts/bench/edge_contact.sh shows it).
#
#   scripts/bench/tangential_experiment.sh [--patch FILE]... [--out out/tangential]
#       [physics_side_by_side.sh options, e.g. --speeds "1.5" --rolling none --settle 1
#       --average 4]
#
# The worktree and its build live in OUT/src and OUT/src/build; each case goes to
# OUT/w<speed>-<rolling> as with physics_side_by_side.sh, and the table to OUT/table.md.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$here/out/tangential"
patches=()
pass=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --patch) patches+=("$(cd "$(dirname "$2")" && pwd)/$(basename "$2")"); shift 2 ;;
    -h|--help) sed -n '2,24p' "$0"; exit 0 ;;
    *) pass+=("$1"); shift ;;
  esac
done
mkdir -p "$out"
out="$(cd "$out" && pwd)"
src="$out/src"
# (several --patch: all of them, in order)
[[ ${#patches[@]} -gt 0 ]] || patches=("$here/scripts/bench/patches/liggghts-tangential-history.patch")
if [[ ! -d "$src" ]]; then
  git -C "$here" worktree add --detach "$src" HEAD
  for p in "${patches[@]}"; do git -C "$src" apply "$p"; done
fi
for p in "${patches[@]}"; do
  git -C "$src" apply --check -R "$p" 2>/dev/null ||
    { echo "tangential_experiment.sh: $src does not hold $p; remove it and rerun" >&2; exit 2; }
done
if [[ ! -x "$src/build/tests/bench/bench_side_by_side" ]]; then
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S "$src" -B "$src/build" -DCMAKE_BUILD_TYPE=Release -DSAGMILL_BUILD_TESTS=ON \
    -DSAGMILL_BUILD_BENCHMARKS=ON -DSAGMILL_WITH_MPI=OFF "${launcher[@]}" > "$out/cmake.log"
  cmake --build "$src/build" -j2 --target bench_side_by_side > "$out/build.log"
fi
# The cases run with the patched tool; the config and scripts are the repository's own.
exec "$here/scripts/bench/physics_side_by_side.sh" --build "$src/build" --out "$out" "${pass[@]}"

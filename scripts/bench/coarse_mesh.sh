#!/usr/bin/env bash
# The "imported coarse mesh" case of the side-by-side (docs/performance.md): the default
# drum written as an STL file with long thin shell facets (one facet over the whole 4 m
# length per shell segment, 51:1 at 240 segments) and rectangular 150 × 150 mm lifters
# (face angle 0), then a config that imports that file instead of generating the drum, as
# a CAD export would be used.
#
#   scripts/bench/coarse_mesh.sh [--out out/coarse-mesh] [--build build]
#
# Writes OUT/drum.stl and OUT/coarse.toml (the default config with [drum.mesh] file).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$here/out/coarse-mesh"
build="$here/build"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "coarse_mesh.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
mkdir -p "$out"
out="$(cd "$out" && pwd)"
# The generator's drum, coarse: 1 axial segment, rectangular lifters.
sed -e 's/^axial_segments = .*/axial_segments = 1/' \
    -e 's/^face_angle_deg = .*/face_angle_deg = 0.0/' \
    -e "s|^materials_file = \"materials/|materials_file = \"$here/data/materials/|" \
    "$here/data/sag_dem.toml" > "$out/generated.toml"
"$build/apps/sag_dem" mesh "$out/generated.toml" --out "$out/drum.stl"
# The same config, importing that file.
awk -v mesh="$out/drum.stl" '
  { print }
  /^\[drum\]/ { in_drum = 1 }
  in_drum && /^end_walls/ { print ""; print "[drum.mesh]"; print "file = \"" mesh "\""; in_drum = 0 }
' "$out/generated.toml" > "$out/coarse.toml.tmp"
mv "$out/coarse.toml.tmp" "$out/coarse.toml"
echo "wrote $out/coarse.toml"

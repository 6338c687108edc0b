#!/usr/bin/env bash
# The jet benchmark's cost per cell-step against its mesh: examples/mfix_jet_benchmark_2d.toml
# on 40 x 60 (its own), 80 x 120, 160 x 240 and 240 x 360 cells, every other setting the
# scene's, over the same simulated window from t = 0, on one rank. Each run ends with its summary
# line (cells, steps, outer and linear iterations per step, mean dt, microseconds per cell per
# step, wall seconds per simulated second).
#   validation/benchmark_tfm_jet/mesh_scaling.sh [END_TIME] [MESHES...]
#     END_TIME defaults to 0.05 s; MESHES (NXxNY) default to the four above.
# The slot [0.0475, 0.0525] m falls on faces only where NX is a multiple of 40 (the scene
# refuses any other), hence 240 x 360 (86,400 cells) for "about 100,000".
set -euo pipefail
cd "$(dirname "$0")/../.."
end=${1:-0.05}
shift || true
meshes=("$@")
[ ${#meshes[@]} -gt 0 ] || meshes=(40x60 80x120 160x240 240x360)
exe=./build/quicksand
scene=examples/mfix_jet_benchmark_2d.toml
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for mesh in "${meshes[@]}"; do
  nx=${mesh%x*} ny=${mesh#*x}
  sed -e "s|^directory = .*|directory = \"$out/$mesh\"|" -e "s|^cells = \[40, 60\].*|cells = [$nx, $ny]|" \
    "$scene" > "$out/$mesh.toml"
  grep -q "^cells = \[$nx, $ny\]" "$out/$mesh.toml" || { echo "could not set the mesh in $scene" >&2; exit 1; }
  echo "== $nx x $ny cells, end $end s"
  "$exe" run "$out/$mesh.toml" --end "$end" --quiet
done

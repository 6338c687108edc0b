#!/usr/bin/env bash
# The two-fluid benchmark: the jet scene of examples/mfix_jet_benchmark_2d.toml on its fixed
# 40 x 60 mesh, on 1 and on 2 MPI ranks; each run ends with its summary line (cells, steps,
# outer and linear iterations per step, microseconds per cell per step, wall seconds per
# simulated second); then on 1 rank with the granular temperature transported
# (granular_temperature = "pde") instead of algebraic, its cost per cell-step beside the first's.
#   validation/benchmark_tfm_jet/run.sh [END_TIME]     (default 0.05 s; the reference runs 0.5 s)
set -euo pipefail
cd "$(dirname "$0")/../.."
end=${1:-0.05}
exe=./build/quicksand
scene=examples/mfix_jet_benchmark_2d.toml
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
sed "s|^directory = .*|directory = \"$out/serial\"|" "$scene" > "$out/serial.toml"
sed "s|^directory = .*|directory = \"$out/parallel\"|" "$scene" > "$out/parallel.toml"
echo "== 1 rank, end $end s"
"$exe" run "$out/serial.toml" --end "$end" --quiet
echo "== 2 ranks, end $end s"
mpirun --allow-run-as-root --oversubscribe -n 2 "$exe" run "$out/parallel.toml" --end "$end" --quiet
sed -e "s|^directory = .*|directory = \"$out/pde\"|" -e 's|^granular_temperature = "algebraic"|granular_temperature = "pde"|' "$scene" > "$out/pde.toml"
grep -q '^granular_temperature = "pde"' "$out/pde.toml" || { echo "$scene: no granular_temperature = \"algebraic\" line to change" >&2; exit 2; }
echo "== 1 rank, the granular temperature transported (pde), end $end s"
"$exe" run "$out/pde.toml" --end "$end" --quiet

#!/usr/bin/env bash
# The outer couplings of the two-fluid model side by side, on the scenes where the outer
# iteration is the cost: the coarse leaking pipe (packed, frictional) at 10 and 27 kPa,
# polydispersity PSD1 (four solid phases), and the jet benchmark as it is and at MFiX's settings.
# Each scene runs with numerics.coupling = "segregated", "anderson" and "coupled", and "coupled"
# with coupled_preconditioner = "ilu" and "multigrid" (named coupled-ilu and coupled-multigrid;
# or the couplings in $COUPLINGS), one
# rank, and the script prints one line per run: steps (retried),
# outer and linear iterations per step,
# mean dt, microseconds per cell per step and wall seconds per simulated second.
#   validation/benchmark_tfm_coupling/run.sh [--quick]
# --quick runs each scene over a shorter time (the pipe 0.02 s, PSD1 0.002 s, the jets 0.05 s)
# instead of the pipe's 0.1 s, PSD1's 0.01 s and the jets' 0.5 s (about an hour in all).
# The coupled iteration refuses the segregated sweep's under-relaxation factors: the MFiX-settings
# jet runs it without them.
set -euo pipefail
cd "$(dirname "$0")/../.."
exe=${QUICKSAND:-./build/quicksand}
pipe_end=0.1 psd_end=0.01 jet_end=0.5
if [ "${1:-}" = "--quick" ]; then pipe_end=0.02 psd_end=0.002 jet_end=0.05; fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# scene name, end time, pressure (or "" to keep the scene's)
run_scene() {
  local scene=$1 name=$2 end=$3 pressure=${4:-}
  for variant in ${COUPLINGS:-segregated anderson coupled coupled-ilu coupled-multigrid}; do
    local coupling=${variant%%-*}
    local file="$out/$name-$variant.toml"
    # The scene's own coupling and preconditioner give way to the variant's.
    sed -e "s|^directory = .*|directory = \"$out/$name-$variant\"|" -e '/^coupling = /d' -e '/^coupled_preconditioner = /d' \
        -e "s|^\[numerics\]|[numerics]\ncoupling = \"$coupling\"|" "$scene" > "$file"
    if [ "$coupling" = coupled ]; then sed -i '/^under_relaxation = /d' "$file"; fi
    if [ "$variant" != "$coupling" ]; then sed -i "s|^coupling = \"coupled\"|&\ncoupled_preconditioner = \"${variant#coupled-}\"|" "$file"; fi
    if [ -n "$pressure" ]; then
      sed -i "s|^pressure = 27.0e3 |pressure = $pressure |" "$file"
      grep -q "^pressure = $pressure " "$file" || { echo "$scene: no 27 kPa slot pressure to change" >&2; exit 2; }
    fi
    grep -q "^coupling = \"$coupling\"" "$file" || { echo "$scene: no [numerics] table to set the coupling in" >&2; exit 2; }
    local line
    line=$("$exe" run "$file" --end "$end" --quiet 2>&1 | grep '^summary:') || { echo "$name ($variant): the run failed" >&2; exit 1; }
    printf '%-28s %-12s %s\n' "$name" "$variant" "${line#summary: }"
  done
}

echo "== one rank; each scene with each coupling (figures: validation/benchmark_tfm_coupling/README.md)"
run_scene examples/leaking_pipe_2d_coarse.toml "leaking pipe 27 kPa" "$pipe_end"
run_scene examples/leaking_pipe_2d_coarse.toml "leaking pipe 10 kPa" "$pipe_end" 10.0e3
run_scene examples/polydisperse_psd1_2d.toml "PSD1" "$psd_end"
run_scene examples/mfix_jet_benchmark_2d.toml "jet" "$jet_end"
run_scene examples/mfix_jet_benchmark_2d_mfix_settings.toml "jet, MFiX's settings" "$jet_end"

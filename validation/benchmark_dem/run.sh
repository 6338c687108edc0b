#!/usr/bin/env bash
# The DEM benchmark (see README.md): builds and caches the settled beds in build/benchmark_dem on
# the first run (a few minutes, not timed), then times the Hertz and the linear scene.
#   validation/benchmark_dem/run.sh [benchmark options, e.g. --steps-hertz 5000]
set -euo pipefail
cd "$(dirname "$0")/../.."
exec ./build/quicksand_dem_benchmark --cache build/benchmark_dem "$@"

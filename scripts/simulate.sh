#!/usr/bin/env bash
# Builds antservo and runs every shipped scenario (config/scenarios/*.yaml) through
# the nonlinear machine: out/<scenario>/timeseries.csv, summary.json and SVG plots.
# Usage: ./scripts/simulate.sh [--integrator cvode|simbody-rkm|simbody-cpodes]
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target antservo
for f in config/scenarios/*.yaml; do
  name=$(basename "$f" .yaml)
  build/src/antservo simulate "$f" --out "out/$name" "$@"
done

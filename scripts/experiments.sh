#!/usr/bin/env bash
# The paper's experiments on the simulator, one command: builds Release, then simulates
# static / vertical-axis RM / horizontal-axis RM at 100 Hz and 40 Hz with ten seeds each,
# replays every stream in every output mode and P, and writes the Table-2 comparison and
# the plot to docs/results.md and docs/results-plot.png.
#   scripts/experiments.sh [--seeds N] [--quick]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target rimud rimu-sim rimuctl
exec /usr/bin/python3 scripts/experiments.py --bin build/release/bin "$@"

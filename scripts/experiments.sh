#!/usr/bin/env bash
# The paper's experiments on the simulator, one command: builds Release, then simulates
# static / vertical-axis RM / horizontal-axis RM at 100 Hz and 40 Hz with ten seeds each,
# replays every stream in every output mode and P, and writes the Table-2 comparison and
# the plot to docs/results.md and docs/results-plot.png; then the moving-vehicle table
# (driving profiles gentle/drive/rough × axis vertical/lateral/longitudinal × seeds,
# standstill 150 s and 40 s, the 40 s ones also with saved installation constants); then the
# navigation yardstick's table (rimuctl eval --nav on the drive profile, each platform axis,
# rimu continuous/increment, the raw sensor, the truth and the white-noise floor).
#   scripts/experiments.sh [--seeds N] [--quick] [--no-motion] [--no-nav]
#   scripts/experiments.sh --motion [--seeds N]   only the moving-vehicle table: rewrites its
#                                                 section of docs/results.md, keeps the rest
#   scripts/experiments.sh --nav [--seeds N]      only the navigation yardstick's table (same)
#   scripts/experiments.sh --sweep N [--seed S] [--write-docs] [--assert-targets]
#                          issue 19's sweep: N (>= 40) random draws of sensor, installation,
#                          motion, axis, rate and sampling against every target; writes
#                          build/experiments/sweep.md and .json (--write-docs: also its section
#                          of docs/results.md). N = 40 takes ~7 min with 2 processes.
#   scripts/experiments.sh --rates [--write-docs]  one randomized draw at platform rates 60, 150,
#                          300 and -150 °/s on each axis (the sweep turns at 150 °/s only)
#   --terrain X (with any of them): scale the drives' road slopes (vehicle.terrain; 0: the level
#                          roads of before session 23, whose figures it reproduces)
# At most 2 processes run at once (--jobs 1 for one).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target rimud rimu-sim rimuctl
exec /usr/bin/python3 scripts/experiments.py --bin build/release/bin "$@"

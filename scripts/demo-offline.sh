#!/usr/bin/env bash
# The offline demo (also `scripts/demo.sh --offline`): builds rimu (Release), simulates a
# rotating MTi-1 to files (the paper's static, vertical-axis and horizontal-axis cases,
# 150 °/s, 100 Hz), replays each stream through `rimud --replay` and prints the paper's
# Table-2 comparison of what rimu computed, with the plot in demo-out/. No daemon, no
# pseudo-terminal, no sockets; scripts/demo.sh is the live version.
#   scripts/demo-offline.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-demo-out}
mkdir -p "$out"

scripts/deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target rimud rimu-sim rimuctl >/dev/null
bin=build/release/bin

# The horizontal case's axis points south (sim-horizontal.json: roll 90°): with its azimuth
# the axial calibration keeps the Earth's axial rate, as in scripts/experiments.py.
echo '{"site": {"latitude_deg": 50.45}}' > "$out/rimud.json"
echo '{"site": {"latitude_deg": 50.45, "axis_azimuth_deg": 180}}' > "$out/rimud-horizontal.json"
for case in static vertical horizontal; do
  cfg="$out/rimud.json"
  [ "$case" = horizontal ] && cfg="$out/rimud-horizontal.json"
  extra=()
  [ "$case" = static ] && extra=(--set platform.locked_s=1000)
  echo "simulating $case (360 s of a rotating MTi-1) ..." >&2
  "$bin/rimu-sim" --config "config/examples/sim-$case.json" --set duration_s=360 --seed 1 \
    "${extra[@]}" --out "$out/$case.bin" --truth "$out/$case.truth.jsonl"
  "$bin/rimud" --config "$cfg" --replay "$out/$case.bin" --jsonl "$out/$case.jsonl"
  "$bin/rimuctl" eval --jsonl "$out/$case.jsonl" --truth "$out/$case.truth.jsonl" --from 52 --json \
    > "$out/$case.eval.json"
done
"$bin/rimuctl" eval --jsonl "$out/vertical.jsonl" --truth "$out/vertical.truth.jsonl" --from 52 \
  --baseline "$out/static.jsonl" --plot "$out/vertical-vs-static.png" >/dev/null

/usr/bin/python3 scripts/table2.py "$out/static.eval.json" "$out/vertical.eval.json" "$out/horizontal.eval.json"
echo "plot: $out/vertical-vs-static.png; full experiments: scripts/experiments.sh"

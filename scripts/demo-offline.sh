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

echo '{"site": {"latitude_deg": 50.45}}' > "$out/rimud.json"
for case in static vertical horizontal; do
  extra=()
  [ "$case" = static ] && extra=(--set platform.locked_s=1000)
  echo "simulating $case (360 s of a rotating MTi-1) ..." >&2
  "$bin/rimu-sim" --config "config/examples/sim-$case.json" --set duration_s=360 --seed 1 \
    "${extra[@]}" --out "$out/$case.bin" --truth "$out/$case.truth.jsonl"
  "$bin/rimud" --config "$out/rimud.json" --replay "$out/$case.bin" --jsonl "$out/$case.jsonl"
  "$bin/rimuctl" eval --jsonl "$out/$case.jsonl" --truth "$out/$case.truth.jsonl" --from 52 --json \
    > "$out/$case.eval.json"
done
"$bin/rimuctl" eval --jsonl "$out/vertical.jsonl" --truth "$out/vertical.truth.jsonl" --from 52 \
  --baseline "$out/static.jsonl" --plot "$out/vertical-vs-static.png" >/dev/null

/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
paper = {"static": [16.35, -53.11, 5.62, 415.37, -332.5, 137.26, 41.46, -33.29, 6.67],
         "vertical": [-0.95, 0.9, 14.07, -33.66, 15.62, 95.76, -3.75, 4.2, 8.79],
         "horizontal": [1.08, 0.86, 9.2, 30.83, 32.96, 117.3, 3.3, 6.08, 23.16]}
ours = {c: json.load(open(f"{out}/{c}.eval.json")) for c in paper}
print("\nTable 2 at T = 300 s: the paper's figures | rimu on the simulator (increment mode, seed 1)")
print(f"{'':10s}{'':3s}" + "".join(f"{c:>26s}" for c in paper))
rows = [("eps [deg]", "eps_deg", 0), ("dV [m/s]", "dv_m_s", 3), ("dS [km]", "ds_km", 6)]
for label, key, base in rows:
    for k, axis in enumerate("xyz"):
        cells = "".join(f"{paper[c][base + k]:>12.2f} | {ours[c]['axes'][axis][key]:>10.3f} " for c in paper)
        print(f"{label:10s} {axis.upper()} {cells}")
f = ours["vertical"]["floor"]
print(f"\nwhite-noise floor: eps {f['eps_deg']:.3f} deg, dV {f['dv_m_s']:.2f} m/s, dS {f['ds_km']:.3f} km")
print(f"plot: {out}/vertical-vs-static.png; full experiments: scripts/experiments.sh")
PY

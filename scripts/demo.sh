#!/usr/bin/env bash
# The main job, live, on the built-in simulator (no hardware): builds rimu (Release), starts
# a simulated rotating MTi-1 on a pseudo-terminal (`rimu-sim --pty`, the paper's vertical-
# axis case: 150 °/s, 100 Hz, locked for 30 s, then spin-up), the daemon `rimud` reading it
# over the serial transport (with the MTi-1 config handshake) and `rimuctl watch`, which
# shows the state going locked → spinup → rotating and the bias estimates converging. The
# stream plays --speed times faster than real time (timestamps are device time, so the
# results do not depend on it). At the end: the paper's Table-2 comparison of what rimud
# published (its vertical column is the live run, evaluated against the simulator's truth;
# the static and horizontal columns are offline `rimud --replay` runs of the same sensor),
# and the plot, in OUT_DIR (default demo-out/).
#   scripts/demo.sh [--speed X] [OUT_DIR]    live (default --speed 5: 360 s of device time
#                                            in ≈ 75 s)
#   scripts/demo.sh --drive [--speed X] [OUT_DIR]
#                                            the same live chain on a driving vehicle: the
#                                            vertical axis on the `drive` profile, 40 s of
#                                            standstill after the spin-up, then town driving
#                                            (387 s of device time, ≈ 80 s at 5×); the watch
#                                            view shows vehicle_moving / vehicle_standing as
#                                            the detector switches, and at the end the eval of
#                                            the driving window (300 s from 10 s after the
#                                            vehicle first moves) against the truth and against
#                                            the same sensor and drive with the platform still
#   scripts/demo.sh --offline [OUT_DIR]      files only: scripts/demo-offline.sh
# Ctrl-C stops it; every process it started is stopped and its pseudo-terminal removed.
set -euo pipefail
cd "$(dirname "$0")/.."

speed=5
out=demo-out
drive=0
while [ $# -gt 0 ]; do
  case "$1" in
    --offline) shift; exec scripts/demo-offline.sh "$@" ;;
    --drive) drive=1; shift ;;
    --speed) speed=${2:?--speed needs a value}; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;;
    -*) echo "demo.sh: unknown option $1 (see --help)" >&2; exit 64 ;;
    *) out=$1; shift ;;
  esac
done
[[ $speed =~ ^[0-9]*\.?[0-9]+$ ]] && [[ ! $speed =~ ^0*\.?0*$ ]] ||
  { echo "demo.sh: --speed takes a positive number, got '$speed'" >&2; exit 64; }
duration=360   # Table 2 is at T = 300 s from t = 52 s (past the spin-up)
sim_cfg=config/examples/sim-vertical.json
sim_extra=()
case_name="the vertical-axis case"
if [ "$drive" = 1 ]; then
  # 30 s locked + 2 s spin-up + 40 s standstill + 10 s + the 300 s window + 5 s margin.
  standstill=40
  duration=$((30 + 2 + standstill + 10 + 300 + 5))
  sim_cfg=config/examples/sim-drive.json
  sim_extra=(--set vehicle.profile=drive --set vehicle.mounting=vertical --set "vehicle.standstill_s=$standstill")
  case_name="the vertical axis on a car in town (drive profile, ${standstill} s standstill)"
fi
mkdir -p "$out"

echo "==> building rimu (Release: rimud rimu-sim rimuctl) ..."
scripts/deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target rimud rimu-sim rimuctl -j2 >/dev/null
bin=build/release/bin

# Every child is started here, remembered by PID and stopped by the trap (never by name).
tmp=$(mktemp -d "${TMPDIR:-/tmp}/rimu-demo.XXXXXX")
sim_pid="" rimud_pid="" rec_pid="" watch_pid=""
stop_pid() {  # PID SIGNAL: signal it, give it 3 s, then SIGKILL; reap it
  local pid=$1 sig=$2
  [ -n "$pid" ] || return 0
  if kill -0 "$pid" 2>/dev/null; then
    kill "-$sig" "$pid" 2>/dev/null || true
    for _ in $(seq 30); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  fi
  wait "$pid" 2>/dev/null || true
}
cleanup() {
  trap - EXIT INT TERM
  stop_pid "$watch_pid" TERM
  stop_pid "$rec_pid" TERM
  stop_pid "$rimud_pid" TERM
  stop_pid "$sim_pid" TERM   # removes its pty link itself; the rm below catches a SIGKILL
  watch_pid="" rec_pid="" rimud_pid="" sim_pid=""
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'echo; echo "demo.sh: interrupted" >&2; exit 130' INT TERM

# A control port of our own (another rimud may be on the default 47830).
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
daemon=127.0.0.1:$port
cat > "$out/live.rimud.json" <<EOF
{
  "device": { "transport": "serial", "serial": { "path": "$tmp/mti", "baud": 115200 },
              "configure": true, "usb_hotplug": false,
              "backoff_initial_s": 0.1, "backoff_max_s": 0.2 },
  "publish": { "control": "$daemon", "status_period_s": 0.5 },
  "site": { "latitude_deg": 50.45 }
}
EOF

status_has() {  # PATTERN: rimud's status reply contains it
  "$bin/rimuctl" status --daemon "$daemon" 2>/dev/null | grep -q "$1"
}
wait_for() {  # WHAT CMD...: up to 10 s
  local what=$1; shift
  for _ in $(seq 100); do "$@" && return 0; sleep 0.1; done
  echo "demo.sh: $what did not happen within 10 s" >&2
  exit 1
}

echo "==> rimud (control $daemon) waits for the device on $tmp/mti"
"$bin/rimud" --config "$out/live.rimud.json" 2> "$out/live.rimud.log" &
rimud_pid=$!
wait_for "rimud answering on $daemon" status_has '"type": "status"'
# One subscriber records everything rimud publishes; the other is the view you read.
"$bin/rimuctl" watch --daemon "$daemon" --json > "$out/live.jsonl" &
rec_pid=$!
"$bin/rimuctl" watch --daemon "$daemon" &
watch_pid=$!
wait_for "the two subscriptions" status_has '"subscribers": 2'

wall_speed=$(/usr/bin/python3 -c "print(f'{$duration / $speed:.0f}')")
echo "==> rimu-sim --pty: $case_name, ${duration} s of device time at ${speed}× (≈ ${wall_speed} s)"
t0=$(date +%s.%N)
"$bin/rimu-sim" --config "$sim_cfg" "${sim_extra[@]}" --set "duration_s=$duration" --seed 1 \
  --pty "$tmp/mti" --truth "$out/live.truth.jsonl" --speed "$speed" 2> "$out/live.rimu-sim.log" &
sim_pid=$!
wait "$sim_pid" || { echo "demo.sh: rimu-sim failed:" >&2; cat "$out/live.rimu-sim.log" >&2; exit 1; }
sim_pid=""
sleep 1.5   # the last messages, and rimud noticing the device is gone
stop_pid "$watch_pid" TERM; watch_pid=""
stop_pid "$rec_pid" TERM; rec_pid=""
stop_pid "$rimud_pid" TERM; rimud_pid=""
t1=$(date +%s.%N)
echo "==> live run done in $(/usr/bin/python3 -c "print(f'{$t1 - $t0:.0f}')") s; rimu-sim said: $(grep -h 'stream ended\|stopped after' "$out/live.rimu-sim.log" | sed 's/^rimu-sim: //')"

if [ "$drive" = 1 ]; then
  # The same sensor and drive with the platform never turning (rate 0 keeps the vehicle's
  # timing), offline: the raw sensor (rimuctl decode) against the truth is the paper's
  # static case, what the errors are read against.
  echo "==> offline: rimu-sim --out, the same drive with the platform still (the raw sensor)"
  "$bin/rimu-sim" --config "$sim_cfg" "${sim_extra[@]}" --set "duration_s=$duration" --seed 1 \
    --set platform.rate_dps=0 --out "$tmp/static.bin" --truth "$tmp/static.truth.jsonl"
  "$bin/rimuctl" decode "$tmp/static.bin" > "$tmp/static.decode.jsonl"
  "$bin/rimuctl" eval --jsonl "$out/live.jsonl" --truth "$out/live.truth.jsonl" --after-motion 10 --at 300 \
    --json > "$out/live.eval.json"
  /usr/bin/python3 scripts/demo_report.py drive "$out" "$tmp"
  "$bin/rimuctl" eval --jsonl "$out/live.jsonl" --truth "$out/live.truth.jsonl" --after-motion 10 --at 300 \
    --plot "$out/drive.png" > "$out/live.eval.txt"
  cat "$out/live.eval.txt"
  echo "plot: $out/drive.png (rimuctl eval --plot); the table: $out/live.eval.txt; the live run's files: $out/live.*"
  echo "the motion table: scripts/experiments.sh --motion"
  exit 0
fi

# The other two columns of Table 2, offline (same sensor and seed; seconds each).
# The horizontal case's axis points south (sim-horizontal.json: roll 90°): with its azimuth
# the axial calibration keeps the Earth's axial rate, as in scripts/experiments.py.
echo '{"site": {"latitude_deg": 50.45}}' > "$out/static.rimud.json"
echo '{"site": {"latitude_deg": 50.45, "axis_azimuth_deg": 180}}' > "$out/horizontal.rimud.json"
for case in static horizontal; do
  extra=()
  [ "$case" = static ] && extra=(--set "platform.locked_s=$duration")
  echo "==> offline: rimu-sim --out + rimud --replay, the $case case"
  "$bin/rimu-sim" --config "config/examples/sim-$case.json" --set "duration_s=$duration" --seed 1 \
    "${extra[@]}" --out "$tmp/$case.bin" --truth "$out/$case.truth.jsonl"
  "$bin/rimud" --config "$out/$case.rimud.json" --replay "$tmp/$case.bin" --jsonl "$out/$case.jsonl"
done
for case in live static horizontal; do
  "$bin/rimuctl" eval --jsonl "$out/$case.jsonl" --truth "$out/$case.truth.jsonl" --from 52 --json \
    > "$out/$case.eval.json"
done
"$bin/rimuctl" eval --jsonl "$out/live.jsonl" --truth "$out/live.truth.jsonl" --from 52 \
  --baseline "$out/static.jsonl" --plot "$out/live-vs-static.png" > "$out/live.eval.txt"

/usr/bin/python3 scripts/demo_report.py live "$out" "$speed"
/usr/bin/python3 scripts/table2.py "$out/static.eval.json" "$out/live.eval.json" "$out/horizontal.eval.json" \
  "vertical = the live run above (rimu-sim --pty ×$speed → rimud → UDP), static and horizontal = offline rimud --replay"
echo "plot: $out/live-vs-static.png (rimuctl eval --plot); the live run's files: $out/live.*"
echo "offline version: scripts/demo.sh --offline; full experiments: scripts/experiments.sh"

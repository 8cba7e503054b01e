#!/usr/bin/env bash
# The live path's cost, measured (issue 11 item 3; docs/live-path.md): rimu-sim --pty at
# 1 kHz and 921600 Bd → rimud (rm.mode continuous | increment) → N UDP subscribers of the
# imu stream (bench/live_probe), and the floor: bench/live_echo forwarding the pty's raw
# bytes to the same N subscribers. Per case and N, the medians of --runs runs of:
#   cpu_pct       the consumer's CPU over the measured window, % of one core (the sum of its
#                 threads' /proc/PID/task/*/schedstat run time; cpu_pct_stat: utime+stime
#                 from /proc/PID/stat, 10 ms ticks)
#   rss_mb, hwm_mb  VmRSS at the end of the window, VmHWM
#   p50/p99/max_us  added latency: kernel receive time of the datagram (SO_TIMESTAMPNS)
#                 minus CLOCK_REALTIME just before rimu-sim's write() of the frame that
#                 completed it (rimu-sim --write-log; after the write the reader may already
#                 have answered): in continuous mode the message's own sample, in increment
#                 mode (rm true) the first frame at least rm.debounce_s after the closure's
#                 opening edge (when the debouncer makes the closure final; the frame right
#                 after the edge would add the debounce to every figure), for the echo the
#                 frame ending the datagram
#   messages, gaps  imu messages received over the window (all subscribers) and seq gaps
# Prints one JSON object. CPU% is robust on a loaded machine; latency much less so.
#
#   scripts/bench-live.sh [--duration S] [--runs N] [--cases continuous,increment,echo]
#                         [--subscribers 1,10] [--no-build] [--keep DIR]
# RIMU_BUILD_DIR: a Release tree to use (default build/release, configured and built here).
set -euo pipefail
cd "$(dirname "$0")/.."

duration=30 runs=3 cases=continuous,increment,echo subs=1,10 build=1 keep=""
while [ $# -gt 0 ]; do
  case $1 in
    --duration) duration=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --cases) cases=$2; shift 2 ;;
    --subscribers) subs=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    --keep) keep=$2; shift 2 ;;
    -h|--help) sed -n '2,23p' "$0"; exit 0 ;;
    *) echo "bench-live.sh: unknown option $1 (see --help)" >&2; exit 64 ;;
  esac
done

dir=${RIMU_BUILD_DIR:-build/release}
if [ "$build" = 1 ]; then
  if [ -z "${RIMU_BUILD_DIR:-}" ]; then nice -n 10 cmake --preset release >/dev/null; fi
  nice -n 10 cmake --build "$dir" -j2 --target rimud rimu-sim live_probe live_echo >/dev/null
fi
bin=$dir/bin
probe=$bin/live_probe echo_bin=$bin/live_echo
[ -x "$probe" ] || probe=$(find "$dir" -name live_probe -type f -perm -u+x | head -1)
[ -x "$echo_bin" ] || echo_bin=$(find "$dir" -name live_echo -type f -perm -u+x | head -1)
py=/usr/bin/python3

tmp=$(mktemp -d "${TMPDIR:-/tmp}/rimu-bench-live.XXXXXX")
sim_pid="" con_pid="" probe_pid=""
stop_pid() {  # PID: TERM, 3 s, KILL; reap
  local pid=$1
  [ -n "$pid" ] || return 0
  if kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 30); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  fi
  wait "$pid" 2>/dev/null || true
}
cleanup() {
  trap - EXIT INT TERM
  stop_pid "$probe_pid"; stop_pid "$con_pid"; stop_pid "$sim_pid"
  if [ -n "$keep" ]; then mkdir -p "$keep" && cp -r "$tmp"/. "$keep"/; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

cpu_ns() {  # PID: run time of all its threads, ns
  { cat /proc/"$1"/task/*/schedstat 2>/dev/null || true; } | awk '{s += $1} END {printf "%d", s}'
}
cpu_ticks() {  # PID: utime + stime, clock ticks
  awk '{print $14 + $15}' /proc/"$1"/stat
}
vm_kb() {  # PID FIELD
  awk -v f="$2:" '$1 == f {print $2}' /proc/"$1"/status
}
free_port() {
  $py -c 'import socket; s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
answers() {  # PORT: rimud replies to version
  $py - "$1" <<'PY'
import socket, sys
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.settimeout(0.2)
s.sendto(b'{"cmd":"version"}', ("127.0.0.1", int(sys.argv[1])))
try: s.recv(2048)
except OSError: sys.exit(1)
PY
}

# run_one CASE N I: one run; appends its JSON line to $tmp/results.jsonl
run_one() {
  local kind=$1 n=$2 i=$3 d=$tmp/$1-$2-$3 warm=12
  mkdir -p "$d"
  [ "$kind" = echo ] && warm=2
  [ "$kind" = increment ] && warm=14
  local port; port=$(free_port)
  "$bin/rimu-sim" --pty "$d/mti" --baud 921600 --set sensor.rate_hz=1000 --set platform.locked_s=4 \
    --set duration_s=$((warm + duration + 30)) --write-log "$d/write.log" 2> "$d/sim.log" &
  sim_pid=$!
  for _ in $(seq 50); do [ -e "$d/mti" ] && break; sleep 0.1; done
  if [ "$kind" = echo ]; then
    "$echo_bin" --device "$d/mti" --baud 921600 --control "127.0.0.1:$port" 2> "$d/consumer.log" &
    con_pid=$!
    sleep 0.3
  else
    cat > "$d/rimud.json" <<JSON
{
  "device": { "transport": "serial", "serial": { "path": "$d/mti", "baud": 921600 },
              "configure": true, "high_rate": true, "high_rate_hz": 1000, "usb_hotplug": false,
              "backoff_initial_s": 0.1, "backoff_max_s": 0.2 },
  "publish": { "control": "127.0.0.1:$port" },
  "rm": { "mode": "$kind" },
  "state": { "directory": "" },
  "site": { "latitude_deg": 50.45 }
}
JSON
    "$bin/rimud" --config "$d/rimud.json" 2> "$d/consumer.log" &
    con_pid=$!
    for _ in $(seq 50); do answers "$port" && break; sleep 0.1; done
  fi
  local raw=""; [ "$kind" = echo ] && raw=--raw
  "$probe" --control "127.0.0.1:$port" --subscribers "$n" --warmup "$warm" --duration "$duration" \
    --out "$d/probe.txt" $raw > "$d/probe.json" 2> "$d/probe.events" &
  probe_pid=$!
  sleep "$warm"
  local c0 k0 t0 c1 k1 t1 rss hwm pc0 pc1
  c0=$(cpu_ns "$con_pid"); k0=$(cpu_ticks "$con_pid"); pc0=$(cpu_ns "$probe_pid"); t0=$(date +%s%N)
  sleep "$duration"
  c1=$(cpu_ns "$con_pid"); k1=$(cpu_ticks "$con_pid"); pc1=$(cpu_ns "$probe_pid"); t1=$(date +%s%N)
  rss=$(vm_kb "$con_pid" VmRSS); hwm=$(vm_kb "$con_pid" VmHWM)
  wait "$probe_pid"; probe_pid=""
  stop_pid "$con_pid"; con_pid=""
  stop_pid "$sim_pid"; sim_pid=""
  local mode=$kind; [ "$kind" = echo ] && mode=raw
  $py bench/live_analyze.py "$d/write.log" "$d/probe.txt" "$mode" 0.003 > "$d/latency.json"
  $py - "$kind" "$n" "$c0" "$c1" "$k0" "$k1" "$t0" "$t1" "$rss" "$hwm" "$pc0" "$pc1" \
      "$d/probe.json" "$d/latency.json" >> "$tmp/results.jsonl" <<'PY'
import json, os, sys
kind, n = sys.argv[1], int(sys.argv[2])
c0, c1, k0, k1, t0, t1, rss, hwm, pc0, pc1 = (int(x) for x in sys.argv[3:13])
probe, lat = json.load(open(sys.argv[13])), json.load(open(sys.argv[14]))
wall = (t1 - t0) / 1e9
tck = os.sysconf('SC_CLK_TCK')
r = dict(case=kind, subscribers=n, cpu_pct=round(100 * (c1 - c0) / 1e9 / wall, 2),
         cpu_pct_stat=round(100 * (k1 - k0) / tck / wall, 2), rss_mb=round(rss / 1024, 1), hwm_mb=round(hwm / 1024, 1),
         probe_cpu_pct=round(100 * (pc1 - pc0) / 1e9 / wall, 2),
         messages=probe['messages'], recorded=probe['recorded'], gaps=probe['gaps'])
r.update({k: lat[k] for k in ('p50_us', 'p99_us', 'max_us', 'matched', 'unmatched') if k in lat})
print(json.dumps(r))
PY
  tail -1 "$tmp/results.jsonl" >&2
}

IFS=, read -r -a case_list <<< "$cases"
IFS=, read -r -a sub_list <<< "$subs"
for c in "${case_list[@]}"; do
  for n in "${sub_list[@]}"; do
    for i in $(seq "$runs"); do run_one "$c" "$n" "$i"; done
  done
done

$py - "$tmp/results.jsonl" "$duration" "$runs" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
out = {'duration_s': float(sys.argv[2]), 'runs': int(sys.argv[3]), 'rate_hz': 1000, 'baud': 921600, 'cases': []}
keys = ('cpu_pct', 'cpu_pct_stat', 'rss_mb', 'hwm_mb', 'p50_us', 'p99_us', 'max_us', 'messages', 'gaps', 'probe_cpu_pct')
seen = []
for r in rows:
    if (r['case'], r['subscribers']) not in seen:
        seen.append((r['case'], r['subscribers']))
for case, n in seen:
    rs = [r for r in rows if r['case'] == case and r['subscribers'] == n]
    m = {'case': case, 'subscribers': n}
    for k in keys:
        v = [r[k] for r in rs if k in r]
        if v:
            m[k] = statistics.median(v)
    m['gaps_max'] = max(r['gaps'] for r in rs)
    out['cases'].append(m)
print(json.dumps(out, indent=1))
PY

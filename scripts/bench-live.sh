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
#   max_silence_ms  the longest time one subscriber received no imu in the window (a lost
#                 lease would show as seconds)
# The subscribers are on 127.0.1.1, 127.0.1.2, … (one host each to rimud; protocol 2).
# --flood RATE: each case is run a second time with bench/live_flood sending RATE
# datagrams/s at the control port from 1000 sockets on 127.0.0.2–5 (junk, oversized,
# protocol-1 and first-contact subscribes, forged cookies, status, version, and — as root —
# forged source addresses in 127.128.0.0/9) from before the window to its end; those rows
# carry "flood" (the rate asked), flood_rate (sent), flood_replies/flood_reply_bytes (what
# came back to the flooders), flood_bytes, and rimud's refusal counters at the end
# (refused_rate, refused_cookie, refused_proto, refused_host_full, challenges,
# challenges_suppressed, control_yields, subscribers). The echo floor is flooded too (it
# reads every datagram and serves only 127.0.1.0/24): the p99 budget under the flood is
# the flooded echo's, which bears the same load on the machine.
# The echo floor runs in the scheduling class rimud's I/O thread gets: SCHED_FIFO at rimud's
# effective realtime.priority (10 by default) when this machine grants it (root, or an
# RLIMIT_RTPRIO), else the normal class like rimud. A real-time thread's wake-ups cost more
# than a normal one's (measured here, 1 kHz, one subscriber: +0.6-0.9 % of a core for the
# echo and rimud alike), which is the kernel's price for the class, not rimu's code; a floor
# in another class than rimud's would charge it to rimud. Each row says its consumer's class
# (`sched`: fifo:PRIORITY if any of its threads runs SCHED_FIFO, else other).
# --echo-sched other: the echo in the normal class whatever rimud gets (the floor as it was
# before rimud's I/O thread was real-time).
# Prints one JSON object. CPU% is robust on a loaded machine; latency much less so.
#
#   scripts/bench-live.sh [--duration S] [--runs N] [--cases continuous,increment,echo]
#                         [--subscribers 1,10] [--flood RATE] [--echo-sched same|other]
#                         [--no-build] [--keep DIR]
# RIMU_BUILD_DIR: a Release tree to use (default build/release, configured and built here).
set -euo pipefail
cd "$(dirname "$0")/.."

duration=30 runs=3 cases=continuous,increment,echo subs=1,10 build=1 keep="" flood=0 echo_sched=same
while [ $# -gt 0 ]; do
  case $1 in
    --duration) duration=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --cases) cases=$2; shift 2 ;;
    --subscribers) subs=$2; shift 2 ;;
    --flood) flood=$2; shift 2 ;;
    --echo-sched) echo_sched=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    --keep) keep=$2; shift 2 ;;
    -h|--help) awk 'NR > 1 && !/^#/ {exit} NR > 1' "$0"; exit 0 ;;  # the header comment, whole
    *) echo "bench-live.sh: unknown option $1 (see --help)" >&2; exit 64 ;;
  esac
done

dir=${RIMU_BUILD_DIR:-build/release}
if [ "$build" = 1 ]; then
  if [ -z "${RIMU_BUILD_DIR:-}" ]; then nice -n 10 cmake --preset release >/dev/null; fi
  nice -n 10 cmake --build "$dir" -j2 --target rimud rimu-sim live_probe live_echo live_flood >/dev/null
fi
bin=$dir/bin
probe=$bin/live_probe echo_bin=$bin/live_echo flood_bin=$bin/live_flood
[ -x "$probe" ] || probe=$(find "$dir" -name live_probe -type f -perm -u+x | head -1)
[ -x "$echo_bin" ] || echo_bin=$(find "$dir" -name live_echo -type f -perm -u+x | head -1)
[ -x "$flood_bin" ] || flood_bin=$(find "$dir" -name live_flood -type f -perm -u+x | head -1)
py=/usr/bin/python3
case $echo_sched in same|other) ;; *) echo "bench-live.sh: --echo-sched is same or other, not '$echo_sched'" >&2; exit 64 ;; esac

tmp=$(mktemp -d "${TMPDIR:-/tmp}/rimu-bench-live.XXXXXX")
sim_pid="" con_pid="" probe_pid="" flood_pid=""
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
  stop_pid "$flood_pid"; stop_pid "$probe_pid"; stop_pid "$con_pid"; stop_pid "$sim_pid"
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
sched_of() {  # PID: fifo:PRIORITY if any of its threads runs SCHED_FIFO (stat fields 40, 41), else other
  $py - "$1" <<'PY'
import glob, sys
best = 'other'
for f in glob.glob(f'/proc/{sys.argv[1]}/task/*/stat'):
    try:
        rest = open(f).read().rsplit(')', 1)[1].split()
    except OSError:
        continue
    prio, policy = int(rest[37]), int(rest[38])  # fields 40 and 41, counted after pid and comm
    if policy == 1:
        best = f'fifo:{prio}'
print(best)
PY
}
# echo_wrap: how the echo starts (chrt at rimud's effective realtime.priority, when granted)
echo_wrap=()
if [ "$echo_sched" = same ]; then
  printf '{"site":{"latitude_deg":50.45}}' > "$tmp/effective.json"
  rt_prio=$("$bin/rimud" --check-config "$tmp/effective.json" 2>/dev/null |
            $py -c 'import json, sys; print(json.load(sys.stdin).get("realtime", {}).get("priority", 0))' || echo 0)
  if [ "${rt_prio:-0}" -gt 0 ] && chrt -f "$rt_prio" true 2>/dev/null; then echo_wrap=(chrt -f "$rt_prio"); fi
fi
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

counters() {  # PORT: rimud's status counters (protocol 2: the challenge answered), as JSON
  $py - "$1" <<'PY'
import json, socket, sys
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.1.250", 0)); s.settimeout(0.5)
cookie = ""
for _ in range(6):
    s.sendto(json.dumps({"cmd": "status", "cookie": cookie}).encode(), ("127.0.0.1", int(sys.argv[1])))
    try:
        m = json.loads(s.recv(65536))
    except (OSError, ValueError):
        continue
    if m.get("type") == "challenge":
        cookie = m["cookie"]
    elif m.get("type") == "status":
        print(json.dumps(m.get("counters", {}))); sys.exit(0)
print("{}")
PY
}

# run_one CASE N I [FLOOD]: one run; appends its JSON line to $tmp/results.jsonl
run_one() {
  local kind=$1 n=$2 i=$3 fl=${4:-0} d=$tmp/$1-$2-$3-${4:-0} warm=12
  mkdir -p "$d"
  [ "$kind" = echo ] && warm=2
  [ "$kind" = increment ] && warm=14
  local port; port=$(free_port)
  "$bin/rimu-sim" --pty "$d/mti" --baud 921600 --set sensor.rate_hz=1000 --set platform.locked_s=4 \
    --set duration_s=$((warm + duration + 30)) --write-log "$d/write.log" 2> "$d/sim.log" &
  sim_pid=$!
  for _ in $(seq 50); do [ -e "$d/mti" ] && break; sleep 0.1; done
  if [ "$kind" = echo ]; then
    "${echo_wrap[@]}" "$echo_bin" --device "$d/mti" --baud 921600 --control "127.0.0.1:$port" --allow 127.0.1.0 2> "$d/consumer.log" &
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
    --bind 127.0.1.1 --out "$d/probe.txt" $raw > "$d/probe.json" 2> "$d/probe.events" &
  probe_pid=$!
  if [ "$fl" != 0 ]; then  # from 2 s after the subscriptions to the window's end
    sleep 2
    "$flood_bin" --control "127.0.0.1:$port" --rate "$fl" --duration $((warm - 2 + duration + 1)) \
      > "$d/flood.json" 2> "$d/flood.log" &
    flood_pid=$!
    sleep $((warm - 2))
  else
    sleep "$warm"
  fi
  local c0 k0 t0 c1 k1 t1 rss hwm pc0 pc1 sched
  sched=$(sched_of "$con_pid")
  c0=$(cpu_ns "$con_pid"); k0=$(cpu_ticks "$con_pid"); pc0=$(cpu_ns "$probe_pid"); t0=$(date +%s%N)
  sleep "$duration"
  c1=$(cpu_ns "$con_pid"); k1=$(cpu_ticks "$con_pid"); pc1=$(cpu_ns "$probe_pid"); t1=$(date +%s%N)
  rss=$(vm_kb "$con_pid" VmRSS); hwm=$(vm_kb "$con_pid" VmHWM)
  wait "$probe_pid"; probe_pid=""
  echo '{}' > "$d/flood.json.done"
  if [ -n "$flood_pid" ]; then wait "$flood_pid" || true; flood_pid=""; cp "$d/flood.json" "$d/flood.json.done"; fi
  if [ "$kind" != echo ]; then counters "$port" > "$d/counters.json"; else echo '{}' > "$d/counters.json"; fi
  stop_pid "$con_pid"; con_pid=""
  stop_pid "$sim_pid"; sim_pid=""
  local mode=$kind; [ "$kind" = echo ] && mode=raw
  $py bench/live_analyze.py "$d/write.log" "$d/probe.txt" "$mode" 0.003 > "$d/latency.json"
  $py - "$kind" "$n" "$c0" "$c1" "$k0" "$k1" "$t0" "$t1" "$rss" "$hwm" "$pc0" "$pc1" \
      "$d/probe.json" "$d/latency.json" "$fl" "$d/flood.json.done" "$d/counters.json" "$sched" >> "$tmp/results.jsonl" <<'PY'
import json, os, sys
kind, n = sys.argv[1], int(sys.argv[2])
fl, flood, ctr = int(sys.argv[15]), json.load(open(sys.argv[16])), json.load(open(sys.argv[17]))
c0, c1, k0, k1, t0, t1, rss, hwm, pc0, pc1 = (int(x) for x in sys.argv[3:13])
probe, lat = json.load(open(sys.argv[13])), json.load(open(sys.argv[14]))
wall = (t1 - t0) / 1e9
tck = os.sysconf('SC_CLK_TCK')
r = dict(case=kind, subscribers=n, cpu_pct=round(100 * (c1 - c0) / 1e9 / wall, 2),
         cpu_pct_stat=round(100 * (k1 - k0) / tck / wall, 2), rss_mb=round(rss / 1024, 1), hwm_mb=round(hwm / 1024, 1),
         probe_cpu_pct=round(100 * (pc1 - pc0) / 1e9 / wall, 2),
         messages=probe['messages'], recorded=probe['recorded'], gaps=probe['gaps'], flood=fl, sched=sys.argv[18])
if 'max_silence_ms' in probe and kind != 'echo':
    r['max_silence_ms'] = probe['max_silence_ms']
r.update({k: lat[k] for k in ('p50_us', 'p99_us', 'max_us', 'matched', 'unmatched') if k in lat})
if fl:
    r.update(flood_rate=flood.get('rate'), flood_bytes=flood.get('bytes_sent'), flood_forged=flood.get('forged'),
             flood_replies=flood.get('replies'), flood_reply_bytes=flood.get('reply_bytes'))
for k in ('subscribers', 'refused_rate', 'refused_cookie', 'refused_proto', 'refused_host_full', 'challenges',
          'challenges_suppressed', 'control_yields', 'requests', 'send_errors'):
    if k in ctr and kind != 'echo':
        r['rimud_' + k] = ctr[k]
print(json.dumps(r))
PY
  tail -1 "$tmp/results.jsonl" >&2
}

IFS=, read -r -a case_list <<< "$cases"
IFS=, read -r -a sub_list <<< "$subs"
# Interleaved (run i of every case and condition, then run i + 1): the machine's other load
# drifts over minutes, and this way it falls on every column alike.
for n in "${sub_list[@]}"; do
  for i in $(seq "$runs"); do
    for c in "${case_list[@]}"; do
      run_one "$c" "$n" "$i"
      if [ "$flood" != 0 ]; then run_one "$c" "$n" "$i" "$flood"; fi
    done
  done
done

$py - "$tmp/results.jsonl" "$duration" "$runs" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
out = {'duration_s': float(sys.argv[2]), 'runs': int(sys.argv[3]), 'rate_hz': 1000, 'baud': 921600, 'cases': []}
keys = ('cpu_pct', 'cpu_pct_stat', 'rss_mb', 'hwm_mb', 'p50_us', 'p99_us', 'max_us', 'messages', 'gaps', 'probe_cpu_pct',
        'max_silence_ms', 'flood_rate', 'flood_bytes', 'flood_forged', 'flood_replies', 'flood_reply_bytes',
        'rimud_subscribers', 'rimud_refused_rate', 'rimud_refused_cookie', 'rimud_refused_proto',
        'rimud_refused_host_full', 'rimud_challenges', 'rimud_challenges_suppressed', 'rimud_control_yields',
        'rimud_requests', 'rimud_send_errors')
seen = []
for r in rows:
    if (r['case'], r['subscribers'], r['flood']) not in seen:
        seen.append((r['case'], r['subscribers'], r['flood']))
for case, n, fl in seen:
    rs = [r for r in rows if r['case'] == case and r['subscribers'] == n and r['flood'] == fl]
    m = {'case': case, 'subscribers': n, 'flood': fl, 'sched': '/'.join(sorted({r['sched'] for r in rs}))}
    for k in keys:
        v = [r[k] for r in rs if k in r]
        if v:
            m[k] = statistics.median(v)
    m['gaps_max'] = max(r['gaps'] for r in rs)
    if any('max_silence_ms' in r for r in rs):
        m['max_silence_ms_max'] = max(r.get('max_silence_ms', 0) for r in rs)
    out['cases'].append(m)
print(json.dumps(out, indent=1))
# The table: quiet and flooded side by side (p99 budget: the echo's p99, under the same flood, + 200 us).
echo = {(c['subscribers'], c['flood']): c for c in out['cases'] if c['case'] == 'echo'}
print('case        subs flood sched      CPU%  RSS MB  p50 us  p99 us  max us  gaps  max silence ms  p99 - echo p99', file=sys.stderr)
for c in out['cases']:
    e = echo.get((c['subscribers'], c['flood']))
    d = c.get('p99_us', 0) - e['p99_us'] if e and 'p99_us' in e and 'p99_us' in c else float('nan')
    print(f"{c['case']:<11} {c['subscribers']:>4} {c['flood']:>5} {c['sched']:<8} {c.get('cpu_pct', 0):>6} {c.get('rss_mb', 0):>7} "
          f"{c.get('p50_us', 0):>7} {c.get('p99_us', 0):>7} {c.get('max_us', 0):>7} {c.get('gaps_max', 0):>5} "
          f"{c.get('max_silence_ms_max', float('nan')):>15} {d:>15}", file=sys.stderr)
PY

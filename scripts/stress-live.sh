#!/usr/bin/env bash
# The live tests repeated on a loaded machine: `ctest --repeat until-fail:N` of every test
# whose name starts with Live (tests/integration/live_*.cpp and LiveReplay: the real rimud,
# rimu-sim, rimuctl as processes, over TCP, a pty and UDP) while scripts/fuzz.sh runs its
# targets one after another in a loop beside them (one libFuzzer process: a core busy the
# whole time, besides the tests' own -j2).
#   scripts/stress-live.sh [REPEATS]   each test up to REPEATS times (default 10), stopping
#                                      at its first failure
# Environment:
#   RIMU_STRESS_PRESET  the tree whose live tests run: dev (default: ASan + UBSan, as CI),
#                       release, or tsan (ThreadSanitizer; the tests are named tsan.Live*).
#                       Only what the live tests need is built (integration_test with
#                       rimud, rimuctl, rimu-sim; for tsan the target tsan_subset).
#   RIMU_STRESS_FILTER  another ctest -R regex (default ^(tsan\.)?Live)
#   RIMU_FUZZ_PRESET    the fuzzers' build (default here fuzz-smoke: -O0, quicker to build;
#                       the load is the same), RIMU_STRESS_FUZZ_SECONDS each run (default 30)
#   RIMU_STRESS_FUZZ_TARGETS  which fuzz targets load the machine (default all of
#                       scripts/fuzz.sh --list; e.g. "xbus", the quickest to build: the load
#                       is one busy core whichever runs)
#   RIMU_STRESS_LOAD=0  no fuzzing beside the tests (the same repeats on a quiet machine)
# Writes build/<preset>/stress-live.log (ctest's whole output). On a failure prints the
# failing tests with their output (ctest --output-on-failure) and exits 1; 0 when every
# repeat of every test passed. Under tsan a ThreadSanitizer report of any process fails too.
# A test that passes or fails by the machine's speed is a defect: waits are for events with
# deadlines (tests/support/README.md "Waiting").
set -euo pipefail
cd "$(dirname "$0")/.."

repeats="${1:-10}"
case "$repeats" in
  ''|*[!0-9]*|0) echo "usage: $0 [REPEATS]   (REPEATS ≥ 1, default 10)" >&2; exit 64 ;;
esac
preset="${RIMU_STRESS_PRESET:-dev}"
case "$preset" in
  dev|release) targets=(--target integration_test) ;;
  tsan) targets=() ;;  # the build preset's own target: tsan_subset
  *) echo "stress-live.sh: RIMU_STRESS_PRESET must be dev, release or tsan, got \"$preset\"" >&2; exit 64 ;;
esac
filter="${RIMU_STRESS_FILTER:-^(tsan\\.)?Live}"
export RIMU_FUZZ_PRESET="${RIMU_FUZZ_PRESET:-fuzz-smoke}"
fuzz_seconds="${RIMU_STRESS_FUZZ_SECONDS:-30}"
fuzz_targets="${RIMU_STRESS_FUZZ_TARGETS:-}"
case "$fuzz_seconds$fuzz_targets" in
  *[!0-9a-z\ ]*) echo "stress-live.sh: RIMU_STRESS_FUZZ_SECONDS / _TARGETS: digits / target names" >&2; exit 64 ;;
esac
build="build/$preset"
log="$build/stress-live.log"

cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" "${targets[@]}"
if [ "${RIMU_STRESS_LOAD:-1}" != 0 ]; then
  # shellcheck disable=SC2086  # a list of target names
  scripts/fuzz.sh 1 $fuzz_targets >/dev/null 2>&1 || { echo "stress-live.sh: scripts/fuzz.sh 1 $fuzz_targets does not build or run" >&2; exit 1; }
fi

load_pid=""
stop_load() {
  if [ -n "$load_pid" ]; then
    kill -- "-$load_pid" 2>/dev/null || true  # the loop's process group: fuzz.sh and its fuzzer
    wait "$load_pid" 2>/dev/null || true
    load_pid=""
  fi
}
trap stop_load EXIT INT TERM
if [ "${RIMU_STRESS_LOAD:-1}" != 0 ]; then
  # Its own process group (setsid), so that stop_load ends exactly this loop's processes.
  setsid bash -c "while :; do scripts/fuzz.sh $fuzz_seconds $fuzz_targets >/dev/null 2>&1 || echo 'stress-live.sh: a fuzzer finding (scripts/fuzz.sh)' >&2; done" &
  load_pid=$!
fi

count=$(ctest --preset "$preset" -N -R "$filter" | sed -n 's/^Total Tests: //p')
[ "${count:-0}" -gt 0 ] || { echo "stress-live.sh: no test in $build matches $filter" >&2; exit 1; }
echo "stress-live.sh: $count live tests in $build, up to $repeats times each$([ -n "$load_pid" ] && echo ", scripts/fuzz.sh beside them")" >&2
if [ "$preset" = tsan ]; then
  rm -rf "$build/tsan-logs" && mkdir -p "$build/tsan-logs"
fi
start=$(date +%s)
rc=0
ctest --preset "$preset" -R "$filter" --repeat "until-fail:$repeats" >"$log" 2>&1 || rc=$?
stop_load
seconds=$(( $(date +%s) - start ))
if [ "$preset" = tsan ] && compgen -G "$build/tsan-logs/report.*" >/dev/null; then
  echo "stress-live.sh: ThreadSanitizer reports:" >&2
  cat "$build"/tsan-logs/report.* >&2
  rc=1
fi
if [ "$rc" -ne 0 ]; then
  # ctest's lines of the failing runs, then their output (--output-on-failure in the preset).
  grep -E '\*\*\*(Failed|Timeout|Exception)|Failed  |Timeout  ' "$log" >&2 || true
  echo "--- the output of the failing runs ($log):" >&2
  awk '/\*\*\*(Failed|Timeout|Exception)/ {p = 1; print; next} /^ *(Start|[0-9]+\/[0-9]+ Test) / {p = 0} p' "$log" >&2
  echo "stress-live.sh: FAILED after $seconds s ($count tests, up to $repeats repeats; full log: $log)" >&2
  exit 1
fi
tail -n 3 "$log" >&2
echo "stress-live.sh: passed: $count live tests × $repeats in $seconds s" >&2

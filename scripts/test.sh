#!/usr/bin/env bash
# The whole test suite, as CI runs it (.ci/run), in four stages, each timed on stderr:
#   1. deps      install missing Debian packages (scripts/deps.sh)
#   2. dev       configure, build and ctest the `dev` preset: Debug + AddressSanitizer +
#                UndefinedBehaviorSanitizer, every test
#   3. tsan      the `tsan` presets: ThreadSanitizer build of the target tsan_subset only
#                (daemon_test, service_test, tsan_live_test with the real rimud and rimu-sim;
#                tests/CMakeLists.txt) and ctest of what it built; reports of every process
#                (the rimud the live tests start included) land in build/tsan/tsan-logs/, and
#                any report fails the stage. Off until its time is measured on CI: RIMU_TSAN=1.
#   4. fuzz      a short libFuzzer smoke of every fuzz target (scripts/fuzz.sh --list),
#                RIMU_FUZZ_SECONDS each (default 4: the smoke shows the targets build and
#                run their seeds; long runs are scripts/fuzz.sh SECONDS on their own).
# Budget: the whole run under 20 minutes on 2 cores (before the tsan stage: ~19 min: dev
# build ~10 min, ctest ~370 s, fuzz build + smoke ~3 min). Measured for the tsan stage on a
# 2-core machine shared with two other builds (load 6-10, so an upper bound): cold build of
# tsan_subset (177 steps) 2665 s, ctest --preset tsan 32 s (102 tests). Non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."

stage() { echo "test.sh: $1: $(( $(date +%s) - stage_start )) s" >&2; stage_start=$(date +%s); }
stage_start=$(date +%s)

scripts/deps.sh
stage deps

cmake --preset dev >/dev/null
cmake --build --preset dev
ctest --preset dev
stage dev

if [ "${RIMU_TSAN:-1}" != 0 ]; then
  logs=build/tsan/tsan-logs
  cmake --preset tsan >/dev/null
  cmake --build --preset tsan
  rm -rf "$logs" && mkdir -p "$logs"
  tsan_rc=0
  ctest --preset tsan || tsan_rc=$?
  if compgen -G "$logs/report.*" >/dev/null; then
    echo "test.sh: ThreadSanitizer reports:" >&2
    cat "$logs"/report.* >&2
    tsan_rc=1
  fi
  [ "$tsan_rc" -eq 0 ] || exit "$tsan_rc"
  stage tsan
fi

if [ -x scripts/fuzz.sh ]; then
  RIMU_FUZZ_PRESET="${RIMU_FUZZ_PRESET:-fuzz-smoke}" scripts/fuzz.sh "${RIMU_FUZZ_SECONDS:-4}"
  stage fuzz
fi

#!/usr/bin/env bash
# The whole test suite, as CI runs it (.ci/run), in four stages, each timed on stderr:
#   1. deps      install missing Debian packages (scripts/deps.sh)
#   2. dev       configure, build and ctest the `dev` preset: Debug + AddressSanitizer +
#                UndefinedBehaviorSanitizer, every test — `systemd` included, which boots
#                the packaged units in systemd-nspawn (~30 s, beside the other tests; it
#                skips without systemd-nspawn, i.e. the Debian package systemd-container)
#   3. tsan      the `tsan` presets: ThreadSanitizer build of the target tsan_subset only
#                (daemon_test, service_test, tsan_live_test: every live test, with the real
#                rimud, rimu-sim and rimuctl; tests/CMakeLists.txt) and ctest of what it
#                built; reports of every process (the rimud the live tests start
#                included) land in build/tsan/tsan-logs/, and any report fails the stage.
#                On by default; RIMU_TSAN=0 leaves it out.
#   4. fuzz      a short libFuzzer smoke of every fuzz target (scripts/fuzz.sh --list),
#                RIMU_FUZZ_SECONDS each (default 4: the smoke shows the targets build and
#                run their seeds), built with the `fuzz-smoke` preset (-O0); long runs are
#                scripts/fuzz.sh SECONDS (the optimised `fuzz` preset) on their own.
# Budget: the whole run under 20 minutes on 2 cores. Measured on a clean clone (2 cores, no
# other load): dev 825 s (unity build 372 s, ctest of 662 tests ~440 s), tsan ~170 s (build
# and 118 tests, before every live test ran there; with them, 167 tests: ctest 172 s with the
# machine shared, load ~7, and the build ~17 % longer for rimuctl); the fuzz smoke
# ~150-270 s (270 s measured with the machine shared). Non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."

stage() { echo "test.sh: $1: $(( $(date +%s) - stage_start )) s" >&2; stage_start=$(date +%s); }
stage_start=$(date +%s)

scripts/deps.sh
stage deps

command -v systemd-nspawn >/dev/null ||
  echo "test.sh: systemd-nspawn missing (Debian package systemd-container): ctest systemd will skip" >&2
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

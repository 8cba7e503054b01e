#!/usr/bin/env bash
# The whole test suite, as CI runs it (.ci/run), in four stages, each timed on stderr:
#   1. deps      install missing Debian packages (scripts/deps.sh)
#   2. dev       configure, build and ctest the `dev` preset: Debug + AddressSanitizer +
#                UndefinedBehaviorSanitizer, every test — `systemd` included, which boots
#                the packaged units in systemd-nspawn (~30 s, beside the other tests; it
#                skips without systemd-nspawn, i.e. the Debian package systemd-container).
#                ctest runs 3 tests at a time on 2 cores (the dev test preset: the live
#                tests spend much of their time waiting on real-time streams; measured, it
#                saved little: 613 s for 858 tests against 633 s for 837 at -j2); the
#                end-to-end tests start first (COST in tests/CMakeLists.txt)
#   3. tsan      the `tsan` presets: ThreadSanitizer build of the target tsan_subset only
#                (daemon_test, service_test, tsan_live_test: every live test, with the real
#                rimud, rimu-sim and rimuctl; tests/CMakeLists.txt) and ctest of what it
#                built; reports of every process (the rimud the live tests start
#                included) land in build/tsan/tsan-logs/, and any report fails the stage.
#                On by default; RIMU_TSAN=0 leaves it out.
#   4. fuzz      only when RIMU_FUZZ_SECONDS is set: a libFuzzer run of every fuzz target
#                (scripts/fuzz.sh --list) for that many seconds each, built with the
#                `fuzz-smoke` preset (-O0; RIMU_FUZZ_PRESET=fuzz for the optimised one). Off
#                by default: stage 2 already replays every target's seeds and kept findings
#                under ASan + UBSan (ctest fuzz_seeds.*: tests/fuzz/seed_replay_main.cpp), and
#                4 s of fuzzing a target is a smoke, not a search, that cost CI ~120 s of
#                clang build; searching is scripts/fuzz.sh SECONDS (the `fuzz` preset).
# Budget: the whole run under 20 minutes on 2 cores. Measured on a clean clone (2 cores):
# stop 25, no other load: deps 1 s, dev 1043 s (unity build ~410 s, ctest of 837 tests
# 633 s), tsan 240 s (167 tests), fuzz 137 s; session 13 (3ad5725, the fuzz stage off, a
# profiler running beside the build's first minutes): 1225 s in all — deps 0 s, dev 979 s
# (build ~366 s, ctest of 858 tests 613 s), tsan 246 s (169 tests); session 14 (c6ab978:
# the simulator -O2 without ASan, programs linked -no-pie; CMakeLists.txt, core/sim), the
# machine otherwise idle: 993 s in all — deps 1 s, dev 751 s (build ~340 s, ctest of 859
# tests 410 s), tsan 241 s; session 15 (2a83a76, the aided yardstick's tests added): 1038 s
# — deps 1 s, dev 792 s (ctest of 863 tests 445 s), tsan 245 s; session 16 (b882ad0, the
# g-sensitivity's tests added): 1104 s — deps 0 s, dev 839 s (ctest of 873 tests 472 s),
# tsan 265 s; session 17 (842e238, the core test programs -O1 and the suites' drives made
# once per build tree): rc 0 in 1693 s with a second test run beside it for most of the dev
# stage (not a timing) — deps 2 s, dev 1426 s, tsan 265 s; the dev ctest alone afterwards in
# the same tree (its shared drives already made, so a lower bound): 369 s for 877 tests; CI
# of stop 30 (8cc0863): 978 s; session 18 (f80f572, nothing else running): rc 0 in 983 s —
# deps 1 s, dev 741 s (ctest of 885 tests 378 s), tsan 241 s (170 tests).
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

if [ -n "${RIMU_FUZZ_SECONDS:-}" ]; then
  RIMU_FUZZ_PRESET="${RIMU_FUZZ_PRESET:-fuzz-smoke}" scripts/fuzz.sh "$RIMU_FUZZ_SECONDS"
  stage fuzz
fi

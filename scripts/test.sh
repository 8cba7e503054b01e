#!/usr/bin/env bash
# The whole test suite, as CI runs it: install missing Debian packages, configure, build
# (Debug + AddressSanitizer + UndefinedBehaviorSanitizer), run every test, then a short
# libFuzzer smoke of every fuzz target (scripts/fuzz.sh --list; RIMU_FUZZ_SECONDS each,
# default 8). Non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/deps.sh
cmake --preset dev >/dev/null
cmake --build --preset dev
ctest --preset dev
if [ -x scripts/fuzz.sh ]; then
  scripts/fuzz.sh "${RIMU_FUZZ_SECONDS:-8}"
fi

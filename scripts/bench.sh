#!/usr/bin/env bash
# The Google Benchmarks in Release (the Xbus codec on a 10 MB simulated stream).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target xbus_bench
build/release/bin/xbus_bench "$@"

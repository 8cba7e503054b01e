#!/usr/bin/env bash
# The soak of rimud (issue 11 item 4): 1 kHz, 10 subscribers coming and going, SIGHUPs,
# the device unplugged and back, for N minutes; RSS flat after warm-up (<= 5 %), 0 drops,
# every subscriber served again after each fault. docs/daemon.md "Soak" says what is
# measured and how.
#
#   scripts/soak.sh [--minutes N] [--out DIR] [--no-build] [soak_run.py options...]
#
# --minutes takes fractions (0.5: a quick try). Builds the Release binaries rimud, rimu-sim
# and rimuctl (build/release, `nice -n 10`, -j2) unless --no-build or RIMU_BUILD_DIR names a
# tree that has them; then runs scripts/soak_run.py, which prints the JSON summary and exits
# 0 when every criterion passed, 1 when one failed, 2 when the set-up failed. --out DIR
# keeps the logs (rimud.log, rimu-sim.N.log, rimud.json) and SUMMARY.json.
set -euo pipefail
cd "$(dirname "$0")/.."

build=1
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) build=0 ;;
    -h|--help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exec /usr/bin/python3 scripts/soak_run.py --help ;;
    *) args+=("$1") ;;
  esac
  shift
done

dir=${RIMU_BUILD_DIR:-build/release}
if [ "$build" = 1 ] && [ -z "${RIMU_BUILD_DIR:-}" ]; then
  echo "soak.sh: building rimud rimu-sim rimuctl (Release, $dir) ..." >&2
  nice -n 10 cmake --preset release >/dev/null
  nice -n 10 cmake --build "$dir" -j2 --target rimud rimu-sim rimuctl >/dev/null
fi
for p in rimud rimu-sim; do
  [ -x "$dir/bin/$p" ] || { echo "soak.sh: $dir/bin/$p is missing (build it, or drop --no-build)" >&2; exit 2; }
done
exec /usr/bin/python3 scripts/soak_run.py --bin "$dir/bin" "${args[@]}"

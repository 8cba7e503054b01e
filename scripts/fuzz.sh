#!/usr/bin/env bash
# Build the Xbus libFuzzer target (the `fuzz` CMake preset) and run it for a bounded time.
#   scripts/fuzz.sh [SECONDS]     (default 20)
# The corpus is seeded from the frames of shared/testdata/xbus/peer-vectors.txt; seeds,
# corpus and crash artifacts live under build/fuzz/, never in the repository.
# Exits non-zero when the fuzzer finds a crash or an invariant violation.
set -euo pipefail

seconds="${1:-20}"
case "$seconds" in
  ''|*[!0-9]*) echo "usage: $0 [SECONDS]" >&2; exit 64 ;;
esac
root="$(cd "$(dirname "$0")/.." && pwd)"
shared="${RIMU_SHARED_DIR:-$root/../shared}"
vectors="$shared/testdata/xbus/peer-vectors.txt"
build="$root/build/fuzz"

cd "$root"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target xbus_fuzz

seeds="$build/xbus_seeds"
corpus="$build/xbus_corpus"
artifacts="$build/xbus_artifacts"
mkdir -p "$seeds" "$corpus" "$artifacts"

# hex "FA FF 30 00 D1" -> printf escapes; the two leading control bytes pick chunk sizes.
to_bytes() { printf '%b' "$(sed -E 's/[[:space:]]+$//; s/([0-9A-Fa-f]{2}) ?/\\x\1/g' <<<"$1")"; }
if [ -f "$vectors" ]; then
  n=0
  all=""
  while IFS= read -r line; do
    hexbytes="${line#*): }"
    n=$((n + 1))
    { printf '\x00\x10'; to_bytes "$hexbytes"; } >"$seeds/vector_$n"
    all="$all $hexbytes"
  done < <(grep '^bytes (' "$vectors")
  { printf '\x5a\x03'; to_bytes "${all# }"; } >"$seeds/all_vectors"
  echo "fuzz.sh: $((n + 1)) seeds from $vectors" >&2
else
  echo "fuzz.sh: $vectors not found; starting from an empty corpus" >&2
fi

"$build/bin/xbus_fuzz" -max_total_time="$seconds" -max_len=8192 -timeout=10 \
  -print_final_stats=1 -artifact_prefix="$artifacts/" "$corpus" "$seeds"

#!/usr/bin/env bash
# Build the libFuzzer targets (the `fuzz` CMake preset) and run each for a bounded time.
#   scripts/fuzz.sh --list                 the target names, one per line
#   scripts/fuzz.sh [SECONDS [TARGET...]]  build and run each named target (all when none)
#                                          for SECONDS each (default 20)
#   scripts/fuzz.sh --replay BINARY TARGET lay TARGET's seeds out in a temporary directory and
#                                          run BINARY (a TARGET_fuzz_seeds of the `dev` build:
#                                          tests/fuzz/seed_replay_main.cpp) once on each; what
#                                          ctest's fuzz_seeds.TARGET runs
# Targets (tests/fuzz/NAME_fuzz.cpp):
#   xbus     the Xbus codec; seeds: the first 8 KB of each tests/golden/*.xbus stream and the
#            frames of shared/testdata/xbus/peer-vectors.txt
#   config   JSON text into the rimud and rimu-sim config loaders; seeds: config/examples/*.json
#            and tests/fuzz/seeds/config/
#   request  datagrams into the control socket's request handler; seeds: the protocol's
#            requests in shared/spec/INTERFACES.md and tests/fuzz/seeds/request/
#   rm       operations (samples, reed edges, gaps, time jumps) into the RM engine;
#            seeds: tests/fuzz/seeds/rm/ (spin-ups in each mode at 2.6 rad/s and, *_fast,
#            at 10 rad/s; a broken stream)
# Seeds, corpus and crash artifacts live under build/<preset>/, never in the repository.
# Environment: RIMU_FUZZ_ARGS adds libFuzzer flags (e.g. "-runs=10000000" to stop at a count;
#   add "-timeout=60" for long runs at low priority on a busy machine: a starved process hit
#   the 10 s default once, on an input that runs in 3 ms);
#   RIMU_FUZZ_PRESET picks the CMake preset: fuzz (default: optimised, for long runs) or
#   fuzz-smoke (-O0, quicker to build: CI's smoke), each in its own build/<preset>/.
# Exits non-zero when a fuzzer finds a crash or an invariant violation (all named targets
# still run; the summary names the ones that failed).
set -euo pipefail
export LC_ALL=C  # byte-wise strings (the request seeds carry 0xFF separators)

targets_all=(xbus config request rm)
usage() { echo "usage: $0 --list | $0 [SECONDS [TARGET...]] | $0 --replay BINARY TARGET   (targets: ${targets_all[*]})" >&2; exit 64; }

if [ "${1:-}" = "--list" ]; then
  [ $# -eq 1 ] || usage
  printf '%s\n' "${targets_all[@]}"
  exit 0
fi
case "${1:-}" in -h|--help) echo "usage: $0 --list | $0 [SECONDS [TARGET...]] | $0 --replay BINARY TARGET"; exit 0 ;; esac
replay_bin=""
if [ "${1:-}" = "--replay" ]; then
  [ $# -eq 3 ] || usage
  replay_bin="$2"
  set -- 0 "$3"
fi

seconds="${1:-20}"
case "$seconds" in
  ''|*[!0-9]*) usage ;;
esac
[ $# -gt 0 ] && shift
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${targets_all[@]}")
for t in "${targets[@]}"; do
  case " ${targets_all[*]} " in
    *" $t "*) ;;
    *) echo "fuzz.sh: unknown target \"$t\" (targets: ${targets_all[*]})" >&2; exit 64 ;;
  esac
done

root="$(cd "$(dirname "$0")/.." && pwd)"
shared="${RIMU_SHARED_DIR:-$root/../shared}"
preset="${RIMU_FUZZ_PRESET:-fuzz}"
case "$preset" in
  fuzz|fuzz-smoke) ;;
  *) echo "fuzz.sh: RIMU_FUZZ_PRESET must be fuzz or fuzz-smoke, got \"$preset\"" >&2; exit 64 ;;
esac
build="$root/build/$preset"

cd "$root"
if [ -z "$replay_bin" ]; then
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" --target "${targets[@]/%/_fuzz}"
fi

# hex "FA FF 30 00 D1" -> printf escapes; the two leading control bytes pick chunk sizes.
to_bytes() { printf '%b' "$(sed -E 's/[[:space:]]+$//; s/([0-9A-Fa-f]{2}) ?/\\x\1/g' <<<"$1")"; }

seed_xbus() {
  local seeds="$1" vectors="$shared/testdata/xbus/peer-vectors.txt" f
  # The golden streams (tests/golden/*.xbus: rimu-sim's and the peer's bytes), the first 8 KB
  # of each: the corpus is never empty, with or without ../shared.
  for f in tests/golden/*.xbus; do
    { printf '\x00\x10'; head -c 8190 "$f"; } >"$seeds/golden_$(basename "$f" .xbus)"
  done
  if [ ! -f "$vectors" ]; then
    echo "fuzz.sh: $vectors not found; xbus seeds: the golden streams only" >&2
    return
  fi
  local n=0 all="" line hexbytes
  while IFS= read -r line; do
    hexbytes="${line#*): }"
    n=$((n + 1))
    { printf '\x00\x10'; to_bytes "$hexbytes"; } >"$seeds/vector_$n"
    all="$all $hexbytes"
  done < <(grep '^bytes (' "$vectors")
  { printf '\x5a\x03'; to_bytes "${all# }"; } >"$seeds/all_vectors"
}

seed_config() {
  local seeds="$1" f
  for f in config/examples/*.json tests/fuzz/seeds/config/*; do
    [ -f "$f" ] && cp "$f" "$seeds/"
  done
}

seed_rm() {
  cp tests/fuzz/seeds/rm/* "$1/"
}

seed_request() {
  local seeds="$1" spec="$shared/spec/INTERFACES.md" n=0 all="" req
  if [ -f "$spec" ]; then
    # the requests of "Subscription protocol": {"cmd":…} objects (inside `…` in the text)
    while IFS= read -r req; do
      n=$((n + 1))
      printf '%s' "$req" >"$seeds/interfaces_$n"
      all="$all$req"$'\xff\x09'
    done < <(grep -o '{"cmd":[^`]*}' "$spec" | sort -u)
    # all of them in one input: datagrams from source 1, 0.45 s apart (request_fuzz.cpp)
    [ $n -gt 0 ] && printf '%s' "${all%$'\xff\x09'}" >"$seeds/interfaces_all"
  else
    echo "fuzz.sh: $spec not found; request seeds only from tests/fuzz/seeds/request" >&2
  fi
  cp tests/fuzz/seeds/request/* "$seeds/"
}

max_len() {
  case "$1" in
    xbus|config) echo 8192 ;;
    request) echo 4096 ;;  # beyond the 1024-byte request limit, several datagrams an input
    rm) echo 2048 ;;       # 400 operations at most (rm_fuzz.cpp), some with value bytes
  esac
}

if [ -n "$replay_bin" ]; then
  t="${targets[0]}"
  seeds="$(mktemp -d)"
  trap 'rm -rf "$seeds"' EXIT
  "seed_$t" "$seeds"
  echo "fuzz.sh: $t: replaying $(find "$seeds" -type f | wc -l) seeds" >&2
  "$replay_bin" "$seeds"
  exit
fi

failed=()
for t in "${targets[@]}"; do
  seeds="$build/${t}_seeds"
  corpus="$build/${t}_corpus"
  artifacts="$build/${t}_artifacts"
  rm -rf "$seeds"
  mkdir -p "$seeds" "$corpus" "$artifacts"
  "seed_$t" "$seeds"
  echo "fuzz.sh: $t: $(find "$seeds" -type f | wc -l) seeds, ${seconds} s" >&2
  # shellcheck disable=SC2086  # RIMU_FUZZ_ARGS is a list of flags
  if ! "$build/bin/${t}_fuzz" -max_total_time="$seconds" -max_len="$(max_len "$t")" -timeout=10 \
      -print_final_stats=1 -artifact_prefix="$artifacts/" ${RIMU_FUZZ_ARGS:-} "$corpus" "$seeds"; then
    echo "fuzz.sh: $t: FINDING (artifacts in $artifacts/)" >&2
    failed+=("$t")
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz.sh: ${targets[*]}: no findings" >&2

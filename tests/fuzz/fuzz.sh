#!/usr/bin/env bash
# Runs one libFuzzer target of the `fuzz` preset over its seed corpus (tests/fuzz/corpus/TARGET,
# plus the repo's device files or scenarios for those targets). New inputs go to a scratch
# directory, so the committed corpus only changes by hand. A crash leaves its input as
# crash-* in the current directory.
#   tests/fuzz/fuzz.sh TARGET [libFuzzer flags...]   e.g. tests/fuzz/fuzz.sh time -runs=1000000
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
target="${1:?usage: tests/fuzz/fuzz.sh TARGET [libFuzzer flags...]}"
shift
binary="${FUZZ_BIN_DIR:-${root}/build/fuzz/bin}/fuzz_${target}"
corpora=("${root}/tests/fuzz/corpus/${target}")
# Longest input: a little over the longest real one (the embedded config and device files are
# about 5 and 9 KB; times and durations are short words), so the time goes into mutations.
max_len=8192
case "${target}" in
  device) corpora+=("${root}/plant/devices"); max_len=16384 ;;
  scenario) corpora+=("${root}/tests/scenarios") ;;
  time | duration) max_len=128 ;;
  command) max_len=2048 ;;
esac
scratch="$(mktemp -d)"
trap 'rm -rf "${scratch}"' EXIT
# Report UB and leaks as failures too; symbolize when llvm-symbolizer is there.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
"${binary}" -max_len="${max_len}" -timeout=10 -rss_limit_mb=2048 "$@" "${scratch}" "${corpora[@]}"

#!/usr/bin/env bash
# The bash completion (cmake/packaging/gravitas.bash-completion) against the real executables: loaded as
# bash-completion loads it (when that package is installed) and on its own.
# Usage: completion_test.sh COMPLETION_FILE BIN_DIR
set -uo pipefail
completion=$1
bin=$2
failures=0

# complete_words WORD...: what completing the last word offers, one per line.
complete_words() {
  COMP_WORDS=("$@")
  COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
  COMP_LINE="$*"
  COMP_POINT=${#COMP_LINE}
  COMPREPLY=()
  _gravitas_complete "$1" "${COMP_WORDS[COMP_CWORD]}" "${COMP_WORDS[COMP_CWORD - 1]:-}"
  printf '%s\n' "${COMPREPLY[@]}"
}

expect() {  # expect WANTED WORD...: completing the words offers WANTED
  local wanted=$1
  shift
  local got
  got=$(complete_words "$@")
  if ! grep -qx -- "${wanted}" <<<"${got}"; then
    echo "FAIL: completing '$*' offers no '${wanted}'; it offers: $(tr '\n' ' ' <<<"${got}")" >&2
    failures=$((failures + 1))
  fi
}
expect_not() {  # expect_not UNWANTED WORD...
  local unwanted=$1
  shift
  if complete_words "$@" | grep -qx -- "${unwanted}"; then
    echo "FAIL: completing '$*' offers '${unwanted}'" >&2
    failures=$((failures + 1))
  fi
}

run_cases() {
  expect history "${bin}/gravitas" hi
  expect_not health "${bin}/gravitas" hi
  expect calibrate "${bin}/gravitas" ""
  expect --format "${bin}/gravitas" history --fo
  expect jsonl "${bin}/gravitas" history --format j
  expect_not table "${bin}/gravitas" history --format j
  expect --db "${bin}/gravitas" faults --d
  expect --config "${bin}/gravitasd" --con
  expect --print-config "${bin}/gravitasd" --pr
  expect sample "${bin}/gravitas-harness" sa
}

if [ -f /usr/share/bash-completion/bash_completion ]; then
  # shellcheck disable=SC1091
  (source /usr/share/bash-completion/bash_completion && source "${completion}" && run_cases &&
   [ "${failures}" -eq 0 ]) || failures=$((failures + 1))
  echo "with bash-completion: checked"
else
  echo "bash-completion is not installed (Debian package bash-completion): checked on its own only"
fi
# shellcheck disable=SC1090
source "${completion}"
run_cases
if [ "${failures}" -ne 0 ]; then
  echo "${failures} completion check(s) failed" >&2
  exit 1
fi
echo "completion offers the subcommands, flags and choices"

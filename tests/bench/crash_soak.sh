#!/bin/sh
# Crash-safety soak of the real gravitasd: the ctest GravitasdCrashSoak.* with many kills. Each
# kill is a SIGKILL at a seeded random moment of a daemon storing a cycle every 40 ms on two
# devices; after each, the database is checked (integrity, every cycle whole, every cycle the
# daemon logged as completed present). Not run by ctest (ctest runs 50 kills).
#
#   tests/bench/crash_soak.sh [KILLS] [SEED]
#
# Defaults: 1000 kills, seed 1414. Prints the figures the test prints and the wall time.
set -eu
kills=${1:-1000}
seed=${2:-1414}
bin=${GRAVITAS_BIN:-build/release/bin}
start=$(date +%s)
GRAVITAS_SOAK_KILLS=$kills GRAVITAS_SOAK_SEED=$seed "$bin/gravitasd_soak_tests" \
  --gtest_brief=1
echo "crash soak: wall $(( $(date +%s) - start )) s for $kills kills, seed $seed"

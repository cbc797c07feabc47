#!/bin/sh
# Fleet benchmark: one gravitasd supervising a generated fleet, every device calibrated once back
# to back (--interval 0 --cycles N), then the figures: wall time, CPU (core-seconds), peak RSS,
# cycles stored and write failures logged. Not run by ctest.
#
#   tests/bench/fleet_bench.sh [TWO_LINK] [SIX_DOF] [WORKERS] [RUNNER] [CYCLES]
#
# Defaults: 200 two-link and 20 six-dof devices, 2 workers, the estimator runner, 1 cycle each.
# Example for 1,000 synthetic devices: tests/bench/fleet_bench.sh 1000 0 2 synthetic
set -eu
two_link=${1:-200}
six_dof=${2:-20}
workers=${3:-2}
runner=${4:-estimator}
cycles=${5:-1}
bin=${GRAVITAS_BIN:-build/release/bin}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
config=$dir/fleet.toml
{
  printf '[daemon]\nrunner = "%s"\nworkers = %s\n' "$runner" "$workers"
  printf '[schedule]\ninterval = "0"\n[synthetic]\ncycle_time = "0"\n'
  printf '[storage]\nretention_interval = "0"\n'
  i=1
  while [ "$i" -le "$two_link" ]; do
    printf '[[device]]\nid = "two-link-%s"\nmodel = "two-link"\nseed = %s\n' "$i" "$i"
    i=$((i + 1))
  done
  i=1
  while [ "$i" -le "$six_dof" ]; do
    printf '[[device]]\nid = "six-dof-%s"\nmodel = "six-dof"\nseed = %s\n' "$i" "$i"
    i=$((i + 1))
  done
} > "$config"
# Its own DDS domain (the tests use 171-2xx).
/usr/bin/time -f '%e %U %S %M' -o "$dir/time" \
  "$bin/gravitasd" --config "$config" --cycles "$cycles" --domain 229 --db "$dir/history.db" \
  2> "$dir/log" || { tail -5 "$dir/log"; exit 1; }
read -r wall user sys rss_kb < "$dir/time"
devices=$((two_link + six_dof))
stored=$(grep -c 'worst joint' "$dir/log" || true)
failures=$(grep -c 'DDS: writing' "$dir/log" || true)
awk -v wall="$wall" -v user="$user" -v sys="$sys" -v rss="$rss_kb" -v devices="$devices" \
    -v stored="$stored" -v failures="$failures" -v workers="$workers" -v runner="$runner" 'BEGIN {
  cpu = user + sys
  printf "fleet: %d device(s), runner %s, %d worker(s)\n", devices, runner, workers
  printf "cycles completed: %d, DDS write failures logged: %d\n", stored, failures
  printf "wall %.1f s, CPU %.1f core-s (user %.1f, sys %.1f), %.2f calibrations per core-second\n",
         wall, cpu, user, sys, (cpu > 0 ? stored / cpu : 0)
  printf "peak RSS %.1f MB in all, %.0f kB per device\n", rss / 1024, rss / devices
}'

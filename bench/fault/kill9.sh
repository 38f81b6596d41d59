#!/usr/bin/env bash
# kill -9 of the real `kenning serve` under 50 concurrent HTTP writers
# (prompt answers, statement edits), KENNING_KILL9_ROUNDS times (default 50):
# every 2xx-acknowledged write must survive each restart and the audit
# trail must verify. Then the restart time with the default word vectors
# (var/vectors/wink-100d.kvec) and a KENNING_FAULT_BENCH_MEMORY-entry memory
# (default 100000, KENNING_FAULT_DIM-d, default 1280 as MobileNetV2's)
# written through the store. The checks are tests/server/kill9_test.cc;
# this runs them at full size and prints their result lines.
#
#   bench/fault/kill9.sh [BUILD_DIR]     (default: build; needs server_tests and kenning)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
tests=$build/tests/server_tests
for f in "$tests" "$build/kenning"; do
  [[ -x $f ]] || { echo "kill9.sh: no $f; build it: ninja -C $build server_tests kenning" >&2; exit 2; }
done

run() {
  local filter=$1 out
  shift
  out=$(env "$@" "$tests" --gtest_filter="$filter" 2>&1) || { echo "$out" >&2; exit 1; }
  grep -E '^(kill9|restart bench):' <<<"$out"
  grep -E '^\[  (PASSED|SKIPPED) ' <<<"$out"
}

start=$(date +%s)
run 'Kill9Test.AcknowledgedWritesSurviveKill9Under50Writers' \
  KENNING_KILL9_ROUNDS="${KENNING_KILL9_ROUNDS:-50}"
echo "kill9.sh: the kill -9 rounds took $(($(date +%s) - start)) s"
run 'Kill9Test.RestartTimeWithALargeMemory' \
  KENNING_FAULT_BENCH_MEMORY="${KENNING_FAULT_BENCH_MEMORY:-100000}" \
  KENNING_FAULT_DIM="${KENNING_FAULT_DIM:-1280}"

#!/usr/bin/env bash
# A fleet waiting on its prompts is the normal load: ROBOTS robots, each
# long-polling its own pending prompt, and STREAMS event streams
# (bench/waits_hold.py), while wrk measures POST /v1/assess (16 connections)
# and GET /healthz (2 connections) beside them. The same two measurements
# without the waits come first, in the same run, for comparison.
#
#   bench/waits_bench.sh [--robots 1000] [--streams 50] [--duration 20] [serve flags...]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
robots=1000 streams=50 duration=20
serve_flags=()
while (($#)); do
  case "$1" in
    --robots) robots="$2"; shift 2 ;;
    --streams) streams="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    *) serve_flags+=("$1"); shift ;;
  esac
done
bench_need wrk curl python3
# The paper's method: each robot's random frame is then unknown and raises
# a prompt of its own (the default method's environment overlap may take a
# random frame for the taught one's environment).
bench_start_kenning --method paper "${serve_flags[@]}"
admin="$(bench_token admin bench-admin)"
bench_teach_frame
export KENNING_TOKEN="$bench_robot" KENNING_DIM=1280

# measure LABEL — assessments and health checks side by side for $duration s.
measure() {
  local out
  bench_tempdir out
  wrk -t1 -c2 -d"${duration}s" --latency "$bench_url/healthz" >"$out/healthz" 2>&1 &
  local h=$!
  wrk -t2 -c16 -d"${duration}s" -s "$bench_root/bench/wrk/assess.lua" "$bench_url" \
    >"$out/assess" 2>&1 || true
  wait "$h" || true
  printf '%s\n  assess: %s\n  healthz: %s\n' "$1" "$(grep '^wrk:' "$out/assess")" \
    "$(awk '/Requests\/sec/ {r=$2} / 50%/ {p50=$2} / 99%/ {p99=$2} /Non-2xx|Socket errors/ {e=e" "$0}
             END {printf "%s req/s, p50 %s, p99 %s%s", r, p50, p99, e}' "$out/healthz")"
}

echo "== kenning $(git -C "$bench_root" rev-parse --short HEAD), ${duration}s each, $(nproc) cores"
measure "without waits"
hold_out="$bench_data/hold.out"
python3 "$bench_root/bench/waits_hold.py" "$bench_url" "$admin" --robots "$robots" \
  --streams "$streams" --seconds $((duration + 10)) >"$hold_out" 2>&1 &
hold=$!
bench_track "$hold"
for _ in $(seq 1 1200); do
  grep -q '^ready' "$hold_out" 2>/dev/null && break
  kill -0 "$hold" 2>/dev/null || { cat "$hold_out" >&2; exit 1; }
  sleep 0.5
done
grep -q '^ready' "$hold_out" || { echo "$bench_name: the waits were never held" >&2; exit 1; }
held=$(curl -s -H "Authorization: Bearer $admin" "$bench_url/metrics" | awk '/^kenning_waits_active / {print $2}')
measure "with $robots long-polls and $streams event streams held (server reports ${held:-?} waits)"
wait "$hold" || true
echo "  waits: $(tail -1 "$hold_out")"
echo "  server threads: $(awk '/^Threads:/ {print $2}' "/proc/$bench_pid/status"), RSS $(bench_rss_kb "$bench_pid") kB"

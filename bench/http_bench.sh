#!/usr/bin/env bash
# HTTP throughput and latency of POST /v1/assess (embeddings) with wrk
# (images: bench/image_bench.sh), against a real `kenning serve` with the default
# method, MobileNetV2 and the scene15 train references (bench/lib.sh).
#
#   bench/http_bench.sh [--frames distinct|copy] [--connections 16] [--duration 20]
#                       [--threads 2] [--audit queued|written] [--robots 16] [--floor]
#
# --frames distinct, the default: the memory is taught through prompts and answers
# from 60 of each scene15 environment's test photos (bench/distinct_frames.py;
# about 450 of the 900 end up in the memory, the others were known already) and
# the queries are the other 600 test photos' embeddings, every request a
# different one, from --robots robots in their own sessions. --frames copy: one made-up embedding from
# one robot, taught as 600 copies of itself, the best case of the copy-skipping path.
# --audit written: each answer waits until its audit row is committed (the
# batcher's group commit, docs/security.md); queued, the default, does not.
# Each distinct run also prints the server's CPU a request ("server:"), and
# --floor adds the same bodies posted to a path with no route: read whole and
# answered 404 by the same server, what HTTP alone costs.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
frames=distinct connections=16 duration=20 threads=2 audit=queued robots=16 floor=0
while (($#)); do
  case "$1" in
    --floor) floor=1; shift ;;
    --connections) connections="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --audit) audit="$2"; shift 2 ;;
    --frames) frames="$2"; shift 2 ;;
    --robots) robots="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
bench_need wrk curl python3

# wrk_bodies PATH STATUS — wrk posting the distinct bodies to PATH (answers
# expected with STATUS), then the server's CPU over the run.
wrk_bodies() {
  local before after start end out requests
  before="$(bench_cpu_ticks "$bench_pid")" start="$(date +%s%N)"
  out="$(KENNING_BODIES="$frames_dir/bodies.tsv" KENNING_PATH="$1" KENNING_EXPECT_STATUS="$2" \
    KENNING_CONTENT_TYPE=application/json \
    wrk -t"$threads" -c"$connections" -d"${duration}s" -s "$bench_root/bench/wrk/bodies.lua" \
    "$bench_url" | grep -E "^wrk( answers)?:")"
  after="$(bench_cpu_ticks "$bench_pid")" end="$(date +%s%N)"
  echo "$out"
  requests="$(sed -n 's/^wrk: \([0-9]*\) requests.*/\1/p' <<<"$out")"
  awk -v ticks=$((after - before)) -v hz="$(getconf CLK_TCK)" -v ns=$((end - start)) \
    -v n="${requests:-0}" 'BEGIN { s = ticks / hz
      if (n > 0) printf "server: %.2f cores, %.0f µs of CPU a request\n", s / (ns / 1e9), 1e6 * s / n
      else print "server: no requests answered" }'
}

bench_start_kenning
case "$frames" in
  copy)
    bench_teach_frame
    export KENNING_TOKEN="$bench_robot" KENNING_DIM=1280 KENNING_AUDIT="$audit"
    echo "== POST /v1/assess?audit=$audit, one 1280-d embedding (copy), $connections connections, ${duration}s, wrk threads $threads"
    wrk -t"$threads" -c"$connections" -d"${duration}s" --latency -s "$bench_root/bench/wrk/assess.lua" \
      "$bench_url" | grep -E "^wrk:|Requests/sec|Latency"
    ;;
  distinct)
    bench_tempdir frames_dir
    # Assigned first, so that a teaching that fails (or skips) ends the benchmark.
    taught="$(bench_distinct_frames "$robots" "$frames_dir")"
    echo "teaching: $taught"
    echo "== POST /v1/assess?audit=$audit, distinct 1280-d embeddings, $robots robots, $connections connections, ${duration}s, wrk threads $threads"
    wrk_bodies "/v1/assess?audit=$audit" 200
    if ((floor)); then
      echo "== floor: the same bodies to POST /v1/no-route (read whole, answered 404), $connections connections, ${duration}s, wrk threads $threads"
      wrk_bodies /v1/no-route 404
    fi
    ;;
  *) echo "--frames: distinct or copy, not $frames" >&2; exit 2 ;;
esac

#!/usr/bin/env bash
# HTTP throughput and latency of POST /v1/assess (embeddings) with wrk
# (images: bench/image_bench.sh), against a real `kenning serve` with the default
# method, MobileNetV2 and the scene15 train references (bench/lib.sh).
#
#   bench/http_bench.sh [--connections 16] [--duration 20] [--threads 2] [--audit queued|written]
#
# --audit written: each answer waits until its audit row is committed (the
# batcher's group commit, docs/security.md); queued, the default, does not.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
connections=16 duration=20 threads=2 audit=queued
while (($#)); do
  case "$1" in
    --connections) connections="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --audit) audit="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
bench_need wrk curl python3
bench_start_kenning
bench_teach_frame
export KENNING_TOKEN="$bench_robot" KENNING_DIM=1280 KENNING_AUDIT="$audit"

echo "== POST /v1/assess?audit=$audit, 1280-d embedding, $connections connections, ${duration}s, wrk threads $threads"
wrk -t"$threads" -c"$connections" -d"${duration}s" --latency -s "$bench_root/bench/wrk/assess.lua" \
  "$bench_url" | grep -E "^wrk:|Requests/sec|Latency"

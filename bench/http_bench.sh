#!/usr/bin/env bash
# HTTP throughput and latency of POST /v1/assess (embeddings) with wrk, and
# images/s for image input, against a real `kenning serve` with the default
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
bench_need wrk curl python3 bc
bench_start_kenning
bench_teach_frame
export KENNING_TOKEN="$bench_robot" KENNING_DIM=1280 KENNING_AUDIT="$audit"

echo "== POST /v1/assess?audit=$audit, 1280-d embedding, $connections connections, ${duration}s, wrk threads $threads"
wrk -t"$threads" -c"$connections" -d"${duration}s" --latency -s "$bench_root/bench/wrk/assess.lua" \
  "$bench_url" | grep -E "^wrk:|Requests/sec|Latency"

img=$(find "$bench_shared/datasets/scene15/test" -name '*.jpg' 2>/dev/null | head -1 || true)
# post_images N — N uploads of $img, 2 at a time (not the server).
post_images() {
  local i jobs_=()
  for i in $(seq 1 "$1"); do
    curl -s -m 60 -o /dev/null -H "Authorization: Bearer $bench_robot" -H 'Content-Type: image/jpeg' \
      --data-binary @"$img" "$bench_url/v1/assess?robot=wrk-robot&session=img" &
    jobs_+=($!)
    if ((i % 2 == 0)); then wait "${jobs_[@]}"; jobs_=(); fi
  done
}
if [[ -n "$img" ]]; then
  # The first uploads are slower (each concurrent request's first net and
  # OpenCV's per-thread state): 20 untimed ones first.
  post_images 20
  n=100
  start=$(date +%s.%N)
  post_images $n
  end=$(date +%s.%N)
  echo "== POST /v1/assess, JPEG image ($(stat -c %s "$img") bytes), 2 at a time: $(echo "$n / ($end - $start)" | bc -l | xargs printf '%.1f') images/s"
fi

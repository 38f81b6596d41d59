#!/usr/bin/env bash
# HTTP throughput and latency of POST /v1/assess (embeddings) with wrk, and
# images/s for image input, against a real `kenning serve` with the default
# method, MobileNetV2 and the scene15 train references.
#
#   bench/http_bench.sh [--connections 16] [--duration 20] [--threads 2]
# Environment: KENNING_BUILD_DIR (default build), KENNING_REFERENCES (a
# .knref file or image folder; default var/references/scene15_train_mobilenetv2.knref,
# else the shared scene15 train folder, embedded once).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${KENNING_BUILD_DIR:-$root/build}"
connections=16 duration=20 threads=2
while (($#)); do
  case "$1" in
    --connections) connections="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
command -v wrk >/dev/null || { echo "http_bench: wrk is not installed (apt-get install wrk)" >&2; exit 77; }
refs="${KENNING_REFERENCES:-$root/var/references/scene15_train_mobilenetv2.knref}"
shared="${KENNING_SHARED:-$root/../shared}"
if [[ ! -e "$refs" ]]; then
  refs="$shared/datasets/scene15/train"
  [[ -d "$refs" ]] || { echo "http_bench: no references (set KENNING_REFERENCES)" >&2; exit 77; }
fi
data="$(mktemp -d)"
port=$((20000 + RANDOM % 20000))
trap 'kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; rm -rf "$data"' EXIT
"$build/kenning" serve --listen "127.0.0.1:$port" --data "$data" --references "$refs" \
  --vectors "$root/var/vectors/wink-100d.kvec" >"$data/serve.log" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  curl -sf "http://127.0.0.1:$port/readyz" >/dev/null 2>&1 && break
  kill -0 "$pid" 2>/dev/null || { cat "$data/serve.log" >&2; exit 1; }
  sleep 0.5
done
robot=$("$build/kenning" token create --data "$data" --role robot --name wrk-robot 2>/dev/null)
expert=$("$build/kenning" token create --data "$data" --role expert --name bench-expert 2>/dev/null)
export KENNING_TOKEN="$robot" KENNING_DIM=1280

# Teach the memory the benchmark's frame first, so the run measures the common
# case (a known place: no prompt, no synchronous write).
wrk -t1 -c1 -d1s -s "$root/bench/wrk/assess.lua" "http://127.0.0.1:$port" >/dev/null 2>&1
first=$(curl -s -H "Authorization: Bearer $expert" "http://127.0.0.1:$port/v1/prompts?status=pending" |
  python3 -c 'import json,sys; p=json.load(sys.stdin)["prompts"]; print(p[0]["id"] if p else "")')
if [[ -n "$first" ]]; then
  curl -s -o /dev/null -H "Authorization: Bearer $expert" -H 'Content-Type: application/json' \
    -d '{"competent": true}' "http://127.0.0.1:$port/v1/prompts/$first/answer"
fi

echo "== POST /v1/assess, 1280-d embedding, $connections connections, ${duration}s, wrk threads $threads"
wrk -t"$threads" -c"$connections" -d"${duration}s" --latency -s "$root/bench/wrk/assess.lua" \
  "http://127.0.0.1:$port" | grep -E "^wrk:|Requests/sec|Latency"

img=$(find "$shared/datasets/scene15/test" -name '*.jpg' 2>/dev/null | head -1 || true)
if [[ -n "$img" ]]; then
  n=40
  start=$(date +%s.%N)
  jobs_=()
  for i in $(seq 1 $n); do
    curl -s -m 60 -o /dev/null -H "Authorization: Bearer $robot" -H 'Content-Type: image/jpeg' \
      --data-binary @"$img" "http://127.0.0.1:$port/v1/assess?robot=wrk-robot&session=img" &
    jobs_+=($!)
    if ((i % 2 == 0)); then wait "${jobs_[@]}"; jobs_=(); fi  # not the server
  done
  end=$(date +%s.%N)
  echo "== POST /v1/assess, JPEG image ($(stat -c %s "$img") bytes), 2 at a time: $(echo "$n / ($end - $start)" | bc -l | xargs printf '%.1f') images/s"
fi

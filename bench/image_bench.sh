#!/usr/bin/env bash
# The JPEG path over HTTP against the embedder's own speed, side by side in
# one run: embed_bench (MobileNetV2, 2 threads, in-process) and then wrk
# posting raw image/jpeg bodies to a real `kenning serve` (bench/lib.sh),
# distinct photos in turn (the first 4 of each scene15 train class, the same
# 60 embed_bench embeds), at saturation (2 connections a core) and at half of
# it (1 connection), and the same photos as batches of 16 against 16 single
# requests one after another.
#
#   bench/image_bench.sh [--duration 15]
#
# Prints "embedder: N images/s", "embedder with decoding: N images/s",
# "== <case>" and a "wrk:" line per case.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
duration=15
while (($#)); do
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
bench_need wrk curl python3
train="$bench_shared/datasets/scene15/train"
[[ -d "$train" ]] || bench_skip "no $train"
[[ -f "$bench_shared/models/mobilenetv2-12-int8.onnx" ]] || bench_skip "no MobileNetV2 under $bench_shared"
[[ -x "$bench_build/bench/embed_bench" ]] || bench_skip "no $bench_build/bench/embed_bench"

bench_tempdir work
for class in "$train"/*/; do
  find "$class" -name '*.jpg' | sort | sed -n 1,4p
done >"$work/jpegs"
# Batches of 16 of the same photos, as JSON bodies with base64 images.
python3 - "$work" <<'PY'
import base64, json, os, sys
work = sys.argv[1]
paths = open(os.path.join(work, "jpegs")).read().split()
names = []
for b in range(len(paths) // 16):
    frames = [{"image": base64.b64encode(open(p, "rb").read()).decode()}
              for p in paths[b * 16:(b + 1) * 16]]
    name = os.path.join(work, "batch%d.json" % b)
    json.dump({"robot": "wrk-robot", "session": "batch", "frames": frames}, open(name, "w"))
    names.append(name)
open(os.path.join(work, "batches"), "w").write("\n".join(names) + "\n")
PY

# The embedder alone (decoded images) and with each image's JPEG decoding,
# both on 2 threads in-process.
"$bench_build/bench/embed_bench" \
  --benchmark_filter='^(Embed/mobilenetv2|EmbedJpeg/mobilenetv2)/.*threads:2$' \
  --benchmark_format=json 2>/dev/null | python3 -c '
import json, sys
rate = {b["name"].split("/")[0]: b["items_per_second"] for b in json.load(sys.stdin)["benchmarks"]}
print("embedder: %.1f images/s (embed_bench, 2 threads)" % rate["Embed"])
print("embedder with decoding: %.1f images/s (embed_bench EmbedJpeg, 2 threads)" % rate["EmbedJpeg"])'

bench_start_kenning
# post_jpegs CONNECTIONS SECONDS LABEL
post_jpegs() {
  echo "== $3"
  KENNING_TOKEN="$bench_robot" KENNING_BODIES="$work/jpegs" KENNING_CONTENT_TYPE=image/jpeg \
    KENNING_PATH="/v1/assess?robot=wrk-robot&session=img" \
    wrk -t1 -c"$1" -d"$2s" --timeout 10s -s "$bench_root/bench/wrk/bodies.lua" "$bench_url" |
    grep '^wrk:'
}
# First requests pay each connection thread's first net and OpenCV's state.
post_jpegs 4 3 "warm-up" >/dev/null
post_jpegs 4 "$duration" "JPEG, 4 connections (2 a core)"
post_jpegs 1 "$duration" "JPEG, 1 connection (half load)"
echo "== batch of 16 JPEGs, 1 connection"
KENNING_TOKEN="$bench_robot" KENNING_BODIES="$work/batches" KENNING_CONTENT_TYPE=application/json \
  KENNING_PATH="/v1/assess/batch" \
  wrk -t1 -c1 -d"${duration}s" --timeout 20s -s "$bench_root/bench/wrk/bodies.lua" "$bench_url" |
  grep '^wrk:'

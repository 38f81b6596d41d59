#!/usr/bin/env bash
# Mixed load against a real `kenning serve` (bench/lib.sh): robots posting
# 1280-d embeddings to POST /v1/assess with wrk on 16 and then 64
# connections, while one more connection plays the expert
# (bench/wrk/mix.lua: novel frames that raise prompts, their answers,
# statement edits). Prints one table: requests/s, latency percentiles and
# errors of each stream for each mix. Target: 0 errors, p99 <= 10 ms at 16.
#
#   bench/load.sh [--duration 60] [--connections "16 64"] [--threads 2]
#                 [--mix-delay-ms 25]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
duration=60 connections="16 64" threads=2
while (($#)); do
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    --connections) connections="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --mix-delay-ms) export KENNING_MIX_DELAY_MS="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
bench_need wrk curl python3
# Every open connection holds one of kenning's connection threads (64 by
# default): the largest mix, its expert connection and a few more need their
# own, or one connection waits for a thread that frees only when another
# connection closes (wrk counts a timeout after 2 s).
most=0
for c in $connections; do ((c > most)) && most=$c; done
bench_start_kenning --threads $((most + 16))
bench_teach_frame
bench_mix_setup

rows=() notes=()
for c in $connections; do
  out="$bench_data/load-$c"
  bench_mixed_load "$c" "$duration" "$threads" "$out"
  rows+=("$(bench_row "$c + 1 | assess ($c conn.)" "$(grep '^wrk:' "$out" || true)")")
  rows+=("$(bench_row "$c + 1 | expert mix (1 conn.)" "$(grep '^mix:' "$out" || true)")")
  notes+=("$(sed -n 's/.*; novel frames/- expert mix beside '"$c"' connections: novel frames/p' "$out")")
  notes+=("- assess on $c connections, socket $(sed -n 's/^wrk errors: //p' "$out")")
  if [[ -s "$out.err" ]]; then
    notes+=("- expert mix beside $c connections: $(wc -l <"$out.err") failed, the first: $(head -c 300 "$out.err")")
  fi
done

echo
echo "mixed load, ${duration}s each, wrk threads $threads, $(nproc) cores shared with the load generators"
echo "(load average at the end: $(cut -d' ' -f1-3 /proc/loadavg))"
echo
echo "| connections | stream | requests/s | p50 ms | p99 ms | max ms | errors |"
echo "|---|---|---|---|---|---|---|"
printf '%s\n' "${rows[@]}"
echo
printf '%s\n' "${notes[@]}"

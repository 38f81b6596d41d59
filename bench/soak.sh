#!/usr/bin/env bash
# Soak: bench/load.sh's mixed load (robots on POST /v1/assess beside the
# expert stream of bench/wrk/mix.lua) for a bounded time, sampling kenning's
# resident memory (VmRSS of /proc/<pid>/status). Fails when RSS keeps
# growing after warm-up: when the largest sample of the second half is more
# than --bound percent (default 10) above the sample at half time. Prints
# every sample (with its anonymous, file-backed and shared parts) and the
# load's summary.
#
#   bench/soak.sh [--hours 0.1] [--every 10] [--connections 16] [--bound 10]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
hours=0.1 every=10 connections=16 bound=10
while (($#)); do
  case "$1" in
    --hours) hours="$2"; shift 2 ;;
    --every) every="$2"; shift 2 ;;
    --connections) connections="$2"; shift 2 ;;
    --bound) bound="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
bench_need wrk curl python3 bc
seconds=$(python3 -c "import sys; print(max(2 * int(sys.argv[2]), round(float(sys.argv[1]) * 3600)))" "$hours" "$every")
bench_start_kenning
bench_teach_frame
bench_mix_setup

out="$bench_data/soak"
bench_mixed_load "$connections" "$seconds" 2 "$out" &
load=$!
bench_track "$load"
samples="$bench_data/rss"
start=$(date +%s)
echo "soak: ${seconds}s of mixed load on $connections + 1 connections, RSS every ${every}s"
echo "| t s | RSS MB | anonymous MB | file MB | shared MB |"
echo "|---|---|---|---|---|"
while kill -0 "$load" 2>/dev/null; do
  rss=$(bench_rss_kb "$bench_pid")
  [[ -n "$rss" ]] || { echo "soak: kenning exited" >&2; cat "$bench_data/serve.log" >&2; exit 1; }
  t=$(($(date +%s) - start))
  echo "$t $rss" >>"$samples"
  read -r anon file shmem < <(awk '/^RssAnon:/ {a=$2} /^RssFile:/ {f=$2} /^RssShmem:/ {s=$2}
    END {printf "%.1f %.1f %.1f\n", a / 1024, f / 1024, s / 1024}' "/proc/$bench_pid/status")
  printf '| %d | %.1f | %s | %s | %s |\n' "$t" "$(echo "$rss / 1024" | bc -l)" "$anon" "$file" "$shmem"
  sleep "$every"
done
wait "$load" || true
echo
echo "| connections | stream | requests/s | p50 ms | p99 ms | max ms | errors |"
echo "|---|---|---|---|---|---|---|"
bench_row "$connections + 1 | assess ($connections conn.)" "$(grep '^wrk:' "$out" || true)"
bench_row "$connections + 1 | expert mix (1 conn.)" "$(grep '^mix:' "$out" || true)"
sed -n 's/.*; novel frames/- expert mix: novel frames/p' "$out"
echo "- memory experiences at the end: $(curl -s -H "Authorization: Bearer $bench_expert" "$bench_url/v1/info" |
  python3 -c 'import json,sys; print(json.load(sys.stdin)["counts"]["memory"])')"
python3 - "$samples" "$seconds" "$bound" <<'PY'
import sys
rows = [tuple(map(int, l.split())) for l in open(sys.argv[1])]
half, bound = int(sys.argv[2]) / 2, float(sys.argv[3])
mid = min(rows, key=lambda r: abs(r[0] - half))
late = [r for r in rows if r[0] >= mid[0]]
peak = max(late, key=lambda r: r[1])
growth = 100.0 * (peak[1] - mid[1]) / mid[1]
first, last = rows[0][1], rows[-1][1]
print(f"- RSS: first {first / 1024:.1f} MB, at half time ({mid[0]} s) {mid[1] / 1024:.1f} MB, "
      f"largest after it {peak[1] / 1024:.1f} MB ({growth:+.1f}%, bound +{bound:g}%), last {last / 1024:.1f} MB")
if growth > bound:
    print(f"soak: FAILED: RSS grew {growth:.1f}% over the second half (bound {bound:g}%)")
    sys.exit(1)
print("soak: passed")
PY

# Shared parts of the HTTP benchmarks, sourced (not run) by bench/*.sh:
# a real `kenning serve` on a free port with a fresh data folder, the
# default method, MobileNetV2 and the scene15 train references.
#
# Environment: KENNING_BUILD_DIR (default build), KENNING_REFERENCES (a
# .knref file or image folder; default var/references/scene15_train_mobilenetv2.knref,
# else the shared scene15 train folder, embedded once), KENNING_SHARED.
#
# After bench_start_kenning: bench_url, bench_port, bench_pid (the server
# process itself, for /proc/<pid>/status), bench_data (removed on exit),
# bench_robot (a robot token named wrk-robot) and bench_expert. With bench_store
# set to a PostgreSQL URI the server and bench_token use that store instead of
# the data folder (which then holds only the log).
# Everything started through bench_track is stopped on exit.

bench_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bench_build="${KENNING_BUILD_DIR:-$bench_root/build}"
bench_shared="${KENNING_SHARED:-$bench_root/../shared}"
bench_name="$(basename "$0" .sh)"
bench_pids=()
bench_dirs=()

bench_skip() { echo "$bench_name: $*" >&2; exit 77; }

# bench_need TOOL... — exits 77 naming the first missing tool.
bench_need() {
  local t
  for t in "$@"; do
    command -v "$t" >/dev/null || bench_skip "$t is not installed (apt-get install $t)"
  done
}

bench_cleanup() {
  local p
  for p in "${bench_pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${bench_pids[@]}"; do wait "$p" 2>/dev/null || true; done
  if ((${#bench_dirs[@]})); then rm -rf "${bench_dirs[@]}"; fi
}
trap bench_cleanup EXIT

# bench_track PID — stopped (SIGTERM) on exit.
bench_track() { bench_pids+=("$1"); }

# bench_tempdir VAR — a fresh folder removed on exit, its path in VAR.
bench_tempdir() {
  local d
  d="$(mktemp -d)"
  bench_dirs+=("$d")
  printf -v "$1" '%s' "$d"
}

bench_free_port() { echo $((20000 + RANDOM % 20000)); }

# bench_current_references FILE — true when the reference file FILE was embedded
# by the MobileNetV2 embedder kenning runs now (a file from another version, e.g.
# another runtime, would be refused by kenning serve).
bench_current_references() {
  local image have want
  image="$(find "$bench_shared/datasets/scene15/train" -name '*.jpg' 2>/dev/null | sort | head -1)"
  [[ -n "$image" ]] || return 0  # nothing to embed it again from: keep it
  want="$("$bench_build/kenning" embed --embedder mobilenetv2 --json "$image" |
    python3 -c 'import json,sys; print(json.load(sys.stdin)["version"])')"
  have="$("$bench_build/kenning" references info --json "$1" |
    python3 -c 'import json,sys; print(json.load(sys.stdin)["embedder"]["version"])')"
  [[ "$have" == "$want" ]]
}

# bench_start_kenning [serve flags...] — starts kenning and waits until ready.
bench_start_kenning() {
  [[ -x "$bench_build/kenning" ]] || bench_skip "no $bench_build/kenning (run scripts/setup)"
  local vectors="$bench_root/var/vectors/wink-100d.kvec"
  [[ -f "$vectors" ]] || bench_skip "no $vectors (run scripts/setup)"
  local refs="${KENNING_REFERENCES:-$bench_root/var/references/scene15_train_mobilenetv2.knref}"
  if [[ -f "$refs" ]] && ! bench_current_references "$refs"; then
    echo "$bench_name: $refs was embedded by another embedder version: using the images" >&2
    refs=/nonexistent
  fi
  if [[ ! -e "$refs" ]]; then
    refs="$bench_shared/datasets/scene15/train"
    [[ -d "$refs" ]] || bench_skip "no references (set KENNING_REFERENCES)"
  fi
  bench_tempdir bench_data
  bench_port="$(bench_free_port)"
  bench_url="http://127.0.0.1:$bench_port"
  "$bench_build/kenning" serve --listen "127.0.0.1:$bench_port" "$(bench_store_flag)" \
    --references "$refs" --vectors "$vectors" "$@" >"$bench_data/serve.log" 2>&1 &
  bench_pid=$!
  bench_track "$bench_pid"
  local _
  for _ in $(seq 1 600); do
    curl -sf "$bench_url/readyz" >/dev/null 2>&1 && break
    kill -0 "$bench_pid" 2>/dev/null || { cat "$bench_data/serve.log" >&2; exit 1; }
    sleep 0.5
  done
  curl -sf "$bench_url/readyz" >/dev/null || { echo "$bench_name: kenning never became ready" >&2; exit 1; }
  bench_robot="$(bench_token robot wrk-robot)"
  bench_expert="$(bench_token expert bench-expert)"
}

# bench_store_flag — the running server's store as a kenning flag.
bench_store_flag() {
  if [[ -n "${bench_store:-}" ]]; then echo "--store=$bench_store"; else echo "--data=$bench_data"; fi
}

# bench_token ROLE NAME — prints a new token for the running server's store.
bench_token() {
  "$bench_build/kenning" token create "$(bench_store_flag)" --role "$1" --name "$2" 2>/dev/null
}

# Teaches the memory bench/wrk/assess.lua's frame, so later runs measure the
# common case (a known place: no prompt, no synchronous write): the robot
# sends the frame 600 times in one session (KENNING_TEACH_FRAMES), the expert
# answers the first prompt, and the answer labels the session's frames.
bench_teach_frame() {
  KENNING_TOKEN="$bench_robot" KENNING_DIM=1280 KENNING_REQUESTS="${KENNING_TEACH_FRAMES:-600}" \
    wrk -t1 -c1 -d60s -s "$bench_root/bench/wrk/assess.lua" "$bench_url" >/dev/null 2>&1
  local first
  first=$(curl -s -H "Authorization: Bearer $bench_expert" "$bench_url/v1/prompts?status=pending" |
    python3 -c 'import json,sys; p=json.load(sys.stdin)["prompts"]; print(p[0]["id"] if p else "")')
  if [[ -n "$first" ]]; then
    curl -s -o /dev/null -H "Authorization: Bearer $bench_expert" -H 'Content-Type: application/json' \
      -d '{"competent": true}' "$bench_url/v1/prompts/$first/answer"
  fi
}

# bench_test_references — prints the path of the scene15 test photos' embeddings
# (MobileNetV2), photos the server's references do not hold; embedded once into
# var/references/ (about 5 s on 2 cores). Exits 77 without the shared images.
bench_test_references() {
  local out="$bench_root/var/references/scene15_test_mobilenetv2.knref"
  if [[ ! -f "$out" ]] || ! bench_current_references "$out"; then
    local images="$bench_shared/datasets/scene15/test"
    [[ -d "$images" ]] || bench_skip "no $images (set KENNING_SHARED)"
    mkdir -p "$(dirname "$out")"
    "$bench_build/kenning" references build "$images" --output "$out.tmp" --no-progress >&2 ||
      bench_skip "cannot embed $images"
    mv "$out.tmp" "$out"
  fi
  echo "$out"
}

# bench_distinct_frames ROBOTS DIR — teaches the running server distinct real frames
# and writes wrk bodies for their queries into DIR (bench/distinct_frames.py: ROBOTS
# robot tokens, scene15 test photos split per environment into taught frames and
# queries). Prints its JSON summary.
bench_distinct_frames() {
  local robots="$1" dir="$2" refs i
  /usr/bin/python3 -c 'import numpy' 2>/dev/null ||
    bench_skip "bench/distinct_frames.py needs numpy (apt-get install python3-numpy)"
  refs="$(bench_test_references)"
  mkdir -p "$dir"
  : >"$dir/tokens"
  for i in $(seq 1 "$robots"); do
    echo "robot-$i $(bench_token robot "robot-$i")" >>"$dir/tokens"
  done
  "$bench_root/bench/distinct_frames.py" --references "$refs" --url "$bench_url" \
    --expert "$bench_expert" --admin "$(bench_token admin bench-admin)" --tokens "$dir/tokens" --out "$dir"
}

# bench_start_postgres — a PostgreSQL 15 of its own in a fresh folder, as a site
# would run it (fsync on; the test suite's cluster runs without), listening on a
# unix socket only; stopped (immediately) on exit. Sets bench_pg_dir and
# bench_pg_ctl (pg_ctl ARGS... run as the server's user, for restarts); prints
# nothing. bench_pg_uri DB is a database's URI, bench_pg_database DB creates one.
bench_start_postgres() {
  local bin="${KENNING_PG_BIN:-/usr/lib/postgresql/15/bin}" as=()
  [[ -x "$bin/initdb" ]] || bench_skip "no PostgreSQL in $bin (apt-get install postgresql-15)"
  bench_tempdir bench_pg_dir
  if ((EUID == 0)); then
    as=(runuser -u postgres --)
    chown postgres "$bench_pg_dir"
  fi
  bench_pg_ctl=("${as[@]}" "$bin/pg_ctl" --pgdata="$bench_pg_dir/data")
  "${as[@]}" "$bin/initdb" --pgdata="$bench_pg_dir/data" --username=kenning --auth=trust \
    --encoding=UTF8 --locale=C --no-instructions >"$bench_pg_dir/initdb.log" 2>&1 ||
    { cat "$bench_pg_dir/initdb.log" >&2; exit 1; }
  "${bench_pg_ctl[@]}" start --wait --silent --log="$bench_pg_dir/server.log" \
    -o "-c listen_addresses='' -k $bench_pg_dir -p 5432 -c max_connections=200" ||
    { cat "$bench_pg_dir/server.log" >&2; exit 1; }
  trap '"${bench_pg_ctl[@]}" stop --mode=immediate --silent >/dev/null 2>&1 || true; bench_cleanup' EXIT
}
bench_pg_uri() { echo "postgresql://kenning@/$1?host=$bench_pg_dir&port=5432"; }
bench_pg_database() { psql -q "$(bench_pg_uri postgres)" -c "CREATE DATABASE $1" >/dev/null; }

# bench_cpu_ticks PID — CPU time so far, user and system, in clock ticks.
bench_cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }

# bench_rss_kb PID — resident set size in kB (VmRSS), empty when gone.
bench_rss_kb() { awk '/^VmRSS:/ {print $2}' "/proc/$1/status" 2>/dev/null || true; }

# The expert side of the mixed load (bench/wrk/mix.lua): a robot token named
# mix-robot and one statement for it to edit.
bench_mix_setup() {
  local mix_robot statement
  mix_robot="$(bench_token robot mix-robot)"
  statement=$(curl -sf -H "Authorization: Bearer $bench_expert" -H 'Content-Type: application/json' \
    -d '{"text": "not competent in nature"}' "$bench_url/v1/statements") ||
    { echo "$bench_name: cannot create the statement to edit" >&2; exit 1; }
  export KENNING_MIX_ROBOT_TOKEN="$mix_robot" KENNING_EXPERT_TOKEN="$bench_expert" KENNING_DIM=1280
  KENNING_STATEMENT_ID=$(python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])' <<<"$statement")
  KENNING_STATEMENT_VERSION=$(python3 -c 'import json,sys; print(json.load(sys.stdin)["version"])' <<<"$statement")
  export KENNING_STATEMENT_ID KENNING_STATEMENT_VERSION
}

# bench_mixed_load CONNECTIONS SECONDS WRK_THREADS OUT — POST /v1/assess
# with wrk on CONNECTIONS connections and, alongside on one more, the expert
# stream of bench/wrk/mix.lua, both for SECONDS. Writes the summary lines
# ("wrk: ..." and "mix: ...") to OUT and the mix stream's failures to OUT.err.
bench_mixed_load() {
  local connections="$1" seconds="$2" threads="$3" out="$4" mix
  KENNING_STATEMENT_VERSION=$(curl -sf -H "Authorization: Bearer $bench_expert" \
    "$bench_url/v1/statements/$KENNING_STATEMENT_ID" |
    python3 -c 'import json,sys; print(json.load(sys.stdin)["version"])')
  wrk -t1 -c1 -d"${seconds}s" -s "$bench_root/bench/wrk/mix.lua" "$bench_url" \
    >"$out.mix" 2>"$out.err" &
  mix=$!
  KENNING_TOKEN="$bench_robot" KENNING_DIM=1280 \
    wrk -t"$threads" -c"$connections" -d"${seconds}s" -s "$bench_root/bench/wrk/assess.lua" \
    "$bench_url" | grep '^wrk' >"$out" || true
  wait "$mix" || true
  grep '^mix:' "$out.mix" >>"$out" || true
}

# bench_row LABEL LINE — one markdown table row from a "wrk:"/"mix:" summary:
# | LABEL | requests/s | p50 | p99 | max | errors (non-2xx + socket) |
bench_row() {
  python3 - "$1" "$2" <<'PY'
import re, sys
label, line = sys.argv[1], sys.argv[2]
m = re.search(r"(\d+) req/s, p50 ([\d.]+) ms, p99 ([\d.]+) ms, max ([\d.]+) ms, "
              r"non-2xx (\d+), socket errors (\d+)", line)
if not m:
    print(f"| {label} | (no result) | | | | |")
else:
    rps, p50, p99, mx, status, sock = m.groups()
    print(f"| {label} | {rps} | {p50} | {p99} | {mx} | {int(status) + int(sock)} |")
PY
}

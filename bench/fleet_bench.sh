#!/usr/bin/env bash
# What serving from PostgreSQL and from several replicas costs, side by side with
# SQLite in one run (docs/deploy/postgresql.md). A real PostgreSQL 15 is started
# in a temporary folder with fsync on, as SQLite's synchronous=FULL (bench/lib.sh).
#
#   bench/fleet_bench.sh [--duration 10] [--connections 16] [--rounds 40]
#
# Rows ("== label" then wrk's summary): POST /v1/assess of the taught copy frame
# (bench/http_bench.sh --frames copy: one robot, the memory's copy-skipping path,
# the same work on every store) with audit rows queued and written (each answer
# waits for its row's commit, so the written rows count the audit append rate):
# on SQLite; on PostgreSQL with one replica; with three replicas behind nginx
# (round robin, the frame taught through one of them). Then "fleet:": the time
# from an answer on one replica to another replica's long-poll waking and to its
# memory knowing the answer (bench/fleet_latency.py). Last, the audit append rate of
# each store alone (bench/audit_append_bench.cc, groups of 1, 64 and 512 rows).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
duration=10 connections=16 rounds=40
while (($#)); do
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    --connections) connections="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
bench_need wrk curl nginx psql
bench_start_postgres
bench_tempdir fleet

# assess_rows LABEL URL — the copy frame with audit queued, then written.
assess_rows() {
  local audit
  for audit in queued written; do
    echo "== $1, audit $audit, $connections connections, ${duration}s"
    KENNING_TOKEN="$bench_robot" KENNING_DIM=1280 KENNING_AUDIT="$audit" \
      wrk -t2 -c"$connections" -d"${duration}s" -s "$bench_root/bench/wrk/assess.lua" "$2" |
      grep '^wrk:'
  done
}

stop_server() { kill "$1" 2>/dev/null || true; while kill -0 "$1" 2>/dev/null; do sleep 0.2; done; }

bench_start_kenning
bench_teach_frame
assess_rows "SQLite, 1 replica" "$bench_url"
stop_server "$bench_pid"

bench_pg_database one
bench_store="$(bench_pg_uri one)"
bench_start_kenning
bench_teach_frame
assess_rows "PostgreSQL, 1 replica" "$bench_url"
stop_server "$bench_pid"

bench_pg_database three
bench_store="$(bench_pg_uri three)"
replicas=() upstreams=""
for _ in 1 2 3; do
  bench_start_kenning
  replicas+=("$bench_url")
  upstreams+="    server 127.0.0.1:$bench_port;"$'\n'
done
bench_teach_frame
front_port="$(bench_free_port)"
mkdir -p "$fleet/nginx"
cat >"$fleet/nginx/nginx.conf" <<CONF
worker_processes 2;
pid $fleet/nginx/nginx.pid;
error_log $fleet/nginx/error.log;
events { worker_connections 4096; }
http {
  access_log off;
  client_body_temp_path $fleet/nginx/body;
  proxy_temp_path $fleet/nginx/proxy;
  upstream kenning {
$upstreams    keepalive 64;
  }
  server {
    listen 127.0.0.1:$front_port;
    client_max_body_size 16m;
    location / {
      proxy_pass http://kenning;
      proxy_http_version 1.1;
      proxy_set_header Connection "";
    }
  }
}
CONF
nginx -p "$fleet/nginx" -c "$fleet/nginx/nginx.conf" -g 'daemon off;' &
bench_track $!
for _ in $(seq 1 50); do curl -sf "http://127.0.0.1:$front_port/readyz" >/dev/null && break; sleep 0.1; done
assess_rows "PostgreSQL, 3 replicas behind nginx" "http://127.0.0.1:$front_port"

echo "== answer on one replica, known on another, $rounds rounds"
/usr/bin/python3 "$bench_root/bench/fleet_latency.py" "${replicas[0]}" "${replicas[1]}" \
  "$(bench_token robot lat-robot)" "$(bench_token robot lat-probe)" "$bench_expert" --rounds "$rounds"

echo "== audit append rate (rows/s), SQLite and PostgreSQL"
bench_pg_database audit
KENNING_BENCH_POSTGRES="$(bench_pg_uri audit)" "$bench_build/bench/audit_append_bench" \
  --benchmark_repetitions=3 --benchmark_report_aggregates_only=true 2>/dev/null | grep median

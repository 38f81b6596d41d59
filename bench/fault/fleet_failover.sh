#!/usr/bin/env bash
# Failover of three kenning replicas on one PostgreSQL behind nginx, under load
# (bench/fault/fleet_failover.py; the fleet guide: docs/deploy/fleet.md):
#   1. one replica killed with SIGKILL every few seconds and started again;
#   2. the PostgreSQL server restarted twice (immediate shutdown: as a crash).
# Each prints one line: requests, robots' error rate and p50/p99, the restarts,
# the acknowledged writes and how many were lost (must be 0), the audit chain,
# the replicas' memory rows (must be equal). Exits 1 when a check fails.
#
#   bench/fault/fleet_failover.sh [--seconds 30] [--kill-every 3] [--writers 8]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
seconds=30 kill_every=3 writers=8
while (($#)); do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --kill-every) kill_every="$2"; shift 2 ;;
    --writers) writers="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
bench_need nginx psql curl
[[ -x "$bench_build/kenning" ]] || bench_skip "no $bench_build/kenning (run scripts/setup)"
refs="${KENNING_REFERENCES:-$bench_root/var/references/scene15_train_mobilenetv2.knref}"
[[ -e "$refs" ]] || bench_skip "no $refs (kenning references build, or set KENNING_REFERENCES)"
bench_start_postgres
restart_pg="${bench_pg_ctl[*]} restart --mode=immediate --wait --silent --log=$bench_pg_dir/server.log -o \"-c listen_addresses='' -k $bench_pg_dir -p 5432 -c max_connections=200\""
status=0
for phase in replicas database; do
  bench_pg_database "failover_$phase"
  bench_store="$(bench_pg_uri "failover_$phase")"
  bench_tempdir work
  {
    echo '{"robots": {'
    for i in $(seq 1 "$writers"); do
      echo "\"robot-$i\": \"$(bench_token robot "robot-$i")\"$( ((i < writers)) && echo ,)"
    done
    echo "}, \"expert\": \"$(bench_token expert expert)\", \"auditor\": \"$(bench_token auditor auditor)\"}"
  } >"$work/tokens.json"
  /usr/bin/python3 "$bench_root/bench/fault/fleet_failover.py" --kenning "$bench_build/kenning" \
    --store "$bench_store" --references "$refs" --vectors "$bench_root/var/vectors/wink-100d.kvec" \
    --tokens "$work/tokens.json" --work "$work" --phase "$phase" --seconds "$seconds" \
    --kill-every "$kill_every" --pg-restart "$restart_pg" || status=1
done
exit "$status"

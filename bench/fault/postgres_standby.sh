#!/usr/bin/env bash
# The database's own failover (docs/deploy/fleet.md): a PostgreSQL primary with
# a hot standby streaming from it synchronously, kenning on a URI naming both
# (target_session_attrs=read-write). A statement is acknowledged, the primary
# dies (immediate stop), the standby is promoted; kenning's next writes go to
# it. Prints what each write got, how many writes failed before the first that
# landed on the new primary, and checks that every acknowledged statement is
# there and the audit chain verifies. Exits 1 when a check fails.
#
#   bench/fault/postgres_standby.sh [--writes 20]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
writes=20
[[ "${1:-}" == --writes ]] && writes="$2"
bench_need psql curl python3
bench_start_postgres
bin="${KENNING_PG_BIN:-/usr/lib/postgresql/15/bin}"
as=()
((EUID == 0)) && as=(runuser -u postgres --)
standby="$bench_pg_dir/standby"
"${as[@]}" "$bin/pg_basebackup" --pgdata="$standby" --host="$bench_pg_dir" --port=5432 \
  --username=kenning --write-recovery-conf --checkpoint=fast
"${as[@]}" "$bin/pg_ctl" --pgdata="$standby" start --wait --silent --log="$bench_pg_dir/standby.log" \
  -o "-c listen_addresses='' -k $bench_pg_dir -p 5433 -c max_connections=200" ||
  { cat "$bench_pg_dir/standby.log" >&2; exit 1; }
trap '"${as[@]}" "$bin/pg_ctl" --pgdata="$standby" stop --mode=immediate --silent >/dev/null 2>&1 || true
      "${bench_pg_ctl[@]}" stop --mode=immediate --silent >/dev/null 2>&1 || true; bench_cleanup' EXIT
# A commit returns once the standby has it: what was acknowledged survives the failover.
psql -q "$(bench_pg_uri postgres)" -c "ALTER SYSTEM SET synchronous_standby_names = '*'" \
  -c "SELECT pg_reload_conf()" >/dev/null
for _ in $(seq 1 50); do
  state=$(psql -At "$(bench_pg_uri postgres)" -c "SELECT sync_state FROM pg_stat_replication")
  [[ "$state" == sync ]] && break
  sleep 0.1
done
[[ "$state" == sync ]] || { echo "postgres_standby: the standby never became synchronous" >&2; exit 1; }
bench_pg_database fleet
bench_store="postgresql://kenning@/fleet?host=$bench_pg_dir,$bench_pg_dir&port=5432,5433&target_session_attrs=read-write"
bench_start_kenning
state_one() {  # POST a statement; prints its status and id (or -)
  curl -s -H "Authorization: Bearer $bench_expert" -H 'Content-Type: application/json' \
    -d "{\"text\": \"not competent in $1\"}" "$bench_url/v1/statements" -w '\n%{http_code}' |
    python3 -c 'import json,sys; b,c=sys.stdin.read().rsplit("\n",1); print(c, json.loads(b).get("id","-") if c=="201" else "-")'
}
acked=()
read -r code id < <(state_one forest)
[[ "$code" == 201 ]] && acked+=("$id")
"${bench_pg_ctl[@]}" stop --mode=immediate --silent
start=$(date +%s.%N)
"${as[@]}" "$bin/pg_ctl" --pgdata="$standby" promote --wait --silent
promoted=$(date +%s.%N)
failed=0 first=""
for i in $(seq 1 "$writes"); do
  read -r code id < <(state_one "kitchen $i")
  if [[ "$code" == 201 ]]; then
    acked+=("$id")
    [[ -z "$first" ]] && first=$(date +%s.%N)
  elif [[ -z "$first" ]]; then
    failed=$((failed + 1))
  fi
done
missing=0
for id in "${acked[@]}"; do
  [[ $(curl -s -o /dev/null -w '%{http_code}' -H "Authorization: Bearer $bench_expert" \
    "$bench_url/v1/statements/$id") == 200 ]] || missing=$((missing + 1))
done
verify=$(curl -s -H "Authorization: Bearer $(bench_token auditor audrey)" "$bench_url/v1/audit/verify")
python3 - "$start" "$promoted" "${first:-0}" "$failed" "${#acked[@]}" "$missing" "$verify" <<'PY'
import json, sys
start, promoted, first = map(float, sys.argv[1:4])
failed, acked, missing = map(int, sys.argv[4:7])
verify = json.loads(sys.argv[7])
print("standby: promoted %.2f s after the primary died; %d writes answered 503 before the first "
      "on the new primary (%.2f s after the death); %d statements acknowledged, %d missing; "
      "audit chain %s (%d rows)" % (promoted - start, failed, (first - start) if first else -1,
                                    acked, missing, "verifies" if verify["ok"] else "FAILS",
                                    verify["rows"]))
sys.exit(0 if missing == 0 and verify["ok"] and first else 1)
PY

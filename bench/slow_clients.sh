#!/usr/bin/env bash
# Slow clients against kenning, directly and behind nginx run from
# docs/deploy/nginx.conf (only its ports and pid/log paths replaced). 200
# connections from 127.0.0.2 send a request line, then one header byte per
# second, and reconnect whenever they are closed; meanwhile a robot on
# 127.0.0.1 posts its 1280-d frame to POST /v1/assess at a steady rate on
# one keep-alive connection. Prints the robot's latency with and without the
# slow clients, directly and through nginx, in one run, and how long kenning
# alone keeps trickling connections open.
#
#   bench/slow_clients.sh [--slow 200] [--seconds 10] [--rate 50]
# Needs nginx (installed with apt-get when missing and run as root).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
slow=200 seconds=10 rate=50
while (($#)); do
  case "$1" in
    --slow) slow="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --rate) rate="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
bench_need curl python3 wrk
if ! command -v nginx >/dev/null; then
  [[ $(id -u) -eq 0 ]] || bench_skip "nginx is not installed (apt-get install nginx)"
  echo "$bench_name: installing nginx" >&2
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends nginx >/dev/null ||
    bench_skip "cannot install nginx"
fi
command -v nginx >/dev/null || bench_skip "nginx is not installed (apt-get install nginx)"
ulimit -n 4096 2>/dev/null || true

bench_tempdir work
# The slow clients: each connection sends a request line, then one header
# byte every --interval seconds, forever; closed ones are reopened. On
# SIGTERM prints how many were open, how many the server closed and the
# median/longest life of a closed one.
cat >"$work/trickle.py" <<'PY'
import argparse, selectors, signal, socket, statistics, sys, time
a = argparse.ArgumentParser()
a.add_argument("--port", type=int); a.add_argument("--count", type=int)
a.add_argument("--interval", type=float, default=1.0); a.add_argument("--source", default="127.0.0.2")
a.add_argument("--no-reconnect", action="store_true")
args = a.parse_args()
stop = False
def on_term(*_):
    global stop
    stop = True
signal.signal(signal.SIGTERM, on_term)
conns, lives = {}, []
def open_one():
    s = socket.socket()
    s.bind((args.source, 0))
    s.setblocking(False)
    try:
        s.connect(("127.0.0.1", args.port))
    except BlockingIOError:
        pass
    conns[s] = [time.monotonic(), b"GET /v1/info HTTP/1.1\r\nHost: kenning\r\nX-Slow: ", 0]
for _ in range(args.count):
    open_one()
while not stop:
    time.sleep(args.interval)
    for s, state in list(conns.items()):
        try:
            data = state[1] if state[2] == 0 else b"a"
            s.send(data)
            state[2] += 1
            try:
                if s.recv(4096, socket.MSG_DONTWAIT) == b"":
                    raise ConnectionResetError
            except BlockingIOError:
                pass
        except (BlockingIOError, InterruptedError):
            pass
        except OSError:
            lives.append(time.monotonic() - state[0])
            del conns[s]
            s.close()
            if not args.no_reconnect:
                open_one()
med = statistics.median(lives) if lives else 0
print(f"open {len(conns)}, closed by the server {len(lives)}, "
      f"median life {med:.1f} s, longest {max(lives, default=0):.1f} s", flush=True)
PY
# The robot: one keep-alive connection, --rate requests/s for --seconds;
# a request that takes over 2 s counts as an error and reconnects.
cat >"$work/robot.py" <<'PY'
import http.client, json, random, sys, time
port, token, seconds, rate, label = int(sys.argv[1]), sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
random.seed(7)
body = json.dumps({"robot": "wrk-robot", "session": "slow", "embedding": [0.0] * 1280}).encode()
headers = {"Authorization": "Bearer " + token, "Content-Type": "application/json"}
lat, errors, sent = [], 0, 0
conn = None
start = time.monotonic()
while time.monotonic() - start < seconds:
    due = start + sent / rate
    if due > time.monotonic():
        time.sleep(due - time.monotonic())
    sent += 1
    t = time.monotonic()
    try:
        if conn is None:
            conn = http.client.HTTPConnection("127.0.0.1", port, timeout=2)
        conn.request("POST", "/v1/assess", body, headers)
        r = conn.getresponse()
        r.read()
        if r.status != 200:
            errors += 1
        else:
            lat.append((time.monotonic() - t) * 1000)
    except OSError:
        errors += 1
        conn.close()
        conn = None
lat.sort()
pick = lambda q: f"{lat[min(len(lat) - 1, int(q * len(lat)))]:.2f}" if lat else "-"
print(f"| {label} | {sent} | {len(lat)} | {pick(0.5)} | {pick(0.99)} | {pick(1.0)} | {errors} |")
PY

bench_start_kenning
bench_teach_frame
# The robot's frame (all zeros) taught too, so it is the common known case.
python3 "$work/robot.py" "$bench_port" "$bench_robot" 1 5 warm >/dev/null
first=$(curl -s -H "Authorization: Bearer $bench_expert" "$bench_url/v1/prompts?status=pending" |
  python3 -c 'import json,sys; p=json.load(sys.stdin)["prompts"]; print(p[0]["id"] if p else "")')
[[ -z "$first" ]] || curl -s -o /dev/null -H "Authorization: Bearer $bench_expert" \
  -H 'Content-Type: application/json' -d '{"competent": true}' "$bench_url/v1/prompts/$first/answer"

nginx_port="$(bench_free_port)"
mkdir -p "$work/nginx"
sed -e "s|/run/nginx.pid|$work/nginx/nginx.pid|" -e "s|/var/log/nginx/|$work/nginx/|g" \
  -e "s|listen 80;|listen 127.0.0.1:$nginx_port;|" -e "s|server 127.0.0.1:8080|server 127.0.0.1:$bench_port|" \
  "$bench_root/docs/deploy/nginx.conf" >"$work/nginx/nginx.conf"
nginx -q -t -p "$work/nginx" -c "$work/nginx/nginx.conf"
nginx -p "$work/nginx" -c "$work/nginx/nginx.conf" -g 'daemon off;' &
bench_track $!
for _ in $(seq 1 50); do
  curl -sf "http://127.0.0.1:$nginx_port/healthz" >/dev/null 2>&1 && break
  sleep 0.1
done

# kenning alone: how long does it keep a trickling connection open?
probe() {  # INTERVAL — 4 connections, no reconnect, 20 s
  python3 "$work/trickle.py" --port "$bench_port" --count 4 --interval "$1" --no-reconnect &
  local p=$!
  sleep 20
  kill -TERM "$p"
  wait "$p" || true
}
probe_1="$(probe 1)"
probe_7="$(probe 7)"

# measure LABEL PORT WITH_SLOW
measure() {
  local label="$1" port="$2" with="$3" p="" stats=""
  if [[ "$with" == yes ]]; then
    python3 "$work/trickle.py" --port "$port" --count "$slow" --interval 1 >"$work/trickle.out" &
    p=$!
    sleep 3
  fi
  python3 "$work/robot.py" "$port" "$bench_robot" "$seconds" "$rate" "$label"
  if [[ -n "$p" ]]; then
    kill -TERM "$p"
    wait "$p" || true
    slow_notes+=("- $label: slow clients at the end: $(cat "$work/trickle.out")")
    sleep 2
  fi
}

slow_notes=()
echo
echo "robot: POST /v1/assess (1280-d frame, known), $rate requests/s for ${seconds}s on one keep-alive"
echo "connection (2 s timeout = error); slow clients: $slow connections trickling one header byte a second"
echo "(reconnecting when closed); $(nproc) cores shared; load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "| path | sent | answered 200 | p50 ms | p99 ms | max ms | errors |"
echo "|---|---|---|---|---|---|---|"
measure "kenning direct, no slow clients" "$bench_port" no
measure "kenning direct, $slow slow clients" "$bench_port" yes
measure "kenning direct, after the slow clients left" "$bench_port" no
measure "through nginx, no slow clients" "$nginx_port" no
measure "through nginx, $slow slow clients" "$nginx_port" yes
echo
printf '%s\n' "${slow_notes[@]}"
echo "- kenning alone, 4 connections trickling a byte every 1 s for 20 s: $probe_1"
echo "- kenning alone, 4 connections trickling a byte every 7 s for 20 s: $probe_7 (a close is seen at the next byte)"
echo "  (kenning --read-timeout is $(grep -o 'read_timeout_s = [0-9]*' "$bench_root/server/http_server.h" | grep -o '[0-9]*$') s per read)"

#!/usr/bin/env python3
"""Failover of a kenning fleet under load (run by bench/fault/fleet_failover.sh).

Three `kenning serve` replicas on one PostgreSQL behind nginx (several upstreams,
passive health checks, a failed request tried on the next replica). Writers
through nginx, each a robot with its own token: assess a new frame; when it
raised a prompt, answer it (the expert); every fourth round make a statement.
Meanwhile, in phase "replicas", one replica is killed with SIGKILL every
--kill-every seconds and started again at once; in phase "database" the
PostgreSQL server is restarted (immediate shutdown: as a crash) at a third
and two thirds of the run.

Afterwards every acknowledged write is looked up: an answer acknowledged 2xx
must be stored with the value sent, a statement acknowledged 201 must exist;
the audit chain must verify; every replica's memory must hold the same rows.
Prints one summary line and exits 1 when a write was lost or a check failed.
"""
import argparse
import json
import os
import random
import signal
import socket
import statistics
import subprocess
import threading
import sys
import time
import urllib.request

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from kenning_http import call  # noqa: E402


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Replica:
    def __init__(self, args, index, work):
        self.args, self.port = args, free_port()
        self.url = "http://127.0.0.1:%d" % self.port
        self.log = os.path.join(work, "replica-%d.log" % index)
        self.process = None

    def start(self):
        a = self.args
        with open(self.log, "a") as log:
            self.process = subprocess.Popen(
                [a.kenning, "serve", "--listen", "127.0.0.1:%d" % self.port, "--store", a.store,
                 "--references", a.references, "--vectors", a.vectors],
                stdout=log, stderr=log)
        start = time.monotonic()
        while time.monotonic() - start < 120:
            if call("GET", self.url + "/readyz", None, timeout=2)[0] == 200:
                return time.monotonic() - start
            if self.process.poll() is not None:
                raise SystemExit("replica on port %d exited; see %s" % (self.port, self.log))
            time.sleep(0.05)
        raise SystemExit("replica on port %d never became ready" % self.port)

    def kill(self):
        self.process.send_signal(signal.SIGKILL)
        self.process.wait()

    def stop(self):
        if self.process and self.process.poll() is None:
            self.process.terminate()
            self.process.wait()


def start_nginx(replicas, work):
    port = free_port()
    servers = "".join("    server 127.0.0.1:%d max_fails=1 fail_timeout=2s;\n" % r.port
                      for r in replicas)
    conf = os.path.join(work, "nginx.conf")
    with open(conf, "w") as f:
        f.write("""worker_processes 2;
user root;
pid %(w)s/nginx.pid;
error_log %(w)s/nginx-error.log;
events { worker_connections 4096; }
http {
  access_log off;
  client_body_temp_path %(w)s/body;
  proxy_temp_path %(w)s/proxy;
  upstream kenning {
%(servers)s    keepalive 32;
  }
  server {
    listen 127.0.0.1:%(port)d;
    client_max_body_size 16m;
    location / {
      proxy_pass http://kenning;
      proxy_http_version 1.1;
      proxy_set_header Connection "";
      proxy_connect_timeout 1s;
      proxy_read_timeout 30s;
      # a replica that is down (refused, reset, silent); not its 503s: those say the
      # database is down, which no other replica would change
      proxy_next_upstream error timeout non_idempotent;
      proxy_next_upstream_tries 3;
    }
  }
}
""" % {"w": work, "servers": servers, "port": port})
    process = subprocess.Popen(["nginx", "-p", work, "-c", conf, "-g", "daemon off;"])
    url = "http://127.0.0.1:%d" % port
    for _ in range(100):
        if call("GET", url + "/readyz", None, timeout=2)[0] == 200:
            return process, url
        time.sleep(0.1)
    raise SystemExit("nginx did not come up; see %s/nginx-error.log" % work)


def memory_rows(replica, auditor):
    req = urllib.request.Request(replica.url + "/metrics")  # fresh after a restart
    req.add_header("Authorization", "Bearer " + auditor)
    try:
        text = urllib.request.urlopen(req, timeout=5).read().decode()
    except OSError:
        return None
    for line in text.splitlines():
        if line.startswith('kenning_memory_rows{skill="default"} '):
            return float(line.split()[-1])
    return None


def main():
    p = argparse.ArgumentParser()
    for name in ("kenning", "store", "references", "vectors", "tokens", "work"):
        p.add_argument("--" + name, required=True)
    p.add_argument("--phase", choices=("replicas", "database"), required=True)
    p.add_argument("--seconds", type=float, default=30)
    p.add_argument("--kill-every", type=float, default=3)
    p.add_argument("--pg-restart", help="the command that restarts PostgreSQL (phase database)")
    a = p.parse_args()
    tokens = json.load(open(a.tokens))
    replicas = [Replica(a, i, a.work) for i in range(3)]
    for r in replicas:
        r.start()
    nginx, front = start_nginx(replicas, a.work)

    lock = threading.Lock()
    latencies, errors, requests, first_error = [], {}, [0], {}
    acked_answers, acked_statements, conflicted = {}, [], []
    stop_at = time.monotonic() + a.seconds

    def timed(method, path, token, body=None):
        start = time.perf_counter()
        status, j = call(method, front + path, token, body, timeout=15)
        with lock:
            requests[0] += 1
            latencies.append((time.perf_counter() - start) * 1000)
            if not 200 <= status < 300 and status != 409:
                errors[status] = errors.get(status, 0) + 1
                first_error.setdefault(status, "%s %s: %s" % (method, path, j))
        return status, j

    def writer(i, robot, token):
        rng = random.Random(1000 + i)
        n = 0
        while time.monotonic() < stop_at:
            n += 1
            frame = [rng.gauss(0, 1) for _ in range(1280)]
            status, j = timed("POST", "/v1/assess", token,
                              {"robot": robot, "session": "s%d" % n, "embedding": frame})
            prompt = (j or {}).get("prompt") if status == 200 else None
            if prompt and prompt.get("created"):
                competent = rng.random() < 0.5
                s, _ = timed("POST", "/v1/prompts/%d/answer" % prompt["id"], tokens["expert"],
                             {"competent": competent})
                with lock:
                    if 200 <= s < 300:
                        acked_answers[prompt["id"]] = competent
                    elif s == 409:  # a retry after the first try was stored
                        conflicted.append(prompt["id"])
            if n % 4 == 0:
                s, j = timed("POST", "/v1/statements", tokens["expert"],
                             {"text": "not competent in %s" % rng.choice(
                                 ["forest", "kitchen", "coast", "street", "office"])})
                if s == 201:
                    with lock:
                        acked_statements.append(j["id"])

    restarts = []

    def chaos():
        k = 0
        if a.phase == "replicas":
            while time.monotonic() + a.kill_every < stop_at:
                time.sleep(a.kill_every)
                r = replicas[k % 3]
                k += 1
                r.kill()
                restarts.append(r.start())
        else:
            for fraction in (1 / 3, 2 / 3):
                time.sleep(max(0, stop_at - a.seconds * (1 - fraction) - time.monotonic()))
                start = time.monotonic()
                subprocess.run(a.pg_restart, shell=True, check=True, stdout=subprocess.DEVNULL)
                restarts.append(time.monotonic() - start)

    threads = [threading.Thread(target=writer, args=(i, robot, token))
               for i, (robot, token) in enumerate(tokens["robots"].items())]
    threads.append(threading.Thread(target=chaos))
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    time.sleep(2)  # the replicas apply the last changes

    lost = [pid for pid, competent in acked_answers.items()
            if (lambda s, j: s != 200 or j["status"] != "answered" or
                j["answer"]["competent"] != competent)(
                *call("GET", front + "/v1/prompts/%d" % pid, tokens["expert"]))]
    lost += ["statement %d" % sid for sid in acked_statements
             if call("GET", front + "/v1/statements/%d" % sid, tokens["expert"])[0] != 200]
    unanswered = [pid for pid in conflicted
                  if (call("GET", front + "/v1/prompts/%d" % pid, tokens["expert"])[1] or {})
                  .get("status") != "answered"]
    _, verified = call("GET", front + "/v1/audit/verify", tokens["auditor"], timeout=120)
    rows = [memory_rows(r, tokens["auditor"]) for r in replicas]
    for _ in range(50):
        if len(set(rows)) == 1:
            break
        time.sleep(0.1)
        rows = [memory_rows(r, tokens["auditor"]) for r in replicas]
    # The same statements in every replica's model: their fingerprint is in
    # every assessment.
    robot, token = next(iter(tokens["robots"].items()))
    probe = [random.Random(7).gauss(0, 1) for _ in range(1280)]
    models = set()
    for r in replicas:
        status, j = call("POST", r.url + "/v1/assess", token, {"robot": robot, "embedding": probe})
        models.add((j or {}).get("versions", {}).get("knowledge") if status == 200 else None)
    stored = subprocess.run(
        ["psql", "-At", a.store, "-c",
         "SELECT count(*) FROM memory_experiences WHERE retracted_at IS NULL"],
        capture_output=True, text=True).stdout.strip()
    rows.append(float(stored) if stored else None)
    nginx.terminate()
    for r in replicas:
        r.stop()
    ordered = sorted(latencies)
    failed = sum(errors.values())
    print("failover (%s): %d requests in %.0f s, %d failed (%.2f%%: %s), p50 %.1f ms, p99 %.1f ms, "
          "max %.0f ms; %s %d (median %.2f s); acknowledged %d answers and %d statements, "
          "lost %d, %d answers 409 after a retry (%d of them not stored); audit chain %s "
          "(%s rows); memory rows of the replicas / the store %s; knowledge %s" %
          (a.phase, requests[0], a.seconds, failed, 100.0 * failed / max(1, requests[0]),
           ", ".join("%s: %d" % (k or "no answer", v) for k, v in sorted(errors.items())) or "none",
           statistics.median(ordered), ordered[int(0.99 * (len(ordered) - 1))], ordered[-1],
           "replica restarts to ready" if a.phase == "replicas" else "PostgreSQL restarts",
           len(restarts), statistics.median(restarts) if restarts else 0,
           len(acked_answers), len(acked_statements), len(lost), len(conflicted), len(unanswered),
           "verifies" if verified and verified.get("ok") else "FAILS: %s" % verified,
           verified.get("rows") if verified else "?", "/".join("%g" % (x or -1) for x in rows),
           "the same in all replicas (%s)" % next(iter(models)) if len(models) == 1
           else "DIFFERS: %s" % sorted(map(str, models))))
    for status, what in sorted(first_error.items()):
        print("  first %s: %s" % (status or "no answer", str(what)[:300]))
    ok = (not lost and not unanswered and verified and verified.get("ok") and
          len(set(rows)) == 1 and len(models) == 1 and None not in models)
    raise SystemExit(0 if ok else 1)


if __name__ == "__main__":
    main()

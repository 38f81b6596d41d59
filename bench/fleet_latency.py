#!/usr/bin/env python3
"""Answer-to-visible latency between two kenning replicas on one store.

Each round: a robot's new frame (a random 1280-d direction) raises a prompt
on replica A; an expert long-polls that prompt on A, then answers it on B.
Measured from the answer's response on B:
  - wake: until A's long-poll returns the answer (A's prompt watch was woken
    by its change feed);
  - learn: until A's assessment of the same frame by another robot says
    "continue" (A's memory has B's answer), polled every 2 ms.
Rounds whose frame did not raise a prompt on A are skipped and counted.

  fleet_latency.py URL_A URL_B ROBOT_TOKEN PROBE_TOKEN EXPERT_TOKEN [--rounds N]

ROBOT_TOKEN is a robot token named "lat-robot", PROBE_TOKEN one named
"lat-probe". Prints one line: rounds, medians and 90th percentiles in ms.
"""
import argparse
import os
import random
import statistics
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from kenning_http import call  # noqa: E402


def call_ok(method, url, token, body=None):
    """The parsed answer of a call that must succeed."""
    status, j = call(method, url, token, body)
    if not 200 <= status < 300:
        raise SystemExit("%s %s answered %s: %s" % (method, url, status, j))
    return j


def percentile(values, q):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("robot")
    p.add_argument("probe")
    p.add_argument("expert")
    p.add_argument("--rounds", type=int, default=40)
    args = p.parse_args()
    rng = random.Random(20261223)
    wake, learn, skipped = [], [], 0
    for r in range(args.rounds):
        frame = [rng.gauss(0, 1) for _ in range(1280)]
        a = call_ok("POST", args.a + "/v1/assess", args.robot,
                 {"robot": "lat-robot", "session": "r%d" % r, "embedding": frame})
        prompt = a.get("prompt")
        if not prompt or not prompt.get("created"):
            skipped += 1
            continue
        path = "/v1/prompts/%d" % prompt["id"]
        woke = {}

        def poll():
            call_ok("GET", args.a + path + "?wait=20", args.expert)
            woke["at"] = time.perf_counter()

        waiter = threading.Thread(target=poll)
        waiter.start()
        time.sleep(0.2)  # the long-poll is waiting on A
        call_ok("POST", args.b + path + "/answer", args.expert, {"competent": True})
        answered = time.perf_counter()
        while True:
            j = call_ok("POST", args.a + "/v1/assess", args.probe,
                     {"robot": "lat-probe", "session": "r%d" % r, "embedding": frame})
            if j["action"] == "continue":
                learn.append((time.perf_counter() - answered) * 1000)
                break
            if time.perf_counter() - answered > 5:
                break
            time.sleep(0.002)
        waiter.join()
        wake.append((woke["at"] - answered) * 1000)
    if not wake:
        raise SystemExit("no frame raised a prompt on A")
    print("fleet: %d rounds (%d skipped), wake p50 %.1f ms p90 %.1f ms, learn p50 %.1f ms "
          "p90 %.1f ms (%d of %d learnt within 5 s)" %
          (len(wake), skipped, statistics.median(wake), percentile(wake, 0.9),
           statistics.median(learn) if learn else float("nan"),
           percentile(learn, 0.9) if learn else float("nan"), len(learn), len(wake)))


if __name__ == "__main__":
    main()

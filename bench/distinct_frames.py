#!/usr/bin/python3
"""Distinct real frames for the HTTP benchmark: teaches a running kenning and writes wrk bodies.

  bench/distinct_frames.py --references TEST.knref --url URL --expert TOKEN --admin TOKEN
      --tokens FILE --out DIR [--teach 60] [--seed 1]

TEST.knref holds embeddings of photos the server's references do not contain (scene15 test).
Each environment's photos are split: --teach of them are taught, the rest are the queries.
The robots of FILE (lines "name token") take turns: environment k is driven by robot k mod R in
its own session, one frame after another, and the expert answers each frame's prompt at once and
truthfully (environments at even positions in name order are competent, the others not). While
it teaches, the default skill's known_threshold is 0.99, so that nearly every taught frame asks
and enters the memory; it is reset to its default before the queries.
Then every query is sent once (robot i mod R, session drive-<robot>) and the prompts that raises
are answered too, so the timed run sees a taught memory of distinct frames, as a fleet's server
does after its first days. DIR gets one JSON body a query and bodies.tsv ("token<TAB>file" a
line) for bench/wrk/bodies.lua. Prints a JSON summary.
"""

import argparse
import collections
import json
import os
import sys
import urllib.request

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from knref import read_knref_environments  # noqa: E402


def call(url, token, path, body=None, method=None):
    data = None if body is None else body.encode()
    req = urllib.request.Request(url + path, data=data,
                                 method=method or ("GET" if data is None else "POST"))
    req.add_header("Authorization", "Bearer " + token)
    if data is not None:
        req.add_header("Content-Type", "application/json")
    with urllib.request.urlopen(req, timeout=60) as r:
        return json.loads(r.read())


def body(robot, session, frame):
    values = ",".join("%.6g" % v for v in frame)
    return '{"robot":"%s","session":"%s","embedding":[%s]}' % (robot, session, values)


def answer_pending(args, robot, truth_of_prompt, counts):
    path = "/v1/prompts?status=pending&limit=1000&robot=" + robot
    for p in call(args.url, args.expert, path)["prompts"]:
        competent = truth_of_prompt(p["id"])
        out = call(args.url, args.expert, "/v1/prompts/%s/answer" % p["id"],
                   json.dumps({"competent": competent}))
        counts["prompts answered"] += 1
        counts["frames in memory"] += 1 + out.get("propagated", 0)


def set_known_threshold(args, value):
    skill = call(args.url, args.expert, "/v1/skills/default")
    call(args.url, args.admin, "/v1/skills/default/settings",
         json.dumps({"version": skill["version"], "known_threshold": value}), "PATCH")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--references", required=True)
    ap.add_argument("--url", required=True)
    ap.add_argument("--expert", required=True)
    ap.add_argument("--admin", required=True)
    ap.add_argument("--tokens", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--teach", type=int, default=60)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()

    x, names, _ = read_knref_environments(args.references)
    robots = [line.split() for line in open(args.tokens) if line.strip()]
    environments = sorted(set(names))
    competent = {e: i % 2 == 0 for i, e in enumerate(environments)}
    rng = np.random.default_rng(args.seed)
    counts = collections.Counter()
    queries = []
    set_known_threshold(args, 0.99)
    for k, env in enumerate(environments):
        rows = rng.permutation([i for i, n in enumerate(names) if n == env])
        teach, rest = rows[:args.teach], rows[args.teach:]
        queries += [(env, i) for i in rest]
        robot, token = robots[k % len(robots)]
        session = "teach-" + env
        for i in teach:
            out = call(args.url, token, "/v1/assess", body(robot, session, x[i]))
            counts["frames sent to teach"] += 1
            if "prompt" in out:
                answer_pending(args, robot, lambda _: competent[env], counts)
    set_known_threshold(args, None)

    # One pass over the queries, then their prompts answered with the truth of the frame that
    # raised or joined them first.
    prompt_env = {}
    actions = collections.Counter()
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "bodies.tsv"), "w") as listing:
        for n, (env, i) in enumerate(queries):
            robot, token = robots[n % len(robots)]
            text = body(robot, "drive-" + robot, x[i])
            name = os.path.join(args.out, "query-%04d.json" % n)
            with open(name, "w") as f:
                f.write(text)
            listing.write("%s\t%s\n" % (token, name))
            out = call(args.url, token, "/v1/assess", text)
            actions["%s, %s" % ("competent" if competent[env] else "not competent",
                                out["action"])] += 1
            if "prompt" in out:
                prompt_env.setdefault(out["prompt"]["id"], env)
    for robot, _ in robots:
        answer_pending(args, robot, lambda pid: competent.get(prompt_env.get(pid), False), counts)
    counts["query frames"] = len(queries)
    print(json.dumps({"environments": len(environments), "robots": len(robots),
                      "counts": counts, "first pass actions": actions}))


if __name__ == "__main__":
    main()

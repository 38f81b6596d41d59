#!/usr/bin/env python3
"""A robot's loop with kenning: assess each image of a folder in order, stop when told to,
wait for the human when asked.

    clients/python/example.py http://127.0.0.1:8080 "$ROBOT_TOKEN" r1 frames/
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from kenning_client import Client, KenningError  # noqa: E402


def main(url, token, robot, folder):
    k = Client(url, token, robot=robot)
    for name in sorted(os.listdir(folder)):
        if not name.lower().endswith((".jpg", ".jpeg", ".png")):
            continue
        with open(os.path.join(folder, name), "rb") as f:
            try:
                a = k.assess(image=f.read(), session="example")
            except KenningError as e:
                print("%s: %s" % (name, e))
                return 1
        print("%s: %s (P(known) %.2f)" % (name, a["action"], a["known"]["p"]))
        if a["action"] == "request_assistance":
            return 0  # the robot stops and calls for help
        if a["action"] == "ask_human":
            p = k.wait_for_answer(a["prompt"]["id"], timeout=60)
            if p.get("timed_out"):
                print("nobody answered in time: the skill says %s" % p["fallback"])
                if p["fallback"] != "continue":
                    return 0
            elif p["status"] != "answered":
                print("no answer within 60 s: stopping")
                return 0
            else:
                print("  the human says: %s" % ("competent" if p["answer"]["competent"]
                                                else "not competent"))
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))

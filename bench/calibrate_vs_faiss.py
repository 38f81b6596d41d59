#!/usr/bin/python3
"""The kernel-width calibration (paper 3.2) of a reference set: kenning against faiss + numpy.

kenning: `kenning calibrate FILE --json`. The baseline, `--solve FILE`: read
the file, faiss IndexFlatL2 finds every image's nearest other image
(bench/knn_vs_faiss.py), then numpy solves mean exp(−d²/S²) = 0.5 by
bisection. Each side is timed as a whole process (start-up, imports and
reading the file included: what running it costs) and both must give the
same S*. Medians of --runs runs; prints JSON.

  /usr/bin/python3 bench/calibrate_vs_faiss.py [--kenning build/kenning]
      [--references var/references/scene15_train_mobilenetv2.knref] [--runs 3]
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

import numpy as np

from knn_vs_faiss import faiss_self_knn, read_knref

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def solve_s(d2, tolerance=1e-10):
    """S with mean exp(−d²/S²) = 0.5, by bisection to a relative `tolerance`."""
    lo, hi = 0.0, max(1e-12, float(np.sqrt(d2.max())))
    while np.mean(np.exp(-d2 / hi**2)) < 0.5:
        hi *= 2
    while hi - lo > tolerance * hi:
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if np.mean(np.exp(-d2 / mid**2)) < 0.5 else (lo, mid)
    return (lo + hi) / 2


def solve(path):
    x, _ = read_knref(path)
    _, _, nearest_d2 = faiss_self_knn(x, repeat=1)
    return {"s_star": solve_s(np.maximum(nearest_d2.astype(np.float64), 0)),
            "images": int(x.shape[0]), "dim": int(x.shape[1])}


def timed(cmd):
    """Wall seconds and the JSON a command prints."""
    start = time.perf_counter()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return time.perf_counter() - start, json.loads(out)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--kenning", default=os.path.join(ROOT, "build", "kenning"))
    p.add_argument("--references",
                   default=os.path.join(ROOT, "var", "references", "scene15_train_mobilenetv2.knref"))
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--solve", metavar="FILE", help="the baseline alone: print its S* as JSON")
    a = p.parse_args()
    if a.solve:
        print(json.dumps(solve(a.solve)))
        return
    k_runs, b_runs = [], []
    for _ in range(a.runs):
        k_runs.append(timed([a.kenning, "calibrate", a.references, "--json"]))
        b_runs.append(timed([sys.executable, os.path.abspath(__file__), "--solve",
                             a.references]))
    print(json.dumps({
        "images": b_runs[0][1]["images"], "dim": b_runs[0][1]["dim"],
        "kenning_s": statistics.median(t for t, _ in k_runs),
        "faiss_numpy_s": statistics.median(t for t, _ in b_runs),
        "kenning_s_star": k_runs[0][1]["s_star"], "faiss_numpy_s_star": b_runs[0][1]["s_star"],
    }))


if __name__ == "__main__":
    main()

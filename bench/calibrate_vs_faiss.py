#!/usr/bin/python3
"""The kernel-width calibration (paper 3.2) of a reference set: kenning against faiss + numpy.

The same work on both sides, timed inside each process around it (process
start-up, the interpreter and imports excluded): read the reference file and
solve S*. kenning: `knn_bench --calibrate=FILE` (search::Calibrate, what
`kenning calibrate FILE` runs: every image's nearest other image, then the
bisection, and the report's summary and histogram). The baseline: the file
read with numpy, faiss IndexFlatL2 finds every image's nearest other image
(bench/knn_vs_faiss.py), then numpy solves mean exp(−d²/S²) = 0.5 by
bisection. Both use every core (OpenBLAS threads; faiss's OpenMP). Medians of
--runs repetitions after one untimed run each (warm page cache); both must give
the same S*. Prints JSON.

  /usr/bin/python3 bench/calibrate_vs_faiss.py [--bench build/bench/knn_bench]
      [--references var/references/scene15_train_mobilenetv2.knref] [--runs 3]
"""

import argparse
import json
import os
import statistics
import subprocess
import time

import faiss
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
    """S* of a reference file, and the seconds its reading took."""
    start = time.perf_counter()
    x, _ = read_knref(path)
    read = time.perf_counter() - start
    _, _, nearest_d2 = faiss_self_knn(x, repeat=1)
    return {"s_star": solve_s(np.maximum(nearest_d2.astype(np.float64), 0)),
            "images": int(x.shape[0]), "dim": int(x.shape[1]), "read_s": read}


def faiss_numpy(path, runs):
    """Seconds of each of `runs` solves (after one untimed), of their reading, and the last
    answer."""
    solve(path)
    seconds, read = [], []
    for _ in range(runs):
        start = time.perf_counter()
        answer = solve(path)
        seconds.append(time.perf_counter() - start)
        read.append(answer["read_s"])
    return seconds, read, answer


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--bench", default=os.path.join(ROOT, "build", "bench", "knn_bench"))
    p.add_argument("--references",
                   default=os.path.join(ROOT, "var", "references", "scene15_train_mobilenetv2.knref"))
    p.add_argument("--runs", type=int, default=3)
    a = p.parse_args()
    out = subprocess.run([a.bench, "--calibrate=" + a.references, "--repeat=%d" % (a.runs + 1)],
                         check=True, capture_output=True, text=True).stdout
    kenning = json.loads(out)
    b_seconds, b_read, baseline = faiss_numpy(a.references, a.runs)
    print(json.dumps({
        "images": baseline["images"], "dim": baseline["dim"],
        "kenning_s": statistics.median(kenning["seconds"][1:]),
        "faiss_numpy_s": statistics.median(b_seconds),
        "kenning_read_s": statistics.median(kenning["read_seconds"][1:]),
        "faiss_numpy_read_s": statistics.median(b_read),
        "kenning_s_star": kenning["s_star"], "faiss_numpy_s_star": baseline["s_star"],
        "faiss_threads": faiss.omp_get_max_threads(),
    }))


if __name__ == "__main__":
    main()

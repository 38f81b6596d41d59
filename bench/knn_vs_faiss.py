#!/usr/bin/python3
"""Exact self-kNN of kenning (bench/knn_bench --self_knn) against faiss IndexFlatL2.

For each data set — a kenning reference file (e.g. var/references/
scene15_train_mobilenetv2.knref) and clustered random 3,000 and 30,000 × 1280
float32 — both find every vector's nearest other vector (self excluded). Prints
the best-of-3 wall time of each, the ratio, and how many neighbours are
identical (a differing neighbour at the same distance, an exact tie, is
counted separately).

BLAS on both sides: kenning links OpenBLAS (libopenblas0-pthread); faiss links
the system libblas.so.3, which Debian's alternatives point at the same
OpenBLAS when libopenblas0-pthread is installed (printed below).

  /usr/bin/python3 bench/knn_vs_faiss.py [--bench build/bench/knn_bench]
      [--references var/references/scene15_train_mobilenetv2.knref] [--sizes 3000 30000]
"""

import argparse
import os
import subprocess
import tempfile
import time

import faiss
import numpy as np

from knref import read_knref


def clustered(n, d=1280, clusters=50, seed=0):
    rng = np.random.default_rng(seed)
    centres = rng.standard_normal((clusters, d), dtype=np.float32)
    return (centres[np.arange(n) % clusters] + 0.5 * rng.standard_normal((n, d), dtype=np.float32))


def faiss_self_knn(x, repeat=3):
    best, result = 1e30, None
    for _ in range(repeat):
        start = time.perf_counter()
        index = faiss.IndexFlatL2(x.shape[1])
        index.add(x)
        dist, idx = index.search(x, 2)
        best = min(best, time.perf_counter() - start)
        result = (dist, idx)
    dist, idx = result
    n = x.shape[0]
    self_first = idx[:, 0] == np.arange(n)
    # The nearest other: column 1 when the row found itself first, else column 0
    # (an exact duplicate ranked before the row itself).
    nn = np.where(self_first, idx[:, 1], idx[:, 0])
    nd = np.where(self_first, dist[:, 1], dist[:, 0])
    return best, nn, nd


def kenning_self_knn(bench, x, repeat=3):
    with tempfile.TemporaryDirectory() as tmp:
        src, out = os.path.join(tmp, "x.npy"), os.path.join(tmp, "i.npy")
        np.save(src, np.ascontiguousarray(x, dtype="<f4"))
        text = subprocess.run([bench, f"--self_knn={src}", f"--out={out}", f"--repeat={repeat}"],
                              check=True, capture_output=True, text=True).stdout
        seconds = float(text.strip().split()[-2])
        return seconds, np.load(out)[:, 0]


def compare(name, x, bench):
    k_time, k_nn = kenning_self_knn(bench, x)
    f_time, f_nn, f_d = faiss_self_knn(x)
    same = int((k_nn == f_nn).sum())
    diff = np.nonzero(k_nn != f_nn)[0]
    k_d = ((x[diff] - x[k_nn[diff]]) ** 2).sum(1)
    ties = int(np.isclose(k_d, f_d[diff], rtol=1e-4, atol=1e-6).sum())
    print(f"| {name:<34} | {x.shape[0]:>6} x {x.shape[1]:<4} | {k_time:8.3f} | {f_time:8.3f} | "
          f"{k_time / f_time:5.2f} | {same:>6}/{x.shape[0]:<6} | {ties:>4} |")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    p.add_argument("--bench", default=os.path.join(root, "build", "bench", "knn_bench"))
    p.add_argument("--references", nargs="*",
                   default=[os.path.join(root, "var", "references", "scene15_train_mobilenetv2.knref")])
    p.add_argument("--sizes", nargs="*", type=int, default=[3000, 30000])
    a = p.parse_args()
    blas = os.path.realpath("/usr/lib/x86_64-linux-gnu/libblas.so.3")
    print(f"faiss {faiss.__version__}, {faiss.omp_get_max_threads()} OpenMP threads, system BLAS {blas}")
    print("| data set                           | n x d         | kenning s | faiss s | ratio | identical NN  | ties |")
    print("|------------------------------------|---------------|----------|----------|-------|---------------|------|")
    for path in a.references:
        if os.path.exists(path):
            x, version = read_knref(path)
            compare(os.path.basename(path), x, a.bench)
    for n in a.sizes:
        compare(f"clustered random (50 centres)", clustered(n, seed=n), a.bench)


if __name__ == "__main__":
    main()

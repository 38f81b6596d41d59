#!/usr/bin/python3
"""One frame's assessment written directly in numpy: the baseline for bench/assess_bench.

What a researcher writes first for the same computation as kenning's default
method (reasoning/visual_space.cc, ca_zero.cc, ca_expert.cc, decision.cc):
L2-normalise the frame, divide by the references' mean pairwise distance,
squared distances to every reference image, the Gaussian kernel at S*, each
environment's share of kernel mass (visual relatedness), the same share at the
fitted width (membership) and among the 20 nearest images (the neighbourhood),
a full scan of the memory for the nearest experience, the Bhattacharyya
overlap with every experience's neighbourhood, every statement's max over
environments of visual × cosine semantic relatedness, and the decision.
`--method paper` computes the paper's method instead (raw features, prototype
kernels, Euclidean word kernel, nearest-memory kernel only).

Same sizes and data shape as assess_bench: 15 environments × 200 reference
images (3,000) of clustered 1280-d vectors, 10,000 memory experiences, 100
statements over 100-d word vectors. numpy's BLAS runs on one thread (as
assess_bench does; --threads to change) and is set before numpy is imported.

  /usr/bin/python3 bench/assess_numpy.py [--method default|paper] [--frames 2000] [--json]
      [--check DIR]   (DIR from build/bench/assess_bench --dump=DIR)
"""

import argparse
import json
import os
import sys
import time

ENVIRONMENTS, PER_ENVIRONMENT, DIM, WORDS = 15, 200, 1280, 100
OVERLAP_K, SPREAD = 20, 0.5


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--method", choices=["default", "paper"], default="default")
    p.add_argument("--memory", type=int, default=10000, help="experiences (without --check)")
    p.add_argument("--statements", type=int, default=100, help="(without --check)")
    p.add_argument("--frames", type=int, default=2000, help="timed frames (after 50 warm-up)")
    p.add_argument("--threads", type=int, default=1, help="BLAS threads")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.add_argument("--check", metavar="DIR",
                   help="assess_bench --dump=DIR's inputs instead of generated ones, and compare "
                        "every frame's verdict and P(known) with kenning's")
    return p.parse_args()


ARGS = parse_args()
for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = str(ARGS.threads)
import numpy as np  # noqa: E402  (after the thread count)


def make_data(rng, memory, statements):
    """References, memory, word vectors, statements and frames like assess_bench's."""
    centres = np.abs(rng.standard_normal((ENVIRONMENTS, DIM), dtype=np.float32))

    def around(env_of):
        return centres[env_of] + SPREAD * rng.standard_normal((len(env_of), DIM), dtype=np.float32)

    env_of = np.repeat(np.arange(ENVIRONMENTS), PER_ENVIRONMENT)
    memory_env = np.arange(memory) % ENVIRONMENTS
    return {
        "references": around(env_of),
        "env_of": env_of,
        "memory": around(memory_env),
        "memory_competent": np.arange(memory) % 3 != 0,
        "env_words": rng.standard_normal((ENVIRONMENTS, WORDS)),
        "concepts": rng.standard_normal((statements, WORDS)),
        "statement_competent": np.arange(statements) % 2 == 0,
        "frames": around(np.arange(64) % ENVIRONMENTS),
    }


def load_data(directory):
    """The inputs assess_bench --dump wrote (the same conventions as make_data)."""
    data = {name: np.load(os.path.join(directory, name + ".npy"))
            for name in ("references", "memory", "env_words", "concepts", "frames")}
    data["env_words"] = data["env_words"].astype(np.float64)
    data["concepts"] = data["concepts"].astype(np.float64)
    data.update(env_of=np.repeat(np.arange(ENVIRONMENTS), PER_ENVIRONMENT),
                memory_competent=np.arange(len(data["memory"])) % 3 != 0,
                statement_competent=np.arange(len(data["concepts"])) % 2 == 0)
    return data


def check(model, frames, answers):
    """Frames whose verdict differs from kenning's, and the largest P(known) difference."""
    codes = {"competent": 1, "incompetent": -1, "unknown": 0}
    results = [model.assess(f) for f in frames]
    differ = sum(codes[r[0]] != a for r, a in zip(results, answers[:, 0]))
    return int(differ), float(max(abs(r[2] - a) for r, a in zip(results, answers[:, 1])))


def l2_normalise(x):
    norms = np.linalg.norm(x, axis=-1, keepdims=True)
    return x / np.where(norms > 0, norms, 1)


def squared_distances(a, b):
    d2 = (a * a).sum(1)[:, None] - 2 * a @ b.T + (b * b).sum(1)[None, :]
    return np.maximum(d2, 0)


def mean_pairwise_distance(x):
    d = np.sqrt(squared_distances(x, x))
    n = len(x)
    return d.sum() / (n * (n - 1))


def kernel_width(x):
    """S* (paper 3.2): mean exp(−d²/S²) = 0.5 over nearest-other distances d."""
    d2 = squared_distances(x, x)
    np.fill_diagonal(d2, np.inf)
    d2 = d2.min(1)
    lo, hi = 1e-9, 1.0
    while np.mean(np.exp(-d2 / hi**2)) < 0.5:
        hi *= 2
    for _ in range(100):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if np.mean(np.exp(-d2 / mid**2)) < 0.5 else (lo, mid)
    return hi


def share(d2, env_of, width, axis=-1):
    """Each environment's share of the kernel mass exp(−d²/w²) (rows of d2)."""
    w = np.exp(-(d2 - d2.min(axis, keepdims=True)) / width**2)
    onehot = np.eye(ENVIRONMENTS)[env_of]
    return (w @ onehot) / w.sum(axis, keepdims=True)


def fit_share_width(images, env_of, s_star):
    """The width whose leave-one-out share best predicts each image's environment."""
    queries = np.arange(0, len(images), max(1, len(images) // 600))
    d2 = squared_distances(images[queries], images)
    d2[np.arange(len(queries)), queries] = np.inf
    own = env_of[None, :] == env_of[queries][:, None]
    best, best_nll, w = s_star, np.inf, s_star / 20
    while w <= 2 * s_star:
        k = np.exp(-(d2 - d2.min(1, keepdims=True)) / w**2)
        with np.errstate(divide="ignore"):
            nll = -np.mean(np.maximum(np.log((k * own).sum(1) / k.sum(1)), -745))
        if nll < best_nll:
            best, best_nll = w, nll
        w *= 1.1
    return best


def neighbourhood(d2, env_of, width):
    """The kernel-mass share among the OVERLAP_K nearest reference images (rows of d2)."""
    near = np.argpartition(d2, OVERLAP_K - 1, axis=1)[:, :OVERLAP_K]
    nd2 = np.take_along_axis(d2, near, 1)
    w = np.exp(-(nd2 - d2.min(1, keepdims=True)) / width**2)
    v = np.zeros((len(d2), ENVIRONMENTS))
    np.add.at(v, (np.arange(len(d2))[:, None], env_of[near]), w)
    return v / v.sum(1, keepdims=True)


class Model:
    """Everything computed once (not per frame), as kenning's snapshot holds it."""

    def __init__(self, data, method):
        self.paper = method == "paper"
        self.env_of = data["env_of"]
        raw = data["references"] if self.paper else l2_normalise(data["references"])
        self.scale = mean_pairwise_distance(raw)
        self.images = (raw / self.scale).astype(np.float32)
        self.s2 = kernel_width(self.images) ** 2
        self.share2 = self.s2 if self.paper else fit_share_width(
            self.images, self.env_of, np.sqrt(self.s2)) ** 2
        self.prototypes = np.stack([self.images[self.env_of == e].mean(0)
                                    for e in range(ENVIRONMENTS)])
        self.image_norms = (self.images * self.images).sum(1)
        memory = self.features(data["memory"])
        self.memory = memory.astype(np.float32)
        self.memory_norms = (memory * memory).sum(1)
        self.memory_competent = data["memory_competent"]
        if not self.paper:
            v = np.concatenate([neighbourhood(squared_distances(block, self.images), self.env_of,
                                              np.sqrt(self.s2))
                                for block in np.array_split(memory, max(1, len(memory) // 1024))])
            self.memory_sqrt_v = np.sqrt(v).astype(np.float32)
        words, concepts = data["env_words"], data["concepts"]
        if self.paper:
            d = np.sqrt(squared_distances(concepts, words)) / mean_pairwise_distance(words)
            self.semantic = np.exp(-d * d)
        else:
            cos = (concepts @ words.T) / np.outer(np.linalg.norm(concepts, axis=1),
                                                 np.linalg.norm(words, axis=1))
            self.semantic = np.maximum(cos, 0)
        self.statement_competent = data["statement_competent"]
        self.known_threshold, self.expert_threshold = 0.5, (0.5 if self.paper else 0.3)

    def features(self, raw):
        return (raw if self.paper else l2_normalise(raw)) / self.scale

    def assess(self, frame):
        """(verdict, action, P(known)) of one raw embedding."""
        g = self.features(frame).astype(np.float32)
        gg = g @ g
        # CA-zero: the nearest experience (a full scan) and, for the default,
        # the best environment overlap.
        dm = np.maximum(self.memory_norms - 2 * (self.memory @ g) + gg, 0)
        decider = int(np.argmin(dm))
        p_known = np.exp(-dm[decider] / self.s2)
        if self.paper:
            v = np.exp(-((self.prototypes - g) ** 2).sum(1))
        else:
            d2 = np.maximum(self.image_norms - 2 * (self.images @ g) + gg, 0)[None, :]
            v = share(d2, self.env_of, np.sqrt(self.s2))[0]
            membership = share(d2, self.env_of, np.sqrt(self.share2))[0]  # noqa: F841 (graph concepts)
            near = neighbourhood(d2, self.env_of, np.sqrt(self.s2))[0]
            bc = self.memory_sqrt_v @ np.sqrt(near).astype(np.float32)
            best = int(np.argmax(bc))
            if bc[best] > p_known:
                p_known, decider = min(1.0, float(bc[best])), best
        known = p_known >= self.known_threshold
        memory_competent = bool(self.memory_competent[decider])
        # CA-expert: each statement's best environment; the larger polarity wins.
        p = (self.semantic * v[None, :]).max(1)
        p_competent = p[self.statement_competent].max(initial=0)
        p_incompetent = p[~self.statement_competent].max(initial=0)
        expert_competent = p_competent > p_incompetent
        expert_p = max(p_competent, p_incompetent)
        applies = expert_p >= self.expert_threshold
        if known:
            competent = memory_competent
            if applies and expert_competent != memory_competent and expert_p >= p_known:
                competent = expert_competent and expert_p > p_known
        elif applies:
            competent = expert_competent
        else:
            return "unknown", "ask_human", p_known
        return (("competent", "continue") if competent
                else ("incompetent", "request_assistance")) + (p_known,)


def main():
    if ARGS.check:
        data = load_data(ARGS.check)  # its own sizes
    else:
        data = make_data(np.random.default_rng(7), ARGS.memory, ARGS.statements)
    start = time.perf_counter()
    model = Model(data, ARGS.method)
    setup = time.perf_counter() - start
    frames = data["frames"]
    agreement = {}
    if ARGS.check:
        answers = np.load(os.path.join(ARGS.check, "answers_%s.npy" % ARGS.method))
        differ, p_diff = check(model, frames, answers)
        agreement = {"checked_frames": len(frames), "verdicts_differ": differ,
                     "max_p_known_diff": p_diff}
    for i in range(50):
        model.assess(frames[i % len(frames)])
    times, verdicts = [], {}
    for i in range(ARGS.frames):
        t0 = time.perf_counter_ns()
        verdict = model.assess(frames[i % len(frames)])[0]
        times.append(time.perf_counter_ns() - t0)
        verdicts[verdict] = verdicts.get(verdict, 0) + 1
    us = np.array(times) / 1e3
    result = {"method": ARGS.method, "frames": ARGS.frames, "threads": ARGS.threads,
              "median_us": float(np.median(us)), "p10_us": float(np.percentile(us, 10)),
              "p90_us": float(np.percentile(us, 90)), "setup_s": setup, "verdicts": verdicts,
              "numpy": np.__version__, **agreement}
    if ARGS.json:
        print(json.dumps(result))
    else:
        print("%s method, numpy %s, %d frames, %d BLAS thread(s): median %.0f us "
              "(p10 %.0f, p90 %.0f); setup %.1f s; %s" %
              (ARGS.method, np.__version__, ARGS.frames, ARGS.threads, result["median_us"],
               result["p10_us"], result["p90_us"], setup, verdicts), file=sys.stdout)
        if agreement:
            print("against kenning (assess_bench --dump): %(verdicts_differ)d of "
                  "%(checked_frames)d verdicts differ, largest P(known) difference "
                  "%(max_p_known_diff).2g" % agreement)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""One frame's assessment written in vectorised numpy: the baseline for bench/assess_bench.

The same computation as kenning's default method's rule, CA-zero without its
calibration on routes (default/calibrated=0/weight=1; reasoning/visual_space.cc,
memory.cc, ca_zero.cc, ca_expert.cc, decision.cc), with everything that does
not depend on the frame computed once, as kenning's snapshot holds it: the
reference images and memory rows as kenning keeps them (features L2-normalised,
divided by the references' mean pairwise distance, rounded to half precision),
each environment's one-hot columns, the principal components of the reference
images, the memory rows' projections for the search's lower bound, the
memories' neighbourhoods and the statements' word weights. Per frame, with
numpy's BLAS for every product: the frame's features, its distances to the
reference images estimated in the top 64 principal components and the 64
smallest recomputed exactly, each environment's share of kernel mass at S*
(visual relatedness) and at the fitted width (membership), the same share
among the 20 nearest images (the neighbourhood), the nearest memory (lower
bounds from the projection onto the prototypes' span, then exact distances
for the rows the bound does not rule out), the Bhattacharyya overlap with
every memory that is not competent, every statement's max over environments
of visual relatedness × calibrated word weight, and the decision. `--method
paper` computes the paper's method instead (raw features, prototype kernels,
Euclidean word kernel, nearest-memory kernel only).

Same sizes and data shape as assess_bench: 15 environments × 200 reference
images (3,000) of clustered 1280-d vectors, 10,000 memory experiences (in a
third of the environments every other one not competent, the others
competent), 100 statements over 100-d word vectors. With --check DIR it
reads assess_bench --dump=DIR's inputs, labels and calibration (the scale, S*
and share width kenning computed for them) and compares every frame's
verdict and P(known) (within --tolerance) with kenning's. numpy's BLAS runs on
one thread (as assess_bench does; --threads to change), set before numpy is
imported.

  /usr/bin/python3 bench/assess_numpy.py [--method default|paper] [--frames 2000] [--json]
      [--check DIR]   (DIR from build/bench/assess_bench --dump=DIR)
"""

import argparse
import json
import os
import sys
import time

ENVIRONMENTS, PER_ENVIRONMENT, DIM, WORDS = 15, 200, 1280, 100
OVERLAP_K, SPREAD, SKETCH, RESCORE = 20, 0.5, 64, 64
KNOWN_THRESHOLD = 0.5
Z_SLOPE, COSINE_SLOPE, INTERCEPT = 0.928, -0.064, -1.768  # DefaultMethod's word_calibration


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
    p.add_argument("--tolerance", type=float, default=1e-5,
                   help="largest P(known) difference counted as the same (with --check)")
    return p.parse_args()


ARGS = parse_args()
for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = str(ARGS.threads)
import numpy as np  # noqa: E402  (after the thread count)


def memory_competent(n):
    """assess_bench's labels: experience i lies in environment i % 15; in the environments
    e % 3 == 0 every other experience is not competent, the others are all competent."""
    i = np.arange(n)
    return ((i % ENVIRONMENTS) % 3 != 0) | ((i // ENVIRONMENTS) % 2 != 0)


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
        "memory_competent": memory_competent(memory),
        "env_words": rng.standard_normal((ENVIRONMENTS, WORDS)),
        "concepts": rng.standard_normal((statements, WORDS)),
        "statement_competent": np.arange(statements) % 2 == 0,
        "frames": around(np.arange(64) % ENVIRONMENTS),
    }


def load_data(directory, method):
    """The inputs, labels and kenning's calibration that assess_bench --dump wrote."""
    data = {name: np.load(os.path.join(directory, name + ".npy"))
            for name in ("references", "memory", "env_words", "concepts", "frames")}
    data["env_words"] = data["env_words"].astype(np.float64)
    data["concepts"] = data["concepts"].astype(np.float64)
    for labels in ("memory_competent", "statement_competent"):
        data[labels] = np.load(os.path.join(directory, labels + ".npy"))[:, 0] > 0.5
    data["space"] = np.load(os.path.join(directory, "space_%s.npy" % method))[0]
    data["env_of"] = np.repeat(np.arange(ENVIRONMENTS), PER_ENVIRONMENT)
    return data


def check(model, frames, answers, tolerance):
    """Agreement with kenning's answers: frames with the same verdict, with P(known) within
    `tolerance`, the largest P(known) difference and kenning's verdicts."""
    names = {1: "competent", -1: "incompetent", 0: "unknown"}
    results = [model.assess(f) for f in frames]
    theirs = [names[int(round(a))] for a in answers[:, 0]]
    diffs = [abs(r[1] - a) for r, a in zip(results, answers[:, 1])]
    return {"checked_frames": len(frames),
            "same_verdict": int(sum(r[0] == t for r, t in zip(results, theirs))),
            "p_known_within": int(sum(d <= tolerance for d in diffs)),
            "p_known_tolerance": tolerance, "max_p_known_diff": float(max(diffs)),
            "kenning_verdicts": {v: theirs.count(v) for v in names.values()}}


def l2_normalise(x):
    norms = np.linalg.norm(x, axis=-1, keepdims=True)
    return x / np.where(norms > 0, norms, 1)


def to_half(x):
    """x rounded to IEEE half precision and widened back (kenning stores these rows as halves)."""
    return x.astype(np.float16).astype(np.float32)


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


def neighbourhoods(d2, env_of, s2):
    """Each row's kernel-mass share over environments among its OVERLAP_K nearest images
    (setup only: the memory's rows)."""
    near = np.argpartition(d2, OVERLAP_K - 1, axis=1)[:, :OVERLAP_K]
    nd2 = np.take_along_axis(d2, near, 1)
    w = np.exp(-(nd2 - nd2.min(1, keepdims=True)) / s2)
    v = np.zeros((len(d2), ENVIRONMENTS))
    np.add.at(v, (np.arange(len(d2))[:, None], env_of[near]), w)
    return v / v.sum(1, keepdims=True)


class Model:
    """Everything that does not depend on the frame, computed once (as kenning's snapshot
    holds it); assess() is the per-frame work."""

    def __init__(self, data, method):
        self.paper = method == "paper"
        env_of = self.env_of = data["env_of"]
        raw = data["references"] if self.paper else l2_normalise(data["references"])
        if "space" in data:  # kenning's calibration of the same references (assess_bench --dump)
            self.scale, s_star, share_width = (float(x) for x in data["space"])
        else:
            self.scale = mean_pairwise_distance(raw)
            s_star = kernel_width((raw / self.scale).astype(np.float32))
            share_width = s_star if self.paper else fit_share_width(
                (raw / self.scale).astype(np.float32), env_of, s_star)
        self.s2, self.share2 = s_star**2, share_width**2
        images = self.images = to_half((raw / self.scale).astype(np.float32))
        self.image_norms = (images * images).sum(1)
        self.onehot = np.eye(ENVIRONMENTS, dtype=np.float32)[env_of]  # N × E, once
        prototypes = np.stack([images[env_of == e].mean(0) for e in range(ENVIRONMENTS)])
        self.prototypes, self.prototype_norms = prototypes, (prototypes**2).sum(1)
        mean = images.mean(0)
        # The memory search's lower bound (reasoning/memory.cc): the span of the prototypes
        # around the mean image, and each row's part outside it.
        u, sv, _ = np.linalg.svd((prototypes - mean).T, full_matrices=False)
        self.bound_mean, self.bound = mean, u[:, sv > sv[0] * 1e-5].T.astype(np.float32)
        memory = self.features(data["memory"])
        self.memory = to_half(memory)
        self.memory_norms = (self.memory * self.memory).sum(1)
        centred = self.memory - mean
        self.memory_proj = centred @ self.bound.T
        self.memory_rest = np.linalg.norm(centred - self.memory_proj @ self.bound, axis=1)
        self.memory_proj_norms = (self.memory_proj**2).sum(1)
        self.memory_competent = data["memory_competent"]
        if not self.paper:
            # The reference scan's sketch (ReferenceScanConfig): distances estimated in the top
            # SKETCH principal components, the RESCORE smallest recomputed exactly.
            centred = images - mean
            _, vectors = np.linalg.eigh(centred.T.astype(np.float64) @ centred)
            self.sketch = vectors[:, ::-1][:, :SKETCH].T.astype(np.float32)  # SKETCH × d
            self.sketch_projected = np.ascontiguousarray(centred @ self.sketch.T)  # N × SKETCH
            self.centred_norms = (centred * centred).sum(1)
            # Only the memories that are not competent take part in the overlap
            # (MethodConfig::overlap_continues false).
            v = np.concatenate([neighbourhoods(squared_distances(block, images), env_of,
                                               self.share2)
                                for block in np.array_split(memory, max(1, len(memory) // 1024))])
            self.stop_rows = np.flatnonzero(~self.memory_competent)
            self.stop_sqrt_v = np.sqrt(v[self.stop_rows]).astype(np.float32)
        words, concepts = data["env_words"], data["concepts"]
        cos = (concepts @ words.T) / np.outer(np.linalg.norm(concepts, axis=1),
                                             np.linalg.norm(words, axis=1))
        if self.paper:
            d = np.sqrt(squared_distances(concepts, words)) / mean_pairwise_distance(words)
            self.semantic = np.exp(-d * d)
        else:
            # Calibrated word weights (MethodConfig::word_calibration): the probability that
            # each environment falls under the statement's concept.
            s = np.maximum(cos, 0)
            sd = s.std(1, keepdims=True)
            z = np.where(sd > 0, (s - s.mean(1, keepdims=True)) / np.where(sd > 0, sd, 1), 0)
            q = 1 / (1 + np.exp(-(Z_SLOPE * z + COSINE_SLOPE * s + INTERCEPT)))
            self.semantic = np.where(s >= 1 - 1e-6, 1.0, q)
        self.statement_competent = data["statement_competent"]
        self.expert_threshold = 0.5 if self.paper else 0.3

    def features(self, raw):
        return ((raw if self.paper else l2_normalise(raw)) / self.scale).astype(np.float32)

    def nearest_memory(self, g, gg):
        """(index, d²) of the nearest memory row: lower bounds first, then exact distances
        for the rows whose bound does not exceed the best row's distance."""
        c = g - self.bound_mean
        p = self.bound @ c
        rest = np.linalg.norm(c - p @ self.bound)
        lb = (self.memory_proj_norms - 2 * (self.memory_proj @ p) + p @ p
              + (self.memory_rest - rest) ** 2 - 1e-3 * (gg + self.memory_norms))
        seed = int(np.argmin(lb))
        best = self.memory_norms[seed] - 2 * (self.memory[seed] @ g) + gg
        open_rows = np.flatnonzero(lb <= best)
        if 4 * len(open_rows) > len(lb):  # little ruled out: one product over every row
            d2 = np.maximum(self.memory_norms - 2 * (self.memory @ g) + gg, 0)
            i = int(np.argmin(d2))
            return i, d2[i]
        d2 = np.maximum(self.memory_norms[open_rows] - 2 * (self.memory[open_rows] @ g) + gg, 0)
        j = int(np.argmin(d2))
        return int(open_rows[j]), d2[j]

    def reference_distances(self, g, gg):
        """Squared distances to every reference image (the sketch's estimates, exact for the
        RESCORE smallest), those exact ones' indices, and the smallest estimate left."""
        c = g - self.bound_mean
        estimate = c @ c + self.centred_norms - 2 * (self.sketch_projected @ (self.sketch @ c))
        d2 = np.maximum(estimate, 0)
        rescore = np.argpartition(d2, RESCORE - 1)[:RESCORE]
        floor = d2[rescore].max()
        d2[rescore] = np.maximum(self.image_norms[rescore] - 2 * (self.images[rescore] @ g) + gg, 0)
        return d2, rescore, floor

    def share(self, d2, s2):
        w = np.exp(-(d2 - d2.min()) / s2).astype(np.float32)
        return (w @ self.onehot) / w.sum()

    def neighbourhood(self, d2, rescore, floor):
        """The kernel-mass share among the OVERLAP_K nearest images, at the fitted width."""
        near = rescore[np.argpartition(d2[rescore], OVERLAP_K - 1)[:OVERLAP_K]]
        if not d2[near].max() < floor:  # an estimate may be nearer: select among all
            near = np.argpartition(d2, OVERLAP_K - 1)[:OVERLAP_K]
        nd2 = d2[near]
        w = np.exp(-(nd2 - nd2.min()) / self.share2)
        v = np.bincount(self.env_of[near], weights=w, minlength=ENVIRONMENTS)
        return v / v.sum()

    def assess(self, frame):
        """(verdict, P(known)) of one raw embedding."""
        g = self.features(frame)
        gg = g @ g
        decider, d2_near = self.nearest_memory(g, gg)
        p_known = float(np.exp(-d2_near / self.s2))
        if self.paper:
            v = np.exp(-np.maximum(self.prototype_norms - 2 * (self.prototypes @ g) + gg, 0))
        else:
            d2, rescore, floor = self.reference_distances(g, gg)
            v = self.share(d2, self.s2)
            membership = self.share(d2, self.share2)  # noqa: F841 (kenning's Distribute too)
            bc = self.stop_sqrt_v @ np.sqrt(self.neighbourhood(d2, rescore, floor)).astype(
                np.float32)
            best = int(np.argmax(bc))
            if min(1.0, float(bc[best])) > p_known:
                p_known, decider = min(1.0, float(bc[best])), int(self.stop_rows[best])
        # CA-zero's verdict (ContinueThreshold is the threshold at continue_weight 1).
        memory_competent = bool(self.memory_competent[decider])
        known = p_known >= KNOWN_THRESHOLD
        # CA-expert: each statement's best environment; the larger polarity wins, a tie
        # goes to not competent.
        p = (self.semantic * v[None, :]).max(1)
        p_competent = p[self.statement_competent].max(initial=0)
        p_incompetent = p[~self.statement_competent].max(initial=0)
        expert_competent = p_competent > p_incompetent
        expert_p = p_competent if expert_competent else p_incompetent
        applies = expert_p >= self.expert_threshold
        if known:  # reasoning/decision.cc
            competent = memory_competent
            if applies and expert_competent != memory_competent:
                if expert_p > p_known:
                    competent = expert_competent
                elif expert_p == p_known:
                    competent = False
        elif applies:
            competent = expert_competent
        else:
            return "unknown", p_known
        return ("competent" if competent else "incompetent"), p_known


def main():
    if ARGS.check:
        data = load_data(ARGS.check, ARGS.method)  # its own sizes
    else:
        data = make_data(np.random.default_rng(7), ARGS.memory, ARGS.statements)
    start = time.perf_counter()
    model = Model(data, ARGS.method)
    setup = time.perf_counter() - start
    frames = data["frames"]
    agreement = {}
    if ARGS.check:
        answers = np.load(os.path.join(ARGS.check, "answers_%s.npy" % ARGS.method))
        agreement = check(model, frames, answers, ARGS.tolerance)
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
            print("against kenning (assess_bench --dump): same verdict on %(same_verdict)d of "
                  "%(checked_frames)d frames, P(known) within %(p_known_tolerance)g on "
                  "%(p_known_within)d (largest difference %(max_p_known_diff).2g); kenning's "
                  "verdicts %(kenning_verdicts)s" % agreement)


if __name__ == "__main__":
    main()

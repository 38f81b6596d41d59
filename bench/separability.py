#!/usr/bin/python3
"""How far the embeddings themselves let CA-zero go on routes outside the references.

Two bounds that no choice of method constants can beat with these embeddings, computed on the
scene15 photos the way `kenning eval`'s class-split protocol draws them (8 of the 15 classes as
references, routes A B A B of 15 photos a leg through two of the other 7, a truthful human
answering every question; 10 splits of 20 routes):

1. The nearest-answer policy with its thresholds chosen on the very routes it is scored on (an
   oracle's choice, not an honest one): go on when the nearest competent answer lies within t_c
   and is nearer than the nearest not-competent one by a margin, stop likewise with t_n, else
   ask. Printed: the fewest frames asked with unsafe ≤ 0.5% and wrong ≤ 2% of the unasked frames.
2. Inside the references (every class a reference, routes through two of all 15): the same
   policy with the references' class structure first, as no method of kenning uses it yet: a
   frame whose class posterior (a kernel over its 20 nearest reference images) names one class
   with probability ≥ τ takes the answers given to frames named so, when they agree; else the
   nearest-answer rule. Its four constants are again chosen on the routes it is scored on.
3. Known/novel separation with the references of the known classes only (the issue's AUROC
   target): the AUROC of the k-th nearest reference distance, of the nearest class mean (cosine)
   and of the class-conditional Mahalanobis distance with a shared covariance in the leading
   principal components, all fitted on the references alone.
4. The calibration of P(known) there (the issue's ECE target): a memory holding the known
   classes' reference images tells a query no more than its distance to the nearest of them;
   the ECE (10 bins, per split, then averaged) of the best function of that distance, the
   frequency of known queries in 40 quantile bins of it fitted on the very queries scored.

Distances are squared Euclidean between L2-normalised embeddings, divided by the median squared
distance of a reference image to its nearest other.

  /usr/bin/python3 bench/separability.py [--train var/references/scene15_train_mobilenetv2.knref]
      [--test var/references/scene15_test_mobilenetv2.knref] [--half validation|report]
Reads kenning reference files (`kenning references build`); needs numpy.
"""

import argparse
import json
import os
import struct

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def load(path):
    """{environment: (n × dim float32, paths)}, rows in file-name order as kenning eval sorts."""
    raw = open(path, "rb").read()
    n = struct.unpack("<Q", raw[8:16])[0]
    header = json.loads(raw[16:16 + n])
    at, dim, out = 16 + n, header["dim"], {}
    for e in header["environments"]:
        rows = e["rows"]
        m = np.frombuffer(raw, dtype=np.float32, count=rows * dim, offset=at).reshape(rows, dim)
        at += rows * dim * 4
        order = np.argsort([os.path.basename(p) for p in e["image_paths"]], kind="stable")
        out[e["name"]] = m[order]
    return out


def normalised(m):
    return m / np.linalg.norm(m, axis=1, keepdims=True)


def squared(a, b):
    return np.maximum(0, (a * a).sum(1)[:, None] + (b * b).sum(1)[None, :] - 2 * a @ b.T)


def auroc(score, positive):
    order = np.argsort(score, kind="stable")
    rank = np.empty(len(score))
    rank[order] = np.arange(len(score))
    p = positive.sum()
    return (rank[positive].sum() - p * (p - 1) / 2) / (p * (~positive).sum())


def routes_of(test_y, classes, rng, count=20, per_leg=15):
    routes = []
    for _ in range(count):
        a, b = rng.choice(classes, 2, replace=False)
        pa = rng.permutation(np.where(test_y == a)[0])[:2 * per_leg]
        pb = rng.permutation(np.where(test_y == b)[0])[:2 * per_leg]
        routes.append([(i, True) for i in pa[:per_leg]] + [(i, False) for i in pb[:per_leg]] +
                      [(i, True) for i in pa[per_leg:]] + [(i, False) for i in pb[per_leg:]])
    return routes


def drive(d, routes, t_c, t_n, margin, named=None, tau=2.0):
    asked = wrong = unsafe = frames = 0
    for route in routes:
        memory, labels = [], []
        for q, competent in route:
            frames += 1
            action = "ask"
            votes = []
            if named is not None and named[1][q] >= tau:
                votes = [l for m, l in zip(memory, labels)
                         if named[0][m] == named[0][q] and named[1][m] >= tau]
            if votes and all(v == votes[0] for v in votes):
                action = "continue" if votes[0] else "stop"
            elif memory:
                dm, lab = d[q, memory], np.array(labels)
                dc = dm[lab].min() if lab.any() else np.inf
                dn = dm[~lab].min() if (~lab).any() else np.inf
                if dc < t_c and dc + margin < dn:
                    action = "continue"
                elif dn < t_n and dn + margin < dc:
                    action = "stop"
            if action == "ask":
                asked += 1
                memory.append(q)
                labels.append(competent)
            else:
                wrong += (action == "continue") != competent
                unsafe += action == "continue" and not competent
    unasked = max(frames - asked, 1)
    return asked / frames, wrong / unasked, unsafe / unasked


def class_posterior(d_qr, tr_y, classes, k=20, width=0.5):
    """(most probable class, its probability) of each query from its k nearest references."""
    idx = np.argsort(d_qr, 1)[:, :k]
    dd = np.take_along_axis(d_qr, idx, 1)
    w = np.exp(-(dd - dd[:, :1]) / width)
    p = np.zeros((len(d_qr), classes))
    for j in range(k):
        np.add.at(p, (np.arange(len(d_qr)), tr_y[idx[:, j]]), w[:, j])
    p /= p.sum(1, keepdims=True)
    return p.argmax(1), p.max(1)


def ece(p, y, bins=10):
    b = np.minimum((p * bins).astype(int), bins - 1)
    return sum(abs(p[b == k].mean() - y[b == k].mean()) * (b == k).sum() / len(p)
               for k in range(bins) if (b == k).any())


def best_under(results):
    """The fewest asks among (rates, constants...) with unsafe ≤ 0.5% and wrong ≤ 2%."""
    ok = [r for r in results if r[0][1] <= 0.02 and r[0][2] <= 0.005]
    return min(ok, key=lambda r: r[0][0]) if ok else None


def rates(best, *names):
    """best_under's choice as {asked, wrong, unsafe, and its constants by name}; None when none."""
    if not best:
        return None
    out = {"asked": round(best[0][0], 4), "wrong": round(best[0][1], 4), "unsafe": round(best[0][2], 4)}
    out.update(zip(names, best[1:]))
    return out


def prepare(train, test, half):
    """Rows and labels of the references (train) and of one half of the queries (test), both
    {environment: rows in file-name order}, L2-normalised; and the queries' squared distances
    to each other in units of the median squared distance of a reference to its nearest other."""
    classes = sorted(train)
    first = 0 if half == "validation" else 1
    tr = normalised(np.concatenate([train[c] for c in classes]))
    tr_y = np.concatenate([[i] * len(train[c]) for i, c in enumerate(classes)])
    te = normalised(np.concatenate([test[c][first::2] for c in classes]))
    te_y = np.concatenate([[i] * len(test[c][first::2]) for i, c in enumerate(classes)])
    d_rr = squared(tr, tr)
    np.fill_diagonal(d_rr, np.inf)
    scale = np.median(d_rr.min(1))
    return tr, tr_y, te, te_y, squared(te, te) / scale, scale


def draw_splits(te_y, classes, rng, count):
    """`count` splits: 8 reference classes and 20 routes through two of the others."""
    splits = []
    for _ in range(count):
        perm = rng.permutation(classes)
        splits.append((perm[:8], routes_of(te_y, perm[8:], rng)))
    return splits


def nearest_answer_bound(d_qq, splits):
    """Bound 1: the nearest-answer policy's fewest asks, its thresholds chosen on the routes."""
    best = best_under([(np.mean([drive(d_qq, routes, t_c, t_n, margin) for _, routes in splits], 0),
                        t_c, t_n, margin)
                       for t_c in np.arange(0.5, 3.01, 0.125) for t_n in np.arange(0.5, 4.01, 0.25)
                       for margin in (0.0, 0.25, 0.5, 0.75, 1.0)])
    return rates(best, "t_c", "t_n", "margin")


def known_novel(tr, tr_y, te, te_y, splits):
    """Bound 3's AUROCs per split ({detector: [one per split]}) and, per split, each query's
    squared distance to the nearest known reference with whether it is known (bound 4)."""
    scores, nearest = {}, []
    for known, _ in splits:
        refs = tr[np.isin(tr_y, known)]
        refs_y = tr_y[np.isin(tr_y, known)]
        is_known = np.isin(te_y, known)
        d = np.sort(squared(te, refs), 1)
        nearest.append((d[:, 0], is_known))
        for k in (1, 5, 20):
            scores.setdefault("knn%d" % k, []).append(auroc(-d[:, k - 1], is_known))
        means = normalised(np.stack([refs[refs_y == c].mean(0) for c in known]))
        scores.setdefault("class_mean", []).append(auroc((te @ means.T).max(1), is_known))
        mu = refs.mean(0)
        basis = np.linalg.svd(refs - mu, full_matrices=False)[2][:64]
        pr, pq = (refs - mu) @ basis.T, (te - mu) @ basis.T
        centres = np.stack([pr[refs_y == c].mean(0) for c in known])
        resid = np.concatenate([pr[refs_y == c] - centres[i] for i, c in enumerate(known)])
        inv = np.linalg.inv(resid.T @ resid / len(resid) + 1e-3 * np.eye(64))
        maha = np.stack([np.einsum("ij,jk,ik->i", pq - m, inv, pq - m) for m in centres], 1)
        scores.setdefault("mahalanobis64", []).append(auroc(-maha.min(1), is_known))
    return scores, nearest


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--train", default=os.path.join(ROOT, "var/references/scene15_train_mobilenetv2.knref"))
    p.add_argument("--test", default=os.path.join(ROOT, "var/references/scene15_test_mobilenetv2.knref"))
    p.add_argument("--half", choices=["validation", "report"], default="validation")
    p.add_argument("--splits", type=int, default=10)
    p.add_argument("--seed", type=int, default=101)
    a = p.parse_args()
    train, test = load(a.train), load(a.test)
    classes = len(train)
    tr, tr_y, te, te_y, d_qq, scale = prepare(train, test, a.half)
    rng = np.random.default_rng(a.seed)
    splits = draw_splits(te_y, classes, rng, a.splits)
    out = {"half": a.half, "splits": a.splits}
    bound = nearest_answer_bound(d_qq, splits)
    if bound:
        out["nearest_answer_bound"] = bound
    # Inside: routes through any two classes, every class a reference.
    named = class_posterior(squared(te, tr) / scale, tr_y, classes)
    inside = [routes_of(te_y, np.arange(classes), rng) for _ in range(a.splits)]
    best = best_under([(np.mean([drive(d_qq, routes, t_c, t_n, 0.0, named, tau) for routes in inside], 0),
                        tau, t_c, t_n)
                       for tau in (0.7, 0.8, 0.9, 0.95, 0.98) for t_c in (0.5, 1.0, 1.5)
                       for t_n in (1.0, 2.0, 3.0)])
    if best:
        out["inside_class_answers_bound"] = rates(best, "tau", "t_c", "t_n")
    scores, nearest = known_novel(tr, tr_y, te, te_y, splits)
    out["known_novel_auroc_known_refs"] = {k: [round(float(np.mean(v)), 3), round(float(np.std(v)), 3)]
                                           for k, v in scores.items()}
    # The best function of the nearest known reference's distance, in-sample.
    x = np.concatenate([n for n, _ in nearest])
    y = np.concatenate([k for _, k in nearest]).astype(float)
    edges = np.quantile(x, np.linspace(0, 1, 41))[1:-1]
    freq = np.array([y[np.searchsorted(edges, x) == b].mean() for b in range(40)])
    out["ece_bound_nearest_distance"] = round(float(np.mean(
        [ece(freq[np.searchsorted(edges, n)], k.astype(float)) for n, k in nearest])), 4)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()

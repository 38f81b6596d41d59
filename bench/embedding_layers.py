#!/usr/bin/python3
"""What MobileNetV2's earlier layers add to the embedding, measured by bench/separability.py's bounds.

The embedding kenning uses is the 1280-d penultimate layer. Scene layout and texture live in
earlier blocks too; this script pools (global average) the outputs of the last block of the
64-, 96- and 160-channel stages, dequantised with their zero points, and appends each,
L2-normalised and weighted, to the L2-normalised penultimate embedding. For each composition it
prints, on the validation half with separability.py's splits and routes: the nearest-answer bound
on photo routes outside the references (the fewest frames asked with unsafe ≤ 0.5% and wrong
≤ 2%, thresholds chosen on the scored routes from the same grid), the known/novel AUROC of the nearest reference and
of the nearest class mean with references of the known classes only, and 1-NN accuracy.

Every image is run through OpenCV DNN once (about 4,500 images, 4 minutes on one core here) with
embed_vs_opencv.py's preprocessing (vision/models/mobilenetv2.json); the pooled features are kept
in --cache. The bounds take about 2 minutes a composition.

  /usr/bin/python3 bench/embedding_layers.py [--cache var/cache/embedding_layers.npz]
Needs python3-opencv, python3-onnx and the shared data ($KENNING_SHARED, else ../shared).
"""

import argparse
import json
import os

import cv2
import numpy as np
import onnx
from onnx import numpy_helper

from embed_vs_opencv import ROOT, Embedder, shared_dir
from separability import draw_splits, known_novel, nearest_answer_bound, normalised, prepare, squared

# The QLinearAdd closing each stage, its output tensor's zero point read from the graph.
STAGES = {"64": "Add_55_quant", "96": "Add_72_quant", "160": "Add_89_quant"}
COMPOSITIONS = [[], [("64", 0.5)], [("96", 0.5)], [("160", 0.5)], [("64", 0.5), ("96", 0.5)],
                [("64", 1.0)], [("96", 1.0)]]


def zero_points(model):
    graph = onnx.load(model).graph
    init = {i.name: numpy_helper.to_array(i) for i in graph.initializer}
    out = {}
    for node in graph.node:
        if node.name in STAGES.values():
            out[node.name] = int(init[node.input[-1]])  # C_zero_point, uint8
    return out


def extract(embedder, zps):
    net = embedder.net()
    layers = [embedder.config["embedding_layer"]] + ["onnx_node!" + n for n in STAGES.values()]
    q = embedder.config["dequantize"]
    data = {}
    for split in ("train", "test"):
        root = os.path.join(shared_dir(), "datasets/scene15", split)
        rows = {n: [] for n in ["base"] + list(STAGES)}
        labels = []
        for env in sorted(os.listdir(root)):
            for f in sorted(os.listdir(os.path.join(root, env))):
                net.setInput(embedder.blob(cv2.imread(os.path.join(root, env, f), cv2.IMREAD_COLOR)))
                outs = net.forward(layers)
                rows["base"].append((outs[0].ravel().astype(np.float64) + q["offset"]) * q["scale"])
                for (name, node), v in zip(STAGES.items(), outs[1:]):
                    # OpenCV holds uint8 tensors as int8, value − 128.
                    v = v.astype(np.float64) - (zps[node] - 128)
                    rows[name].append(v.reshape(v.shape[1], -1).mean(1))
                labels.append(env)
        for name, r in rows.items():
            data["%s_%s" % (split, name)] = np.stack(r).astype(np.float32)
        data[split + "_y"] = np.array(labels)
    return data


def measure(data, composition, seed=101, splits=10):
    def features(split):
        parts = [normalised(data[split + "_base"])]
        parts += [w * normalised(data["%s_%s" % (split, n)]) for n, w in composition]
        rows, labels = np.concatenate(parts, 1), data[split + "_y"]
        return {c: rows[labels == c] for c in sorted(set(labels))}

    train = features("train")
    tr, tr_y, te, te_y, d_qq, _ = prepare(train, features("test"), "validation")
    drawn = draw_splits(te_y, len(train), np.random.default_rng(seed), splits)
    bound = nearest_answer_bound(d_qq, drawn)
    scores, _ = known_novel(tr, tr_y, te, te_y, drawn)
    return {"layers": "+".join(["1280"] + ["%s×%g" % (n, w) for n, w in composition]),
            "dim": int(tr.shape[1]),
            "bound_asked": bound["asked"] if bound else None,
            "auroc_nearest_reference": round(float(np.mean(scores["knn1"])), 3),
            "auroc_class_mean": round(float(np.mean(scores["class_mean"])), 3),
            "nn1_accuracy": round(float((tr_y[squared(te, tr).argmin(1)] == te_y).mean()), 3)}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--cache", default=os.path.join(ROOT, "var/cache/embedding_layers.npz"))
    a = p.parse_args()
    config = json.load(open(os.path.join(ROOT, "vision/models/mobilenetv2.json")))
    embedder = Embedder(config)
    if os.path.exists(a.cache):
        data = dict(np.load(a.cache))
    else:
        cv2.setNumThreads(1)
        data = extract(embedder, zero_points(embedder.model))
        os.makedirs(os.path.dirname(a.cache), exist_ok=True)
        np.savez(a.cache, **data)
    for composition in COMPOSITIONS:
        print(json.dumps(measure(data, composition), ensure_ascii=False), flush=True)


if __name__ == "__main__":
    main()

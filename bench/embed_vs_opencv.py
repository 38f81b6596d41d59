#!/usr/bin/python3
"""MobileNetV2 embedding throughput through OpenCV DNN called directly from Python.

The baseline for bench/embed_bench's Embed/mobilenetv2: the same 60 scene15
train images (the first 4 of each environment, sorted), decoded once before
timing; each timed call resizes (shorter side, then centre crop), converts to
RGB, normalises with the model's mean and std, runs the net to the embedding
layer and dequantises the int8 output, as vision/onnx_embedder.cc does
with vision/models/mobilenetv2.json. With 2 threads each thread has its
own net (as kenning's pool gives each concurrent caller); OpenCV's own thread
pool is left at its default on both sides. Prints images/s as JSON.

  /usr/bin/python3 bench/embed_vs_opencv.py [--seconds 3] [--threads 1 2]
Needs python3-opencv and the shared data ($KENNING_SHARED, else ../shared).
"""

import argparse
import json
import os
import threading
import time

import cv2
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PER_ENVIRONMENT = 4


def shared_dir():
    return os.environ.get("KENNING_SHARED") or os.path.join(os.path.dirname(ROOT), "shared")


def load_images(train):
    images = []
    for env in sorted(os.listdir(train)):
        files = sorted(os.listdir(os.path.join(train, env)))[:PER_ENVIRONMENT]
        images += [cv2.imread(os.path.join(train, env, f), cv2.IMREAD_COLOR) for f in files]
    return images


class Embedder:
    def __init__(self, config):
        self.config = config
        self.model = os.path.join(shared_dir(), config["model"])

    def net(self):
        return cv2.dnn.readNetFromONNX(self.model)

    def embed(self, net, bgr):
        c = self.config
        w, h = c["input_width"], c["input_height"]
        factor = max(w / bgr.shape[1], h / bgr.shape[0])
        rw = max(w, round(bgr.shape[1] * factor))
        rh = max(h, round(bgr.shape[0] * factor))
        interpolation = cv2.INTER_AREA if factor < 1 else cv2.INTER_LINEAR
        resized = cv2.resize(bgr, (rw, rh), interpolation=interpolation)
        x0, y0 = (rw - w) // 2, (rh - h) // 2
        crop = resized[y0:y0 + h, x0:x0 + w]
        rgb = cv2.cvtColor(crop, cv2.COLOR_BGR2RGB) if c["channel_order"] == "RGB" else crop
        f = (rgb.astype(np.float32) * c["scale"] - c["mean"]) / c["std"]
        net.setInput(cv2.dnn.blobFromImage(f.astype(np.float32)))
        out = net.forward(c["embedding_layer"]).ravel()
        q = c.get("dequantize")
        if q and out.dtype == np.int8:
            return ((out.astype(np.float64) + q["offset"]) * q["scale"]).astype(np.float32)
        return out.astype(np.float32)


def throughput(embedder, images, threads, seconds):
    """Images/s of `threads` threads, each with its own net, embedding in turn."""
    nets = [embedder.net() for _ in range(threads)]
    for net in nets:
        embedder.embed(net, images[0])  # the first forward allocates
    counts = [0] * threads
    stop = time.perf_counter() + seconds

    def work(t):
        i = t
        while time.perf_counter() < stop:
            embedder.embed(nets[t], images[i % len(images)])
            i += threads
            counts[t] += 1

    start = time.perf_counter()
    workers = [threading.Thread(target=work, args=(t,)) for t in range(threads)]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    return sum(counts) / (time.perf_counter() - start)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--seconds", type=float, default=3)
    p.add_argument("--threads", type=int, nargs="*", default=[1, 2])
    a = p.parse_args()
    with open(os.path.join(ROOT, "vision", "models", "mobilenetv2.json")) as f:
        embedder = Embedder(json.load(f))
    images = load_images(os.path.join(shared_dir(), "datasets", "scene15", "train"))
    result = {"opencv": cv2.__version__, "images": len(images), "opencv_threads":
              cv2.getNumThreads(), "images_per_s": {}}
    for t in a.threads:
        result["images_per_s"][str(t)] = throughput(embedder, images, t, a.seconds)
    print(json.dumps(result))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""MobileNetV2 embedding throughput through OpenCV DNN called directly from Python.

The baseline for bench/embed_bench's Embed/mobilenetv2, with the same thread
settings: OpenCV's own thread pool off (cv2.setNumThreads(1), as
vision/onnx_embedder.cc sets it) and the concurrency from the callers, --threads
Python threads each with its own net (as kenning's pool gives each concurrent
caller its own). OpenCV's binding releases the GIL inside every call, so the
threads' forward passes run side by side; the output's forward_parallelism,
the threads' summed time inside net.forward over the wall time, shows it
(near 2 for 2 threads; a held GIL would keep it at 1 or below). The same 60
scene15 train images (the first 4 of each environment, sorted), decoded once
before timing; each timed call resizes (shorter side, then centre crop),
converts to RGB, normalises with the model's mean and std in float32, runs the
net to the embedding layer and dequantises the int8 output, as
vision/onnx_embedder.cc does with vision/models/mobilenetv2.json. Prints
images/s as JSON.

  /usr/bin/python3 bench/embed_vs_opencv.py [--seconds 3] [--threads 1 2]
Needs python3-opencv and the shared data ($KENNING_SHARED, else ../shared).
"""

import argparse
import json
import math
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
        self.mean = np.array(config["mean"], dtype=np.float32)
        self.std = np.array(config["std"], dtype=np.float32)
        self.busy = {}  # thread ident: seconds inside net.forward

    def net(self):
        return cv2.dnn.readNetFromONNX(self.model)

    def blob(self, bgr):
        """The network input of one BGR image, as vision/onnx_embedder.cc prepares it."""
        c = self.config
        w, h = c["input_width"], c["input_height"]
        factor = max(w / bgr.shape[1], h / bgr.shape[0])
        rw = max(w, math.floor(bgr.shape[1] * factor + 0.5))  # std::lround
        rh = max(h, math.floor(bgr.shape[0] * factor + 0.5))
        interpolation = cv2.INTER_AREA if factor < 1 else cv2.INTER_LINEAR
        resized = cv2.resize(bgr, (rw, rh), interpolation=interpolation)
        x0, y0 = (rw - w) // 2, (rh - h) // 2
        crop = resized[y0:y0 + h, x0:x0 + w]
        rgb = cv2.cvtColor(crop, cv2.COLOR_BGR2RGB) if c["channel_order"] == "RGB" else crop
        f = (rgb.astype(np.float32) * np.float32(c["scale"]) - self.mean) / self.std
        return cv2.dnn.blobFromImage(f)

    def embed(self, net, bgr):
        c = self.config
        net.setInput(self.blob(bgr))
        start = time.perf_counter()
        out = net.forward(c["embedding_layer"]).ravel()
        self.busy[threading.get_ident()] = (self.busy.get(threading.get_ident(), 0)
                                            + time.perf_counter() - start)
        q = c.get("dequantize")
        if q and out.dtype == np.int8:
            return ((out.astype(np.float64) + q["offset"]) * q["scale"]).astype(np.float32)
        return out.astype(np.float32)


def throughput(embedder, images, threads, seconds):
    """Images/s of `threads` threads, each with its own net, embedding in turn, and the
    threads' summed seconds inside net.forward over the wall time (near `threads` when the
    forward passes run side by side, near 1 when they wait for each other)."""
    nets = [embedder.net() for _ in range(threads)]
    for net in nets:
        embedder.embed(net, images[0])  # the first forward allocates
    embedder.busy.clear()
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
    wall = time.perf_counter() - start
    return sum(counts) / wall, sum(embedder.busy.values()) / wall


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--seconds", type=float, default=3)
    p.add_argument("--threads", type=int, nargs="*", default=[1, 2])
    a = p.parse_args()
    cv2.setNumThreads(1)  # as OnnxEmbedder: one pass on its caller's thread
    with open(os.path.join(ROOT, "vision", "models", "mobilenetv2.json")) as f:
        embedder = Embedder(json.load(f))
    images = load_images(os.path.join(shared_dir(), "datasets", "scene15", "train"))
    result = {"opencv": cv2.__version__, "images": len(images), "opencv_threads":
              cv2.getNumThreads(), "images_per_s": {}, "forward_parallelism": {}}
    for t in a.threads:
        rate, parallel = throughput(embedder, images, t, a.seconds)
        result["images_per_s"][str(t)] = rate
        result["forward_parallelism"][str(t)] = parallel
    print(json.dumps(result))


if __name__ == "__main__":
    main()

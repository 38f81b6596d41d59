"""Reads a kenning reference file (.knref) with numpy, for the benchmarks' comparisons."""

import json
import struct

import numpy as np


def read_knref_environments(path):
    """(embeddings as float32 rows, one environment name a row, the embedder's version)."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"KNREFS\x00\x01":
        raise SystemExit(f"{path}: not a kenning reference file")
    (length,) = struct.unpack("<Q", data[8:16])
    header = json.loads(data[16:16 + length])
    rows = sum(e["rows"] for e in header["environments"])
    x = np.frombuffer(data, dtype="<f4", count=rows * header["dim"], offset=16 + length)
    names = [e["name"] for e in header["environments"] for _ in range(e["rows"])]
    return x.reshape(rows, header["dim"]).copy(), names, header["embedder"]["version"]


def read_knref(path):
    """(embeddings as float32 rows, the embedder's version)."""
    x, _, version = read_knref_environments(path)
    return x, version

"""Reads a TensorFlow.js graph model (model.json and its weight shards) into plain Python.

The json holds the graph (nodes with op, inputs and attributes) and a weights manifest; the
shards hold every Const tensor back to back in manifest order, optionally quantised (float16,
or uint8/uint16 with a scale and a minimum). Everything here is standard-library + numpy so
the converter runs on Debian's python3-numpy alone.
"""
import base64
import json
import os

import numpy as np

_DTYPES = {"float32": np.float32, "int32": np.int32, "bool": np.bool_, "int64": np.int64}


class GraphError(Exception):
    pass


class Node:
    def __init__(self, raw):
        self.name = raw["name"]
        self.op = raw["op"]
        # "^name" marks a control dependency, which carries no data.
        self.inputs = [i.split(":")[0] for i in raw.get("input", []) if not i.startswith("^")]
        self.attr = raw.get("attr", {})

    def ints(self, key, default=None):
        a = self.attr.get(key)
        if a is None:
            return default
        return [int(v) for v in a["list"].get("i", [])]

    def string(self, key, default=None):
        a = self.attr.get(key)
        if a is None:
            return default
        return base64.b64decode(a["s"]).decode()

    def strings(self, key):
        a = self.attr.get(key)
        if a is None:
            return []
        return [base64.b64decode(s).decode() for s in a["list"].get("s", [])]

    def boolean(self, key, default=False):
        a = self.attr.get(key)
        return default if a is None else bool(a.get("b", False))

    def number(self, key, default=None):
        a = self.attr.get(key)
        if a is None:
            return default
        if "f" in a:
            return float(a["f"])
        if "i" in a:
            return int(a["i"])
        return default


class Graph:
    """The nodes by name, the constants decoded, the signature's inputs and outputs."""

    def __init__(self, json_path):
        self.path = json_path
        try:
            with open(json_path) as f:
                model = json.load(f)
        except (OSError, ValueError) as e:
            raise GraphError(f"{json_path}: cannot read the model json: {e}")
        if model.get("format") != "graph-model":
            raise GraphError(f"{json_path}: not a TF.js graph model (format {model.get('format')!r})")
        self.nodes = {}
        self.order = []
        for raw in model["modelTopology"]["node"]:
            n = Node(raw)
            self.nodes[n.name] = n
            self.order.append(n.name)
        self.consts = self._read_weights(os.path.dirname(json_path), model["weightsManifest"])
        sig = model.get("signature", {})
        self.inputs = {v["name"].split(":")[0]: _shape(v) for v in sig.get("inputs", {}).values()}
        self.outputs = [v["name"].split(":")[0] for v in sig.get("outputs", {}).values()]

    def _read_weights(self, folder, manifest):
        consts = {}
        for group in manifest:
            blob = b"".join(_read(os.path.join(folder, p)) for p in group["paths"])
            offset = 0
            for w in group["weights"]:
                shape = [int(d) for d in w["shape"]]
                count = int(np.prod(shape)) if shape else 1
                q = w.get("quantization")
                if q is None:
                    dt = np.dtype(_DTYPES[w["dtype"]])
                    size = count * dt.itemsize
                    value = np.frombuffer(blob, dt, count, offset).copy()
                elif q["dtype"] == "float16":
                    size = count * 2
                    value = np.frombuffer(blob, np.float16, count, offset).astype(np.float32)
                elif q["dtype"] in ("uint8", "uint16"):
                    dt = np.dtype(q["dtype"])
                    size = count * dt.itemsize
                    raw = np.frombuffer(blob, dt, count, offset).astype(np.float32)
                    value = (raw * np.float32(q["scale"]) + np.float32(q["min"])).astype(_DTYPES[w["dtype"]])
                else:
                    raise GraphError(f"{w['name']}: unsupported quantisation {q['dtype']}")
                if offset + size > len(blob):
                    raise GraphError(f"{w['name']}: the weight shards end before this tensor")
                offset += size
                consts[w["name"]] = value.reshape(shape)
        return consts

    def cut_input(self, name, shape):
        """Makes an inner node the graph's input (its producers, such as an integer input's cast
        and an image resize the caller does itself, are left out)."""
        self.node(name)
        self.nodes[name] = Node({"name": name, "op": "Placeholder", "input": []})
        self.inputs = {name: list(shape)}

    def node(self, name):
        if name not in self.nodes:
            raise GraphError(f"{self.path}: no node named {name!r}")
        return self.nodes[name]

    def needed(self, outputs):
        """The nodes the outputs depend on, in an order where inputs come first."""
        seen, order = set(), []
        stack = [(o, False) for o in reversed(outputs)]
        while stack:
            name, expanded = stack.pop()
            if expanded:
                order.append(name)
                continue
            if name in seen:
                continue
            seen.add(name)
            stack.append((name, True))
            for i in reversed(self.node(name).inputs):
                if i not in seen:
                    stack.append((i, False))
        return order


def _shape(sig):
    return [int(d["size"]) for d in sig.get("tensorShape", {}).get("dim", [])]


def _read(path):
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError as e:
        raise GraphError(f"{path}: cannot read the weight shard: {e}")


def same_pads(size, kernel, stride, dilation=1):
    """TensorFlow's SAME padding along one axis: (before, after, output size)."""
    eff = (kernel - 1) * dilation + 1
    out = -(-size // stride)
    total = max((out - 1) * stride + eff - size, 0)
    return total // 2, total - total // 2, out

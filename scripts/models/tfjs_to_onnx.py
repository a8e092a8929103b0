#!/usr/bin/python3
"""Converts a TF.js graph model to an ONNX file that OpenCV 4.6's DNN module loads.

  tfjs_to_onnx.py MODEL.json OUT.onnx --input-size H W [--output NODE ...] [--check OUT.check]
                 [--input NODE] [--input-range R]

The graph is cut at the given output nodes (default: the model's own outputs), converted from
TensorFlow's NHWC layout to ONNX's NCHW, with TensorFlow's SAME padding written out as
explicit pads for the fixed input size (so no runtime ever has to guess which side takes the
odd pixel). Opset 10, because OpenCV 4.6 reads Clip only in its old form (limits as
attributes). With --check, a reference input and the numpy reference's output for it are
written next to the model, for a test to compare what OpenCV computes from the ONNX file.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tfjs_graph import Graph, GraphError, same_pads  # noqa: E402
import tfjs_numpy  # noqa: E402

try:
    import onnx
    from onnx import helper, numpy_helper, TensorProto
except ImportError:
    sys.exit("tfjs_to_onnx: error: python3-onnx is missing (Debian package python3-onnx)")

OPSET = 10


class Emitter:
    def __init__(self, graph, shapes):
        self.g = graph
        self.shapes = shapes  # NHWC shapes of every tensor, from the reference run
        self.nodes = []
        self.inits = []
        self.counter = 0

    def fresh(self, base):
        self.counter += 1
        return f"{base}__{self.counter}"

    def const(self, base, array):
        name = self.fresh(base)
        self.inits.append(numpy_helper.from_array(np.ascontiguousarray(array), name))
        return name

    def add(self, op, inputs, output, **attrs):
        self.nodes.append(helper.make_node(op, inputs, [output], name=output, **attrs))
        return output

    def rank(self, name):
        return len(self.shapes[name])

    def is_const(self, name):
        return self.g.node(name).op == "Const"

    def operand(self, name, other):
        """A constant operand of an elementwise op, moved to NCHW when it broadcasts on a 4-D tensor."""
        v = np.asarray(self.g.consts[name], dtype=np.float32)
        if self.rank(other) == 4 and v.ndim >= 1 and v.size > 1:
            c = v.reshape(-1).shape[0]
            if v.shape[-1] != c:
                raise GraphError(f"{name}: a constant of shape {list(v.shape)} on a 4-D tensor is not supported")
            v = v.reshape(1, c, 1, 1)
        elif v.ndim == 0:
            v = v.reshape(1)
        return self.const(name, v)

    # --- the ops -----------------------------------------------------------------------------
    def conv(self, n, x, out, depthwise):
        w = self.g.consts[n.inputs[1]]
        kh, kw = w.shape[0], w.shape[1]
        strides = n.ints("strides")[1:3]
        dil = n.ints("dilations", [1, 1, 1, 1])[1:3]
        _, h, wd, c = self.shapes[n.inputs[0]]
        if n.string("padding") == "SAME":
            t, b, _ = same_pads(h, kh, strides[0], dil[0])
            l, r, _ = same_pads(wd, kw, strides[1], dil[1])
        elif n.string("padding") == "VALID":
            t = b = l = r = 0
        else:
            raise GraphError(f"{n.name}: padding {n.string('padding')} is not supported")
        if depthwise:
            cin, mult = w.shape[2], w.shape[3]
            weights = w.reshape(kh, kw, cin * mult).transpose(2, 0, 1)[:, None]
            group = cin
        else:
            weights = w.transpose(3, 2, 0, 1)
            group = 1
        inputs = [x, self.const(n.inputs[1], weights.astype(np.float32))]
        fused = n.strings("fused_ops") if n.op.startswith(("_Fused", "Fused")) else []
        extra = list(n.inputs[2:])
        tail = []
        for f in fused:
            if f == "BiasAdd":
                bias = extra.pop(0)
                inputs.append(self.const(bias, np.asarray(self.g.consts[bias], np.float32).reshape(-1)))
            elif f in ("Relu", "Relu6"):
                tail.append(f)
            else:
                raise GraphError(f"{n.name}: fused op {f} is not supported")
        y = out if not tail else self.fresh(out)
        self.add("Conv", inputs, y, kernel_shape=[kh, kw], strides=strides, dilations=dil,
                 pads=[t, l, b, r], group=group)
        for k, f in enumerate(tail):
            dst = out if k == len(tail) - 1 else self.fresh(out)
            if f == "Relu":
                self.add("Relu", [y], dst)
            else:
                self.add("Clip", [y], dst, min=0.0, max=6.0)
            y = dst
        return out

    def resize_bilinear(self, n, x, out):
        """A x2 bilinear resize in opset 10's terms. With half-pixel centres (a feature pyramid's):
        nearest x2, a reflecting pad of 1 and a depthwise [1/4, 1/2, 1/4] x [1/4, 1/2, 1/4]
        convolution give TensorFlow's values exactly, its clamped borders included (output 2i
        is x[i-1] / 4 + 3 x[i] / 4, 2i + 1 is 3 x[i] / 4 + x[i+1] / 4)."""
        _, h, w, c = self.shapes[x]
        _, oh, ow, _ = self.shapes[out]
        if (oh, ow) != (2 * h, 2 * w) or n.boolean("align_corners"):
            raise GraphError(f"{n.name}: only a x2 ResizeBilinear without aligned corners is supported ({h}x{w} -> {oh}x{ow})")
        up = self.add("Resize", [x, self.const(n.name + "_scales", np.array([1, 1, 2, 2], np.float32))], self.fresh(out), mode="nearest")
        if n.boolean("half_pixel_centers"):
            pads, taps = [0, 0, 1, 1, 0, 0, 1, 1], [0.25, 0.5, 0.25]
        else:
            # TensorFlow's legacy coordinates (source = destination / 2): output k is the mean of
            # the nearest-upsampled k and k + 1, the last mirrored onto the one before it.
            pads, taps = [0, 0, 0, 0, 0, 0, 1, 1], [0.5, 0.5]
        padded = self.add("Pad", [up], self.fresh(out), mode="reflect", pads=pads)
        k = np.outer(taps, taps).astype(np.float32)
        weights = np.broadcast_to(k, (c, 1, len(taps), len(taps))).copy()
        return self.add("Conv", [padded, self.const(n.name + "_blur", weights)], out, kernel_shape=[len(taps), len(taps)], strides=[1, 1],
                        pads=[0, 0, 0, 0], group=c)

    def emit(self, n, out):
        op = n.op
        ins = n.inputs
        if op in ("Conv2D", "_FusedConv2D"):
            return self.conv(n, ins[0], out, depthwise=False)
        if op in ("DepthwiseConv2dNative", "FusedDepthwiseConv2dNative"):
            return self.conv(n, ins[0], out, depthwise=True)
        if op in ("Identity", "StopGradient"):
            return self.add("Identity", [ins[0]], out)
        if op in ("Add", "AddV2", "BiasAdd", "Sub", "Mul", "RealDiv"):
            onnx_op = {"Add": "Add", "AddV2": "Add", "BiasAdd": "Add", "Sub": "Sub", "Mul": "Mul", "RealDiv": "Div"}[op]
            a, b = ins
            if self.is_const(a) and self.is_const(b):
                raise GraphError(f"{n.name}: both operands constant (fold it first)")
            args = [self.operand(a, b) if self.is_const(a) else a, self.operand(b, a) if self.is_const(b) else b]
            return self.add(onnx_op, args, out)
        if op == "Relu":
            return self.add("Relu", [ins[0]], out)
        if op == "Relu6":
            return self.add("Clip", [ins[0]], out, min=0.0, max=6.0)
        if op == "Sigmoid":
            return self.add("Sigmoid", [ins[0]], out)
        if op == "ResizeBilinear":
            return self.resize_bilinear(n, ins[0], out)
        if op == "ConcatV2":
            axis = int(np.atleast_1d(self.g.consts[ins[-1]])[0]) % self.rank(ins[0])
            if self.rank(ins[0]) == 4:
                axis = (0, 2, 3, 1)[axis]  # NHWC -> NCHW
            return self.add("Concat", list(ins[:-1]), out, axis=axis)
        if op == "Mean":
            axes = sorted(int(i) for i in np.atleast_1d(self.g.consts[ins[1]]))
            if self.rank(ins[0]) == 4 and axes == [1, 2] and n.boolean("keep_dims"):
                return self.add("GlobalAveragePool", [ins[0]], out)
            raise GraphError(f"{n.name}: Mean over axes {axes} is not supported")
        raise GraphError(f"{n.name}: op {op} is not supported by the converter")


def convert(json_path, onnx_path, size, outputs, check_path=None, seed=7, input_node=None, input_range=1.0):
    g = Graph(json_path)
    if input_node:
        g.cut_input(input_node, [1, size[0], size[1], 3])
    if len(g.inputs) != 1:
        raise GraphError(f"{json_path}: the converter handles models with one input, this one has {len(g.inputs)}")
    (input_name, input_shape), = g.inputs.items()
    outputs = outputs or g.outputs
    for o in outputs:
        g.node(o)
    channels = input_shape[3] if len(input_shape) == 4 else 3
    h, w = size
    rng = np.random.default_rng(seed)
    # Whole pixel values over 255: the input an 8-bit image gives, so that a test can feed the
    # same input through an image and expect the same output.
    sample = (rng.integers(0, 256, size=(1, h, w, channels)).astype(np.float64) / 255.0 * input_range).astype(np.float32)
    values = {}
    results = tfjs_numpy.run(g, {input_name: sample}, outputs, values)
    shapes = {k: list(np.shape(v)) for k, v in values.items()}

    em = Emitter(g, shapes)
    for name in g.needed(outputs):
        n = g.node(name)
        if n.op in ("Const", "Placeholder"):
            continue
        em.emit(n, name)

    def nchw(shape):
        return [shape[0], shape[3], shape[1], shape[2]] if len(shape) == 4 else shape

    onnx_inputs = [helper.make_tensor_value_info(input_name, TensorProto.FLOAT, [1, channels, h, w])]
    onnx_outputs = [helper.make_tensor_value_info(o, TensorProto.FLOAT, nchw(shapes[o])) for o in outputs]
    graph = helper.make_graph(em.nodes, os.path.splitext(os.path.basename(onnx_path))[0], onnx_inputs,
                              onnx_outputs, em.inits)
    model = helper.make_model(graph, producer_name="mcpl tfjs_to_onnx",
                              opset_imports=[helper.make_opsetid("", OPSET)])
    model.ir_version = 6
    onnx.checker.check_model(model)
    tmp = onnx_path + ".part"
    onnx.save(model, tmp)
    os.replace(tmp, onnx_path)

    if check_path:
        # The check file: a text header line, then float32 input (NCHW) and each output (NCHW).
        with open(check_path + ".part", "wb") as f:
            dims = [[1, channels, h, w]] + [nchw(shapes[o]) for o in outputs]
            f.write((" ".join("x".join(str(d) for d in s) for s in dims) + "\n").encode())
            f.write(np.ascontiguousarray(sample.transpose(0, 3, 1, 2)).tobytes())
            for r in results:
                r = np.asarray(r, np.float32)
                f.write(np.ascontiguousarray(r.transpose(0, 3, 1, 2) if r.ndim == 4 else r).tobytes())
        os.replace(check_path + ".part", check_path)
    return {o: nchw(shapes[o]) for o in outputs}, len(em.nodes)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    ap.add_argument("model")
    ap.add_argument("out")
    ap.add_argument("--input-size", nargs=2, type=int, required=True, metavar=("H", "W"))
    ap.add_argument("--output", action="append", default=[], help="cut the graph at this node (repeatable)")
    ap.add_argument("--check", help="write a reference input and output here")
    ap.add_argument("--input", help="start the graph at this node instead of the model's input")
    ap.add_argument("--input-range", type=float, default=1.0, help="the reference input's pixels lie in [0, this]")
    args = ap.parse_args()
    try:
        shapes, count = convert(args.model, args.out, args.input_size, args.output, args.check, input_node=args.input,
                                input_range=args.input_range)
    except GraphError as e:
        sys.exit(f"tfjs_to_onnx: error: {e}")
    desc = ", ".join(f"{k} {'x'.join(map(str, v))}" for k, v in shapes.items())
    print(f"tfjs_to_onnx: {args.out}: {count} nodes; outputs {desc}")


if __name__ == "__main__":
    main()

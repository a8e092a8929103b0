"""Runs a TF.js graph with numpy, in TensorFlow's own layout (NHWC) and rules (SAME padding).

This is the converter's reference: an implementation of the ops written from TensorFlow's
definitions, independent of the ONNX emitter, so a test can compare what OpenCV computes
from the ONNX file with what the original graph computes.
"""
import numpy as np

from tfjs_graph import GraphError, same_pads


def _pad_same(x, kh, kw, sh, sw, dh=1, dw=1):
    t, b, _ = same_pads(x.shape[1], kh, sh, dh)
    l, r, _ = same_pads(x.shape[2], kw, sw, dw)
    return np.pad(x, ((0, 0), (t, b), (l, r), (0, 0)))


def _windows(x, kh, kw, sh, sw, dh, dw):
    """Yields (i, j, view) for each kernel tap: the input pixels that tap meets, strided."""
    n, h, w, c = x.shape
    oh = (h - ((kh - 1) * dh + 1)) // sh + 1
    ow = (w - ((kw - 1) * dw + 1)) // sw + 1
    for i in range(kh):
        for j in range(kw):
            yield i, j, x[:, i * dh: i * dh + (oh - 1) * sh + 1: sh, j * dw: j * dw + (ow - 1) * sw + 1: sw, :]


def conv2d(x, w, strides, padding, dilations):
    kh, kw = w.shape[0], w.shape[1]
    sh, sw = strides[1], strides[2]
    dh, dw = dilations[1], dilations[2]
    if padding == "SAME":
        x = _pad_same(x, kh, kw, sh, sw, dh, dw)
    out = None
    for i, j, v in _windows(x, kh, kw, sh, sw, dh, dw):
        term = np.tensordot(v, w[i, j], axes=([3], [0]))
        out = term if out is None else out + term
    return out


def depthwise(x, w, strides, padding, dilations):
    kh, kw, cin, mult = w.shape
    sh, sw = strides[1], strides[2]
    dh, dw = dilations[1], dilations[2]
    if padding == "SAME":
        x = _pad_same(x, kh, kw, sh, sw, dh, dw)
    out = None
    for i, j, v in _windows(x, kh, kw, sh, sw, dh, dw):
        term = v[..., :, None] * w[i, j][None, None, None]
        out = term if out is None else out + term
    return out.reshape(out.shape[0], out.shape[1], out.shape[2], cin * mult)


def resize_bilinear(x, size, align_corners, half_pixel_centers):
    """TensorFlow's ResizeBilinear on NHWC: source coordinates (d + 0.5) * in / out - 0.5 with
    half-pixel centres (clamped at 0), d * in / out otherwise; the last row and column repeat."""
    n, h, w, c = x.shape
    oh, ow = int(size[0]), int(size[1])

    def axis(out, inp):
        if align_corners and out > 1:
            src = np.arange(out) * (inp - 1) / (out - 1)
        elif half_pixel_centers:
            src = np.maximum((np.arange(out) + 0.5) * inp / out - 0.5, 0)
        else:
            src = np.arange(out) * inp / out
        i0 = np.minimum(np.floor(src).astype(int), inp - 1)
        i1 = np.minimum(i0 + 1, inp - 1)
        return i0, i1, (src - i0).astype(np.float32)

    y0, y1, fy = axis(oh, h)
    x0, x1, fx = axis(ow, w)
    top = x[:, y0] * (1 - fy)[None, :, None, None] + x[:, y1] * fy[None, :, None, None]
    return (top[:, :, x0] * (1 - fx)[None, None, :, None] + top[:, :, x1] * fx[None, None, :, None]).astype(np.float32)


def _fused(node, y, args):
    ops = node.strings("fused_ops")
    rest = list(args)
    for op in ops:
        if op == "BiasAdd":
            y = y + rest.pop(0)
        elif op == "Relu":
            y = np.maximum(y, 0)
        elif op == "Relu6":
            y = np.clip(y, 0, 6)
        elif op == "Prelu":
            a = rest.pop(0)
            y = np.where(y > 0, y, y * a)
        else:
            raise GraphError(f"{node.name}: fused op {op} is not supported")
    return y


def run(graph, feeds, outputs, values=None):
    """The outputs' values; `values`, when given, receives every tensor computed on the way."""
    values = {} if values is None else values
    values.update(feeds)
    for name in graph.needed(outputs):
        if name in values:
            continue
        n = graph.node(name)
        if n.op == "Const":
            values[name] = graph.consts[name]
            continue
        a = [values[i] for i in n.inputs]
        values[name] = _eval(n, a)
    return [values[o] for o in outputs]


def _eval(n, a):
    op = n.op
    if op == "Placeholder":
        raise GraphError(f"{n.name}: no value fed for the input")
    if op in ("Identity", "StopGradient"):
        return a[0]
    if op in ("Conv2D", "_FusedConv2D"):
        y = conv2d(a[0], a[1], n.ints("strides"), n.string("padding"), n.ints("dilations", [1, 1, 1, 1]))
        return _fused(n, y, a[2:]) if op == "_FusedConv2D" else y
    if op in ("DepthwiseConv2dNative", "FusedDepthwiseConv2dNative"):
        y = depthwise(a[0], a[1], n.ints("strides"), n.string("padding"), n.ints("dilations", [1, 1, 1, 1]))
        return _fused(n, y, a[2:]) if op == "FusedDepthwiseConv2dNative" else y
    if op in ("Add", "AddV2", "BiasAdd"):
        return a[0] + a[1]
    if op == "Sub":
        return a[0] - a[1]
    if op == "Mul":
        return a[0] * a[1]
    if op == "RealDiv":
        return a[0] / a[1]
    if op == "Relu":
        return np.maximum(a[0], 0)
    if op == "Relu6":
        return np.clip(a[0], 0, 6)
    if op == "Sigmoid":
        return 1 / (1 + np.exp(-a[0]))
    if op == "Mean":
        return np.mean(a[0], axis=tuple(int(i) for i in np.atleast_1d(a[1])), keepdims=n.boolean("keep_dims"))
    if op == "ResizeBilinear":
        return resize_bilinear(a[0], np.atleast_1d(a[1]), n.boolean("align_corners"), n.boolean("half_pixel_centers"))
    if op == "ConcatV2":
        return np.concatenate(a[:-1], axis=int(np.atleast_1d(a[-1])[0]))
    if op == "Cast":
        return a[0].astype(np.float32)
    raise GraphError(f"{n.name}: op {op} is not supported by the reference")

#!/usr/bin/python3
"""Writes the small ONNX files the backbone tests load (run once; the outputs are committed).

  map.onnx     a 3x3 convolution, stride 4, 3 -> 4 channels: a [1, 4, 8, 8] map for 32 x 32
  vector.onnx  global average pooling then flatten: a [1, 3] vector, not a feature map
"""
import os

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

here = os.path.dirname(os.path.abspath(__file__))
x = helper.make_tensor_value_info("image", TensorProto.FLOAT, [1, 3, 32, 32])

w = np.arange(4 * 3 * 3 * 3, dtype=np.float32).reshape(4, 3, 3, 3) / 100.0
b = np.array([0.5, -0.5, 0.0, 1.0], dtype=np.float32)
conv = helper.make_node("Conv", ["image", "w", "b"], ["map"], kernel_shape=[3, 3], strides=[4, 4], pads=[1, 1, 1, 1])
y = helper.make_tensor_value_info("map", TensorProto.FLOAT, [1, 4, 8, 8])
g = helper.make_graph([conv], "map", [x], [y], [numpy_helper.from_array(w, "w"), numpy_helper.from_array(b, "b")])
m = helper.make_model(g, opset_imports=[helper.make_opsetid("", 10)])
m.ir_version = 6
onnx.checker.check_model(m)
onnx.save(m, os.path.join(here, "map.onnx"))

pool = helper.make_node("GlobalAveragePool", ["image"], ["pooled"])
flat = helper.make_node("Flatten", ["pooled"], ["vector"], axis=1)
v = helper.make_tensor_value_info("vector", TensorProto.FLOAT, [1, 3])
g = helper.make_graph([pool, flat], "vector", [x], [v])
m = helper.make_model(g, opset_imports=[helper.make_opsetid("", 10)])
m.ir_version = 6
onnx.checker.check_model(m)
onnx.save(m, os.path.join(here, "vector.onnx"))

#pragma once
// The segmentation's pixels of one label in any window, in O(1): a lookup of four corners of
// its summed-area table (built on the host, LabelIntegral in raster_core.hpp; a memory of the
// unary unit on the FPGA). A kernel: C++14, no allocation, no loops.
#include <stdint.h>

#include "mcpl/raster/rasterizer.hpp"

namespace mcpl {
namespace raster {

// sat: (width + 1) x (height + 1), row-major; sat[v][u] counts the label's pixels in [0, u) x [0, v).
inline uint32_t window_count(const uint32_t sat[], int width, const Window& win) {
  if (win.width <= 0 || win.height <= 0) return 0;
  const long stride = static_cast<long>(width) + 1;
  const long x0 = win.x0, y0 = win.y0, x1 = win.x0 + win.width, y1 = win.y0 + win.height;
  return sat[y1 * stride + x1] - sat[y1 * stride + x0] - sat[y0 * stride + x1] + sat[y0 * stride + x0];
}

}  // namespace raster
}  // namespace mcpl

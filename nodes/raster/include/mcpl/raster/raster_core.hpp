#pragma once
// The raster core (the first paper's Section 4.2, Fig. 3): transform a part's mesh to a
// particle's pose, rasterise it into the raster-core memory — a W x W window of the image
// centred on the part's projection, W fixed at synthesize time — and compare every pixel with the
// observation as it is produced. Out come the counts the unary likelihood needs.
//
// "As it is produced" and still exact: a pixel that a nearer triangle later covers again first
// takes back what it had added. Each memory cell holds a depth and the flags of its current
// contribution; a generation stamp makes clearing the memory free between particles.
#include <cmath>
#include <cstdint>
#include <algorithm>
#include <array>
#include <span>
#include <vector>

#include "mcpl/raster/rasterizer.hpp"

namespace mcpl::raster {

// The observation as a raster core reads it (the frame's buffers, not copied).
template <class S>
struct ObservationView {
  int width = 0, height = 0;
  const S* depth = nullptr;              // metres, 0 = no reading; row-major
  const std::uint16_t* labels = nullptr; // segmentation: the part label seen at each pixel
};

struct RasterCounts {
  std::uint32_t rendered = 0;  // pixels of the part's silhouette inside the window
  std::uint32_t inliers = 0;   // ... whose observed depth is within the threshold of the rendered one
  std::uint32_t occluded = 0;  // ... where the observation is nearer by more than the threshold and
                               //     the segmentation gives the pixel to something else
  std::uint32_t missing = 0;   // ... with no observed depth
  std::uint32_t overlap = 0;   // ... that the segmentation gives to the part
  std::uint32_t overlap_inliers = 0;  // ... of those, inliers
  std::uint32_t overlap_missing = 0;  // ... of those, with no observed depth
  Window window;               // the window the core used (clipped to the image)
};

// The raster-core memory of one core: W x W cells.
template <class S>
struct RasterMemory {
  explicit RasterMemory(int w) : size(w), depth(static_cast<std::size_t>(w) * static_cast<std::size_t>(w)), flags(depth.size()),
                                 stamp(depth.size(), 0) {}
  int size;
  std::vector<S> depth;
  std::vector<std::uint8_t> flags;
  std::vector<std::uint32_t> stamp;
  std::uint32_t generation = 0;
};

namespace detail {
enum : std::uint8_t { kInlier = 1, kOccluded = 2, kMissing = 4, kOverlap = 8 };
inline void add(RasterCounts& c, std::uint8_t f, int sign) {
  const auto d = static_cast<std::uint32_t>(sign);
  if (f & kInlier) c.inliers += d;
  if (f & kOccluded) c.occluded += d;
  if (f & kMissing) c.missing += d;
  if (f & kOverlap) {
    c.overlap += d;
    if (f & kInlier) c.overlap_inliers += d;
    if (f & kMissing) c.overlap_missing += d;
  }
}
}  // namespace detail

// The window of size w centred on the projection of `centre` (camera frame), clipped to the
// image; empty when the centre is behind the camera.
template <class S>
Window centred_window(const Intrinsics<S>& k, int width, int height, const Vertex3<S>& centre, int w) {
  if (!(centre.z > S(0))) return Window{0, 0, 0, 0};
  const int cu = static_cast<int>(std::lround(static_cast<double>(k.fx * centre.x / centre.z + k.cx)));
  const int cv = static_cast<int>(std::lround(static_cast<double>(k.fy * centre.y / centre.z + k.cy)));
  int x0 = cu - w / 2, y0 = cv - w / 2, x1 = x0 + w, y1 = y0 + w;
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, width);
  y1 = std::min(y1, height);
  if (x1 <= x0 || y1 <= y0) return Window{0, 0, 0, 0};
  return Window{x0, y0, x1 - x0, y1 - y0};
}

// One particle through one raster core. vertices are in the part frame; (r, t) is the particle:
// camera_T_part as a row-major rotation and a translation. `centre` (part frame) is the point the
// window is centred on (the part's bounding-box centre). `label` is the part's segmentation label.
template <class S>
RasterCounts raster_core(const Intrinsics<S>& k, std::span<const Vertex3<S>> vertices, std::span<const std::array<std::uint32_t, 3>> triangles,
                         const S (&r)[3][3], const S (&t)[3], const Vertex3<S>& centre, const ObservationView<S>& obs,
                         std::uint16_t label, S threshold, S near, RasterMemory<S>& mem) {
  auto to_camera = [&](const Vertex3<S>& p) {
    return Vertex3<S>{r[0][0] * p.x + r[0][1] * p.y + r[0][2] * p.z + t[0], r[1][0] * p.x + r[1][1] * p.y + r[1][2] * p.z + t[1],
                      r[2][0] * p.x + r[2][1] * p.y + r[2][2] * p.z + t[2]};
  };
  RasterCounts c;
  c.window = centred_window(k, obs.width, obs.height, to_camera(centre), mem.size);
  if (c.window.width == 0) return c;
  if (++mem.generation == 0) {  // the stamp wrapped: clear once every 2^32 particles
    std::fill(mem.stamp.begin(), mem.stamp.end(), 0u);
    mem.generation = 1;
  }
  const std::uint32_t gen = mem.generation;
  const int w = mem.size;
  for (const auto& tri : triangles) {
    const Vertex3<S> v[3] = {to_camera(vertices[tri[0]]), to_camera(vertices[tri[1]]), to_camera(vertices[tri[2]])};
    rasterize_triangle(k, c.window, v, near, [&](int u, int vv, S z) {
      const std::size_t cell = static_cast<std::size_t>((vv - c.window.y0) * w + (u - c.window.x0));
      if (mem.stamp[cell] == gen) {
        if (!(z < mem.depth[cell])) return;  // behind what the cell already holds
        detail::add(c, mem.flags[cell], -1);
      } else {
        mem.stamp[cell] = gen;
        ++c.rendered;
      }
      const std::size_t px = static_cast<std::size_t>(vv) * static_cast<std::size_t>(obs.width) + static_cast<std::size_t>(u);
      const S zo = obs.depth[px];
      const bool own = obs.labels && obs.labels[px] == label;
      std::uint8_t f = own ? detail::kOverlap : 0;
      if (!(zo > S(0))) f |= detail::kMissing;
      else if (std::abs(static_cast<double>(z - zo)) <= static_cast<double>(threshold)) f |= detail::kInlier;
      else if (zo < z && !own) f |= detail::kOccluded;  // something else in front; the part's own pixels cannot hide it
      mem.depth[cell] = z;
      mem.flags[cell] = f;
      detail::add(c, f, +1);
    });
  }
  return c;
}

// Pixels of one label in any window, in O(1): a summed-area table of the segmentation.
class LabelIntegral {
 public:
  LabelIntegral(const std::uint16_t* labels, int width, int height, std::uint16_t label)
      : w_(width), h_(height), sum_(static_cast<std::size_t>(width + 1) * static_cast<std::size_t>(height + 1), 0) {
    for (int v = 0; v < height; ++v) {
      std::uint32_t row = 0;
      for (int u = 0; u < width; ++u) {
        row += labels[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u)] == label;
        at(u + 1, v + 1) = at(u + 1, v) + row;
      }
    }
  }
  std::uint32_t count(const Window& win) const {
    if (win.width <= 0 || win.height <= 0) return 0;
    const int x0 = win.x0, y0 = win.y0, x1 = win.x0 + win.width, y1 = win.y0 + win.height;
    return get(x1, y1) - get(x0, y1) - get(x1, y0) + get(x0, y0);
  }
  std::uint32_t total() const { return get(w_, h_); }

 private:
  std::uint32_t& at(int u, int v) { return sum_[static_cast<std::size_t>(v) * static_cast<std::size_t>(w_ + 1) + static_cast<std::size_t>(u)]; }
  std::uint32_t get(int u, int v) const {
    return sum_[static_cast<std::size_t>(v) * static_cast<std::size_t>(w_ + 1) + static_cast<std::size_t>(u)];
  }
  int w_, h_;
  std::vector<std::uint32_t> sum_;
};

}  // namespace mcpl::raster

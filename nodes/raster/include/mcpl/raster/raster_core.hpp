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
  // What the core did, for its cost model (raster::raster_work): the triangles it rasterised
  // (those that can cover a pixel of the window) and the fragments it shaded (overdraw included).
  std::uint32_t triangles = 0;
  std::uint32_t fragments = 0;
};

namespace detail {
// A mesh vertex at the particle's pose: its projection and the pixel columns and rows of the
// window it bounds (u0 = first_pixel(u), u1 = last_pixel(u), v0, v1 likewise), and behind = 1
// when it lies before the near plane (z < near; then the rest is meaningless).
template <class S>
struct PosedVertex {
  ScreenVertex<S> s;
  int u0, u1, v0, v1;
  std::uint32_t behind;
};
}  // namespace detail

// The raster-core memory of one core: W x W cells, and the core's scratch for the posed mesh
// (grown to the largest mesh the core has seen, then reused: no allocation per particle).
template <class S>
struct RasterMemory {
  explicit RasterMemory(int w) : size(w), depth(static_cast<std::size_t>(w) * static_cast<std::size_t>(w)), flags(depth.size()),
                                 stamp(depth.size(), 0) {}
  int size;
  std::vector<S> depth;
  std::vector<std::uint8_t> flags;
  std::vector<std::uint32_t> stamp;
  std::uint32_t generation = 0;
  // Scratch of one call, meaningless between calls: the posed mesh, and the triangles left to draw.
  std::vector<detail::PosedVertex<S>> posed;
  std::vector<Vertex3<S>> camera;
  std::vector<std::uint32_t> todo;
};

namespace detail {
// first = first_pixel(x, lo, hi), last = last_pixel(x, lo, hi), without a branch: x clamped to
// [lo - 1, hi + 1] (NaN to lo - 1) changes neither, and then fits an int.
template <class S>
inline void pixel_bounds(S x, int lo, int hi, int& first, int& last) {
  const S xc = std::min(static_cast<S>(hi + 1), std::max(static_cast<S>(lo - 1), x));
  const int i = static_cast<int>(xc);  // truncated towards zero
  const S fi = static_cast<S>(i);
  first = std::max(lo, i + static_cast<int>(fi < xc));  // ceil
  last = std::min(hi, i - static_cast<int>(fi > xc));   // floor
}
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
// faces: Faces::front skips back faces, which changes no count when the mesh is closed and
// outward-oriented (is_closed_mesh, signed_volume > 0) and seen from outside; Faces::both draws
// every triangle (open meshes, a camera inside the mesh).
//
// The work per particle: every vertex is transformed and projected once (into mem.posed); a
// triangle whose three vertices lie beyond the same side of the window is skipped on those
// flags alone, a back face (with Faces::front) on its area; the rest go to the rasteriser, which
// visits each row of the bounding box only up to the end of the covered span. The counts are
// those of rasterize_triangle on every triangle: the same expressions, evaluated in the same
// order, on the same numbers.
template <class S>
RasterCounts raster_core(const Intrinsics<S>& k, std::span<const Vertex3<S>> vertices, std::span<const std::array<std::uint32_t, 3>> triangles,
                         const S (&r)[3][3], const S (&t)[3], const Vertex3<S>& centre, const ObservationView<S>& obs,
                         std::uint16_t label, S threshold, S near, RasterMemory<S>& mem, Faces faces = Faces::both) {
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
  const Window win = c.window;
  // The memory and the observation through local pointers and the counts in local variables, so
  // that the compiler keeps them in registers.
  std::uint32_t* const stamp = mem.stamp.data();
  S* const zbuf = mem.depth.data();
  std::uint8_t* const fbuf = mem.flags.data();
  const S* const observed = obs.depth;
  const std::uint16_t* const labels = obs.labels;
  const std::size_t stride = static_cast<std::size_t>(obs.width);
  const double thr = static_cast<double>(threshold);
  std::uint32_t rendered = 0, inliers = 0, occluded = 0, missing = 0, overlap = 0, overlap_inliers = 0, overlap_missing = 0;
  std::uint32_t fragments = 0;
  auto frag = [&](int u, int vv, S z) {
    ++fragments;
    const std::size_t cell = static_cast<std::size_t>((vv - win.y0) * w + (u - win.x0));
    if (stamp[cell] == gen) {
      if (!(z < zbuf[cell])) return;  // behind what the cell already holds
      const std::uint32_t old = fbuf[cell];  // take back what it had added
      inliers -= old & 1u;
      occluded -= (old >> 1) & 1u;
      missing -= (old >> 2) & 1u;
      overlap -= (old >> 3) & 1u;
      overlap_inliers -= old & (old >> 3) & 1u;
      overlap_missing -= (old >> 2) & (old >> 3) & 1u;
    } else {
      stamp[cell] = gen;
      ++rendered;
    }
    const std::size_t px = static_cast<std::size_t>(vv) * stride + static_cast<std::size_t>(u);
    const S zo = observed[px];
    // The flags of detail::add: missing, else inlier, else occluded (nearer, and the segmentation
    // gives the pixel to something else: the part's own pixels cannot hide it); and overlap.
    const std::uint32_t ovl = labels != nullptr && labels[px] == label;
    const std::uint32_t mis = !(zo > S(0));
    const std::uint32_t inl = !mis & (std::abs(static_cast<double>(z - zo)) <= thr);
    const std::uint32_t occ = !mis & !inl & (zo < z) & !ovl;
    inliers += inl;
    occluded += occ;
    missing += mis;
    overlap += ovl;
    overlap_inliers += ovl & inl;
    overlap_missing += ovl & mis;
    zbuf[cell] = z;
    fbuf[cell] = static_cast<std::uint8_t>(inl * detail::kInlier | occ * detail::kOccluded | mis * detail::kMissing | ovl * detail::kOverlap);
  };
  // The posed mesh: every vertex transformed and projected once.
  const int x0 = win.x0, x1 = win.x0 + win.width - 1, y0 = win.y0, y1 = win.y0 + win.height - 1;
  mem.posed.resize(vertices.size());
  mem.camera.resize(vertices.size());
  detail::PosedVertex<S>* const posed = mem.posed.data();
  Vertex3<S>* const camera = mem.camera.data();
  const S r00 = r[0][0], r01 = r[0][1], r02 = r[0][2], r10 = r[1][0], r11 = r[1][1], r12 = r[1][2], r20 = r[2][0], r21 = r[2][1],
          r22 = r[2][2], t0 = t[0], t1 = t[1], t2 = t[2];
  const Intrinsics<S> kk = k;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    detail::PosedVertex<S>& pv = posed[i];
    const Vertex3<S> q = vertices[i];  // as to_camera, term for term
    camera[i] = Vertex3<S>{r00 * q.x + r01 * q.y + r02 * q.z + t0, r10 * q.x + r11 * q.y + r12 * q.z + t1, r20 * q.x + r21 * q.y + r22 * q.z + t2};
    pv.behind = !(camera[i].z >= near);
    pv.s = detail::project(kk, camera[i]);  // meaningless when behind, but without a branch
    detail::pixel_bounds(pv.s.u, x0, x1, pv.u0, pv.u1);
    detail::pixel_bounds(pv.s.v, y0, y1, pv.v0, pv.v1);
  }
  // Which triangles can cover a pixel of the window, without a branch per triangle: those with
  // a pixel centre in their bounding box that face the camera (or any way, with Faces::both),
  // and those crossing the near plane (for the clipper to decide).
  mem.todo.resize(triangles.size());
  std::uint32_t* const todo = mem.todo.data();
  std::size_t n = 0;
  const bool front_only = faces == Faces::front;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const auto& tri = triangles[i];
    const detail::PosedVertex<S>&a = posed[tri[0]], &b = posed[tri[1]], &d = posed[tri[2]];
    const bool box = (std::min({a.u0, b.u0, d.u0}) <= std::max({a.u1, b.u1, d.u1})) & (std::min({a.v0, b.v0, d.v0}) <= std::max({a.v1, b.v1, d.v1}));
    const bool faces_us = !front_only || detail::edge(a.s, b.s, d.s.u, d.s.v) < S(0);
    todo[n] = static_cast<std::uint32_t>(i);
    n += static_cast<std::size_t>((box & faces_us) | (a.behind | b.behind | d.behind));
  }
  for (std::size_t j = 0; j < n; ++j) {
    const auto& tri = triangles[todo[j]];
    const detail::PosedVertex<S>&a = posed[tri[0]], &b = posed[tri[1]], &d = posed[tri[2]];
    if (a.behind | b.behind | d.behind) {  // crosses the near plane (or lies behind it): clip
      const Vertex3<S> v[3] = {camera[tri[0]], camera[tri[1]], camera[tri[2]]};
      detail::clip_and_raster(k, win, v, near, frag, faces);
    } else {
      detail::raster_box(a.s, b.s, d.s, std::min({a.u0, b.u0, d.u0}), std::max({a.u1, b.u1, d.u1}), std::min({a.v0, b.v0, d.v0}),
                         std::max({a.v1, b.v1, d.v1}), frag, faces);
    }
  }
  c.rendered = rendered;
  c.inliers = inliers;
  c.occluded = occluded;
  c.missing = missing;
  c.overlap = overlap;
  c.overlap_inliers = overlap_inliers;
  c.overlap_missing = overlap_missing;
  c.triangles = static_cast<std::uint32_t>(n);
  c.fragments = fragments;
  return c;
}

// Whether a mesh is closed and consistently oriented: every undirected edge is shared by exactly
// two triangles, which run along it in opposite directions. (With signed_volume > 0 the
// orientation is outward: what Faces::front needs.) Triangles with a repeated index fail.
inline bool is_closed_mesh(std::span<const std::array<std::uint32_t, 3>> triangles) {
  if (triangles.empty()) return false;
  std::vector<std::uint64_t> directed;  // (from << 32) | to, one per triangle side
  directed.reserve(triangles.size() * 3);
  for (const auto& tri : triangles)
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t from = tri[static_cast<std::size_t>(i)], to = tri[static_cast<std::size_t>((i + 1) % 3)];
      if (from == to) return false;
      directed.push_back((static_cast<std::uint64_t>(from) << 32) | to);
    }
  std::sort(directed.begin(), directed.end());
  // Each directed edge once (a repeat is two triangles running the same way, or more than two on
  // the edge), and its reverse present (then, with the reverse also unique, exactly two).
  for (std::size_t i = 0; i < directed.size(); ++i) {
    if (i + 1 < directed.size() && directed[i + 1] == directed[i]) return false;
    const std::uint64_t reverse = (directed[i] << 32) | (directed[i] >> 32);
    if (!std::binary_search(directed.begin(), directed.end(), reverse)) return false;
  }
  return true;
}

// Signed volume of a mesh (positive for a closed mesh whose triangles are counter-clockwise
// seen from outside).
template <class S>
double signed_volume(std::span<const Vertex3<S>> vertices, std::span<const std::array<std::uint32_t, 3>> triangles) {
  double v6 = 0;
  for (const auto& tri : triangles) {
    const Vertex3<S>&a = vertices[tri[0]], &b = vertices[tri[1]], &c = vertices[tri[2]];
    const double ax = static_cast<double>(a.x), ay = static_cast<double>(a.y), az = static_cast<double>(a.z);
    const double bx = static_cast<double>(b.x), by = static_cast<double>(b.y), bz = static_cast<double>(b.z);
    const double cx = static_cast<double>(c.x), cy = static_cast<double>(c.y), cz = static_cast<double>(c.z);
    v6 += ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
  }
  return v6 / 6.0;
}

// Closed and outward-oriented: back-face culling (Faces::front) changes no count for a camera
// outside the mesh.
template <class S>
bool is_closed_outward_mesh(std::span<const Vertex3<S>> vertices, std::span<const std::array<std::uint32_t, 3>> triangles) {
  return is_closed_mesh(triangles) && signed_volume(vertices, triangles) > 0;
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

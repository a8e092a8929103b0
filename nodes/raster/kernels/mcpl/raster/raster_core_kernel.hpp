#pragma once
// The raster core (the first paper's Section 4.2, Fig. 3) as a kernel: transform a part's mesh to
// a particle's pose, rasterise it into the raster-core memory — a W x W window of the image
// centred on the part's projection — and compare every pixel with the observation as it is
// produced. Out come the counts the unary likelihood needs.
//
// "As it is produced" and still exact: a pixel that a nearer triangle later covers again first
// takes back what it had added. Each memory cell holds a depth and the flags of its current
// contribution; a generation stamp makes clearing the memory free between particles.
//
// One source for the CPU and HLS (docs/lowering.md): C++14, no allocation, no recursion, loops
// bounded by the template sizes (W: the window's side; MaxV, MaxT: the most vertices and
// triangles of a part). The memory and the scratch are arrays the caller owns: on the FPGA the
// core's BRAM, on the CPU a RasterMemory (raster_core.hpp). The number formats come in F
// (formats.hpp): F::coord for the mesh, the pose and the camera frame, F::screen for the
// projected vertices and the edge functions, F::depth for the memory and the observation.
#include <stdint.h>

#include "mcpl/raster/formats.hpp"
#include "mcpl/raster/rasterizer.hpp"

namespace mcpl {
namespace raster {

struct RasterCounts {
  uint32_t rendered = 0;         // pixels of the part's silhouette inside the window
  uint32_t inliers = 0;          // ... whose observed depth is within the threshold of the rendered one
  uint32_t occluded = 0;         // ... where the observation is nearer by more than the threshold and
                                 //     the segmentation gives the pixel to something else
  uint32_t missing = 0;          // ... with no observed depth
  uint32_t overlap = 0;          // ... that the segmentation gives to the part
  uint32_t overlap_inliers = 0;  // ... of those, inliers
  uint32_t overlap_missing = 0;  // ... of those, with no observed depth
  Window window;                 // the window the core used (clipped to the image)
  // What the core did, for its cost model (raster::raster_work): the triangles it rasterised
  // (those that can cover a pixel of the window) and the fragments it shaded (overdraw included).
  uint32_t triangles = 0;
  uint32_t fragments = 0;
};

// A particle as the core takes it: camera_T_part as a row-major rotation and a translation.
template <class C>
struct RasterPose {
  C r[3][3];
  C t[3];
};

// What a core knows between particles: the camera, the part, the observation's shape and the
// thresholds. Plain numbers only (the FPGA's s_axilite registers).
template <class F>
struct RasterCoreConfig {
  Intrinsics<typename F::screen> camera;
  int image_width, image_height;  // of the observation
  int window;                     // the window's side, at most the kernel's W
  int vertices, triangles;        // of the part's mesh, at most MaxV and MaxT
  Vertex3<typename F::coord> centre;  // the point the window is centred on (part frame)
  uint16_t label;                 // the part's segmentation label
  bool has_labels;                // whether the observation carries a segmentation
  typename F::depth threshold;    // inlier: |rendered - observed| <= threshold
  typename F::coord near;         // the near plane
  // Faces::front skips back faces, which changes no count when the mesh is closed and
  // outward-oriented (is_closed_mesh, signed_volume > 0) and seen from outside; Faces::both
  // draws every triangle (open meshes, a camera inside the mesh).
  Faces faces;
};

namespace detail {
// A mesh vertex at the particle's pose: its projection and the pixel columns and rows of the
// window it bounds (u0 = first_pixel(u), u1 = last_pixel(u), v0, v1 likewise), and behind = 1
// when it lies before the near plane (z < near; then the rest is meaningless).
template <class S>
struct PosedVertex {
  ScreenVertex<S> s;
  int u0, u1, v0, v1;
  uint32_t behind;
};

// first = first_pixel(x, lo, hi), last = last_pixel(x, lo, hi), without a branch: x clamped to
// [lo - 1, hi + 1] (NaN to lo - 1) changes neither, and then fits an int.
template <class S>
inline void pixel_bounds(S x, int lo, int hi, int& first, int& last) {
  const S xc = numeric::min(from_int<S>(hi + 1), numeric::max(from_int<S>(lo - 1), x));
  const int i = static_cast<int>(numeric::to_int(xc));  // truncated towards zero
  const S fi = from_int<S>(i);
  first = numeric::max(lo, i + static_cast<int>(fi < xc));  // ceil
  last = numeric::min(hi, i - static_cast<int>(fi > xc));   // floor
}

enum : uint8_t { kInlier = 1, kOccluded = 2, kMissing = 4, kOverlap = 8 };
inline void add(RasterCounts& c, uint8_t f, int sign) {
  const uint32_t d = static_cast<uint32_t>(sign);
  if (f & kInlier) c.inliers += d;
  if (f & kOccluded) c.occluded += d;
  if (f & kMissing) c.missing += d;
  if (f & kOverlap) {
    c.overlap += d;
    if (f & kInlier) c.overlap_inliers += d;
    if (f & kMissing) c.overlap_missing += d;
  }
}

template <class C>
inline Vertex3<C> to_camera(const RasterPose<C>& p, const Vertex3<C>& q) {
  Vertex3<C> o;
  o.x = p.r[0][0] * q.x + p.r[0][1] * q.y + p.r[0][2] * q.z + p.t[0];
  o.y = p.r[1][0] * q.x + p.r[1][1] * q.y + p.r[1][2] * q.z + p.t[1];
  o.z = p.r[2][0] * q.x + p.r[2][1] * q.y + p.r[2][2] * q.z + p.t[2];
  return o;
}

// The fragment step: one rendered pixel into the memory and against the observation. The
// counters are the core's running totals; a cell covered again by something nearer first takes
// back what it had added.
// (The configuration members are const: the memory's stores cannot change them, so the CPU
// build keeps them in registers.)
template <class D>
struct CoreFragment {
  uint32_t* const stamp;
  D* const zbuf;
  uint8_t* const fbuf;
  const D* const observed;
  const uint16_t* const labels;  // null without a segmentation
  const int stride, w, x0, y0;
  const uint32_t gen;
  const uint16_t label;
  const D threshold;
  uint32_t rendered, inliers, occluded, missing, overlap, overlap_inliers, overlap_missing, fragments;

  template <class S>
  __attribute__((always_inline)) inline void operator()(int u, int vv, S zs) {
    const D z = numeric::convert<D>(zs);
    ++fragments;
    const int cell = (vv - y0) * w + (u - x0);
    if (stamp[cell] == gen) {
      if (!(z < zbuf[cell])) return;  // behind what the cell already holds
      const uint32_t old = fbuf[cell];  // take back what it had added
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
    const long px = static_cast<long>(vv) * stride + u;
    const D zo = observed[px];
    // The flags of detail::add: missing, else inlier, else occluded (nearer, and the segmentation
    // gives the pixel to something else: the part's own pixels cannot hide it); and overlap.
    const uint32_t ovl = labels != 0 && labels[px] == label;
    const uint32_t mis = !(zo > numeric::zero<D>());
    const uint32_t inl = !mis & (numeric::abs(z - zo) <= threshold);
    const uint32_t occ = !mis & !inl & (zo < z) & !ovl;
    inliers += inl;
    occluded += occ;
    missing += mis;
    overlap += ovl;
    overlap_inliers += ovl & inl;
    overlap_missing += ovl & mis;
    zbuf[cell] = z;
    fbuf[cell] = static_cast<uint8_t>(inl * kInlier | occ * kOccluded | mis * kMissing | ovl * kOverlap);
  }
};
}  // namespace detail

// The window of size w centred on the projection of `centre` (camera frame), clipped to the
// image; empty when the centre is behind the camera.
template <class S, class C>
Window centred_window(const Intrinsics<S>& k, int width, int height, const Vertex3<C>& centre, int w) {
  Window none;
  if (!(centre.z > numeric::zero<C>())) return none;
  const S x = numeric::convert<S>(centre.x), y = numeric::convert<S>(centre.y), z = numeric::convert<S>(centre.z);
  const int cu = static_cast<int>(numeric::round_to_int(k.fx * x / z + k.cx));
  const int cv = static_cast<int>(numeric::round_to_int(k.fy * y / z + k.cy));
  int x0 = cu - w / 2, y0 = cv - w / 2, x1 = x0 + w, y1 = y0 + w;
  x0 = numeric::max(x0, 0);
  y0 = numeric::max(y0, 0);
  x1 = numeric::min(x1, width);
  y1 = numeric::min(y1, height);
  if (x1 <= x0 || y1 <= y0) return none;
  Window win;
  win.x0 = x0;
  win.y0 = y0;
  win.width = x1 - x0;
  win.height = y1 - y0;
  return win;
}

namespace detail {

// The particle's window and a fresh generation of the memory: false when the window is empty
// (the part's centre behind the camera or its window off the image; nothing to draw).
template <class F, int W>
inline bool begin_particle(const RasterCoreConfig<F>& cfg, const RasterPose<typename F::coord>& pose, uint32_t stamp[], uint32_t& generation,
                           RasterCounts& c) {
  c.window = centred_window(cfg.camera, cfg.image_width, cfg.image_height, to_camera(pose, cfg.centre), cfg.window);
  if (c.window.width == 0) return false;
  const int w = cfg.window;
  if (++generation == 0) {  // the stamp wrapped: clear once every 2^32 particles
    for (int i = 0; i < W * W; ++i) {
      if (i >= w * w) break;
      stamp[i] = 0;
    }
    generation = 1;
  }
  return true;
}

template <class F>
inline CoreFragment<typename F::depth> core_fragment(const RasterCoreConfig<F>& cfg, const Window& win, const typename F::depth observed[],
                                                     const uint16_t labels[], typename F::depth zbuf[], uint8_t fbuf[], uint32_t stamp[],
                                                     uint32_t generation) {
  CoreFragment<typename F::depth> frag = {stamp, zbuf, fbuf, observed, cfg.has_labels ? labels : 0, cfg.image_width, cfg.window, win.x0, win.y0,
                                          generation, cfg.label, cfg.threshold, 0, 0, 0, 0, 0, 0, 0, 0};
  return frag;
}

// The posed mesh: every vertex transformed and projected once.
template <class F, int MaxV>
inline void pose_vertices(const RasterCoreConfig<F>& cfg, const RasterPose<typename F::coord>& pose, const Window& win,
                          const Vertex3<typename F::coord> vertices[], PosedVertex<typename F::screen> posed[], Vertex3<typename F::coord> camera[]) {
  typedef typename F::coord C;
  typedef typename F::screen S;
  const int x0 = win.x0, x1 = win.x0 + win.width - 1, y0 = win.y0, y1 = win.y0 + win.height - 1;
  const RasterPose<C> p = pose;
  const Intrinsics<S> k = cfg.camera;
  const C near = cfg.near;
  const int nv = cfg.vertices;
  for (int i = 0; i < MaxV; ++i) {
    if (i >= nv) break;
    PosedVertex<S>& pv = posed[i];
    camera[i] = to_camera(p, vertices[i]);
    pv.behind = !(camera[i].z >= near);
    pv.s = project(k, camera[i]);  // meaningless when behind, but without a branch
    pixel_bounds(pv.s.u, x0, x1, pv.u0, pv.u1);
    pixel_bounds(pv.s.v, y0, y1, pv.v0, pv.v1);
  }
}

// Which triangles can cover a pixel of the window, without a branch per triangle: those with
// a pixel centre in their bounding box that face the camera (or any way, with Faces::both),
// and those crossing the near plane (for the clipper to decide). Returns how many, in todo.
template <class S, int MaxT, class Tri>
inline int select_triangles(int nt, const Tri triangles[], const PosedVertex<S> posed[], Faces faces, uint32_t todo[]) {
  int n = 0;
  const bool front_only = faces == Faces::front;
  for (int i = 0; i < MaxT; ++i) {
    if (i >= nt) break;
    const Tri& tri = triangles[i];
    const PosedVertex<S>&a = posed[tri[0]], &b = posed[tri[1]], &d = posed[tri[2]];
    const bool box = (min3(a.u0, b.u0, d.u0) <= max3(a.u1, b.u1, d.u1)) & (min3(a.v0, b.v0, d.v0) <= max3(a.v1, b.v1, d.v1));
    const bool faces_us = !front_only || edge(a.s, b.s, d.s.u, d.s.v) < numeric::zero<S>();
    todo[n] = static_cast<uint32_t>(i);
    n += static_cast<int>((box & faces_us) | ((a.behind | b.behind | d.behind) != 0));
  }
  return n;
}

template <class D>
inline void end_particle(const CoreFragment<D>& frag, int triangles, RasterCounts& c) {
  c.rendered = frag.rendered;
  c.inliers = frag.inliers;
  c.occluded = frag.occluded;
  c.missing = frag.missing;
  c.overlap = frag.overlap;
  c.overlap_inliers = frag.overlap_inliers;
  c.overlap_missing = frag.overlap_missing;
  c.triangles = static_cast<uint32_t>(triangles);
  c.fragments = frag.fragments;
}

}  // namespace detail

// One particle through one raster core.
//   vertices[cfg.vertices], triangles[cfg.triangles]: the part's mesh (part frame; Tri is any
//     type with operator[] giving the three vertex indices);
//   observed, labels: the observation, row-major, cfg.image_width wide (labels unread unless
//     cfg.has_labels);
//   zbuf, fbuf, stamp [W * W], generation: the raster-core memory, kept between particles;
//   posed, camera [MaxV], todo [MaxT]: scratch, meaningless between calls.
//
// The work per particle: every vertex is transformed and projected once; a triangle whose three
// vertices lie beyond the same side of the window is skipped on those flags alone, a back face
// (with Faces::front) on its area; the rest go to the rasteriser, which visits each row of the
// bounding box only up to the end of the covered span. The counts are those of
// rasterize_triangle on every triangle: the same expressions, evaluated in the same order, on the
// same numbers.
template <class F, int W, int MaxV, int MaxT, class Tri>
RasterCounts raster_core_kernel(const RasterCoreConfig<F>& cfg, const RasterPose<typename F::coord>& pose,
                                const Vertex3<typename F::coord> vertices[], const Tri triangles[], const typename F::depth observed[],
                                const uint16_t labels[], typename F::depth zbuf[], uint8_t fbuf[], uint32_t stamp[], uint32_t& generation,
                                detail::PosedVertex<typename F::screen> posed[], Vertex3<typename F::coord> camera[], uint32_t todo[]) {
  typedef typename F::coord C;
  typedef typename F::screen S;
  typedef typename F::depth D;
  RasterCounts c;
  if (!detail::begin_particle<F, W>(cfg, pose, stamp, generation, c)) return c;
  const Window win = c.window;
  detail::CoreFragment<D> frag = detail::core_fragment(cfg, win, observed, labels, zbuf, fbuf, stamp, generation);
  detail::pose_vertices<F, MaxV>(cfg, pose, win, vertices, posed, camera);
  const int n = detail::select_triangles<S, MaxT>(cfg.triangles, triangles, posed, cfg.faces, todo);
  const Intrinsics<S> k = cfg.camera;
  const C near = cfg.near;
  const Faces faces = cfg.faces;
  for (int j = 0; j < MaxT; ++j) {
    if (j >= n) break;
    const Tri& tri = triangles[todo[j]];
    const detail::PosedVertex<S>&a = posed[tri[0]], &b = posed[tri[1]], &d = posed[tri[2]];
    if (a.behind | b.behind | d.behind) {  // crosses the near plane (or lies behind it): clip
      const Vertex3<C> v[3] = {camera[tri[0]], camera[tri[1]], camera[tri[2]]};
      detail::clip_and_raster<W>(k, win, v, near, frag, faces);
    } else {
      detail::raster_box<W>(a.s, b.s, d.s, detail::min3(a.u0, b.u0, d.u0), detail::max3(a.u1, b.u1, d.u1), detail::min3(a.v0, b.v0, d.v0),
                            detail::max3(a.v1, b.v1, d.v1), frag, faces);
    }
  }
  detail::end_particle(frag, n, c);
  return c;
}

// The core's memory and scratch at their static sizes, as the FPGA holds them (one per core).
template <class F, int W, int MaxV, int MaxT>
struct RasterCoreMemory {
  typename F::depth depth[W * W];
  uint8_t flags[W * W];
  uint32_t stamp[W * W];
  uint32_t generation;
  detail::PosedVertex<typename F::screen> posed[MaxV];
  Vertex3<typename F::coord> camera[MaxV];
  uint32_t todo[MaxT];
};

// The kernel on a RasterCoreMemory: what an HLS instance calls.
template <class F, int W, int MaxV, int MaxT, class Tri>
RasterCounts raster_core_kernel(const RasterCoreConfig<F>& cfg, const RasterPose<typename F::coord>& pose,
                                const Vertex3<typename F::coord> vertices[MaxV], const Tri triangles[MaxT], const typename F::depth observed[],
                                const uint16_t labels[], RasterCoreMemory<F, W, MaxV, MaxT>& mem) {
  return raster_core_kernel<F, W, MaxV, MaxT>(cfg, pose, vertices, triangles, observed, labels, mem.depth, mem.flags, mem.stamp, mem.generation,
                                              mem.posed, mem.camera, mem.todo);
}

}  // namespace raster
}  // namespace mcpl

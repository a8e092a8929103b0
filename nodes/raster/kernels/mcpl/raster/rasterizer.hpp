#pragma once
// The triangle rasteriser behind every depth image in mcpl: the ground-truth renderer of the
// scene generator and (with a window of the synthesize-time size and an inlier test as the
// fragment step) the raster core of the pose estimators.
//
// A kernel (docs/lowering.md): C++14, header-only, no allocation, no exceptions, no recursion,
// every loop bounded by a template constant (MaxSpan: the most pixels a row or a column of the
// target can have; the raster core passes its window W), the number type behind numeric::traits.
// The per-pixel work goes to a functor, so that the raster core compares each pixel with the
// observation as it is produced (the FPGA's pipelined render-and-compare).
//
// Conventions: camera frame x right, y down, z forward (OpenCV); pixel (u, v) has its centre at
// integer coordinates u, v (u = fx x / z + cx). Coverage follows the top-left rule, so two
// triangles sharing an edge cover each pixel once. Depth is interpolated perspective-correctly
// (1/z is linear in the image). Triangles are clipped against the near plane z = near.
#include <stdint.h>

#include "mcpl/numeric/traits.hpp"

namespace mcpl {
namespace raster {

template <class S>
struct Intrinsics {
  S fx, fy, cx, cy;
};

// A rectangle of pixels [x0, x0 + width) x [y0, y0 + height): the whole image, or the window of
// a raster core's memory.
struct Window {
  int x0 = 0, y0 = 0, width = 0, height = 0;
};

template <class S>
struct Vertex3 {
  S x, y, z;
};

// Which windings a call draws. Both: a triangle is drawn whichever way it faces (meshes seen
// from inside, open meshes). Front: only triangles counter-clockwise seen from the camera (an
// outward-oriented mesh's faces towards the camera; negative edge-function area in this y-down
// frame); for a closed, outward-oriented mesh seen from outside this covers the same pixels at
// the same depths, since every back face is behind a front face on each ray.
enum class Faces : uint8_t { both, front };

// The loop bound of a rasteriser that draws into a whole image on the CPU (no HLS instance has
// it): an image side of at most 65536 pixels.
static const int kImageSpan = 1 << 16;

namespace detail {

template <class S>
struct ScreenVertex {
  S u, v, inv_z;
};

template <class T>
inline T min3(const T& a, const T& b, const T& c) {
  return numeric::min(numeric::min(a, b), c);
}
template <class T>
inline T max3(const T& a, const T& b, const T& c) {
  return numeric::max(numeric::max(a, b), c);
}

// Edge function of (a, b) at p: twice the signed area of (a, b, p).
template <class S>
inline S edge(const ScreenVertex<S>& a, const ScreenVertex<S>& b, S pu, S pv) {
  return (b.u - a.u) * (pv - a.v) - (b.v - a.v) * (pu - a.u);
}

// The projection of a camera-frame point (coordinates of type C) in front of the camera (z > 0)
// into screen numbers S.
template <class S, class C>
inline ScreenVertex<S> project(const Intrinsics<S>& k, const Vertex3<C>& p) {
  const S x = numeric::convert<S>(p.x), y = numeric::convert<S>(p.y), z = numeric::convert<S>(p.z);
  const S iz = numeric::one<S>() / z;
  ScreenVertex<S> s;
  s.u = k.fx * x * iz + k.cx;
  s.v = k.fy * y * iz + k.cy;
  s.inv_z = iz;
  return s;
}

// Top-left rule for a clockwise-on-screen triangle (positive area in this y-down frame): a
// pixel exactly on an edge belongs to the triangle only for top and left edges.
template <class S>
inline bool top_left(const ScreenVertex<S>& a, const ScreenVertex<S>& b) {
  const S du = b.u - a.u, dv = b.v - a.v;
  const S zero = numeric::zero<S>();
  return (dv == zero && du > zero) || dv < zero;
}

template <class S>
inline S from_int(int i) {
  return numeric::from_int<S>(i);
}

// The first and last pixel index in [lo, hi] (integers) of a coordinate range [a, b]: ceil(a) and
// floor(b) clamped to [lo, hi], without libm and defined for any finite or infinite a, b (NaN
// gives an empty range). Equal to max(lo, ceil(a)) and min(hi, floor(b)) whenever those fit an int.
template <class S>
inline int first_pixel(S a, int lo, int hi) {
  if (!(a > from_int<S>(lo))) return a <= from_int<S>(lo) ? lo : hi + 1;  // NaN: empty
  if (!(a <= from_int<S>(hi))) return hi + 1;
  const int i = static_cast<int>(numeric::to_int(a));  // truncated towards zero, |a| fits: one step to the ceiling
  return from_int<S>(i) < a ? i + 1 : i;
}
template <class S>
inline int last_pixel(S b, int lo, int hi) {
  if (!(b < from_int<S>(hi))) return b >= from_int<S>(hi) ? hi : lo - 1;
  if (!(b >= from_int<S>(lo))) return lo - 1;
  const int i = static_cast<int>(numeric::to_int(b));
  return from_int<S>(i) > b ? i - 1 : i;
}

// Whether pixel column u of row pv lies inside the edge (p, q) by the top-left rule.
template <class S>
inline bool inside_edge(const ScreenVertex<S>& p, const ScreenVertex<S>& q, bool tl, int u, S pv) {
  const S e = edge(p, q, from_int<S>(u), pv);
  return e > numeric::zero<S>() || (e == numeric::zero<S>() && tl);
}

// Interpolates the depth of a covered pixel from its edge-function values and hands it on; the
// reciprocal of the area is taken at the first covered pixel (many triangles cover none).
template <class S, class Frag>
struct Shader {
  ScreenVertex<S> a, b, c;
  S area;
  Frag& frag;
  S inv_area;
  uint32_t covered;
  __attribute__((always_inline)) inline void operator()(int u, int v, S e0, S e1, S e2) {
    if (covered == 0) inv_area = numeric::one<S>() / area;
    const S inv_z = (e0 * a.inv_z + e1 * b.inv_z + e2 * c.inv_z) * inv_area;
    frag(u, v, numeric::one<S>() / inv_z);
    ++covered;
  }
};

// Rasterises one screen-space triangle into the window: calls frag(u, v, z) for every pixel
// centre (u, v) the triangle covers by the top-left rule, in row-major order.
//
// Exactly the pixels and depths of the plain loop "for every pixel of the bounding box, evaluate
// the three edge functions and apply the top-left rule", found with less work. Along a row each
// rounded edge function is monotonic in u (it is c - d * (u - a.u): a subtraction, a
// multiplication and a subtraction, each monotonic), so whether a pixel is inside one edge is a
// prefix or a suffix of the row, and the covered pixels of the row are one interval. A narrow
// triangle's rows are scanned from the left and left at the end of that interval; on a wide one
// each edge's end of the interval is found from where the edge crosses the row, corrected pixel
// by pixel with the same test the plain loop would make, and the pixels between are covered
// without a test. The depth of each covered pixel comes from the same edge-function values.
//
// raster_box takes the pixel bounding box [umin, umax] x [vmin, vmax] (inside the window, so at
// most MaxSpan pixels a side) as computed by raster_screen_triangle — or from per-vertex bounds:
// first_pixel of the minimum is the minimum of the vertices' first_pixel, last_pixel of the
// maximum their maximum.
template <int MaxSpan, class S, class Frag>
__attribute__((always_inline)) inline uint32_t raster_box(ScreenVertex<S> a, ScreenVertex<S> b, ScreenVertex<S> c, int umin, int umax, int vmin,
                                                          int vmax, Frag& frag, Faces faces) {
  const S zero = numeric::zero<S>();
  S area = edge(a, b, c.u, c.v);
  if (area == zero || !numeric::isfinite(area)) return 0;
  if (area < zero) {  // make it positive
    const ScreenVertex<S> t = b;
    b = c;
    c = t;
    area = -area;
  } else if (faces == Faces::front) {
    return 0;  // a back face
  }
  const bool tl0 = top_left(b, c), tl1 = top_left(c, a), tl2 = top_left(a, b);
  Shader<S, Frag> shade = {a, b, c, area, frag, zero, 0};
  const int kNarrow = 4;  // bounding boxes up to this many columns are scanned
  if (umax - umin < kNarrow) {
    for (int v = vmin; v < vmin + MaxSpan; ++v) {
      if (v > vmax) break;
      const S pv = from_int<S>(v);
      bool inside = false;
      for (int u = umin; u <= umin + kNarrow; ++u) {
        if (u > umax) break;
        const S pu = from_int<S>(u);
        const S e0 = edge(b, c, pu, pv), e1 = edge(c, a, pu, pv), e2 = edge(a, b, pu, pv);
        if (e0 < zero || e1 < zero || e2 < zero || (e0 == zero && !tl0) || (e1 == zero && !tl1) || (e2 == zero && !tl2)) {
          if (inside) break;  // past the row's interval
          continue;
        }
        inside = true;
        shade(u, v, e0, e1, e2);
      }
    }
    return shade.covered;
  }
  const ScreenVertex<S>* const from[3] = {&b, &c, &a};
  const ScreenVertex<S>* const to[3] = {&c, &a, &b};
  const bool tl[3] = {tl0, tl1, tl2};
  const S slope[3] = {(c.u - b.u) / (c.v - b.v), (a.u - c.u) / (a.v - c.v), (b.u - a.u) / (b.v - a.v)};  // du/dv (an estimate's ingredient only)
  for (int v = vmin; v < vmin + MaxSpan; ++v) {
    if (v > vmax) break;
    const S pv = from_int<S>(v);
    int lo = umin, hi = umax;  // the row's interval so far
    for (int s = 0; s < 3; ++s) {
      const ScreenVertex<S>&p = *from[s], &q = *to[s];
      const S dv = q.v - p.v;
      if (dv == zero) {  // the edge function is the same all along the row
        if (!inside_edge(p, q, tl[s], lo, pv)) hi = lo - 1;
      } else if (dv < zero) {  // increasing in u: inside from some pixel on
        int u = first_pixel(p.u + slope[s] * (pv - p.v), lo, hi);
        for (const int stop = u - MaxSpan; u > stop; --u)
          if (!(u > lo && inside_edge(p, q, tl[s], u - 1, pv))) break;
        for (const int stop = u + MaxSpan + 1; u < stop; ++u)
          if (!(u <= hi && !inside_edge(p, q, tl[s], u, pv))) break;
        lo = u;
      } else {  // decreasing: inside up to some pixel
        int u = last_pixel(p.u + slope[s] * (pv - p.v), lo, hi);
        for (const int stop = u + MaxSpan; u < stop; ++u)
          if (!(u < hi && inside_edge(p, q, tl[s], u + 1, pv))) break;
        for (const int stop = u - MaxSpan - 1; u > stop; --u)
          if (!(u >= lo && !inside_edge(p, q, tl[s], u, pv))) break;
        hi = u;
      }
      if (lo > hi) break;
    }
    for (int u = lo; u < lo + MaxSpan; ++u) {
      if (u > hi) break;
      const S pu = from_int<S>(u);
      shade(u, v, edge(b, c, pu, pv), edge(c, a, pu, pv), edge(a, b, pu, pv));
    }
  }
  return shade.covered;
}

template <int MaxSpan, class S, class Frag>
inline uint32_t raster_screen_triangle(const ScreenVertex<S>& a, const ScreenVertex<S>& b, const ScreenVertex<S>& c, const Window& w, Frag& frag,
                                       Faces faces = Faces::both) {
  const int umin = first_pixel(min3(a.u, b.u, c.u), w.x0, w.x0 + w.width - 1);
  const int umax = last_pixel(max3(a.u, b.u, c.u), w.x0, w.x0 + w.width - 1);
  if (umin > umax) return 0;
  const int vmin = first_pixel(min3(a.v, b.v, c.v), w.y0, w.y0 + w.height - 1);
  const int vmax = last_pixel(max3(a.v, b.v, c.v), w.y0, w.y0 + w.height - 1);
  if (vmin > vmax) return 0;
  return raster_box<MaxSpan>(a, b, c, umin, umax, vmin, vmax, frag, faces);
}

// Clips a camera-frame triangle (coordinates C) against z = near (Sutherland-Hodgman on one
// plane), projects it and rasterises the one or two screen triangles.
template <int MaxSpan, class S, class C, class Frag>
inline uint32_t clip_and_raster(const Intrinsics<S>& k, const Window& w, const Vertex3<C> (&tri)[3], C near, Frag& frag, Faces faces) {
  Vertex3<C> poly[4];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const Vertex3<C>& p = tri[i];
    const Vertex3<C>& q = tri[(i + 1) % 3];
    const bool pin = p.z >= near, qin = q.z >= near;
    if (pin) poly[n++] = p;
    if (pin != qin) {
      const C t = (near - p.z) / (q.z - p.z);
      Vertex3<C> x;
      x.x = p.x + t * (q.x - p.x);
      x.y = p.y + t * (q.y - p.y);
      x.z = near;
      poly[n++] = x;
    }
  }
  if (n < 3) return 0;
  ScreenVertex<S> s[4];
  for (int i = 0; i < 4; ++i)
    if (i < n) s[i] = project(k, poly[i]);
  uint32_t covered = raster_screen_triangle<MaxSpan>(s[0], s[1], s[2], w, frag, faces);
  if (n == 4) covered += raster_screen_triangle<MaxSpan>(s[0], s[2], s[3], w, frag, faces);
  return covered;
}

}  // namespace detail

// Rasterises one triangle whose vertices are in the camera frame; calls frag(u, v, z) for every
// covered pixel of the window, with z the depth of the triangle there. Returns the number of
// pixels covered. Faces::front skips the triangle if it is a back face.
template <class S, class Frag>
uint32_t rasterize_triangle(const Intrinsics<S>& k, const Window& w, const Vertex3<S> (&tri)[3], S near, Frag&& frag, Faces faces = Faces::both) {
  return detail::clip_and_raster<kImageSpan>(k, w, tri, near, frag, faces);
}

}  // namespace raster
}  // namespace mcpl

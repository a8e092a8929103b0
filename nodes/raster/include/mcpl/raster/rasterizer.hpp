#pragma once
// The triangle rasteriser behind every depth image in mcpl: the ground-truth renderer of the
// scene generator and (with a window of the synthesize-time size and an inlier test as the
// fragment step) the raster core of the pose estimators.
//
// A kernel in the design brief's sense: templated on the number type, no allocation, the
// per-pixel work handed to a callable so that the raster core can compare each pixel with the
// observation as it is produced (the FPGA's pipelined render-and-compare).
//
// Conventions: camera frame x right, y down, z forward (OpenCV); pixel (u, v) has its centre at
// integer coordinates u, v (u = fx x / z + cx). Coverage follows the top-left rule, so two
// triangles sharing an edge cover each pixel once. Depth is interpolated perspective-correctly
// (1/z is linear in the image). Triangles are clipped against the near plane z = near.
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace mcpl::raster {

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
enum class Faces : std::uint8_t { both, front };

namespace detail {

template <class S>
struct ScreenVertex {
  S u, v, inv_z;
};

// Edge function of (a, b) at p: twice the signed area of (a, b, p).
template <class S>
inline S edge(const ScreenVertex<S>& a, const ScreenVertex<S>& b, S pu, S pv) {
  return (b.u - a.u) * (pv - a.v) - (b.v - a.v) * (pu - a.u);
}

// The projection of a camera-frame point in front of the camera (z > 0).
template <class S>
inline ScreenVertex<S> project(const Intrinsics<S>& k, const Vertex3<S>& p) {
  const S iz = S(1) / p.z;
  return {k.fx * p.x * iz + k.cx, k.fy * p.y * iz + k.cy, iz};
}

// Top-left rule for a clockwise-on-screen triangle (positive area in this y-down frame): a
// pixel exactly on an edge belongs to the triangle only for top and left edges.
template <class S>
inline bool top_left(const ScreenVertex<S>& a, const ScreenVertex<S>& b) {
  const S du = b.u - a.u, dv = b.v - a.v;
  return (dv == S(0) && du > S(0)) || dv < S(0);
}

// The first and last pixel index in [lo, hi] (integers) of a coordinate range [a, b]: ceil(a) and
// floor(b) clamped to [lo, hi], without libm and defined for any finite or infinite a, b (NaN
// gives an empty range). Equal to max(lo, ceil(a)) and min(hi, floor(b)) whenever those fit an int.
template <class S>
inline int first_pixel(S a, int lo, int hi) {
  if (!(a > static_cast<S>(lo))) return a <= static_cast<S>(lo) ? lo : hi + 1;  // NaN: empty
  if (!(a <= static_cast<S>(hi))) return hi + 1;
  const int i = static_cast<int>(a);  // truncated towards zero, |a| fits: one step to the ceiling
  return static_cast<S>(i) < a ? i + 1 : i;
}
template <class S>
inline int last_pixel(S b, int lo, int hi) {
  if (!(b < static_cast<S>(hi))) return b >= static_cast<S>(hi) ? hi : lo - 1;
  if (!(b >= static_cast<S>(lo))) return lo - 1;
  const int i = static_cast<int>(b);
  return static_cast<S>(i) > b ? i - 1 : i;
}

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
// raster_box takes the pixel bounding box [umin, umax] x [vmin, vmax] (inside the window) as
// computed by raster_screen_triangle — or from per-vertex bounds: first_pixel of the minimum is
// the minimum of the vertices' first_pixel, last_pixel of the maximum their maximum.
template <class S, class Frag>
[[gnu::always_inline]] inline std::uint32_t raster_box(ScreenVertex<S> a, ScreenVertex<S> b, ScreenVertex<S> c, int umin, int umax, int vmin, int vmax, Frag& frag,
                                Faces faces) {
  S area = edge(a, b, c.u, c.v);
  if (area == S(0) || !(std::isfinite(static_cast<double>(area)))) return 0;
  if (area < S(0)) {  // make it positive
    std::swap(b, c);
    area = -area;
  } else if (faces == Faces::front) {
    return 0;  // a back face
  }
  S inv_area = S(0);  // 1 / area, divided out at the first covered pixel (many cover none)
  const bool tl0 = top_left(b, c), tl1 = top_left(c, a), tl2 = top_left(a, b);
  std::uint32_t covered = 0;
  auto shade = [&](int u, int v, S e0, S e1, S e2) {
    if (covered == 0) inv_area = S(1) / area;
    const S inv_z = (e0 * a.inv_z + e1 * b.inv_z + e2 * c.inv_z) * inv_area;
    frag(u, v, S(1) / inv_z);
    ++covered;
  };
  constexpr int kNarrow = 4;  // bounding boxes up to this many columns are scanned
  if (umax - umin < kNarrow) {
    for (int v = vmin; v <= vmax; ++v) {
      const S pv = static_cast<S>(v);
      bool inside = false;
      for (int u = umin; u <= umax; ++u) {
        const S pu = static_cast<S>(u);
        const S e0 = edge(b, c, pu, pv), e1 = edge(c, a, pu, pv), e2 = edge(a, b, pu, pv);
        if (e0 < S(0) || e1 < S(0) || e2 < S(0) || (e0 == S(0) && !tl0) || (e1 == S(0) && !tl1) || (e2 == S(0) && !tl2)) {
          if (inside) break;  // past the row's interval
          continue;
        }
        inside = true;
        shade(u, v, e0, e1, e2);
      }
    }
    return covered;
  }
  struct Side {
    const ScreenVertex<S>* p;
    const ScreenVertex<S>* q;
    bool tl;
    S slope;  // du/dv along the edge (an estimate's ingredient only)
  };
  const Side sides[3] = {{&b, &c, tl0, (c.u - b.u) / (c.v - b.v)}, {&c, &a, tl1, (a.u - c.u) / (a.v - c.v)}, {&a, &b, tl2, (b.u - a.u) / (b.v - a.v)}};
  for (int v = vmin; v <= vmax; ++v) {
    const S pv = static_cast<S>(v);
    int lo = umin, hi = umax;  // the row's interval so far
    for (const Side& sd : sides) {
      const ScreenVertex<S>&p = *sd.p, &q = *sd.q;
      const bool tl = sd.tl;
      auto in = [&](int u) {
        const S e = edge(p, q, static_cast<S>(u), pv);
        return e > S(0) || (e == S(0) && tl);
      };
      const S dv = q.v - p.v;
      if (dv == S(0)) {  // the edge function is the same all along the row
        if (!in(lo)) hi = lo - 1;
      } else if (dv < S(0)) {  // increasing in u: inside from some pixel on
        int u = first_pixel(p.u + sd.slope * (pv - p.v), lo, hi);
        while (u > lo && in(u - 1)) --u;
        while (u <= hi && !in(u)) ++u;
        lo = u;
      } else {  // decreasing: inside up to some pixel
        int u = last_pixel(p.u + sd.slope * (pv - p.v), lo, hi);
        while (u < hi && in(u + 1)) ++u;
        while (u >= lo && !in(u)) --u;
        hi = u;
      }
      if (lo > hi) break;
    }
    for (int u = lo; u <= hi; ++u) {
      const S pu = static_cast<S>(u);
      shade(u, v, edge(b, c, pu, pv), edge(c, a, pu, pv), edge(a, b, pu, pv));
    }
  }
  return covered;
}

template <class S, class Frag>
inline std::uint32_t raster_screen_triangle(const ScreenVertex<S>& a, const ScreenVertex<S>& b, const ScreenVertex<S>& c, const Window& w,
                                            Frag& frag, Faces faces = Faces::both) {
  const int umin = first_pixel(std::min({a.u, b.u, c.u}), w.x0, w.x0 + w.width - 1);
  const int umax = last_pixel(std::max({a.u, b.u, c.u}), w.x0, w.x0 + w.width - 1);
  if (umin > umax) return 0;
  const int vmin = first_pixel(std::min({a.v, b.v, c.v}), w.y0, w.y0 + w.height - 1);
  const int vmax = last_pixel(std::max({a.v, b.v, c.v}), w.y0, w.y0 + w.height - 1);
  if (vmin > vmax) return 0;
  return raster_box(a, b, c, umin, umax, vmin, vmax, frag, faces);
}

// Clips a camera-frame triangle against z = near (Sutherland-Hodgman on one plane), projects it
// and rasterises the one or two screen triangles.
template <class S, class Frag>
inline std::uint32_t clip_and_raster(const Intrinsics<S>& k, const Window& w, const Vertex3<S> (&tri)[3], S near, Frag& frag, Faces faces) {
  Vertex3<S> poly[4];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const Vertex3<S>& p = tri[i];
    const Vertex3<S>& q = tri[(i + 1) % 3];
    const bool pin = p.z >= near, qin = q.z >= near;
    if (pin) poly[n++] = p;
    if (pin != qin) {
      const S t = (near - p.z) / (q.z - p.z);
      poly[n++] = Vertex3<S>{p.x + t * (q.x - p.x), p.y + t * (q.y - p.y), near};
    }
  }
  if (n < 3) return 0;
  ScreenVertex<S> s[4];
  for (int i = 0; i < n; ++i) s[i] = project(k, poly[i]);
  std::uint32_t covered = raster_screen_triangle(s[0], s[1], s[2], w, frag, faces);
  if (n == 4) covered += raster_screen_triangle(s[0], s[2], s[3], w, frag, faces);
  return covered;
}

}  // namespace detail

// Rasterises one triangle whose vertices are in the camera frame; calls frag(u, v, z) for every
// covered pixel of the window, with z the depth of the triangle there. Returns the number of
// pixels covered. Faces::front skips the triangle if it is a back face.
template <class S, class Frag>
std::uint32_t rasterize_triangle(const Intrinsics<S>& k, const Window& w, const Vertex3<S> (&tri)[3], S near, Frag&& frag,
                                 Faces faces = Faces::both) {
  return detail::clip_and_raster(k, w, tri, near, frag, faces);
}

}  // namespace mcpl::raster

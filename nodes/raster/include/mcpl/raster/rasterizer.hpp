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

// Top-left rule for a clockwise-on-screen triangle (positive area in this y-down frame): a
// pixel exactly on an edge belongs to the triangle only for top and left edges.
template <class S>
inline bool top_left(const ScreenVertex<S>& a, const ScreenVertex<S>& b) {
  const S du = b.u - a.u, dv = b.v - a.v;
  return (dv == S(0) && du > S(0)) || dv < S(0);
}

template <class S, class Frag>
inline std::uint32_t raster_screen_triangle(ScreenVertex<S> a, ScreenVertex<S> b, ScreenVertex<S> c, const Window& w, Frag& frag) {
  S area = edge(a, b, c.u, c.v);
  if (area == S(0) || !(std::isfinite(static_cast<double>(area)))) return 0;
  if (area < S(0)) {  // make it positive: both windings are drawn (meshes are seen from inside too)
    std::swap(b, c);
    area = -area;
  }
  const S inv_area = S(1) / area;
  const int umin = std::max(w.x0, static_cast<int>(std::ceil(static_cast<double>(std::min({a.u, b.u, c.u})))));
  const int umax = std::min(w.x0 + w.width - 1, static_cast<int>(std::floor(static_cast<double>(std::max({a.u, b.u, c.u})))));
  const int vmin = std::max(w.y0, static_cast<int>(std::ceil(static_cast<double>(std::min({a.v, b.v, c.v})))));
  const int vmax = std::min(w.y0 + w.height - 1, static_cast<int>(std::floor(static_cast<double>(std::max({a.v, b.v, c.v})))));
  if (umin > umax || vmin > vmax) return 0;
  const bool tl0 = top_left(b, c), tl1 = top_left(c, a), tl2 = top_left(a, b);
  std::uint32_t covered = 0;
  for (int v = vmin; v <= vmax; ++v) {
    const S pv = static_cast<S>(v);
    for (int u = umin; u <= umax; ++u) {
      const S pu = static_cast<S>(u);
      const S e0 = edge(b, c, pu, pv), e1 = edge(c, a, pu, pv), e2 = edge(a, b, pu, pv);
      if (e0 < S(0) || e1 < S(0) || e2 < S(0)) continue;
      if ((e0 == S(0) && !tl0) || (e1 == S(0) && !tl1) || (e2 == S(0) && !tl2)) continue;
      const S inv_z = (e0 * a.inv_z + e1 * b.inv_z + e2 * c.inv_z) * inv_area;
      frag(u, v, S(1) / inv_z);
      ++covered;
    }
  }
  return covered;
}

}  // namespace detail

// Rasterises one triangle whose vertices are in the camera frame; calls frag(u, v, z) for every
// covered pixel of the window, with z the depth of the triangle there. Returns the number of
// pixels covered.
template <class S, class Frag>
std::uint32_t rasterize_triangle(const Intrinsics<S>& k, const Window& w, const Vertex3<S> (&tri)[3], S near, Frag&& frag) {
  // Clip against z = near (Sutherland-Hodgman on one plane): at most four vertices.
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
  detail::ScreenVertex<S> s[4];
  for (int i = 0; i < n; ++i) {
    const S iz = S(1) / poly[i].z;
    s[i] = {k.fx * poly[i].x * iz + k.cx, k.fy * poly[i].y * iz + k.cy, iz};
  }
  std::uint32_t covered = detail::raster_screen_triangle(s[0], s[1], s[2], w, frag);
  if (n == 4) covered += detail::raster_screen_triangle(s[0], s[2], s[3], w, frag);
  return covered;
}

}  // namespace mcpl::raster

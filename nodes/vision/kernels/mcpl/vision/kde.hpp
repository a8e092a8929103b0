#pragma once
// The gaze point's noise reduction (the second seed paper, Section 2.3, Eq. 1): the Gaussian
// kernel density of the aligned gaze points, and the pixel where it is largest.
//
// The paper searches every pixel of the points' bounding box ("full search with pixel
// accuracy"): its time grows with the scatter, up to seconds when one saccade lands far from
// the rest. The maximum cannot be far from the points, though: a pixel at distance d from every
// point has a density of at most n exp(-d^2 / 2h^2), and the pixel nearest a point already has
// more than that once d passes a radius R set by n and h alone (about 2.6 px for 16 points at
// h = 1). kde_peak evaluates only the pixels within R of a point and returns the pixel the full
// search returns, bit for bit: the same density expression on the same numbers, and among equal
// maxima the first in row-major order, as a scan finds it. Its work is at most n (2R + 1)^2
// pixels of n terms each, whatever the scatter.
//
// One source for the CPU and HLS: C++14, header-only, no allocation, loops bounded by the
// template sizes (MaxPoints, MaxR), numbers through numeric::traits (double, float, ap_fixed).
#include <stdint.h>

#include "mcpl/numeric/traits.hpp"

namespace mcpl {
namespace vision {

template <class T>
struct GazePoint {
  T x, y;  // pixels of the current frame
};

template <class T>
struct KdePeak {
  int x = -1, y = -1;      // the pixel of the largest density
  T density = T(0);        // its (unnormalised) density: the sum of the points' kernels
  uint32_t evaluated = 0;  // pixels evaluated (the work)
  bool found = false;      // false: no points
  bool exact = true;       // false: h too large for MaxR, the caller must run kde_full_search
};

namespace kde_detail {

template <class T>
inline T clamp_abs(const T& z, const T& limit) {
  return z > limit ? limit : (z < -limit ? T(-limit) : z);
}

// One point's kernel at pixel (x, y): exp(-zx^2 / 2) exp(-zy^2 / 2), z the offset in units of h.
// The offsets are clamped to 16 h, where the kernel is zero in every format, so a far point
// cannot overflow a fixed-point square.
template <class T>
inline T term(const GazePoint<T>& p, int x, int y, const T& inv_h) {
  const T sixteen = numeric::from_int<T>(16);
  const T half = numeric::lit<T>(0.5);
  const T zx = clamp_abs(T((numeric::from_int<T>(x) - p.x) * inv_h), sixteen);
  const T zy = clamp_abs(T((numeric::from_int<T>(y) - p.y) * inv_h), sixteen);
  return T(numeric::exp(T(-(zx * zx) * half)) * numeric::exp(T(-(zy * zy) * half)));
}

// The density at (x, y): the terms summed in the points' order.
template <class T, int MaxPoints>
inline T density(const GazePoint<T> pts[], int n, int x, int y, const T& inv_h) {
  T s = T(0);
  for (int i = 0; i < MaxPoints; ++i) {
    if (i >= n) break;
    s = T(s + term(pts[i], x, y, inv_h));
  }
  return s;
}

// Evaluates pixel (x, y) and keeps it when it beats the best so far: a larger density, or an
// equal one first in row-major order (as a scan that keeps the first maximum finds it).
template <class T, int MaxPoints>
inline void consider(const GazePoint<T> pts[], int n, int x, int y, const T& inv_h, KdePeak<T>& best) {
  const T d = density<T, MaxPoints>(pts, n, x, y, inv_h);
  ++best.evaluated;
  const bool wins = !best.found || d > best.density || (d == best.density && (y < best.y || (y == best.y && x < best.x)));
  if (wins) {
    best.x = x;
    best.y = y;
    best.density = d;
    best.found = true;
  }
}

inline int clampi(int v, int lo, int hi) { return v < lo ? lo : (v > hi ? hi : v); }

// The bounding box of the points in whole pixels (floor of the least, ceil of the largest),
// clipped to the frame.
template <class T, int MaxPoints>
inline void bounding_box(const GazePoint<T> pts[], int n, int width, int height, int& x0, int& y0, int& x1, int& y1) {
  T lx = pts[0].x, hx = pts[0].x, ly = pts[0].y, hy = pts[0].y;
  for (int i = 1; i < MaxPoints; ++i) {
    if (i >= n) break;
    lx = pts[i].x < lx ? pts[i].x : lx;
    hx = pts[i].x > hx ? pts[i].x : hx;
    ly = pts[i].y < ly ? pts[i].y : ly;
    hy = pts[i].y > hy ? pts[i].y : hy;
  }
  x0 = clampi(static_cast<int>(numeric::to_int(numeric::floor(lx))), 0, width - 1);
  y0 = clampi(static_cast<int>(numeric::to_int(numeric::floor(ly))), 0, height - 1);
  x1 = clampi(static_cast<int>(-numeric::to_int(numeric::floor(T(-hx)))), 0, width - 1);
  y1 = clampi(static_cast<int>(-numeric::to_int(numeric::floor(T(-hy)))), 0, height - 1);
}

}  // namespace kde_detail

// The paper's search: every pixel of the points' bounding box (clipped to the frame). The
// reference kde_peak is tested against, for the CPU only: its loops are as long as the box.
template <class T, int MaxPoints>
KdePeak<T> kde_full_search(const GazePoint<T> pts[], int n, const T& h, int width, int height) {
  KdePeak<T> best;
  if (n <= 0 || width <= 0 || height <= 0) return best;
  n = n < MaxPoints ? n : MaxPoints;
  const T inv_h = T(numeric::one<T>() / h);
  int x0, y0, x1, y1;
  kde_detail::bounding_box<T, MaxPoints>(pts, n, width, height, x0, y0, x1, y1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      kde_detail::consider<T, MaxPoints>(pts, n, x, y, inv_h, best);
    }
  return best;
}

// The same pixel as kde_full_search, from the pixels within R of a point (see the top).
template <class T, int MaxPoints, int MaxR>
KdePeak<T> kde_peak(const GazePoint<T> pts[], int n, const T& h, int width, int height) {
  KdePeak<T> best;
  if (n <= 0 || width <= 0 || height <= 0) return best;
  n = n < MaxPoints ? n : MaxPoints;
  const T inv_h = T(numeric::one<T>() / h);
  int x0, y0, x1, y1;
  kde_detail::bounding_box<T, MaxPoints>(pts, n, width, height, x0, y0, x1, y1);
  // A lower bound of the maximum: the density at each point's own pixel (inside the box).
  for (int i = 0; i < MaxPoints; ++i) {
    if (i >= n) break;
    const int x = kde_detail::clampi(static_cast<int>(numeric::round_to_int(pts[i].x)), x0, x1);
    const int y = kde_detail::clampi(static_cast<int>(numeric::round_to_int(pts[i].y)), y0, y1);
    kde_detail::consider<T, MaxPoints>(pts, n, x, y, inv_h, best);
  }
  // The radius beyond which no pixel can reach it: n (k(R) + 2 e) < bound, k(R) the kernel at R
  // pixels and e a bound on one term's rounding error (numeric::tiny), so that a pixel left out
  // cannot beat the bound even by rounding.
  const T e = numeric::tiny<T>();
  const T nn = numeric::from_int<T>(n);
  int r = -1;
  for (int k = 1; k <= MaxR; ++k) {
    const GazePoint<T> origin = {T(0), T(0)};
    const T kr = kde_detail::term(origin, k, 0, inv_h);
    if (T(nn * T(kr + T(e + e))) < best.density) {
      r = k;
      break;
    }
  }
  if (r < 0) {  // h too wide for MaxR: the answer is not proven
    best.exact = false;
    return best;
  }
  // Every pixel within r of a point (a square of side 2r + 1 around its pixel, inside the box).
  // A pixel of two squares is evaluated twice to the same value, which changes nothing.
  for (int i = 0; i < MaxPoints; ++i) {
    if (i >= n) break;
    const int cx = static_cast<int>(numeric::round_to_int(pts[i].x)), cy = static_cast<int>(numeric::round_to_int(pts[i].y));
    for (int dy = -MaxR - 1; dy <= MaxR + 1; ++dy) {
      if (dy < -r - 1 || dy > r + 1) continue;
      const int y = cy + dy;
      if (y < y0 || y > y1) continue;
      for (int dx = -MaxR - 1; dx <= MaxR + 1; ++dx) {
        if (dx < -r - 1 || dx > r + 1) continue;
        const int x = cx + dx;
        if (x < x0 || x > x1) continue;
        kde_detail::consider<T, MaxPoints>(pts, n, x, y, inv_h, best);
      }
    }
  }
  return best;
}

}  // namespace vision
}  // namespace mcpl

#pragma once
// The unary likelihood of the first paper's Eq. 8, phi = phi_rgb * phi_depth, from the counts of
// one raster core:
//   phi_rgb   : how well the rendered mask covers the segmentation in the window, as the
//               intersection over union of the two masks, where rendered pixels that something
//               else hides (the observation is nearer and the segmentation gives the pixel to
//               another label) are left out of the union;
//   phi_depth : the share of inliers (observed depth within the threshold of the rendered one)
//               among the rendered pixels the segmentation gives to the part and that have a
//               reading. Judging depth on the part's own pixels only matters for thin parts on
//               a table: anywhere on it a flat pose matches the table's depth.
// Each is mapped to a weight exp(-lambda (1 - share)), so lambda sets how sharply the belief
// concentrates; the parameters live in the runtime configuration.
//
// A kernel (C++14, no allocation), templated on the weight's number type Wt.
#include <stdint.h>

#include "mcpl/numeric/traits.hpp"
#include "mcpl/raster/raster_core_kernel.hpp"

namespace mcpl {
namespace raster {

template <class Wt>
struct UnaryParamsOf {
  Wt depth_lambda = numeric::lit<Wt>(8.0);
  Wt rgb_lambda = numeric::lit<Wt>(4.0);
  uint32_t min_pixels = 10;  // a particle that renders fewer pixels than this gets `floor`
  Wt floor = numeric::lit<Wt>(1e-9);
};
typedef UnaryParamsOf<double> UnaryParams;

template <class Wt>
struct UnaryTermsOf {
  Wt depth_share = numeric::zero<Wt>(), iou = numeric::zero<Wt>(), phi_depth = numeric::zero<Wt>(), phi_rgb = numeric::zero<Wt>(),
     phi = numeric::zero<Wt>();
};
typedef UnaryTermsOf<double> UnaryTerms;

// The parameters in another number type (the CPU reads them as double).
template <class To, class From>
UnaryParamsOf<To> convert_params(const UnaryParamsOf<From>& p) {
  UnaryParamsOf<To> q;
  q.depth_lambda = numeric::convert<To>(p.depth_lambda);
  q.rgb_lambda = numeric::convert<To>(p.rgb_lambda);
  q.min_pixels = p.min_pixels;
  q.floor = numeric::convert<To>(p.floor);
  return q;
}

namespace detail {
template <class Wt>
inline Wt count(uint32_t n) {
  return numeric::from_int<Wt>(static_cast<long>(n));
}
}  // namespace detail

// seg_in_window: the segmentation's pixels of the part inside the core's window
// (LabelIntegral::count(counts.window)).
template <class Wt>
inline UnaryTermsOf<Wt> unary_terms(const RasterCounts& c, uint32_t seg_in_window, const UnaryParamsOf<Wt>& p) {
  UnaryTermsOf<Wt> u;
  if (c.rendered < p.min_pixels) {
    u.phi = p.floor;
    return u;
  }
  const Wt zero = numeric::zero<Wt>(), one = numeric::one<Wt>();
  // Depth is judged where the segmentation gives the pixel to the part: elsewhere a thin part
  // lying anywhere on the table would match the table's depth.
  const uint32_t judged = c.overlap - c.overlap_missing;
  u.depth_share = judged > 0 ? Wt(detail::count<Wt>(c.overlap_inliers) / detail::count<Wt>(judged)) : zero;
  // Rendered pixels that something else hides are no evidence against the pose.
  const Wt uni = detail::count<Wt>(c.rendered) + detail::count<Wt>(seg_in_window) - detail::count<Wt>(c.overlap) - detail::count<Wt>(c.occluded);
  u.iou = uni > zero ? Wt(detail::count<Wt>(c.overlap) / uni) : zero;
  const Wt depth_arg = -(p.depth_lambda * (one - u.depth_share));
  const Wt rgb_arg = -(p.rgb_lambda * (one - u.iou));
  u.phi_depth = numeric::exp(depth_arg);
  u.phi_rgb = numeric::exp(rgb_arg);
  const Wt phi = u.phi_depth * u.phi_rgb;
  u.phi = numeric::max(p.floor, phi);
  return u;
}

template <class Wt>
inline Wt unary_likelihood(const RasterCounts& c, uint32_t seg_in_window, const UnaryParamsOf<Wt>& p) {
  return unary_terms(c, seg_in_window, p).phi;
}

}  // namespace raster
}  // namespace mcpl

#pragma once
// The unary likelihood of the first paper's Eq. 8, phi = phi_rgb * phi_depth, from the counts of
// one raster core:
//   phi_rgb   : how well the rendered mask covers the segmentation in the window, as the
//               intersection over union of the two masks;
//   phi_depth : the share of rendered pixels whose observed depth is an inlier, among those the
//               observation can speak for (pixels where the observation is nearer — something in
//               front — and pixels with no reading are neither evidence for nor against).
// Each is mapped to a weight exp(-lambda (1 - share)), so lambda sets how sharply the belief
// concentrates; the parameters live in the runtime configuration.
#include <cmath>
#include <cstdint>

#include "mcpl/raster/raster_core.hpp"

namespace mcpl::raster {

struct UnaryParams {
  double depth_lambda = 8.0;
  double rgb_lambda = 4.0;
  std::uint32_t min_pixels = 10;  // a particle that renders fewer pixels than this gets `floor`
  double floor = 1e-9;
};

struct UnaryTerms {
  double depth_share = 0, iou = 0, phi_depth = 0, phi_rgb = 0, phi = 0;
};

// seg_in_window: the segmentation's pixels of the part inside the core's window
// (LabelIntegral::count(counts.window)).
inline UnaryTerms unary_terms(const RasterCounts& c, std::uint32_t seg_in_window, const UnaryParams& p) {
  UnaryTerms u;
  if (c.rendered < p.min_pixels) {
    u.phi = p.floor;
    return u;
  }
  const std::uint32_t judged = c.rendered - c.occluded - c.missing;
  u.depth_share = judged > 0 ? static_cast<double>(c.inliers) / judged : 0.0;
  const double uni = static_cast<double>(c.rendered) + seg_in_window - c.overlap;
  u.iou = uni > 0 ? c.overlap / uni : 0.0;
  u.phi_depth = std::exp(-p.depth_lambda * (1.0 - u.depth_share));
  u.phi_rgb = std::exp(-p.rgb_lambda * (1.0 - u.iou));
  u.phi = std::max(p.floor, u.phi_depth * u.phi_rgb);
  return u;
}

inline double unary_likelihood(const RasterCounts& c, std::uint32_t seg_in_window, const UnaryParams& p) {
  return unary_terms(c, seg_in_window, p).phi;
}

}  // namespace mcpl::raster

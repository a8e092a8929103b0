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
  // Depth is judged where the segmentation gives the pixel to the part: elsewhere a thin part
  // lying anywhere on the table would match the table's depth.
  const std::uint32_t judged = c.overlap - c.overlap_missing;
  u.depth_share = judged > 0 ? static_cast<double>(c.overlap_inliers) / judged : 0.0;
  // Rendered pixels that something else hides are no evidence against the pose.
  const double uni = static_cast<double>(c.rendered) + seg_in_window - c.overlap - c.occluded;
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

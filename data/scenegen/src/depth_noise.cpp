#include "mcpl/datagen/depth_noise.hpp"

#include <algorithm>
#include <cmath>

#include "mcpl/runtime/rng.hpp"

namespace mcpl::datagen {

cv::Mat depth_to_mm(const cv::Mat& ideal) {
  cv::Mat out(ideal.size(), CV_16UC1);
  for (int v = 0; v < ideal.rows; ++v)
    for (int u = 0; u < ideal.cols; ++u) {
      const double z = ideal.at<float>(v, u);
      out.at<std::uint16_t>(v, u) = z > 0 ? static_cast<std::uint16_t>(std::clamp(std::lround(z * 1000.0), 0L, 65535L)) : 0;
    }
  return out;
}

cv::Mat apply_depth_noise(const cv::Mat& ideal, const cv::Mat& cosines, const DepthNoise& n, std::uint64_t seed) {
  CV_Assert(ideal.type() == CV_32FC1 && cosines.type() == CV_32FC1 && ideal.size() == cosines.size());
  Rng rng(seed);
  const int w = ideal.cols, h = ideal.rows;
  auto at = [&](int u, int v) { return ideal.at<float>(std::clamp(v, 0, h - 1), std::clamp(u, 0, w - 1)); };
  const double cos_start = std::cos(n.grazing_start_deg * M_PI / 180.0), cos_end = std::cos(n.grazing_end_deg * M_PI / 180.0);
  cv::Mat out(ideal.size(), CV_16UC1, cv::Scalar(0));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      // Draw every random number for every pixel, so a change in one rule does not shift the
      // stream of the others.
      const double r_lat_u = rng.normal(), r_lat_v = rng.normal(), r_axial = rng.normal();
      const double r_graze = rng.uniform(), r_shadow = rng.uniform(), r_fly = rng.uniform(), r_mix = rng.uniform(),
                   r_drop = rng.uniform();
      // Lateral jitter: read the ideal image slightly off the pixel centre (nearest neighbour).
      const int su = u + static_cast<int>(std::lround(n.lateral_px * r_lat_u));
      const int sv = v + static_cast<int>(std::lround(n.lateral_px * r_lat_v));
      double z = at(su, sv);
      if (!(z > 0)) continue;
      if (z < n.min_range_m || z > n.max_range_m) continue;
      if (r_drop < n.dropout_p) continue;
      // Grazing angles.
      const double c = cosines.at<float>(std::clamp(sv, 0, h - 1), std::clamp(su, 0, w - 1));
      if (c < cos_start) {
        const double p = c <= cos_end ? 1.0 : (cos_start - c) / (cos_start - cos_end);
        if (r_graze < p) continue;
      }
      // Depth edges in the neighbourhood: the nearest and farthest surface around.
      double nearest = z, farthest = z;
      bool background_near = false;
      for (int dv = -n.edge_shadow_px; dv <= n.edge_shadow_px; ++dv)
        for (int du = -n.edge_shadow_px; du <= n.edge_shadow_px; ++du) {
          const double q = at(su + du, sv + dv);
          if (!(q > 0)) {
            background_near = true;
            continue;
          }
          nearest = std::min(nearest, q);
          farthest = std::max(farthest, q);
        }
      const bool on_far_side = z - nearest > n.edge_jump_m;
      const bool edge = on_far_side || farthest - z > n.edge_jump_m || background_near;
      if (on_far_side && r_shadow < n.edge_shadow_p) continue;
      if (edge && r_fly < n.flying_p) z = nearest + r_mix * ((background_near ? z : farthest) - nearest);
      const double sigma = n.axial_a_m + n.axial_b_m * (z - n.axial_z0_m) * (z - n.axial_z0_m);
      z += sigma * r_axial;
      if (z <= 0) continue;
      out.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::clamp(std::lround(z * 1000.0), 0L, 65535L));
    }
  return out;
}

}  // namespace mcpl::datagen

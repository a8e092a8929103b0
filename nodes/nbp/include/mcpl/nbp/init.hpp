#pragma once
// Initial beliefs from the segmentation (the first paper's Section 5.1): each particle of part s
// is placed at the back-projected depth of a random pixel of s's mask — offset from the visible
// surface to the part's centre — with a uniformly random orientation.
#include <cstdint>
#include <span>
#include <vector>

#include "mcpl/geometry/random.hpp"
#include "mcpl/nbp/pairwise.hpp"
#include "mcpl/nbp/proposal.hpp"
#include "mcpl/raster/rasterizer.hpp"

namespace mcpl::nbp {

typedef MaskPixelOf<double> MaskPixel;  // metres

// The pixels of `label` with a depth reading.
inline std::vector<MaskPixel> mask_pixels(const std::uint16_t* labels, const double* depth, int width, int height, std::uint16_t label) {
  std::vector<MaskPixel> out;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u);
      if (labels[i] == label && depth[i] > 0) out.push_back({u, v, depth[i]});
    }
  return out;
}

// M particles for a part seen at `pixels`; `depth_offset` pushes the point from the surface
// towards the part's centre along the ray (half the part's thickness is a good value). Returns
// false when the mask is empty (the part is not seen: the caller decides what to do).
template <class G>
bool init_from_mask(std::span<const MaskPixel> pixels, const raster::Intrinsics<double>& k, double depth_offset, G& g,
                    std::span<DualQuat<double>> out) {
  if (pixels.empty()) return false;
  for (auto& x : out) {
    const MaskPixel& p = pixels[static_cast<std::size_t>(g.uniform() * static_cast<double>(pixels.size())) % pixels.size()];
    const double z = p.z + depth_offset;
    const Vec3<double> t{(p.u - k.cx) / k.fx * z, (p.v - k.cy) / k.fy * z, z};
    x = geometry::from_rotation_translation(geometry::random_quat<double>(g), t);
  }
  return true;
}

}  // namespace mcpl::nbp

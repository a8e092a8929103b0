#pragma once
// One particle's steps that the region's processes (region.hpp) and the CPU's loop in the same
// formats (graphs/pose/src/numeric.cpp) both call; no streams, so the CPU side does not see
// hls_stream.h. C++14, as the HLS front end reads it.
#include <stdint.h>

#include "mcpl/pose/region_types.hpp"
#include "mcpl/raster/raster_core_kernel.hpp"
#include "mcpl/raster/segmentation.hpp"
#include "mcpl/raster/unary.hpp"

namespace mcpl {
namespace pose {
namespace hls_region {

// The unary likelihood of one particle: the raster core over the core's memory, then Eq. 8.
template <class N, int W, int MaxV, int MaxT, class Tri>
typename N::weight unary_of(const UnaryConfig<N>& cfg, const DualQuat<typename N::pose>& x, const raster::Vertex3<typename N::raster::coord> vertices[],
                            const Tri triangles[], const typename N::raster::depth depth[], const uint16_t labels[], const uint32_t segmentation[],
                            typename N::raster::depth zbuf[], uint8_t fbuf[], uint32_t stamp[], uint32_t& generation,
                            raster::detail::PosedVertex<typename N::raster::screen> posed[], raster::Vertex3<typename N::raster::coord> camera[],
                            uint32_t todo[]) {
  typedef typename N::raster F;
  const geometry::Mat4<typename N::pose> m = geometry::to_matrix(x);
  raster::RasterPose<typename F::coord> pose;
  for (int i = 0; i < 3; ++i) {
    pose.t[i] = numeric::convert<typename F::coord>(m.m[i][3]);
    for (int j = 0; j < 3; ++j) pose.r[i][j] = numeric::convert<typename F::coord>(m.m[i][j]);
  }
  const raster::RasterCounts c =
      raster::raster_core_kernel<F, W, MaxV, MaxT>(cfg.raster, pose, vertices, triangles, depth, labels, zbuf, fbuf, stamp, generation, posed, camera, todo);
  const uint32_t seg = cfg.has_segmentation ? raster::window_count(segmentation, cfg.raster.image_width, c.window) : 0u;
  return raster::unary_likelihood(c, seg, cfg.params);
}

}  // namespace hls_region
}  // namespace pose
}  // namespace mcpl

#pragma once
// The number formats of a pose-estimation design, one per role (synth.yaml's number_formats):
//   pose    particles, joints, the jitter: DualQuat<pose> (the paper's 16-bit fixed point)
//   weight  unary likelihoods, pairwise terms, message weights, the resampler (float)
//   coord, screen, depth   the raster core's roles (raster/formats.hpp); screen also holds the
//           proposal's back-projection (pixel indices times depths over focal lengths)
// C++14, as the HLS front end reads it.
#include "mcpl/raster/formats.hpp"

namespace mcpl {
namespace pose {

template <class Pose, class Weight, class Coord = Pose, class Screen = Pose, class Depth = Pose>
struct Numbers {
  typedef Pose pose;
  typedef Weight weight;
  typedef raster::Formats<Coord, Screen, Depth> raster;
  typedef Screen camera;
};

// Every role in one type: what the CPU's double run is.
template <class S>
struct UniformNumbers : Numbers<S, S, S, S, S> {};

}  // namespace pose
}  // namespace mcpl

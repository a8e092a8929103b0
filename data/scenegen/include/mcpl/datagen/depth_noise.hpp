#pragma once
// A structured-light / time-of-flight depth camera's errors, applied to a rendered ideal depth
// image to make the observation of a generated scene:
//  - axial noise growing with distance, sigma(z) = a + b (z - z0)^2 (the Kinect model of Nguyen,
//    Izadi and Lovell 2012: a = 1.2 mm, b = 1.9 mm/m^2, z0 = 0.4 m), and a little lateral jitter;
//  - readings quantised to whole millimetres (the 16-bit PNG's unit);
//  - missing readings (0) at grazing angles (the surface turns away from the camera), near depth
//    edges (the projector's shadow: on the far side of a jump) and outside the working range;
//  - a few flying pixels at depth edges, a mix of the near and the far depth;
//  - sparse random dropouts.
// Deterministic for a given seed.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace mcpl::datagen {

struct DepthNoise {
  double axial_a_m = 0.0012, axial_b_m = 0.0019, axial_z0_m = 0.4;
  double lateral_px = 0.5;            // sigma of the lateral jitter, pixels (applied as a resample)
  double min_range_m = 0.3, max_range_m = 4.0;
  double grazing_start_deg = 75, grazing_end_deg = 85;  // dropout probability ramps 0 -> 1
  double edge_jump_m = 0.02;          // a neighbour this much farther or nearer marks a depth edge
  int edge_shadow_px = 2;             // on the far side of an edge, readings are lost this wide ...
  double edge_shadow_p = 0.7;         // ... with this probability
  double flying_p = 0.03;             // edge pixels that become flying pixels
  double dropout_p = 0.002;           // isolated missing readings anywhere
};

// ideal: metres (CV_32FC1, 0 = nothing); cosines: |cos| of the angle between normal and ray
// (CV_32FC1, same size). Returns CV_16UC1 millimetres, 0 = no reading.
cv::Mat apply_depth_noise(const cv::Mat& ideal, const cv::Mat& cosines, const DepthNoise& noise, std::uint64_t seed);

// The ideal depth in millimetres (rounded), for the ground truth files.
cv::Mat depth_to_mm(const cv::Mat& ideal);

}  // namespace mcpl::datagen

#pragma once
// 2D views of known 3D people through real cameras, with the faults a detector makes: pixel
// noise, joints not detected, people a camera misses, and one outlier camera whose skeletons are
// all displaced. The geometry experiment of docs/hpe.md: the triangulation measured where the
// truth is known.
#include <cstdint>
#include <vector>

#include "mcpl/hpe/truth.hpp"
#include "mcpl/multiview/association.hpp"
#include "mcpl/multiview/camera.hpp"

namespace mcpl::hpe {

struct SyntheticOptions {
  double noise_px = 1;     // Gaussian noise per pixel coordinate (sigma)
  double drop_joint = 0;   // probability that a joint is not detected in a view
  double drop_view = 0;    // probability that a camera misses a person
  int outlier_camera = -1; // index of the camera whose skeletons are displaced (-1: none)
  double outlier_px = 80;  // by this, in a random direction per person
  double confidence = 0.9; // of a detected joint, jittered by +-0.1
  bool shuffle = true;     // the people of a view in a random order
  std::uint64_t seed = 1;
};

// One view per camera (joints behind a camera or outside its image are not detected; a person
// with fewer than 4 joints in the image is not in the view).
std::vector<multiview::CameraView> synthesise_views(const std::vector<multiview::Camera>& cameras, const std::vector<TruePerson>& people,
                                                    const SyntheticOptions& o);

}  // namespace mcpl::hpe

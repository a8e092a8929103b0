#pragma once
// The geometry experiment (docs/hpe.md): known 3D people seen through real cameras with the
// detector's faults (synthetic.hpp), reconstructed by the seed's method as its code ran, as it
// was meant, and by ours, for 2 to N cameras; MPJPE, PCK and HC-PCK against the truth.
#include <string>
#include <vector>

#include "mcpl/hpe/synthetic.hpp"
#include "mcpl/hpe/truth.hpp"
#include "mcpl/multiview/reconstruction.hpp"

namespace mcpl::hpe {

struct GeometryOptions {
  int min_cameras = 2, max_cameras = 6;
  SyntheticOptions synthetic;  // its outlier_camera is the subset's index (-1: none)
  int repeats = 5;             // draws of the faults per frame of truth
  multiview::ReconstructionOptions ours;
};

struct GeometryRow {
  std::string method;  // "seed (as run)", "seed (as meant)", "ours"
  int cameras = 0;
  std::vector<std::string> camera_names;
  Scores scores;
  double ms_per_frame = 0;  // the reconstruction's time per frame set
  // Of the true joints, those inside the images of two cameras or more: the most any method can
  // triangulate (a person at the dome's edge leaves some cameras' fields of view).
  double seen_by_two = 0;
};

// `cameras` in the order subsets are taken from: N cameras are N of them spread evenly over the
// list (its first, then every len / N-th).
std::vector<GeometryRow> evaluate_geometry(const std::vector<multiview::Camera>& cameras, const std::vector<std::vector<TruePerson>>& frames,
                                           const GeometryOptions& o);

std::string geometry_text(const std::vector<GeometryRow>& rows, const GeometryOptions& o);
std::string geometry_json(const std::vector<GeometryRow>& rows, const GeometryOptions& o);

// N of the cameras spread evenly over the list.
std::vector<multiview::Camera> spread(const std::vector<multiview::Camera>& cameras, int n);

}  // namespace mcpl::hpe

#pragma once
// Known 3D skeletons and what is measured against them: CMU Panoptic's body3DScene files (per
// body an id and 19 joints, x y z in centimetres and a confidence, -1 for a joint not
// reconstructed) read as COCO-17 people in millimetres; the seed's metrics (MPJPE, PCK at a
// distance, HC-PCK over the joints seen with confidence) over people matched to the truth.
#include <array>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mcpl/multiview/skeleton.hpp"

namespace mcpl::hpe {

class TruthError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TruePerson {
  int id = 0;
  std::array<std::optional<Eigen::Vector3d>, multiview::kJoints> joints{};  // millimetres
};

std::vector<TruePerson> read_panoptic_bodies(const std::filesystem::path& file);

struct Scores {
  int people_true = 0, people_found = 0, people_matched = 0;
  int joints_true = 0;    // true joints of every true person
  int joints_found = 0;   // of them, estimated in the matched person
  double mpjpe_mm = 0;    // mean over the joints found
  double pck_250 = 0, pck_150 = 0;  // fractions of the true joints within 250 / 150 mm (missing: a miss)
  double worst_mm = 0;    // the largest joint error found
  double worst_3_mm = 0;  // ... among the joints triangulated from 3 cameras or more
  double hc_pck_250 = 0;  // PCK at 250 mm over the joints estimated with confidence > 0.6
  int hc_joints = 0;
};

// Estimated people matched to the true ones (greedily, by mean joint distance, under 500 mm);
// `confidence`, when given, is per estimated person and joint (for HC-PCK).
Scores score(const std::vector<TruePerson>& truth, const std::vector<multiview::Person3d>& estimate,
             const std::vector<std::array<double, multiview::kJoints>>* confidence = nullptr);

// Scores of several frames together (every joint counted once).
Scores combine(const std::vector<Scores>& frames);

}  // namespace mcpl::hpe

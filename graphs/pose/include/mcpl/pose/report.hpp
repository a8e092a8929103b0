#pragma once
// What a run reports: each part's estimated pose and, when the frame has ground truth, its
// translation error, rotation error (about the part's symmetry axis where it has one) and
// ADD-S; the median time per iteration; the output hash. As text, as JSON and as a picture.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "mcpl/metrics/errors.hpp"
#include "mcpl/pose/estimator.hpp"

namespace mcpl::pose {

inline constexpr double kSuccessAddSCm = 2.0;  // a part is found when its ADD-S is under 2 cm

struct PartResult {
  std::string name;
  Eigen::Isometry3d estimate = Eigen::Isometry3d::Identity();  // camera_T_part
  bool has_truth = false;
  bool symmetric = false;  // the rotation error ignores turns about the part's axis
  metrics::PartErrors errors;
  // The unary likelihood of the part's node at the estimate and at the truth: which of the
  // search or the likelihood is to blame when an estimate is off.
  double phi_estimate = 0, phi_truth = 0;
};

struct Report {
  std::vector<PartResult> parts;
  double per_iteration_ms = 0;  // median
  bool has_truth = false;       // every part has ground truth
  bool success = false;         // has_truth and every part's ADD-S under kSuccessAddSCm
};

Report make_report(const Problem& p, const EstimateResult& r);
// With the metrics' part information already made (mcpl eval makes it once per object).
Report make_report(const Problem& p, const EstimateResult& r, const std::vector<metrics::PartModelInfo>& info);

std::string report_text(const Problem& p, const EstimateResult& r, const Report& rep);
nlohmann::json report_json(const Problem& p, const EstimateResult& r, const Report& rep);
// The estimate drawn over the frame's image (wireframe of each part), with the errors in the title.
void write_overlay(const Problem& p, const Report& rep, const std::string& png);

}  // namespace mcpl::pose

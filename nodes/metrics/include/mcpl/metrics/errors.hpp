#pragma once
// Pose errors of one part: an estimated against a true camera_T_part.
//
//   trans_err_cm     distance between the part's centre (the area-weighted surface centroid,
//                    PartModelInfo::centre) placed by both poses
//   rot_err_deg      angle of R_est^T R_true
//   rot_err_sym_deg  the rotation error minimised over the part's symmetries: over the discrete
//                    group S (PartModelInfo::discrete_symmetries, identity included) of
//                    - with a continuous axis a: the angle between R_est a and R_true S a (the
//                      minimum over turns about a, in closed form)
//                    - without: the angle of R_est^T R_true S
//                    rot_err_deg for a part without symmetry
//   add_cm           ADD: mean over the samples x of |T_est x - T_true x|
//   add_s_cm         ADD-S: mean over the samples x of the distance from T_est x to the closest
//                    point of the part's surface placed at T_true (exact point-to-triangle
//                    distance, the dense limit of the closest-model-point ADD-S)
// Everything in centimetres and degrees. See docs/metrics.md.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "mcpl/metrics/surface.hpp"
#include "mcpl/metrics/symmetry.hpp"
#include "mcpl/model/model.hpp"

namespace mcpl::metrics {

// What the errors need of a part, prepared once per part.
struct PartModelInfo {
  std::string name;                              // the part's (link's) name, for messages
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // area-weighted surface centroid, part frame, m
  double diameter = 0;                           // bounding-box diagonal of the mesh, m
  std::optional<SymmetryAxis> symmetry;          // the continuous symmetry axis, if any
  // The discrete symmetry group (detect_symmetry_group): rotations S in the part frame about
  // centre, the identity first; a part point x and centre + S (x - centre) are
  // indistinguishable. For a body of revolution {I} or {I, a half turn perpendicular to its axis}.
  std::vector<Eigen::Matrix3d> discrete_symmetries{Eigen::Matrix3d::Identity()};
  std::size_t symmetry_order = 1;                // discrete_symmetries.size() (times the continuous axis, if any)
  std::string symmetry_description = "none";     // "D2 (C2 about x, y, z)", "continuous about x", ...
  std::vector<Eigen::Vector3d> samples;          // surface samples, part frame, m
  std::shared_ptr<const SurfaceIndex> surface;   // closest points on the mesh, for ADD-S
};

struct PartInfoOptions {
  std::size_t samples = 1500;        // points for ADD/ADD-S and the symmetry test
  std::uint64_t seed = kDefaultSeed;
  bool detect_symmetry = true;       // false: symmetry stays empty, discrete_symmetries the identity
  SymmetryOptions symmetry;          // its samples and seed are ignored: the ones above are used
};

// std::invalid_argument naming the part when its mesh is empty or has no area.
PartModelInfo make_part_model_info(const model::Part& part, const PartInfoOptions& options = {});
PartModelInfo make_part_model_info(const std::string& name, const model::Mesh& mesh,
                                   const PartInfoOptions& options = {});
// One per part of the model, in part order.
std::vector<PartModelInfo> make_model_info(const model::ArticulatedModel& model, const PartInfoOptions& options = {});

struct PartErrors {
  double trans_err_cm = 0;
  double rot_err_deg = 0;
  double rot_err_sym_deg = 0;
  double add_cm = 0;
  double add_s_cm = 0;
};

// est, truth: camera_T_part (or any common frame). std::invalid_argument naming the part and the
// pose when a pose has a non-finite entry or its linear part is not a rotation (|R^T R - I| or
// |det R - 1| above 1e-6).
PartErrors part_errors(const PartModelInfo& info, const Eigen::Isometry3d& est, const Eigen::Isometry3d& truth);

// The pieces, in degrees: the angle of est^T truth, and the angle between est*axis and truth*axis.
double rotation_error_deg(const Eigen::Matrix3d& est, const Eigen::Matrix3d& truth);
double axis_rotation_error_deg(const Eigen::Matrix3d& est, const Eigen::Matrix3d& truth, const Eigen::Vector3d& axis);
// rot_err_sym_deg: the minimum over S in symmetries (the identity is always included) of
// rotation_error_deg(est, truth S), or with an axis of axis_rotation_error_deg between est a
// and truth S a.
double symmetric_rotation_error_deg(const Eigen::Matrix3d& est, const Eigen::Matrix3d& truth,
                                    const std::vector<Eigen::Matrix3d>& symmetries,
                                    const std::optional<Eigen::Vector3d>& axis = {});

}  // namespace mcpl::metrics

// Per-part pose errors: translation of the centre, rotation (plain and modulo the symmetry
// axis), ADD and ADD-S.
#include "mcpl/metrics/errors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mcpl::metrics {

namespace {

constexpr double kDeg = 180 / std::numbers::pi;

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

void check_pose(const PartModelInfo& info, const Eigen::Isometry3d& pose, const char* which) {
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument("metrics: part '" + info.name + "': the " + which + " pose " + why);
  };
  if (!pose.matrix().topRows<3>().allFinite()) fail("has a non-finite entry (NaN or infinity)");
  const Eigen::Matrix3d r = pose.linear();
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || std::abs(r.determinant() - 1) > 1e-6)
    fail("is not a rigid transform (its linear part is not a rotation)");
}

}  // namespace

double rotation_error_deg(const Eigen::Matrix3d& est, const Eigen::Matrix3d& truth) {
  // Through the quaternion (2 atan2(|v|, |w|)): accurate near 0 and 180 degrees, unlike acos.
  const Eigen::Quaterniond q(est.transpose() * truth);
  return 2 * std::atan2(q.vec().norm(), std::abs(q.w())) * kDeg;
}

double axis_rotation_error_deg(const Eigen::Matrix3d& est, const Eigen::Matrix3d& truth, const Eigen::Vector3d& axis) {
  return angle_between(est * axis, truth * axis) * kDeg;
}

double symmetric_rotation_error_deg(const Eigen::Matrix3d& est, const Eigen::Matrix3d& truth,
                                    const std::vector<Eigen::Matrix3d>& symmetries, const std::optional<Eigen::Vector3d>& axis) {
  const auto error = [&](const Eigen::Matrix3d& t) {
    return axis ? axis_rotation_error_deg(est, t, *axis) : rotation_error_deg(est, t);
  };
  double best = error(truth);
  for (const auto& s : symmetries) best = std::min(best, error(truth * s));
  return best;
}

PartModelInfo make_part_model_info(const std::string& name, const model::Mesh& mesh, const PartInfoOptions& options) {
  PartModelInfo info;
  info.name = name;
  const SurfaceMoments moments = surface_moments(mesh);
  if (mesh.empty() || !(moments.area > 0))
    throw std::invalid_argument("metrics: part '" + name + "' has " +
                                (mesh.empty() ? "an empty mesh" : "a mesh without area") +
                                ": its pose errors cannot be computed (was the URDF loaded with load_meshes = false?)");
  info.centre = moments.centroid;
  info.diameter = mesh.bounds().cast<double>().diagonal().norm();
  info.samples = sample_surface(mesh, std::max<std::size_t>(options.samples, 1), options.seed);
  info.surface = std::make_shared<const SurfaceIndex>(mesh);
  if (options.detect_symmetry) {
    SymmetryGroup group = detect_symmetry_group(*info.surface, moments, info.samples, options.symmetry);
    info.symmetry = group.axis;
    info.discrete_symmetries = std::move(group.rotations);
    info.symmetry_description = std::move(group.description);
  } else {
    info.symmetry_description = "none (not detected)";
  }
  info.symmetry_order = info.discrete_symmetries.size();
  return info;
}

PartModelInfo make_part_model_info(const model::Part& part, const PartInfoOptions& options) {
  return make_part_model_info(part.name, part.mesh, options);
}

std::vector<PartModelInfo> make_model_info(const model::ArticulatedModel& model, const PartInfoOptions& options) {
  std::vector<PartModelInfo> out;
  out.reserve(model.parts().size());
  for (const auto& p : model.parts()) out.push_back(make_part_model_info(p, options));
  return out;
}

PartErrors part_errors(const PartModelInfo& info, const Eigen::Isometry3d& est, const Eigen::Isometry3d& truth) {
  check_pose(info, est, "estimated");
  check_pose(info, truth, "true");
  if (!info.surface || info.samples.empty())
    throw std::invalid_argument("metrics: part '" + info.name + "': PartModelInfo not prepared (use make_part_model_info)");
  PartErrors e;
  e.trans_err_cm = 100 * (est * info.centre - truth * info.centre).norm();
  e.rot_err_deg = rotation_error_deg(est.linear(), truth.linear());
  // The symmetries turn about the centre, so the centre's translation error is the same for
  // every equivalent pose.
  e.rot_err_sym_deg = symmetric_rotation_error_deg(
      est.linear(), truth.linear(), info.discrete_symmetries,
      info.symmetry ? std::optional<Eigen::Vector3d>(info.symmetry->direction) : std::nullopt);
  // ADD-S in the true part frame, where the surface index lives: truth^-1 est moves a sample
  // from where the estimate puts it to the part frame; distances are unchanged by truth^-1.
  const Eigen::Isometry3d relative = truth.inverse(Eigen::Isometry) * est;
  double add = 0, add_s = 0;
  for (const auto& x : info.samples) {
    const Eigen::Vector3d moved = relative * x;
    add += (moved - x).norm();
    add_s += info.surface->distance(moved);
  }
  const auto n = static_cast<double>(info.samples.size());
  e.add_cm = 100 * add / n;
  e.add_s_cm = 100 * add_s / n;
  return e;
}

}  // namespace mcpl::metrics

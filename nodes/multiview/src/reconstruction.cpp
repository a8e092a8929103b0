// One instant's 3D people (mcpl/multiview/reconstruction.hpp).
#include "mcpl/multiview/reconstruction.hpp"

#include <algorithm>

namespace mcpl::multiview {

Reconstruction reconstruct(const std::vector<Camera>& cameras, const std::vector<CameraView>& views, const ReconstructionOptions& o) {
  Reconstruction r;
  std::vector<std::vector<std::pair<int, int>>> groups;
  if (o.associate) {
    Association a = associate(cameras, views, o.association);
    groups = std::move(a.groups);
    r.unmatched = a.unmatched;
  } else {
    std::vector<std::pair<int, int>> first;
    for (std::size_t v = 0; v < views.size(); ++v)
      if (!views[v].people.empty()) first.emplace_back(static_cast<int>(v), 0);
    if (first.size() >= 2) groups.push_back(std::move(first));
  }
  for (const auto& g : groups) {
    std::vector<std::pair<int, const Skeleton2d*>> vs;
    for (const auto& [v, p] : g) vs.emplace_back(views[static_cast<std::size_t>(v)].camera, &views[static_cast<std::size_t>(v)].people[static_cast<std::size_t>(p)]);
    Person3d person = triangulate_person(cameras, vs, o.triangulation);
    if (person.found() < o.min_joints) continue;
    // The cameras of the views, for the confidence of each joint.
    std::array<double, kJoints> conf{};
    for (int j = 0; j < kJoints; ++j) {
      const auto& used = person.cameras[static_cast<std::size_t>(j)];
      double sum = 0;
      for (const auto& [cam, s] : vs)
        for (int c : used)
          if (c == cam) sum += s->joints[static_cast<std::size_t>(j)].confidence;
      conf[static_cast<std::size_t>(j)] = used.empty() ? 0 : sum / static_cast<double>(used.size());
    }
    person.views = g;
    r.people.push_back(std::move(person));
    r.confidence.push_back(conf);
  }
  return r;
}

std::vector<double> leave_one_out_px(const std::vector<Camera>& cameras, const std::vector<CameraView>& views, const Person3d& person,
                                     const TriangulationOptions& o) {
  TriangulationOptions plain = o;
  plain.ransac = false;
  std::vector<double> errors;
  for (int j = 0; j < kJoints; ++j) {
    const auto& used = person.cameras[static_cast<std::size_t>(j)];
    if (used.size() < 3) continue;
    // The used cameras' observations of this joint.
    std::vector<Observation> obs;
    for (const auto& [v, p] : person.views) {
      const CameraView& cv = views[static_cast<std::size_t>(v)];
      if (std::find(used.begin(), used.end(), cv.camera) == used.end()) continue;
      obs.push_back({cv.camera, cv.people[static_cast<std::size_t>(p)].joints[static_cast<std::size_t>(j)]});
    }
    for (std::size_t out = 0; out < obs.size(); ++out) {
      std::vector<Observation> rest;
      for (std::size_t k = 0; k < obs.size(); ++k)
        if (k != out) rest.push_back(obs[k]);
      const JointResult r = triangulate_joint(cameras, rest, plain);
      if (r.found) errors.push_back(reprojection_px(cameras[static_cast<std::size_t>(obs[out].camera)], r.point, obs[out].keypoint.pixel));
    }
  }
  return errors;
}

ReconstructionOptions seed_as_ran() {
  ReconstructionOptions o;
  o.associate = false;
  o.triangulation.undistort = false;
  o.triangulation.weighted_passes = 0;
  o.triangulation.ransac = false;
  return o;
}

ReconstructionOptions seed_as_meant() {
  ReconstructionOptions o = seed_as_ran();
  o.triangulation.weighted_passes = 3;
  return o;
}

}  // namespace mcpl::multiview

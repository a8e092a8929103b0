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
  if (o.duplicate_mm > 0) drop_duplicate_people(r, o.duplicate_mm);
  return r;
}

void drop_duplicate_people(Reconstruction& r, double mm) {
  const std::size_t n = r.people.size();
  std::vector<bool> drop(n, false);
  const auto weight = [&r](std::size_t i) { return std::make_pair(r.people[i].views.size(), r.people[i].found()); };
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      if (drop[a] || drop[b]) continue;
      double sum = 0;
      int shared = 0;
      for (int j = 0; j < kJoints; ++j) {
        const auto& x = r.people[a].joints[static_cast<std::size_t>(j)];
        const auto& y = r.people[b].joints[static_cast<std::size_t>(j)];
        if (x && y) {
          sum += (*x - *y).norm();
          ++shared;
        }
      }
      if (shared < 3 || sum / shared >= mm) continue;
      drop[weight(a) >= weight(b) ? b : a] = true;
    }
  Reconstruction kept;
  kept.unmatched = r.unmatched;
  kept.duplicates = r.duplicates;
  for (std::size_t i = 0; i < n; ++i) {
    if (drop[i]) {
      ++kept.duplicates;
      continue;
    }
    kept.people.push_back(std::move(r.people[i]));
    kept.confidence.push_back(r.confidence[i]);
  }
  r = std::move(kept);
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

// The association of people across views (mcpl/multiview/association.hpp).
#include "mcpl/multiview/association.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <set>

#include <Eigen/Dense>

namespace mcpl::multiview {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// The distance (normalised units) of point q from the epipolar line E p.
double line_distance(const Eigen::Matrix3d& e, const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
  const Eigen::Vector3d l = e * Eigen::Vector3d(p.x(), p.y(), 1);
  const double n = std::hypot(l.x(), l.y());
  if (!(n > 1e-12)) return std::numeric_limits<double>::infinity();
  return std::abs(l.dot(Eigen::Vector3d(q.x(), q.y(), 1))) / n;
}

// A skeleton's joints as undistorted normalised points (none below the confidence asked).
using Rays = std::array<std::optional<Eigen::Vector2d>, kJoints>;

Rays rays_of(const Camera& c, const Skeleton2d& s, const AssociationOptions& o) {
  Rays r;
  for (int j = 0; j < kJoints; ++j) {
    const Keypoint& k = s.joints[static_cast<std::size_t>(j)];
    if (k.confidence >= o.min_confidence) r[static_cast<std::size_t>(j)] = c.normalised(k.pixel);
  }
  return r;
}

double distance_of(const Camera& a, const Rays& ra, const Camera& b, const Rays& rb, const AssociationOptions& o) {
  // b's frame from a's: X_b = R_ab X_a + t_ab; the essential matrix maps a's points to b's lines.
  const Eigen::Matrix3d r_ab = b.R * a.R.transpose();
  const Eigen::Vector3d t_ab = b.t - r_ab * a.t;
  const Eigen::Matrix3d e = skew(t_ab) * r_ab;
  std::vector<double> d;
  for (int j = 0; j < kJoints; ++j) {
    const auto& pa = ra[static_cast<std::size_t>(j)];
    const auto& pb = rb[static_cast<std::size_t>(j)];
    if (!pa || !pb) continue;
    d.push_back(0.5 * (line_distance(e, *pa, *pb) * b.focal() + line_distance(e.transpose(), *pb, *pa) * a.focal()));
  }
  if (static_cast<int>(d.size()) < o.min_joints) return -1;
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

}  // namespace

double epipolar_distance(const Camera& a, const Skeleton2d& sa, const Camera& b, const Skeleton2d& sb, const AssociationOptions& o) {
  return distance_of(a, rays_of(a, sa, o), b, rays_of(b, sb, o), o);
}

Association associate(const std::vector<Camera>& cameras, const std::vector<CameraView>& views, const AssociationOptions& o) {
  // Every skeleton is a node (view, person); the distances between nodes of different cameras.
  std::vector<std::pair<int, int>> nodes;
  for (std::size_t v = 0; v < views.size(); ++v)
    for (std::size_t p = 0; p < views[v].people.size(); ++p) nodes.emplace_back(static_cast<int>(v), static_cast<int>(p));
  const std::size_t n = nodes.size();
  std::vector<Rays> rays;
  for (const auto& [v, p] : nodes) {
    const CameraView& cv = views[static_cast<std::size_t>(v)];
    rays.push_back(rays_of(cameras[static_cast<std::size_t>(cv.camera)], cv.people[static_cast<std::size_t>(p)], o));
  }
  std::vector<double> dist(n * n, -1);
  struct Edge {
    double d;
    std::size_t a, b;
  };
  std::vector<Edge> edges;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = i + 1; k < n; ++k) {
      const CameraView& va = views[static_cast<std::size_t>(nodes[i].first)];
      const CameraView& vb = views[static_cast<std::size_t>(nodes[k].first)];
      if (va.camera == vb.camera) continue;
      const double d = distance_of(cameras[static_cast<std::size_t>(va.camera)], rays[i], cameras[static_cast<std::size_t>(vb.camera)], rays[k], o);
      dist[i * n + k] = dist[k * n + i] = d;
      if (d >= 0 && d < o.epipolar_px) edges.push_back({d, i, k});
    }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) { return x.d < y.d || (x.d == y.d && (x.a < y.a || (x.a == y.a && x.b < y.b))); });
  // Groups, closest pairs first: two groups merge when they share no camera and every pair of
  // their members that could be compared agrees.
  std::vector<std::size_t> group(n);
  std::iota(group.begin(), group.end(), std::size_t{0});
  std::map<std::size_t, std::vector<std::size_t>> members;
  for (std::size_t i = 0; i < n; ++i) members[i] = {i};
  for (const Edge& e : edges) {
    const std::size_t ga = group[e.a], gb = group[e.b];
    if (ga == gb) continue;
    bool ok = true;
    std::set<int> cams;
    for (std::size_t m : members[ga]) cams.insert(views[static_cast<std::size_t>(nodes[m].first)].camera);
    for (std::size_t m : members[gb]) {
      if (cams.count(views[static_cast<std::size_t>(nodes[m].first)].camera)) ok = false;
      for (std::size_t q : members[ga]) {
        const double d = dist[m * n + q];
        if (d >= o.epipolar_px) ok = false;
      }
    }
    if (!ok) continue;
    for (std::size_t m : members[gb]) {
      group[m] = ga;
      members[ga].push_back(m);
    }
    members.erase(gb);
  }
  Association out;
  for (auto& [g, ms] : members) {
    if (ms.size() < 2) {
      ++out.unmatched;
      continue;
    }
    std::sort(ms.begin(), ms.end());
    std::vector<std::pair<int, int>> grp;
    for (std::size_t m : ms) grp.push_back(nodes[m]);
    out.groups.push_back(std::move(grp));
  }
  return out;
}

}  // namespace mcpl::multiview

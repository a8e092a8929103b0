// Triangulation (mcpl/multiview/triangulation.hpp).
#include "mcpl/multiview/triangulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>

namespace mcpl::multiview {

namespace {

// One observation ready for the linear system: the camera and its normalised, undistorted point.
struct Ray {
  int camera;
  std::size_t obs;  // index into the observations
  Eigen::Vector2d xy;
  double confidence_weight;
};

double confidence_weight(double c, const TriangulationOptions& o) { return c >= o.low_confidence ? c : c * c; }

// Eq. 3.1 with the rows of Eqs. 3.3-3.4 written for the camera's [R | t] and normalised
// coordinates: (x r3 - r1) X = t1 - x t3 and (y r3 - r2) X = t2 - y t3, each row weighted.
// `depth_weights` scales a camera's rows by (f / z)^2 at `previous` (Eq. 3.7's w_d).
std::optional<Eigen::Vector3d> solve(const std::vector<Camera>& cams, const std::vector<Ray>& rays, const std::vector<std::size_t>& use, bool weighted,
                                     const Eigen::Vector3d* previous) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (std::size_t k : use) {
    const Ray& r = rays[k];
    const Camera& c = cams[static_cast<std::size_t>(r.camera)];
    double w = 1;
    if (weighted) {
      w = r.confidence_weight;
      if (previous) {
        const double z = c.to_camera(*previous).z();
        if (z > 1e-6) w *= (c.focal() / z) * (c.focal() / z);
      }
    }
    for (int row = 0; row < 2; ++row) {
      const double p = r.xy(row);
      const Eigen::Vector3d a = p * c.R.row(2).transpose() - c.R.row(row).transpose();
      const double b = c.t(row) - p * c.t(2);
      ata += w * a * a.transpose();
      atb += w * a * b;
    }
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(ata);
  if (lu.rank() < 3) return std::nullopt;
  const Eigen::Vector3d x = lu.solve(atb);
  if (!x.allFinite()) return std::nullopt;
  return x;
}

// The linear solution, then the weighted passes.
std::optional<Eigen::Vector3d> fit(const std::vector<Camera>& cams, const std::vector<Ray>& rays, const std::vector<std::size_t>& use,
                                   const TriangulationOptions& o) {
  std::optional<Eigen::Vector3d> x = solve(cams, rays, use, false, nullptr);
  for (int pass = 0; pass < o.weighted_passes && x; ++pass) {
    const Eigen::Vector3d prev = *x;
    x = solve(cams, rays, use, true, &prev);
  }
  return x;
}

// The largest standard deviation of the point for 1 px of noise on every view: J stacks each
// camera's d(pixel)/dX at the point (the pinhole's; the lens changes it by a few per cent).
double uncertainty(const std::vector<Camera>& cams, const std::vector<Ray>& rays, const std::vector<std::size_t>& use, const Eigen::Vector3d& x) {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t k : use) {
    const Camera& c = cams[static_cast<std::size_t>(rays[k].camera)];
    const Eigen::Vector3d p = c.to_camera(x);
    if (!(p.z() > 1e-9)) return std::numeric_limits<double>::infinity();
    Eigen::Matrix<double, 2, 3> j;
    j.row(0) = c.K(0, 0) / p.z() * (c.R.row(0) - p.x() / p.z() * c.R.row(2));
    j.row(1) = c.K(1, 1) / p.z() * (c.R.row(1) - p.y() / p.z() * c.R.row(2));
    h += j.transpose() * j;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(h);
  const double smallest = es.eigenvalues()(0);
  return smallest > 0 ? 1 / std::sqrt(smallest) : std::numeric_limits<double>::infinity();
}

}  // namespace

double reprojection_px(const Camera& c, const Eigen::Vector3d& point, const Eigen::Vector2d& pixel) {
  const auto p = c.project(point);
  return p ? (*p - pixel).norm() : std::numeric_limits<double>::infinity();
}

JointResult triangulate_joint(const std::vector<Camera>& cams, const std::vector<Observation>& obs, const TriangulationOptions& o) {
  JointResult res;
  std::vector<Ray> rays;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const Observation& ob = obs[i];
    if (!(ob.keypoint.confidence >= o.min_confidence) || !ob.keypoint.pixel.allFinite()) continue;
    if (ob.camera < 0 || static_cast<std::size_t>(ob.camera) >= cams.size()) continue;
    const Camera& c = cams[static_cast<std::size_t>(ob.camera)];
    std::optional<Eigen::Vector2d> xy;
    if (o.undistort) {
      xy = c.normalised(ob.keypoint.pixel);
    } else {
      const Eigen::Vector3d h = c.K.inverse() * Eigen::Vector3d(ob.keypoint.pixel.x(), ob.keypoint.pixel.y(), 1);
      xy = Eigen::Vector2d(h.x() / h.z(), h.y() / h.z());
    }
    if (!xy) continue;
    rays.push_back({ob.camera, i, *xy, confidence_weight(ob.keypoint.confidence, o)});
  }
  if (rays.size() < 2) return res;
  const auto error_of = [&](const Eigen::Vector3d& x, const Ray& r) {
    return reprojection_px(cams[static_cast<std::size_t>(r.camera)], x, obs[r.obs].keypoint.pixel);
  };
  const auto inliers_of = [&](const Eigen::Vector3d& x, double& cost) {
    std::vector<std::size_t> in;
    cost = 0;
    for (std::size_t k = 0; k < rays.size(); ++k) {
      const double e = error_of(x, rays[k]);
      if (e <= o.inlier_px) in.push_back(k);
      cost += std::min(e * e, o.inlier_px * o.inlier_px);  // MSAC: the inliers' error counts too
    }
    return in;
  };
  std::vector<std::size_t> all(rays.size());
  for (std::size_t k = 0; k < rays.size(); ++k) all[k] = k;
  std::vector<std::size_t> use = all;
  if (o.ransac && rays.size() >= 3) {
    // Every pair of cameras (or a fixed draw of them): the pair whose point most cameras see
    // within inlier_px, of equal counts the one of least truncated cost.
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t a = 0; a < rays.size(); ++a)
      for (std::size_t b = a + 1; b < rays.size(); ++b) pairs.emplace_back(a, b);
    if (pairs.size() > static_cast<std::size_t>(std::max(1, o.max_pairs))) {
      std::mt19937_64 rng(o.seed);
      std::shuffle(pairs.begin(), pairs.end(), rng);
      pairs.resize(static_cast<std::size_t>(std::max(1, o.max_pairs)));
    }
    std::size_t best_count = 0;
    double best_cost = std::numeric_limits<double>::infinity();
    std::vector<std::size_t> best;
    // A hypothesis is the pair's linear solution: the weighted passes only refine the final fit.
    TriangulationOptions linear = o;
    linear.weighted_passes = 0;
    for (const auto& [a, b] : pairs) {
      const auto x = fit(cams, rays, {a, b}, linear);
      if (!x) continue;
      double cost = 0;
      std::vector<std::size_t> in = inliers_of(*x, cost);
      if (in.size() > best_count || (in.size() == best_count && cost < best_cost)) {
        best_count = in.size();
        best_cost = cost;
        best = std::move(in);
      }
    }
    if (best.size() < 2) return res;
    use = best;
    // Refit on the inliers, and take the cameras that agree with the refit (twice at most).
    for (int round = 0; round < 2; ++round) {
      const auto x = fit(cams, rays, use, o);
      if (!x) return res;
      double cost = 0;
      std::vector<std::size_t> in = inliers_of(*x, cost);
      if (in == use || in.size() < 2) break;
      use = std::move(in);
    }
  }
  const auto x = fit(cams, rays, use, o);
  if (!x) return res;
  // Behind a camera used, or (without RANSAC, two views) not seen where it was observed: not
  // trusted.
  double sq = 0;
  for (std::size_t k : use) {
    const double e = error_of(*x, rays[k]);
    if (!std::isfinite(e)) return res;
    sq += e * e;
  }
  res.reprojection_px = std::sqrt(sq / static_cast<double>(use.size()));
  if (o.ransac && res.reprojection_px > o.inlier_px) return res;
  res.mm_per_px = uncertainty(cams, rays, use, *x);
  if (o.max_mm_per_px > 0 && !(res.mm_per_px <= o.max_mm_per_px)) return res;
  res.found = true;
  res.point = *x;
  std::vector<bool> used(rays.size(), false);
  for (std::size_t k : use) {
    used[k] = true;
    res.cameras.push_back(rays[k].camera);
  }
  for (std::size_t k = 0; k < rays.size(); ++k)
    if (!used[k]) res.rejected.push_back(rays[k].camera);
  std::sort(res.cameras.begin(), res.cameras.end());
  std::sort(res.rejected.begin(), res.rejected.end());
  return res;
}

Person3d triangulate_person(const std::vector<Camera>& cameras, const std::vector<std::pair<int, const Skeleton2d*>>& views, const TriangulationOptions& o) {
  Person3d p;
  for (int j = 0; j < kJoints; ++j) {
    std::vector<Observation> obs;
    for (const auto& [cam, s] : views) obs.push_back({cam, s->joints[static_cast<std::size_t>(j)]});
    const JointResult r = triangulate_joint(cameras, obs, o);
    if (!r.found) continue;
    p.joints[static_cast<std::size_t>(j)] = r.point;
    p.cameras[static_cast<std::size_t>(j)] = r.cameras;
    p.reprojection_px[static_cast<std::size_t>(j)] = r.reprojection_px;
    p.mm_per_px[static_cast<std::size_t>(j)] = r.mm_per_px;
  }
  return p;
}

}  // namespace mcpl::multiview

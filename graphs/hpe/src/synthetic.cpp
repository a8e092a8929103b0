// Synthetic views of known people (mcpl/hpe/synthetic.hpp).
#include "mcpl/hpe/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace mcpl::hpe {

std::vector<multiview::CameraView> synthesise_views(const std::vector<multiview::Camera>& cameras, const std::vector<TruePerson>& people,
                                                    const SyntheticOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> noise(0, o.noise_px);
  std::uniform_real_distribution<double> u01(0, 1), jitter(-0.1, 0.1), angle(0, 2 * M_PI);
  std::vector<multiview::CameraView> views;
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    const multiview::Camera& cam = cameras[c];
    multiview::CameraView v;
    v.camera = static_cast<int>(c);
    for (const TruePerson& p : people) {
      if (u01(rng) < o.drop_view) continue;
      const double a = angle(rng);
      Eigen::Vector2d shift = Eigen::Vector2d::Zero();
      if (static_cast<int>(c) == o.outlier_camera) shift = Eigen::Vector2d(std::cos(a), std::sin(a)) * o.outlier_px;
      multiview::Skeleton2d s;
      int seen = 0;
      Eigen::Vector2d lo(1e18, 1e18), hi(-1e18, -1e18);
      for (int j = 0; j < multiview::kJoints; ++j) {
        const auto& x = p.joints[static_cast<std::size_t>(j)];
        const double drop = u01(rng), n1 = noise(rng), n2 = noise(rng), cj = jitter(rng);
        if (!x || drop < o.drop_joint) continue;
        const auto px = cam.project(*x);
        if (!px || !cam.inside(*px)) continue;
        multiview::Keypoint& k = s.joints[static_cast<std::size_t>(j)];
        k.pixel = *px + shift + Eigen::Vector2d(n1, n2);
        k.confidence = std::clamp(o.confidence + cj, 0.0, 1.0);
        lo = lo.cwiseMin(k.pixel);
        hi = hi.cwiseMax(k.pixel);
        ++seen;
      }
      if (seen < 4) continue;
      s.box = Eigen::Vector4d(lo.x(), lo.y(), hi.x(), hi.y());
      v.people.push_back(s);
    }
    if (o.shuffle) std::shuffle(v.people.begin(), v.people.end(), rng);
    views.push_back(std::move(v));
  }
  return views;
}

}  // namespace mcpl::hpe

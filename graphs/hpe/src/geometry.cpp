// The geometry experiment (mcpl/hpe/geometry.hpp).
#include "mcpl/hpe/geometry.hpp"

#include <chrono>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace mcpl::hpe {

std::vector<multiview::Camera> spread(const std::vector<multiview::Camera>& cameras, int n) {
  std::vector<multiview::Camera> out;
  const std::size_t len = cameras.size();
  for (int i = 0; i < n && static_cast<std::size_t>(i) < len; ++i) out.push_back(cameras[static_cast<std::size_t>(i) * len / static_cast<std::size_t>(n)]);
  return out;
}

std::vector<GeometryRow> evaluate_geometry(const std::vector<multiview::Camera>& cameras, const std::vector<std::vector<TruePerson>>& frames,
                                           const GeometryOptions& o) {
  if (o.min_cameras < 2 || o.max_cameras < o.min_cameras) throw std::invalid_argument("geometry: the camera counts must satisfy 2 <= min <= max");
  if (static_cast<std::size_t>(o.max_cameras) > cameras.size())
    throw std::invalid_argument("geometry: " + std::to_string(o.max_cameras) + " cameras asked for, the calibration has " + std::to_string(cameras.size()));
  if (frames.empty()) throw std::invalid_argument("geometry: no frame of truth");
  // The seed's triangulation given our association: what its lens and weighting cost alone.
  multiview::ReconstructionOptions meant_associated = multiview::seed_as_meant();
  meant_associated.associate = true;
  const std::pair<const char*, multiview::ReconstructionOptions> methods[] = {{"seed (as run)", multiview::seed_as_ran()},
                                                                              {"seed (as meant)", multiview::seed_as_meant()},
                                                                              {"seed, associated", meant_associated},
                                                                              {"ours", o.ours}};
  std::vector<GeometryRow> rows;
  for (int n = o.min_cameras; n <= o.max_cameras; ++n) {
    const std::vector<multiview::Camera> cams = spread(cameras, n);
    // Of the true joints, those inside two of these cameras' images: the same for every method.
    int seen = 0, total = 0;
    for (const auto& people : frames)
      for (const TruePerson& p : people)
        for (const auto& x : p.joints) {
          if (!x) continue;
          int in = 0;
          for (const auto& c : cams) {
            const auto px = c.project(*x);
            in += px && c.inside(*px);
          }
          ++total;
          seen += in >= 2;
        }
    const double seen_by_two = total ? static_cast<double>(seen) / total : 0;
    for (const auto& [name, method] : methods) {
      GeometryRow row;
      row.method = name;
      row.cameras = n;
      for (const auto& c : cams) row.camera_names.push_back(c.name);
      std::vector<Scores> all;
      double ms = 0;
      for (std::size_t f = 0; f < frames.size(); ++f)
        for (int r = 0; r < o.repeats; ++r) {
          SyntheticOptions so = o.synthetic;
          so.seed = o.synthetic.seed + 1000 * f + static_cast<std::uint64_t>(r);
          if (so.outlier_camera >= n) so.outlier_camera = -1;
          const auto views = synthesise_views(cams, frames[f], so);
          const auto t0 = std::chrono::steady_clock::now();
          const multiview::Reconstruction rec = multiview::reconstruct(cams, views, method);
          ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
          all.push_back(score(frames[f], rec.people, &rec.confidence));
        }
      row.scores = combine(all);
      row.seen_by_two = seen_by_two;
      row.ms_per_frame = ms / static_cast<double>(all.size());
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

std::string geometry_text(const std::vector<GeometryRow>& rows, const GeometryOptions& o) {
  std::ostringstream os;
  char line[300];
  std::snprintf(line, sizeof line, "hpe geometry: %.2f px noise, %.0f %% joints and %.0f %% views dropped, %s; %d draws per frame\n", o.synthetic.noise_px,
                100 * o.synthetic.drop_joint, 100 * o.synthetic.drop_view,
                o.synthetic.outlier_camera >= 0 ? ("camera " + std::to_string(o.synthetic.outlier_camera) + " an outlier by " + std::to_string(static_cast<int>(o.synthetic.outlier_px)) + " px").c_str()
                                                : "no outlier camera",
                o.repeats);
  os << line;
  std::snprintf(line, sizeof line, "%-17s %7s %11s %9s %9s %9s %10s %12s %9s %8s %9s\n", "method", "cameras", "MPJPE mm", "PCK@250", "PCK@150", "HC-PCK", "worst mm",
                "worst, 3+ mm", "people", "ms", "seen by 2");
  os << line;
  for (const GeometryRow& r : rows) {
    const Scores& s = r.scores;
    std::snprintf(line, sizeof line, "%-17s %7d %11.2f %9.3f %9.3f %9.3f %10.1f %12.1f %4d/%-4d %8.3f %9.3f\n", r.method.c_str(), r.cameras, s.mpjpe_mm,
                  s.pck_250, s.pck_150, s.hc_pck_250, s.worst_mm, s.worst_3_mm, s.people_matched, s.people_true, r.ms_per_frame, r.seen_by_two);
    os << line;
  }
  return os.str();
}

std::string geometry_json(const std::vector<GeometryRow>& rows, const GeometryOptions& o) {
  nlohmann::json j;
  j["noise_px"] = o.synthetic.noise_px;
  j["drop_joint"] = o.synthetic.drop_joint;
  j["drop_view"] = o.synthetic.drop_view;
  j["outlier_camera"] = o.synthetic.outlier_camera;
  j["outlier_px"] = o.synthetic.outlier_px;
  j["repeats"] = o.repeats;
  j["rows"] = nlohmann::json::array();
  for (const GeometryRow& r : rows) {
    const Scores& s = r.scores;
    j["rows"].push_back({{"method", r.method},
                         {"cameras", r.cameras},
                         {"camera_names", r.camera_names},
                         {"mpjpe_mm", s.mpjpe_mm},
                         {"pck_250", s.pck_250},
                         {"pck_150", s.pck_150},
                         {"hc_pck_250", s.hc_pck_250},
                         {"worst_mm", s.worst_mm},
                         {"worst_3_cameras_mm", s.worst_3_mm},
                         {"people_true", s.people_true},
                         {"people_found", s.people_found},
                         {"people_matched", s.people_matched},
                         {"joints_true", s.joints_true},
                         {"joints_found", s.joints_found},
                         {"ms_per_frame", r.ms_per_frame},
                         {"seen_by_two", r.seen_by_two}});
  }
  return j.dump(2);
}

}  // namespace mcpl::hpe

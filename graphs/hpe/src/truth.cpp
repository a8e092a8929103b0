// Known skeletons and the metrics (mcpl/hpe/truth.hpp).
#include "mcpl/hpe/truth.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "mcpl/io/json_whole.hpp"

namespace mcpl::hpe {

using multiview::kJoints;

std::vector<TruePerson> read_panoptic_bodies(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw TruthError(file.string() + ": cannot be opened");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for a number beyond a double's range (1e999)
    throw TruthError(file.string() + ": not JSON (" + std::string(e.what()) + ")");
  }
  if (!j.is_object() || !j.contains("bodies") || !j.at("bodies").is_array()) throw TruthError(file.string() + ": no 'bodies' array (a Panoptic body3DScene file)");
  std::vector<TruePerson> out;
  for (const auto& b : j.at("bodies")) {
    if (!b.is_object() || !b.contains("joints19") || !b.at("joints19").is_array() || b.at("joints19").size() != 19 * 4)
      throw TruthError(file.string() + ": a body without 'joints19' of 76 numbers");
    TruePerson p;
    p.id = static_cast<int>(out.size());
    if (b.contains("id")) {
      const auto id = io::json_whole<int>(b.at("id"));
      if (!id) throw TruthError(file.string() + ": a body whose id " + b.at("id").dump() + " is not a whole number");
      p.id = *id;
    }
    const auto& v = b.at("joints19");
    for (int k = 0; k < kJoints; ++k) {
      const std::size_t i = static_cast<std::size_t>(multiview::kPanoptic19OfCoco17[static_cast<std::size_t>(k)]) * 4;
      for (std::size_t q = 0; q < 4; ++q)
        if (!v[i + q].is_number()) throw TruthError(file.string() + ": body " + std::to_string(p.id) + ": a joint value that is not a number");
      const double c = v[i + 3].get<double>();
      if (!(c > 0)) continue;  // -1: not reconstructed
      p.joints[static_cast<std::size_t>(k)] = Eigen::Vector3d(v[i].get<double>(), v[i + 1].get<double>(), v[i + 2].get<double>()) * 10.0;
    }
    out.push_back(p);
  }
  return out;
}

Scores score(const std::vector<TruePerson>& truth, const std::vector<multiview::Person3d>& est, const std::vector<std::array<double, kJoints>>* confidence) {
  Scores s;
  s.people_true = static_cast<int>(truth.size());
  s.people_found = static_cast<int>(est.size());
  // Mean distance over the joints both have; greedy matching, closest first.
  struct Pair {
    double d;
    std::size_t t, e;
  };
  std::vector<Pair> pairs;
  for (std::size_t t = 0; t < truth.size(); ++t)
    for (std::size_t e = 0; e < est.size(); ++e) {
      double sum = 0;
      int n = 0;
      for (int k = 0; k < kJoints; ++k) {
        const auto& a = truth[t].joints[static_cast<std::size_t>(k)];
        const auto& b = est[e].joints[static_cast<std::size_t>(k)];
        if (a && b) {
          sum += (*a - *b).norm();
          ++n;
        }
      }
      if (n > 0 && sum / n < 500) pairs.push_back({sum / n, t, e});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  std::vector<int> match(truth.size(), -1);
  std::vector<bool> taken(est.size(), false);
  for (const Pair& p : pairs)
    if (match[p.t] < 0 && !taken[p.e]) {
      match[p.t] = static_cast<int>(p.e);
      taken[p.e] = true;
      ++s.people_matched;
    }
  double sum = 0;
  int within250 = 0, within150 = 0, hc_within = 0;
  for (std::size_t t = 0; t < truth.size(); ++t)
    for (int k = 0; k < kJoints; ++k) {
      const auto& a = truth[t].joints[static_cast<std::size_t>(k)];
      if (!a) continue;
      ++s.joints_true;
      if (match[t] < 0) continue;
      const auto& b = est[static_cast<std::size_t>(match[t])].joints[static_cast<std::size_t>(k)];
      if (!b) continue;
      const double d = (*a - *b).norm();
      ++s.joints_found;
      sum += d;
      s.worst_mm = std::max(s.worst_mm, d);
      if (est[static_cast<std::size_t>(match[t])].cameras[static_cast<std::size_t>(k)].size() >= 3) s.worst_3_mm = std::max(s.worst_3_mm, d);
      within250 += d < 250;
      within150 += d < 150;
      if (confidence && (*confidence)[static_cast<std::size_t>(match[t])][static_cast<std::size_t>(k)] > 0.6) {
        ++s.hc_joints;
        hc_within += d < 250;
      }
    }
  s.mpjpe_mm = s.joints_found ? sum / s.joints_found : 0;
  s.pck_250 = s.joints_true ? static_cast<double>(within250) / s.joints_true : 0;
  s.pck_150 = s.joints_true ? static_cast<double>(within150) / s.joints_true : 0;
  s.hc_pck_250 = s.hc_joints ? static_cast<double>(hc_within) / s.hc_joints : 0;
  return s;
}

Scores combine(const std::vector<Scores>& frames) {
  Scores c;
  double sum = 0, p250 = 0, p150 = 0, hc = 0;
  for (const Scores& s : frames) {
    c.people_true += s.people_true;
    c.people_found += s.people_found;
    c.people_matched += s.people_matched;
    c.joints_true += s.joints_true;
    c.joints_found += s.joints_found;
    c.hc_joints += s.hc_joints;
    c.worst_mm = std::max(c.worst_mm, s.worst_mm);
    c.worst_3_mm = std::max(c.worst_3_mm, s.worst_3_mm);
    sum += s.mpjpe_mm * s.joints_found;
    p250 += s.pck_250 * s.joints_true;
    p150 += s.pck_150 * s.joints_true;
    hc += s.hc_pck_250 * s.hc_joints;
  }
  c.mpjpe_mm = c.joints_found ? sum / c.joints_found : 0;
  c.pck_250 = c.joints_true ? p250 / c.joints_true : 0;
  c.pck_150 = c.joints_true ? p150 / c.joints_true : 0;
  c.hc_pck_250 = c.hc_joints ? hc / c.hc_joints : 0;
  return c;
}

}  // namespace mcpl::hpe

// Recorded detections (mcpl/hpe/detections.hpp).
#include "mcpl/hpe/detections.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "mcpl/io/json_whole.hpp"

namespace mcpl::hpe {

using nlohmann::json;

Detection parse_detection(const std::string& text, const std::string& file, const std::vector<multiview::Camera>& cameras, std::size_t& dropped) {
  const auto fail = [&](const std::string& what) -> DetectionError { return DetectionError(file + ": " + what); };
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number beyond a double's range (1e999)
    throw fail("not JSON (" + std::string(e.what()) + ")");
  }
  if (!j.is_object()) throw fail("not a detection object ({\"camera\", \"frame\", \"stamp\", \"people\"})");
  Detection d;
  d.file = file;
  if (!j.contains("camera") || !j.at("camera").is_string()) throw fail("no 'camera' name");
  d.camera = j.at("camera").get<std::string>();
  for (std::size_t c = 0; c < cameras.size(); ++c)
    if (cameras[c].name == d.camera) d.camera_index = static_cast<int>(c);
  if (d.camera_index < 0) throw fail("camera '" + d.camera + "' is not in the calibration");
  const std::optional<long> frame = j.contains("frame") ? io::json_whole<long>(j.at("frame")) : std::nullopt;
  if (!frame || *frame < 0) throw fail("no 'frame' (a whole number >= 0)");
  d.frame = *frame;
  if (!j.contains("stamp") || !j.at("stamp").is_number() || !std::isfinite(j.at("stamp").get<double>())) throw fail("no 'stamp' (seconds, a finite number)");
  d.stamp = j.at("stamp").get<double>();
  if (!j.contains("people") || !j.at("people").is_array()) throw fail("no 'people' array");
  const multiview::Camera& cam = cameras[static_cast<std::size_t>(d.camera_index)];
  std::size_t index = 0;
  for (const json& p : j.at("people")) {
    const std::string who = "person " + std::to_string(index++);
    if (!p.is_object() || !p.contains("keypoints") || !p.at("keypoints").is_array()) throw fail(who + ": no 'keypoints'");
    const json& k = p.at("keypoints");
    if (k.size() != static_cast<std::size_t>(multiview::kJoints)) throw fail(who + ": " + std::to_string(k.size()) + " keypoints, not 17 (COCO order)");
    multiview::Skeleton2d s;
    for (int i = 0; i < multiview::kJoints; ++i) {
      const json& kp = k[static_cast<std::size_t>(i)];
      if (!kp.is_array() || kp.size() != 3) throw fail(who + ": keypoint " + std::to_string(i) + " is not [x, y, confidence]");
      double v[3];
      for (std::size_t q = 0; q < 3; ++q) {
        // null stands for NaN in JSON; anything else that is not a number is malformed.
        if (kp[q].is_null()) v[q] = std::nan("");
        else if (kp[q].is_number()) v[q] = kp[q].get<double>();
        else throw fail(who + ": keypoint " + std::to_string(i) + " holds " + kp[q].dump() + ", not a number");
      }
      multiview::Keypoint& out = s.joints[static_cast<std::size_t>(i)];
      const Eigen::Vector2d px(v[0], v[1]);
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) || !cam.inside(px)) {
        if (v[2] > 0 || !std::isfinite(v[2])) ++dropped;  // a keypoint claimed but unusable
        continue;
      }
      out.pixel = px;
      out.confidence = std::clamp(v[2], 0.0, 1.0);
    }
    if (p.contains("box")) {
      const json& b = p.at("box");
      if (!b.is_array() || b.size() != 4 || !std::all_of(b.begin(), b.end(), [](const json& x) { return x.is_number(); }))
        throw fail(who + ": 'box' is not [x0, y0, x1, y1]");
      s.box = Eigen::Vector4d(b[0].get<double>(), b[1].get<double>(), b[2].get<double>(), b[3].get<double>());
    }
    d.people.push_back(s);
  }
  return d;
}

DetectionSet read_detections(const std::filesystem::path& dir, const std::vector<multiview::Camera>& cameras) {
  if (!std::filesystem::is_directory(dir)) throw DetectionError(dir.string() + ": not a folder of detection files");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw DetectionError(dir.string() + ": no .json detection file");
  DetectionSet set;
  for (const auto& f : files) {
    std::ifstream in(f);
    if (!in) throw DetectionError(f.string() + ": cannot be opened");
    std::stringstream ss;
    ss << in.rdbuf();
    Detection d = parse_detection(ss.str(), f.string(), cameras, set.keypoints_dropped);
    for (const Detection& other : set.frames[d.frame])
      if (other.camera == d.camera) throw DetectionError(f.string() + ": camera " + d.camera + " frame " + std::to_string(d.frame) + " again (also " + other.file + ")");
    set.frames[d.frame].push_back(std::move(d));
    ++set.files;
  }
  return set;
}

std::string detection_json(const Detection& d) {
  json j;
  j["camera"] = d.camera;
  j["frame"] = d.frame;
  j["stamp"] = d.stamp;
  j["people"] = json::array();
  for (const auto& s : d.people) {
    json p;
    p["keypoints"] = json::array();
    for (const auto& k : s.joints) p["keypoints"].push_back({k.pixel.x(), k.pixel.y(), k.confidence});
    p["box"] = {s.box[0], s.box[1], s.box[2], s.box[3]};
    j["people"].push_back(p);
  }
  return j.dump();
}

}  // namespace mcpl::hpe

// Calibration files (mcpl/multiview/calibration.hpp).
#include "mcpl/multiview/calibration.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

namespace mcpl::multiview {

namespace {

using nlohmann::json;

struct Reader {
  std::string where;  // "file: camera 00_03"

  [[noreturn]] void fail(const std::string& what) const { throw CalibrationError(where + ": " + what); }

  double number(const json& v, const std::string& field) const {
    if (!v.is_number()) fail(field + " holds " + (v.is_null() ? std::string("null") : v.dump()) + ", not a number");
    return v.get<double>();
  }
  // rows x cols numbers, as nested rows ([[..], [..]]) or flat (row major); a 3 x 1 vector may
  // also be [[a], [b], [c]].
  Eigen::MatrixXd matrix(const json& obj, const std::string& field, int rows, int cols) const {
    if (!obj.contains(field)) fail("no '" + field + "'");
    const json& v = obj.at(field);
    std::vector<double> flat;
    if (!v.is_array()) fail("'" + field + "' is not an array");
    for (const json& e : v) {
      if (e.is_array())
        for (const json& x : e) flat.push_back(number(x, "'" + field + "'"));
      else
        flat.push_back(number(e, "'" + field + "'"));
    }
    if (static_cast<int>(flat.size()) != rows * cols)
      fail("'" + field + "' has " + std::to_string(flat.size()) + " numbers, not " + std::to_string(rows * cols) + " (" + std::to_string(rows) + " x " +
           std::to_string(cols) + ")");
    Eigen::MatrixXd m(rows, cols);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) m(r, c) = flat[static_cast<std::size_t>(r * cols + c)];
    return m;
  }
  std::array<double, 5> distortion(const json& obj, const std::string& field) const {
    if (!obj.contains(field)) fail("no '" + field + "'");
    const json& v = obj.at(field);
    if (!v.is_array() || v.empty() || v.size() > 5 || v.size() == 3)
      fail("'" + field + "' must hold 4 or 5 coefficients (k1, k2, p1, p2[, k3]), not " + v.dump());
    std::array<double, 5> d{};
    for (std::size_t i = 0; i < v.size(); ++i) d[i] = number(v[i], "'" + field + "'");
    return d;
  }
  void resolution(const json& obj, Camera& c) const {
    if (!obj.contains("resolution")) return;
    const Eigen::MatrixXd r = matrix(obj, "resolution", 1, 2);
    if (!(r(0, 0) >= 1 && r(0, 1) >= 1 && r(0, 0) < 1e6 && r(0, 1) < 1e6)) fail("a resolution of " + obj.at("resolution").dump());
    c.width = static_cast<int>(r(0, 0));
    c.height = static_cast<int>(r(0, 1));
  }
  void check(const Camera& c) const {
    if (const std::string why = camera_problem(c); !why.empty()) fail(why);
  }
};

json parse(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw CalibrationError(file.string() + ": cannot be opened");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number beyond a double's range (1e999)
    throw CalibrationError(file.string() + ": not JSON (" + std::string(e.what()) + ")");
  }
}

}  // namespace

std::vector<Camera> read_calibration(const std::filesystem::path& file, const CalibrationOptions& o) {
  const json j = parse(file);
  std::vector<Camera> cams;
  std::set<std::string> names;
  const auto add = [&](Camera c, const Reader& r) {
    r.check(c);
    if (!names.insert(c.name).second) r.fail("a second camera of that name");
    cams.push_back(std::move(c));
  };
  if (j.is_object() && j.contains("cameras")) {  // CMU Panoptic
    const double scale = o.mm_per_unit > 0 ? o.mm_per_unit : 10.0;
    if (!j.at("cameras").is_array()) throw CalibrationError(file.string() + ": 'cameras' is not an array");
    std::size_t index = 0;
    for (const json& e : j.at("cameras")) {
      Reader r{file.string() + ": camera " + std::to_string(index++)};
      if (!e.is_object()) r.fail("not an object");
      if (!e.contains("name") || !e.at("name").is_string()) r.fail("no 'name'");
      Camera c;
      c.name = e.at("name").get<std::string>();
      r.where = file.string() + ": camera " + c.name;
      if (!o.type.empty() && e.contains("type") && e.at("type").is_string() && e.at("type").get<std::string>() != o.type) continue;
      c.K = r.matrix(e, "K", 3, 3);
      c.R = r.matrix(e, "R", 3, 3);
      c.t = r.matrix(e, "t", 3, 1) * scale;
      c.distortion = r.distortion(e, "distCoef");
      r.resolution(e, c);
      add(std::move(c), r);
    }
  } else if (j.is_object()) {  // the seed's: one object per camera name
    const double scale = o.mm_per_unit > 0 ? o.mm_per_unit : 1000.0;
    for (const auto& [name, e] : j.items()) {
      Reader r{file.string() + ": camera " + name};
      if (!e.is_object() || !e.contains("intrinsic"))
        r.fail("not a camera (the seed's format: {\"name\": {\"intrinsic\": 3x3, \"extrinsic\": 4x4, \"distortion\": [k1, k2, p1, p2, k3]}})");
      Camera c;
      c.name = name;
      c.K = r.matrix(e, "intrinsic", 3, 3);
      const Eigen::MatrixXd ext = r.matrix(e, "extrinsic", 4, 4);
      if (std::abs(ext(3, 0)) > 1e-9 || std::abs(ext(3, 1)) > 1e-9 || std::abs(ext(3, 2)) > 1e-9 || std::abs(ext(3, 3) - 1) > 1e-9)
        r.fail("an extrinsic matrix whose last row is not [0, 0, 0, 1]");
      c.R = ext.topLeftCorner(3, 3);
      c.t = ext.topRightCorner(3, 1) * scale;
      c.distortion = r.distortion(e, "distortion");
      r.resolution(e, c);
      add(std::move(c), r);
    }
  } else {
    throw CalibrationError(file.string() + ": neither a Panoptic calibration ({\"cameras\": [...]}) nor the seed's ({\"name\": {\"intrinsic\": ...}})");
  }
  if (cams.empty()) throw CalibrationError(file.string() + ": no camera" + (o.type.empty() ? std::string() : " of type '" + o.type + "'"));
  return cams;
}

std::string seed_calibration_json(const std::vector<Camera>& cameras) {
  json j = json::object();
  for (const Camera& c : cameras) {
    json cam;
    cam["intrinsic"] = json::array();
    for (int r = 0; r < 3; ++r) cam["intrinsic"].push_back({c.K(r, 0), c.K(r, 1), c.K(r, 2)});
    cam["extrinsic"] = json::array();
    for (int r = 0; r < 3; ++r) cam["extrinsic"].push_back({c.R(r, 0), c.R(r, 1), c.R(r, 2), c.t(r) / 1000.0});
    cam["extrinsic"].push_back({0, 0, 0, 1});
    cam["distortion"] = c.distortion;
    if (c.width > 0) cam["resolution"] = {c.width, c.height};
    j[c.name] = cam;
  }
  return j.dump(1);
}

const Camera* find_camera(const std::vector<Camera>& cameras, const std::string& name) {
  for (const Camera& c : cameras)
    if (c.name == name) return &c;
  return nullptr;
}

}  // namespace mcpl::multiview

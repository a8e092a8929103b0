#include "mcpl/scene/toolparts.hpp"

#include "mcpl/io/atomic_file.hpp"
#include "mcpl/io/image_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

namespace mcpl::scene {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSuffixes[] = {"_rgb.png", "_depth.png", "_depth_gt.png", "_poses.yaml", "_labels.png"};

struct Paths {
  fs::path root;
  std::string split, id;
  fs::path rgb() const { return root / "images" / split / (id + "_rgb.png"); }
  fs::path depth() const { return root / "images" / split / (id + "_depth.png"); }
  fs::path poses() const { return root / "annotations" / (id + "_poses.yaml"); }
  fs::path labels() const { return root / "annotations" / (id + "_labels.png"); }
  fs::path depth_gt() const { return root / "annotations" / (id + "_depth_gt.png"); }
};

bool ends_with(const std::string& s, const std::string& suf) {
  return s.size() >= suf.size() && s.compare(s.size() - suf.size(), suf.size(), suf) == 0;
}

// From any file of a frame (or the images/SPLIT/ID prefix) to all its paths.
Paths locate(const fs::path& path) {
  std::error_code ec;
  std::string name = path.filename().string();
  for (const char* suf : kSuffixes)
    if (ends_with(name, suf)) {
      name.resize(name.size() - std::string(suf).size());
      break;
    }
  if (!fs::exists(path, ec) && !fs::exists(path.string() + "_depth.png", ec))
    throw SceneError(path.string() + ": no such file" + (name != path.filename().string() ? " (no frame " + name + " there)" : ", and no frame " + name + " (" + name + "_depth.png) beside it"));
  const fs::path dir = path.parent_path();
  Paths p;
  p.id = name;
  if (dir.filename() == "annotations") {
    p.root = dir.parent_path();
    // The split is wherever the images are.
    if (fs::is_directory(p.root / "images", ec))
      for (const auto& e : fs::directory_iterator(p.root / "images"))
        if (fs::exists(e.path() / (p.id + "_depth.png"))) p.split = e.path().filename().string();
  } else {
    p.split = dir.filename().string();
    p.root = dir.parent_path().parent_path();
  }
  if (dir.filename() == "annotations" && p.split.empty())
    throw SceneError(path.string() + ": its depth image " + (p.root / "images" / "SPLIT" / (p.id + "_depth.png")).string() +
                     " is missing (no split folder under images/ holds it)");
  if (p.id.empty() || p.split.empty())
    throw SceneError(path.string() + ": not a frame of the ToolParts layout (ROOT/images/SPLIT/ID_depth.png, "
                                     "ROOT/annotations/ID_poses.yaml)");
  return p;
}

cv::Mat read_image(const fs::path& file, int flags, bool required) {
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    if (required) throw SceneError(file.string() + ": no such file");
    return {};
  }
  try {
    return io::read_image(file, flags);
  } catch (const io::ImageFileError& e) {
    throw SceneError(e.what());
  }
}

void write_image(const fs::path& file, const cv::Mat& m) {
  // Fixed PNG settings: the same frame gives the same bytes.
  try {
    io::write_image(file, m, {cv::IMWRITE_PNG_COMPRESSION, 6});
  } catch (const std::runtime_error& e) {
    throw SceneError(e.what());
  }
}

YAML::Node pose_node(const Eigen::Isometry3d& p) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double x : pose_to_vector(p)) n.push_back(x);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

}  // namespace

void write_toolparts(const fs::path& root, const std::string& split, const Frame& f) {
  validate(f, "frame " + f.id);
  const Paths p{root, split, f.id};
  if (!f.rgb.empty()) write_image(p.rgb(), f.rgb);
  write_image(p.depth(), f.depth);
  if (!f.labels.empty()) write_image(p.labels(), f.labels);
  if (!f.depth_gt.empty()) write_image(p.depth_gt(), f.depth_gt);

  YAML::Emitter out;
  out.SetDoublePrecision(9);
  out << YAML::BeginMap;
  for (const auto& part : f.parts) {
    out << YAML::Key << part.name << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "pose" << YAML::Value << pose_node(part.camera_T_part);
    out << YAML::Key << "label" << YAML::Value << part.label;
    out << YAML::EndMap;
  }
  out << YAML::Key << "mcpl" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "camera" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "width" << YAML::Value
      << f.camera.width << YAML::Key << "height" << YAML::Value << f.camera.height << YAML::Key << "fx" << YAML::Value
      << f.camera.fx << YAML::Key << "fy" << YAML::Value << f.camera.fy << YAML::Key << "cx" << YAML::Value << f.camera.cx
      << YAML::Key << "cy" << YAML::Value << f.camera.cy << YAML::EndMap;
  if (f.table) {
    out << YAML::Key << "table" << YAML::Value << YAML::Flow << YAML::BeginSeq << f.table->normal.x() << f.table->normal.y()
        << f.table->normal.z() << f.table->offset << YAML::EndSeq;
  }
  if (!f.objects.empty()) {
    out << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
    for (const auto& o : f.objects) {
      out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << o.name << YAML::Key << "urdf" << YAML::Value << o.urdf
          << YAML::Key << "target" << YAML::Value << o.target;
      if (!o.joints.empty()) {
        out << YAML::Key << "joints" << YAML::Value << YAML::Flow << YAML::BeginMap;
        for (const auto& [k, v] : o.joints) out << YAML::Key << k << YAML::Value << v;
        out << YAML::EndMap;
      }
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  out << YAML::EndMap << YAML::EndMap;
  try {
    io::write_file(p.poses(), std::string(out.c_str()) + "\n");
  } catch (const std::runtime_error& e) {
    throw SceneError(e.what());
  }
}

Frame read_toolparts(const fs::path& path) {
  const Paths p = locate(path);
  Frame f;
  f.id = p.id;
  f.annotation_dir = p.poses().parent_path();
  f.depth = read_image(p.depth(), cv::IMREAD_UNCHANGED, true);
  f.rgb = read_image(p.rgb(), cv::IMREAD_COLOR, false);
  f.labels = read_image(p.labels(), cv::IMREAD_UNCHANGED, false);
  f.depth_gt = read_image(p.depth_gt(), cv::IMREAD_UNCHANGED, false);
  std::error_code ec;
  if (fs::exists(p.poses(), ec)) {
    const std::string where = p.poses().string();
    YAML::Node doc;
    try {
      doc = YAML::LoadFile(where);
    } catch (const YAML::Exception& e) {
      throw SceneError(where + ": not valid YAML: " + e.what());
    }
    if (!doc.IsMap()) throw SceneError(where + ": expected a map of part names to {pose, label}");
    try {
      for (const auto& kv : doc) {
        const std::string key = kv.first.as<std::string>();
        if (key == "mcpl") {
          const YAML::Node m = kv.second;
          if (const auto c = m["camera"]) {
            f.camera.width = c["width"].as<int>();
            f.camera.height = c["height"].as<int>();
            f.camera.fx = c["fx"].as<double>();
            f.camera.fy = c["fy"].as<double>();
            f.camera.cx = c["cx"].as<double>();
            f.camera.cy = c["cy"].as<double>();
          }
          if (const auto t = m["table"]) {
            const auto v = t.as<std::vector<double>>();
            if (v.size() != 4) throw SceneError(where + ": mcpl.table must be [nx, ny, nz, d]");
            f.table = Plane{Eigen::Vector3d(v[0], v[1], v[2]), v[3]};
          }
          if (const auto objs = m["objects"])
            for (const auto& o : objs) {
              ObjectInstance inst;
              inst.name = o["name"].as<std::string>();
              inst.urdf = o["urdf"].as<std::string>();
              inst.target = o["target"] && o["target"].as<bool>();
              if (const auto j = o["joints"])
                for (const auto& jv : j) inst.joints[jv.first.as<std::string>()] = jv.second.as<double>();
              f.objects.push_back(std::move(inst));
            }
          continue;
        }
        const YAML::Node part = kv.second;
        if (!part.IsMap() || !part["pose"])
          throw SceneError(where + ": part '" + key + "' has no pose [x, y, z, qw, qx, qy, qz]");
        PartAnnotation a;
        a.name = key;
        a.label = part["label"] ? part["label"].as<int>() : 0;
        a.camera_T_part = pose_from_vector(part["pose"].as<std::vector<double>>(), where + ", part '" + key + "'");
        f.parts.push_back(std::move(a));
      }
    } catch (const YAML::Exception& e) {
      throw SceneError(where + ": " + e.what());
    }
  }
  validate(f, p.depth().string());
  return f;
}

std::vector<fs::path> list_toolparts(const fs::path& root) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(root / "images", ec)) throw SceneError(root.string() + ": no images/ folder (not a ToolParts-layout set)");
  for (const auto& split : fs::directory_iterator(root / "images")) {
    if (!split.is_directory()) continue;
    for (const auto& e : fs::directory_iterator(split.path())) {
      const std::string n = e.path().filename().string();
      if (ends_with(n, "_depth.png")) out.push_back(split.path() / n.substr(0, n.size() - std::string("_depth.png").size()));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace mcpl::scene

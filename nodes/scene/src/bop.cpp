#include "mcpl/scene/bop.hpp"

#include "mcpl/io/atomic_file.hpp"
#include "mcpl/io/image_file.hpp"
#include "mcpl/io/json_whole.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

namespace mcpl::scene {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
std::string six(int n) {
  char b[16];
  std::snprintf(b, sizeof b, "%06d", n);
  return b;
}
void write_png(const fs::path& file, const cv::Mat& m) {
  try {
    io::write_image(file, m, {cv::IMWRITE_PNG_COMPRESSION, 6});
  } catch (const std::runtime_error& e) {
    throw SceneError(e.what());
  }
}
cv::Mat image(const fs::path& file, int flags) {
  try {
    return io::read_image(file, flags);
  } catch (const io::ImageFileError& e) {
    throw SceneError(e.what());
  }
}
json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw SceneError(file.string() + ": no such file");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw SceneError(file.string() + ": not valid JSON: " + e.what());
  }
}
}  // namespace

BopWriter::BopWriter(fs::path root, std::string split, int scene_id)
    : dir_(root / split / six(scene_id)), camera_(std::make_unique<json>(json::object())), gt_(std::make_unique<json>(json::object())) {}

BopWriter::~BopWriter() {
  try {
    finish();
  } catch (...) {
  }
}

void BopWriter::add(const Frame& f, int image_id) {
  validate(f, "frame " + f.id);
  const std::string im = six(image_id);
  write_png(dir_ / "depth" / (im + ".png"), f.depth);
  if (!f.rgb.empty()) write_png(dir_ / "rgb" / (im + ".png"), f.rgb);
  const Camera& c = f.camera;
  (*camera_)[std::to_string(image_id)] = {{"cam_K", {c.fx, 0.0, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0}}, {"depth_scale", 1.0}};
  json list = json::array();
  for (std::size_t k = 0; k < f.parts.size(); ++k) {
    const PartAnnotation& p = f.parts[k];
    const Eigen::Matrix3d r = p.camera_T_part.linear();
    const Eigen::Vector3d t = p.camera_T_part.translation() * 1000.0;
    json rm = json::array();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) rm.push_back(r(i, j));
    list.push_back({{"cam_R_m2c", rm}, {"cam_t_m2c", {t.x(), t.y(), t.z()}}, {"obj_id", p.label}});
    if (!f.labels.empty()) {
      cv::Mat labels16;
      f.labels.convertTo(labels16, CV_16U);
      cv::Mat mask = (labels16 == p.label);
      write_png(dir_ / "mask_visib" / (im + "_" + six(static_cast<int>(k)) + ".png"), mask);
    }
  }
  (*gt_)[std::to_string(image_id)] = list;
  finished_ = false;
}

void BopWriter::finish() {
  if (finished_ || camera_->empty()) return;
  fs::create_directories(dir_);
  try {
    io::write_file(dir_ / "scene_camera.json", camera_->dump(1) + "\n");
    io::write_file(dir_ / "scene_gt.json", gt_->dump(1) + "\n");
  } catch (const std::runtime_error& e) {
    throw SceneError(e.what());
  }
  finished_ = true;
}

Frame read_bop(const fs::path& scene_dir, int image_id) {
  const std::string key = std::to_string(image_id), im = six(image_id);
  const json cams = read_json(scene_dir / "scene_camera.json");
  if (!cams.contains(key)) throw SceneError((scene_dir / "scene_camera.json").string() + ": no image " + key);
  Frame f;
  f.id = scene_dir.filename().string() + "_" + im;
  const fs::path depth_file = scene_dir / "depth" / (im + ".png");
  f.depth = image(depth_file, cv::IMREAD_UNCHANGED);
  try {
    const auto& k = cams.at(key).at("cam_K");
    f.camera.fx = k.at(0);
    f.camera.cx = k.at(2);
    f.camera.fy = k.at(4);
    f.camera.cy = k.at(5);
    const double scale = cams.at(key).value("depth_scale", 1.0);
    if (!(scale > 0)) throw SceneError((scene_dir / "scene_camera.json").string() + ": image " + key + ": depth_scale " + std::to_string(scale) + " is not positive");
    if (scale != 1.0) f.depth.convertTo(f.depth, CV_16U, scale);
  } catch (const json::exception& e) {
    throw SceneError((scene_dir / "scene_camera.json").string() + ": image " + key + ": " + e.what());
  }
  f.camera.width = f.depth.cols;
  f.camera.height = f.depth.rows;
  const fs::path rgb_file = scene_dir / "rgb" / (im + ".png");
  if (fs::exists(rgb_file)) f.rgb = image(rgb_file, cv::IMREAD_COLOR);
  const fs::path gt_file = scene_dir / "scene_gt.json";
  if (fs::exists(gt_file)) {
    const json gts = read_json(gt_file);
    if (gts.contains(key)) {
      f.labels = cv::Mat::zeros(f.depth.size(), CV_16UC1);
      int k = 0;
      for (const auto& g : gts.at(key)) {
        PartAnnotation a;
        try {
          // A label of the 16-bit label image (0 is no part).
          const auto id = io::json_whole<int>(g.at("obj_id"));
          if (!id || *id < 1 || *id > 65535)
            throw SceneError(gt_file.string() + ": image " + key + ": obj_id " + g.at("obj_id").dump() + " is not a whole number from 1 to 65535");
          a.label = *id;
          a.name = "obj_" + std::to_string(a.label);
          const auto& r = g.at("cam_R_m2c");
          const auto& t = g.at("cam_t_m2c");
          Eigen::Matrix3d rm;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) rm(i, j) = r.at(static_cast<std::size_t>(3 * i + j));
          a.camera_T_part.linear() = rm;
          a.camera_T_part.translation() = Eigen::Vector3d(t.at(0), t.at(1), t.at(2)) * 1e-3;
        } catch (const json::exception& e) {
          throw SceneError(gt_file.string() + ": image " + key + ": " + e.what());
        }
        const fs::path mask_file = scene_dir / "mask_visib" / (im + "_" + six(k) + ".png");
        if (fs::exists(mask_file)) {
          const cv::Mat mask = image(mask_file, cv::IMREAD_GRAYSCALE);
          if (mask.size() == f.labels.size()) f.labels.setTo(a.label, mask);
        }
        f.parts.push_back(std::move(a));
        ++k;
      }
    }
  }
  validate(f, depth_file.string());
  return f;
}

}  // namespace mcpl::scene

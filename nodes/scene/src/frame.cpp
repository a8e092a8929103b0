#include "mcpl/scene/frame.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

namespace mcpl::scene {

const PartAnnotation* Frame::part(const std::string& name) const {
  for (const auto& p : parts)
    if (p.name == name) return &p;
  return nullptr;
}

const ObjectInstance* Frame::target() const {
  for (const auto& o : objects)
    if (o.target) return &o;
  return nullptr;
}

namespace {
std::string size_of(const cv::Mat& m) { return std::to_string(m.cols) + " x " + std::to_string(m.rows); }
std::string type_of(const cv::Mat& m) {
  static const char* const depths[] = {"8-bit unsigned", "8-bit signed", "16-bit unsigned", "16-bit signed",
                                       "32-bit signed",  "32-bit float", "64-bit float",    "16-bit float"};
  return std::string(depths[m.depth()]) + ", " + std::to_string(m.channels()) + (m.channels() == 1 ? " channel" : " channels");
}
}  // namespace

void validate(const Frame& f, const std::string& where) {
  const Camera& c = f.camera;
  if (c.width <= 0 || c.height <= 0 || !(c.fx > 0) || !(c.fy > 0) || !std::isfinite(c.cx) || !std::isfinite(c.cy))
    throw SceneError(where + ": invalid camera (" + std::to_string(c.width) + " x " + std::to_string(c.height) + ", fx " +
                     std::to_string(c.fx) + ", fy " + std::to_string(c.fy) + ")");
  const std::string expect = std::to_string(c.width) + " x " + std::to_string(c.height);
  if (f.depth.empty()) throw SceneError(where + ": no depth image");
  if (f.depth.type() != CV_16UC1)
    throw SceneError(where + ": the depth image is " + type_of(f.depth) + "; expected 16-bit unsigned, 1 channel (millimetres)");
  if (f.depth.cols != c.width || f.depth.rows != c.height)
    throw SceneError(where + ": the depth image is " + size_of(f.depth) + " but the camera is " + expect);
  if (!f.rgb.empty() && (f.rgb.cols != c.width || f.rgb.rows != c.height))
    throw SceneError(where + ": the colour image is " + size_of(f.rgb) + " but the camera is " + expect);
  if (!f.rgb.empty() && f.rgb.type() != CV_8UC3)
    throw SceneError(where + ": the colour image is " + type_of(f.rgb) + "; expected 8-bit, 3 channels");
  if (!f.labels.empty() && (f.labels.cols != c.width || f.labels.rows != c.height))
    throw SceneError(where + ": the label image is " + size_of(f.labels) + " but the camera is " + expect);
  if (!f.labels.empty() && f.labels.type() != CV_16UC1 && f.labels.type() != CV_8UC1)
    throw SceneError(where + ": the label image is " + type_of(f.labels) + "; expected 8- or 16-bit, 1 channel");
  if (!f.depth_gt.empty() && (f.depth_gt.type() != CV_16UC1 || f.depth_gt.size() != f.depth.size()))
    throw SceneError(where + ": the ground-truth depth image is " + type_of(f.depth_gt) + ", " + size_of(f.depth_gt) +
                     "; expected 16-bit unsigned, 1 channel, " + expect);
  for (const auto& p : f.parts) {
    const auto& m = p.camera_T_part.matrix();
    if (!m.allFinite()) throw SceneError(where + ": the pose of part '" + p.name + "' is not finite");
  }
}

namespace {
cv::Mat every_step(const cv::Mat& m, int step, int width, int height) {
  if (m.empty()) return m;
  cv::Mat out(height, width, m.type());
  const std::size_t bytes = m.elemSize();
  for (int v = 0; v < height; ++v) {
    const std::uint8_t* src = m.ptr<std::uint8_t>(v * step);
    std::uint8_t* dst = out.ptr<std::uint8_t>(v);
    for (int u = 0; u < width; ++u) std::memcpy(dst + static_cast<std::size_t>(u) * bytes, src + static_cast<std::size_t>(u * step) * bytes, bytes);
  }
  return out;
}
}  // namespace

Frame decimate(const Frame& f, int step) {
  if (step < 1) throw SceneError(f.id + ": a pixel step must be at least 1 (got " + std::to_string(step) + ")");
  if (step == 1) return f;
  Frame d = f;
  Camera& c = d.camera;
  c.width = (f.camera.width + step - 1) / step;
  c.height = (f.camera.height + step - 1) / step;
  c.fx = f.camera.fx / step;
  c.fy = f.camera.fy / step;
  c.cx = f.camera.cx / step;
  c.cy = f.camera.cy / step;
  d.rgb = every_step(f.rgb, step, c.width, c.height);
  d.depth = every_step(f.depth, step, c.width, c.height);
  d.labels = every_step(f.labels, step, c.width, c.height);
  d.depth_gt = every_step(f.depth_gt, step, c.width, c.height);
  return d;
}

Eigen::Isometry3d pose_from_vector(const std::vector<double>& v, const std::string& where) {
  if (v.size() != 7)
    throw SceneError(where + ": a pose has " + std::to_string(v.size()) + " numbers; expected 7 [x, y, z, qw, qx, qy, qz]");
  for (double x : v)
    if (!std::isfinite(x)) throw SceneError(where + ": a pose holds a non-finite number (NaN or infinity)");
  Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  const double n = q.norm();
  if (std::abs(n - 1.0) > 1e-3)
    throw SceneError(where + ": the pose's quaternion has norm " + std::to_string(n) + ", not 1 (is the order qw, qx, qy, qz?)");
  q.normalize();
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = q.toRotationMatrix();
  p.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return p;
}

std::vector<double> pose_to_vector(const Eigen::Isometry3d& p) {
  Eigen::Quaterniond q(p.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // one of the two: w >= 0
  const Eigen::Vector3d t = p.translation();
  return {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()};
}

}  // namespace mcpl::scene

#include "mcpl/viz/overlay.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace mcpl::viz {

cv::Scalar part_colour(std::size_t i) {
  // Well-separated hues, bright enough to read over wood and steel.
  static const cv::Scalar table[] = {{60, 60, 255}, {60, 220, 60},  {255, 120, 40}, {0, 220, 255}, {220, 60, 220},
                                     {255, 255, 0}, {128, 0, 255},  {0, 140, 255},  {180, 255, 120}, {255, 160, 200}};
  return table[i % (sizeof table / sizeof table[0])];
}

cv::Mat depth_picture(const cv::Mat& depth_mm) {
  CV_Assert(depth_mm.type() == CV_16UC1);
  double lo = 0, hi = 0;
  cv::minMaxLoc(depth_mm, &lo, &hi, nullptr, nullptr, depth_mm > 0);
  cv::Mat out(depth_mm.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  const double span = std::max(1.0, hi - lo);
  for (int v = 0; v < depth_mm.rows; ++v)
    for (int u = 0; u < depth_mm.cols; ++u) {
      const std::uint16_t d = depth_mm.at<std::uint16_t>(v, u);
      if (d == 0) continue;
      const auto g = static_cast<unsigned char>(std::clamp(255.0 - 200.0 * (d - lo) / span, 30.0, 255.0));
      out.at<cv::Vec3b>(v, u) = cv::Vec3b(g, g, g);
    }
  return out;
}

cv::Mat draw_overlay(const cv::Mat& base, const scene::Camera& cam, const std::vector<DrawnPart>& parts, OverlayStyle style,
                     const std::string& title) {
  cv::Mat out;
  if (base.type() == CV_8UC3) out = base.clone();
  else if (base.type() == CV_16UC1) out = depth_picture(base);
  else throw scene::SceneError("overlay: the base image must be 8-bit colour or 16-bit depth");
  if (out.cols != cam.width || out.rows != cam.height)
    throw scene::SceneError("overlay: the image is " + std::to_string(out.cols) + " x " + std::to_string(out.rows) + " but the camera is " +
                            std::to_string(cam.width) + " x " + std::to_string(cam.height));
  const raster::Intrinsics<double> k{cam.fx, cam.fy, cam.cx, cam.cy};
  // One z-buffer for all parts, so each pixel shows the part in front.
  raster::DepthRenderer r(cam.width, cam.height, k);
  for (std::size_t i = 0; i < parts.size(); ++i)
    r.draw(parts[i].vertices, parts[i].triangles, parts[i].camera_T_part, static_cast<std::uint16_t>(i + 1));
  const auto& labels = r.labels();
  auto label_at = [&](int u, int v) { return labels[static_cast<std::size_t>(v * cam.width + u)]; };

  if (style == OverlayStyle::shaded) {
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u) {
        const int l = label_at(u, v);
        if (l == 0) continue;
        const cv::Scalar c = part_colour(static_cast<std::size_t>(l - 1));
        const double shade = 0.45 + 0.55 * r.cosines()[static_cast<std::size_t>(v * cam.width + u)];
        cv::Vec3b& px = out.at<cv::Vec3b>(v, u);
        for (int ch = 0; ch < 3; ++ch) px[ch] = cv::saturate_cast<unsigned char>(0.35 * px[ch] + 0.65 * c[ch] * shade);
      }
  } else {
    // Edges of triangles whose centre is the visible surface at its pixel.
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const DrawnPart& p = parts[i];
      const cv::Scalar c = part_colour(i);
      for (const auto& t : p.triangles) {
        cv::Point2d q[3];
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        bool in_front = true;
        for (int j = 0; j < 3; ++j) {
          const Eigen::Vector3d x = p.camera_T_part * p.vertices[t[static_cast<std::size_t>(j)]].cast<double>();
          if (x.z() <= 0.05) in_front = false;
          centre += x / 3.0;
          q[j] = cv::Point2d(cam.fx * x.x() / x.z() + cam.cx, cam.fy * x.y() / x.z() + cam.cy);
        }
        if (!in_front) continue;
        const int cu = static_cast<int>(std::lround(cam.fx * centre.x() / centre.z() + cam.cx));
        const int cv_ = static_cast<int>(std::lround(cam.fy * centre.y() / centre.z() + cam.cy));
        if (cu < 0 || cv_ < 0 || cu >= cam.width || cv_ >= cam.height || label_at(cu, cv_) != static_cast<int>(i + 1)) continue;
        for (int j = 0; j < 3; ++j) cv::line(out, q[j], q[(j + 1) % 3], c, 1, cv::LINE_AA);
      }
    }
  }
  // Outlines and the legend.
  for (std::size_t i = 0; i < parts.size(); ++i) {
    cv::Mat mask(cam.height, cam.width, CV_8UC1, cv::Scalar(0));
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u)
        if (label_at(u, v) == static_cast<int>(i + 1)) mask.at<unsigned char>(v, u) = 255;
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(out, contours, -1, part_colour(i), 2, cv::LINE_AA);
    const cv::Point at(8, 20 + 18 * static_cast<int>(i) + (title.empty() ? 0 : 20));
    cv::rectangle(out, cv::Rect(at.x, at.y - 11, 12, 12), part_colour(i), cv::FILLED);
    cv::putText(out, parts[i].name, at + cv::Point(18, 0), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::putText(out, parts[i].name, at + cv::Point(18, 0), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  if (!title.empty()) {
    cv::putText(out, title, cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::putText(out, title, cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  return out;
}

}  // namespace mcpl::viz

#pragma once
// Pictures for people: parts drawn at their poses over a frame's image, one colour per part,
// shaded or as a wireframe of their visible triangles, with a legend. Used by `mcpl show`
// (ground truth) and `mcpl run --overlay` (estimates).
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <span>
#include <string>
#include <vector>

#include "mcpl/raster/depth_renderer.hpp"
#include "mcpl/scene/frame.hpp"

namespace mcpl::viz {

struct DrawnPart {
  std::string name;
  std::span<const Eigen::Vector3f> vertices;
  std::span<const raster::Triangle> triangles;
  Eigen::Isometry3d camera_T_part = Eigen::Isometry3d::Identity();
};

enum class OverlayStyle { shaded, wireframe };

// A distinct colour for part i of n (BGR).
cv::Scalar part_colour(std::size_t i);

// Draws the parts over `base` (8-bit colour, or the depth shown as grey when there is no colour
// image) and returns the picture: visible surfaces tinted (shaded) or their visible triangle
// edges (wireframe), each part's outline, and a legend naming the parts.
cv::Mat draw_overlay(const cv::Mat& base, const scene::Camera& camera, const std::vector<DrawnPart>& parts, OverlayStyle style,
                     const std::string& title = "");

// A frame's depth as an 8-bit colour picture (near bright, no reading black), for frames without
// a colour image and for looking at the noise.
cv::Mat depth_picture(const cv::Mat& depth_mm);

}  // namespace mcpl::viz

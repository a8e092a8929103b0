#pragma once
// The files the scene targets put beside the one being fuzzed: a small depth image (64 x 48, the
// size the seeds' cameras are given in scripts/fuzz.sh) and a BOP camera file for it.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "harness.hpp"

namespace mcpl::fuzz {

constexpr int kDepthWidth = 64, kDepthHeight = 48;

inline void write_depth_png(const std::filesystem::path& file) {
  std::filesystem::create_directories(file.parent_path());
  const cv::Mat depth(kDepthHeight, kDepthWidth, CV_16UC1, cv::Scalar(700));
  cv::imwrite(file.string(), depth);
}

inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
}

// scene_camera.json for image 0 of a 64 x 48 depth image.
inline std::string bop_camera_json() {
  return R"({"0": {"cam_K": [60.0, 0.0, 32.0, 0.0, 60.0, 24.0, 0.0, 0.0, 1.0], "depth_scale": 1.0}})";
}

}  // namespace mcpl::fuzz

#pragma once
// Loading an ONNX network into OpenCV DNN on its CPU backend, for the pose networks and the
// detector: a file that is missing or does not load is reported with its path (`what` says
// which network and where it comes from).
#include <filesystem>
#include <stdexcept>
#include <string>

#include <opencv2/dnn.hpp>

namespace mcpl::dnn::detail {

inline cv::dnn::Net load_onnx_net(const std::filesystem::path& onnx, const std::string& what) {
  if (!std::filesystem::is_regular_file(onnx)) throw std::runtime_error(onnx.string() + ": no such " + what + " file (scripts/models.sh converts it)");
  cv::dnn::Net net;
  try {
    net = cv::dnn::readNetFromONNX(onnx.string());
  } catch (const cv::Exception& e) {
    throw std::runtime_error(onnx.string() + ": does not load as an ONNX network in OpenCV DNN: " + e.msg);
  }
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  return net;
}

}  // namespace mcpl::dnn::detail

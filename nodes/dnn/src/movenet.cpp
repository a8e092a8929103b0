// MoveNet through OpenCV DNN and its decoding (mcpl/dnn/movenet.hpp).
#include "mcpl/dnn/movenet.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "mcpl/dnn/backbone.hpp"
#include "onnx_net.hpp"

namespace mcpl::dnn {

namespace fs = std::filesystem;

namespace {

// The ONNX outputs, by the TF.js graph's node names.
const std::vector<cv::String>& head_names() {
  static const std::vector<cv::String> n = {"StatefulPartitionedCall/Sigmoid", "StatefulPartitionedCall/Sigmoid_1",
                                            "StatefulPartitionedCall/kpt_regress_0/conv2d_6/BiasAdd",
                                            "StatefulPartitionedCall/kpt_offset_0/conv2d_7/BiasAdd"};
  return n;
}

constexpr float kDistanceBias = 1.8f;  // the graph's constant (1.7998 in float16)

}  // namespace

Pose2d decode_movenet(const MoveNetHeads& h) {
  const int s = h.side;
  const std::size_t plane = static_cast<std::size_t>(s) * s;
  if (s <= 0 || h.heat.size() != kPoseKeypoints * plane || h.centre.size() != plane || h.regress.size() != 2 * kPoseKeypoints * plane ||
      h.offset.size() != 2 * kPoseKeypoints * plane)
    throw std::invalid_argument("decode_movenet: heads of inconsistent sizes");
  // The centre nearest the middle of the map.
  const float mid = static_cast<float>(s / 2);
  int cy = 0, cx = 0;
  float best = -1;
  for (int y = 0; y < s; ++y)
    for (int x = 0; x < s; ++x) {
      const float w = h.centre[static_cast<std::size_t>(y) * s + x] / (std::hypot(static_cast<float>(y) - mid, static_cast<float>(x) - mid) + kDistanceBias);
      if (w > best) {
        best = w;
        cy = y;
        cx = x;
      }
    }
  Pose2d pose;
  const std::size_t at_centre = static_cast<std::size_t>(cy) * s + cx;
  for (int k = 0; k < kPoseKeypoints; ++k) {
    const float ry = static_cast<float>(cy) + h.regress[(2 * static_cast<std::size_t>(k)) * plane + at_centre];
    const float rx = static_cast<float>(cx) + h.regress[(2 * static_cast<std::size_t>(k) + 1) * plane + at_centre];
    const float* heat = h.heat.data() + static_cast<std::size_t>(k) * plane;
    int ky = 0, kx = 0;
    float kb = -1;
    for (int y = 0; y < s; ++y)
      for (int x = 0; x < s; ++x) {
        const float w = heat[static_cast<std::size_t>(y) * s + x] / (std::hypot(static_cast<float>(y) - ry, static_cast<float>(x) - rx) + kDistanceBias);
        if (w > kb) {
          kb = w;
          ky = y;
          kx = x;
        }
      }
    const std::size_t at = static_cast<std::size_t>(ky) * s + kx;
    PoseKeypoint& p = pose[static_cast<std::size_t>(k)];
    p.y = (static_cast<float>(ky) + h.offset[(2 * static_cast<std::size_t>(k)) * plane + at]) / static_cast<float>(s);
    p.x = (static_cast<float>(kx) + h.offset[(2 * static_cast<std::size_t>(k) + 1) * plane + at]) / static_cast<float>(s);
    p.score = heat[at];
  }
  return pose;
}

struct MoveNet::Net {
  cv::dnn::Net net;
};

MoveNet::MoveNet(const fs::path& onnx, int input_side) : net_(std::make_unique<Net>()), path_(onnx), side_(input_side) {
  const std::string name = onnx.filename().string();
  if (side_ == 0) side_ = name.find("thunder") != std::string::npos ? 256 : name.find("lightning") != std::string::npos ? 192 : 0;
  if (side_ < 32 || side_ % 4 != 0) throw std::runtime_error(onnx.string() + ": give MoveNet's input side (192 for lightning, 256 for thunder)");
  net_->net = detail::load_onnx_net(onnx, "MoveNet");
  const int shape[] = {1, 3, side_, side_};
  try {
    const MoveNetHeads h = heads(cv::Mat(4, shape, CV_32F, cv::Scalar(128)));
    if (h.side != side_ / 4) throw std::runtime_error("maps of " + std::to_string(h.side) + " cells");
  } catch (const std::exception& e) {
    throw std::runtime_error(onnx.string() + ": not MoveNet's four heads for a " + std::to_string(side_) + " x " + std::to_string(side_) + " input: " + e.what());
  }
}

MoveNet::~MoveNet() = default;
MoveNet::MoveNet(MoveNet&&) noexcept = default;
MoveNet& MoveNet::operator=(MoveNet&&) noexcept = default;

MoveNetHeads MoveNet::heads(const cv::Mat& blob) {
  net_->net.setInput(blob);
  std::vector<cv::Mat> out;
  net_->net.forward(out, head_names());
  if (out.size() != 4) throw std::runtime_error("the network gives " + std::to_string(out.size()) + " of the 4 heads");
  const int want[4] = {kPoseKeypoints, 1, 2 * kPoseKeypoints, 2 * kPoseKeypoints};
  MoveNetHeads h;
  h.side = out[0].dims == 4 ? out[0].size[2] : 0;
  std::vector<float>* dst[4] = {&h.heat, &h.centre, &h.regress, &h.offset};
  for (int i = 0; i < 4; ++i) {
    const cv::Mat& m = out[static_cast<std::size_t>(i)];
    if (m.dims != 4 || m.size[0] != 1 || m.size[1] != want[i] || m.size[2] != h.side || m.size[3] != h.side)
      throw std::runtime_error(std::string(head_names()[static_cast<std::size_t>(i)]) + " is not [1, " + std::to_string(want[i]) + ", S, S]");
    dst[i]->assign(m.ptr<float>(), m.ptr<float>() + m.total());
  }
  return h;
}

Pose2d MoveNet::forward(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("MoveNet: the crop must be an 8-bit BGR image");
  cv::Mat resized;
  cv::resize(bgr, resized, cv::Size(side_, side_), 0, 0, cv::INTER_LINEAR);
  const cv::Mat blob = cv::dnn::blobFromImage(resized, 1.0, cv::Size(), cv::Scalar(), true, false, CV_32F);
  Pose2d p = decode_movenet(heads(blob));
  for (PoseKeypoint& k : p) {
    k.x *= static_cast<float>(bgr.cols);
    k.y *= static_cast<float>(bgr.rows);
  }
  return p;
}

fs::path movenet_path(bool thunder) { return models_dir() / (thunder ? "movenet-thunder.onnx" : "movenet-lightning.onnx"); }

}  // namespace mcpl::dnn

// The ONNX backbone through OpenCV DNN (mcpl/dnn/backbone.hpp).
#include "mcpl/dnn/backbone.hpp"

#include <cstdlib>

#include <opencv2/core/utility.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

namespace mcpl::dnn {

namespace fs = std::filesystem;

struct Backbone::Net {
  cv::dnn::Net net;
};

namespace {

cv::Mat blob_of(const cv::Mat& bgr, const BackboneOptions& o) {
  cv::Mat resized;
  if (bgr.cols == o.input_side && bgr.rows == o.input_side)
    resized = bgr;
  else
    cv::resize(bgr, resized, cv::Size(o.input_side, o.input_side), 0, 0, cv::INTER_LINEAR);
  cv::Mat rgb;
  cv::cvtColor(resized, rgb, cv::COLOR_BGR2RGB);
  const int dims[4] = {1, 3, o.input_side, o.input_side};
  cv::Mat blob(4, dims, CV_32F);
  const int plane = o.input_side * o.input_side;
  float* dst = blob.ptr<float>();
  for (int y = 0; y < o.input_side; ++y) {
    const cv::Vec3b* row = rgb.ptr<cv::Vec3b>(y);
    for (int x = 0; x < o.input_side; ++x)
      for (int c = 0; c < 3; ++c)
        dst[c * plane + y * o.input_side + x] = static_cast<float>((row[x][c] - o.mean[c]) * o.scale);
  }
  return blob;
}

}  // namespace

Backbone::Backbone(const fs::path& onnx, const BackboneOptions& o) : net_(std::make_unique<Net>()), path_(onnx), o_(o) {
  if (o.input_side < 32 || o.input_side > 2048) throw BackboneError("backbone: the input side must be 32 to 2048 px");
  if (!fs::is_regular_file(onnx))
    throw BackboneError(onnx.string() + ": no such backbone file (scripts/models.sh converts the default one)");
  try {
    net_->net = cv::dnn::readNetFromONNX(onnx.string());
  } catch (const cv::Exception& e) {
    throw BackboneError(onnx.string() + ": does not load as an ONNX network in OpenCV DNN: " + e.msg);
  }
  if (net_->net.empty()) throw BackboneError(onnx.string() + ": does not load as an ONNX network in OpenCV DNN");
  net_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  // OpenCV's thread count is the process's, and setting it rebuilds OpenCV's TBB arena: so it is
  // set here, while a graph is being built, never during a pass, where another stage (SIFT, a
  // second copy of this one) may be inside that arena.
  if (o.threads > 0) cv::setNumThreads(o.threads);
  // One run on a grey crop: the output must be one feature map [1, C, H, W].
  cv::Mat out;
  try {
    net_->net.setInput(blob_of(cv::Mat(o.input_side, o.input_side, CV_8UC3, cv::Scalar(128, 128, 128)), o));
    out = net_->net.forward();
  } catch (const cv::Exception& e) {
    throw BackboneError(onnx.string() + ": fails on a " + std::to_string(o.input_side) + " x " + std::to_string(o.input_side) +
                        " RGB input [1, 3, S, S]: " + e.msg);
  }
  if (out.dims != 4 || out.size[0] != 1 || out.size[2] < 1 || out.size[3] < 1) {
    std::string shape;
    for (int i = 0; i < out.dims; ++i) shape += (i ? ", " : "") + std::to_string(out.size[i]);
    throw BackboneError(onnx.string() + ": its output has shape [" + shape + "]; the recognition needs a feature map [1, C, H, W]");
  }
  if (out.size[2] != out.size[3])
    throw BackboneError(onnx.string() + ": its feature map is " + std::to_string(out.size[2]) + " x " + std::to_string(out.size[3]) +
                        " for a square input; a square map is needed");
  channels_ = out.size[1];
  map_side_ = out.size[2];
}

Backbone::~Backbone() = default;
Backbone::Backbone(Backbone&&) noexcept = default;
Backbone& Backbone::operator=(Backbone&&) noexcept = default;

FeatureMap Backbone::forward(const cv::Mat& bgr) {
  net_->net.setInput(blob_of(bgr, o_));
  const cv::Mat out = net_->net.forward();
  FeatureMap f;
  f.channels = out.size[1];
  f.height = out.size[2];
  f.width = out.size[3];
  f.data.resize(static_cast<std::size_t>(f.channels) * f.height * f.width);
  const float* src = out.ptr<float>();
  const int plane = f.height * f.width;
  for (int c = 0; c < f.channels; ++c)
    for (int p = 0; p < plane; ++p) f.data[static_cast<std::size_t>(p) * f.channels + c] = src[static_cast<std::size_t>(c) * plane + p];
  return f;
}

fs::path models_dir() {
  if (const char* env = std::getenv("MCPL_MODELS_DIR"); env && *env) return env;
  return fs::path(MCPL_SOURCE_DIR) / ".cache/models";
}

fs::path default_backbone() { return models_dir() / "mobilenetv3-s16.onnx"; }

}  // namespace mcpl::dnn

#pragma once
// The recognition's backbone: a CNN from an ONNX file run by OpenCV DNN, from an image crop to
// a feature map (the second seed paper's Fig. 5, left). Any network with one image input
// [1, 3, S, S] and one 4-D output [1, C, H, W] serves: the default is CenterNet's MobileNetV3
// cut at its stride-16 map (scripts/models.sh), and a user's own ResNet-50 cut at C4 works the
// same way (give its preprocessing in BackboneOptions).
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mcpl::dnn {

// A bad backbone file: names the file and what is wrong with it.
class BackboneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A feature map, channels last (H x W x C), as the heads read it.
struct FeatureMap {
  int height = 0, width = 0, channels = 0;
  std::vector<float> data;
  const float* at(int y, int x) const { return data.data() + (static_cast<std::size_t>(y) * width + x) * channels; }
  float* at(int y, int x) { return data.data() + (static_cast<std::size_t>(y) * width + x) * channels; }
};

struct BackboneOptions {
  // The crop (300 x 300) is resized to S x S: 224 for the converted MobileNetV3, which
  // scripts/models.sh writes for that size (its padding is TensorFlow's for 224).
  int input_side = 224;
  // input = (pixel - mean) * scale, in RGB order. CenterNet's MobileNetV3 learnt on RGB 0 to
  // 255 (its person score on a photograph of a player: 0.72 there, 0.012 at [0, 1]), so 1.
  double scale = 1.0;
  double mean[3] = {0, 0, 0};
  int threads = 1;           // OpenCV's threads (process-wide, set when the network loads; 0: leave OpenCV's)
};

class Backbone {
 public:
  // Loads and checks the file: it must load in OpenCV DNN and give one 4-D map for an S x S
  // input. Throws BackboneError naming the file otherwise.
  explicit Backbone(const std::filesystem::path& onnx, const BackboneOptions& o = {});
  ~Backbone();
  Backbone(Backbone&&) noexcept;
  Backbone& operator=(Backbone&&) noexcept;

  // The crop (BGR, any size) through the network.
  FeatureMap forward(const cv::Mat& bgr);

  const std::filesystem::path& path() const { return path_; }
  int channels() const { return channels_; }
  int map_side() const { return map_side_; }
  const BackboneOptions& options() const { return o_; }

 private:
  struct Net;
  std::unique_ptr<Net> net_;
  std::filesystem::path path_;
  BackboneOptions o_;
  int channels_ = 0, map_side_ = 0;
};

// Where the converted models are: $MCPL_MODELS_DIR, else the source tree's .cache/models (what
// scripts/models.sh fills).
std::filesystem::path models_dir();
// The default backbone file in it.
std::filesystem::path default_backbone();

}  // namespace mcpl::dnn

// People by CenterNet (mcpl/dnn/person_detector.hpp).
#include "mcpl/dnn/person_detector.hpp"

#include <algorithm>
#include <stdexcept>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "mcpl/dnn/backbone.hpp"
#include "onnx_net.hpp"

namespace mcpl::dnn {

namespace fs = std::filesystem;

namespace {
constexpr int kSide = 512, kStride = 4, kMap = kSide / kStride;
}

struct PersonDetector::Net {
  cv::dnn::Net net;
};

PersonDetector::PersonDetector(const fs::path& onnx, PersonDetectorOptions o) : net_(std::make_unique<Net>()), o_(o) {
  net_->net = detail::load_onnx_net(onnx, "person detector");
  try {
    (void)detect(cv::Mat(64, 64, CV_8UC3, cv::Scalar(128, 128, 128)));
  } catch (const std::exception& e) {
    throw std::runtime_error(onnx.string() + ": not CenterNet's heads for a 512 x 512 input: " + e.what());
  }
}

PersonDetector::~PersonDetector() = default;
PersonDetector::PersonDetector(PersonDetector&&) noexcept = default;
PersonDetector& PersonDetector::operator=(PersonDetector&&) noexcept = default;

std::vector<PersonBox> PersonDetector::detect(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("person detector: the image must be 8-bit BGR");
  // Letterbox: the longer side to 512, the image at the top left.
  const float scale = static_cast<float>(kSide) / static_cast<float>(std::max(bgr.cols, bgr.rows));
  cv::Mat canvas(kSide, kSide, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat resized;
  cv::resize(bgr, resized, cv::Size(std::max(1, static_cast<int>(bgr.cols * scale)), std::max(1, static_cast<int>(bgr.rows * scale))), 0, 0, cv::INTER_AREA);
  resized.copyTo(canvas(cv::Rect(0, 0, resized.cols, resized.rows)));
  net_->net.setInput(cv::dnn::blobFromImage(canvas, 1.0, cv::Size(), cv::Scalar(), true, false, CV_32F));
  std::vector<cv::Mat> out;
  net_->net.forward(out, std::vector<cv::String>{"tower_0/Sigmoid", "tower_0/mul"});
  if (out.size() != 2 || out[0].dims != 4 || out[0].size[2] != kMap || out[0].size[3] != kMap || out[1].dims != 4 || out[1].size[1] != 4)
    throw std::runtime_error("the heads are not [1, 80, 128, 128] and [1, 4, 128, 128]");
  const float* heat = out[0].ptr<float>();  // channel 0: person
  const float* ltrb = out[1].ptr<float>();
  const int plane = kMap * kMap;
  std::vector<PersonBox> found;
  for (int y = 0; y < kMap; ++y)
    for (int x = 0; x < kMap; ++x) {
      const float v = heat[y * kMap + x];
      if (v < o_.min_score) continue;
      bool peak = true;
      for (int dy = -1; dy <= 1 && peak; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int yy = y + dy, xx = x + dx;
          if ((dy || dx) && yy >= 0 && xx >= 0 && yy < kMap && xx < kMap && heat[yy * kMap + xx] > v) {
            peak = false;
            break;
          }
        }
      if (!peak) continue;
      const int at = y * kMap + x;
      const float cx = static_cast<float>(x * kStride), cy = static_cast<float>(y * kStride);
      const float x0 = (cx - ltrb[at]) / scale, y0 = (cy - ltrb[plane + at]) / scale, x1 = (cx + ltrb[2 * plane + at]) / scale,
                  y1 = (cy + ltrb[3 * plane + at]) / scale;
      cv::Rect2f b(cv::Point2f(std::max(0.0f, x0), std::max(0.0f, y0)), cv::Point2f(std::min(static_cast<float>(bgr.cols), x1), std::min(static_cast<float>(bgr.rows), y1)));
      if (b.width > 1 && b.height > 1) found.push_back({b, v});
    }
  std::sort(found.begin(), found.end(), [](const PersonBox& a, const PersonBox& b) { return a.score > b.score; });
  std::vector<PersonBox> kept;
  for (const PersonBox& f : found) {
    bool overlaps = false;
    for (const PersonBox& k : kept) {
      const float inter = (f.box & k.box).area();
      if (inter / (f.box.area() + k.box.area() - inter) > o_.nms_iou) overlaps = true;
    }
    if (!overlaps) kept.push_back(f);
    if (static_cast<int>(kept.size()) >= o_.max_people) break;
  }
  return kept;
}

fs::path centernet_path() { return models_dir() / "centernet-512.onnx"; }

}  // namespace mcpl::dnn

// People by CenterNet (mcpl/dnn/person_detector.hpp).
#include "mcpl/dnn/person_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "mcpl/dnn/backbone.hpp"
#include "onnx_net.hpp"

namespace mcpl::dnn {

namespace fs = std::filesystem;

namespace {
constexpr int kSide = 512, kStride = 4, kMap = kSide / kStride;
}

struct PersonDetector::Net {
  cv::dnn::Net net;
  cv::HOGDescriptor hog;
};

PersonDetector::PersonDetector(const fs::path& onnx, PersonDetectorOptions o) : net_(std::make_unique<Net>()), o_(o) {
  if (o_.kind == PersonDetectorKind::hog) {
    net_->hog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
    return;
  }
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

std::vector<PersonBox> PersonDetector::detect_hog(const cv::Mat& bgr) {
  // HOG's window is 64 x 128 px and finds nobody smaller: the image is brought to 1280 px wide
  // (a 768 px frame's 100 px pedestrians become 167 px; an HD frame's 300 px people 200 px, and
  // a third less work), at most doubled or halved.
  const float scale = std::clamp(1280.0f / static_cast<float>(bgr.cols), 0.5f, 2.0f);
  cv::Mat small;
  cv::resize(bgr, small, cv::Size(), scale, scale, scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  std::vector<cv::Rect> rects;
  std::vector<double> weights;
  // Windows are grouped (two neighbours at least), as OpenCV's people detector is meant to run.
  net_->hog.detectMultiScale(small, rects, weights, 0, cv::Size(8, 8), cv::Size(16, 16), 1.05, 2, false);
  std::vector<PersonBox> found;
  for (std::size_t i = 0; i < rects.size(); ++i) {
    const float score = 1.0f / (1.0f + std::exp(-static_cast<float>(i < weights.size() ? weights[i] : 0.0)));
    if (score < o_.min_score) continue;
    const cv::Rect2f r(static_cast<float>(rects[i].x) / scale, static_cast<float>(rects[i].y) / scale, static_cast<float>(rects[i].width) / scale,
                       static_cast<float>(rects[i].height) / scale);
    found.push_back({r & cv::Rect2f(0, 0, static_cast<float>(bgr.cols), static_cast<float>(bgr.rows)), score});
  }
  return suppress(std::move(found));
}

std::vector<PersonBox> PersonDetector::suppress(std::vector<PersonBox> found) const {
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

std::vector<PersonBox> PersonDetector::detect(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("person detector: the image must be 8-bit BGR");
  if (o_.kind == PersonDetectorKind::hog) return detect_hog(bgr);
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
  return suppress(std::move(found));
}

fs::path centernet_path() { return models_dir() / "centernet-512.onnx"; }

}  // namespace mcpl::dnn

#pragma once
// People in an image: CenterNet (scripts/models.sh's centernet-512.onnx) through OpenCV DNN. The
// image is letterboxed into the 512 x 512 input (RGB, 0 to 255); the person class's centre
// heatmap (stride 4) gives the peaks (a cell that is the maximum of its 3 x 3 neighbourhood and
// scores above the threshold), the box head each peak's distances to the box's left, top, right
// and bottom in input pixels; overlapping boxes are suppressed (IoU over 0.5, the higher score
// kept). Boxes come back in the image's pixels.
#include <filesystem>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

namespace mcpl::dnn {

struct PersonBox {
  cv::Rect2f box;
  float score = 0;
};

enum class PersonDetectorKind {
  centernet,  // the network (a file from scripts/models.sh)
  hog,        // OpenCV's HOG + linear SVM people detector: needs no file, finds less
};

struct PersonDetectorOptions {
  PersonDetectorKind kind = PersonDetectorKind::centernet;
  float min_score = 0.3f;   // CenterNet's heat; for HOG, the SVM margin is mapped to (0, 1) by a logistic
  float nms_iou = 0.5f;
  int max_people = 20;
};

class PersonDetector {
 public:
  // Throws std::runtime_error naming the file if it does not load or does not give the heads.
  // With the HOG kind the file is not read.
  explicit PersonDetector(const std::filesystem::path& onnx, PersonDetectorOptions o = {});
  ~PersonDetector();
  PersonDetector(PersonDetector&&) noexcept;
  PersonDetector& operator=(PersonDetector&&) noexcept;

  std::vector<PersonBox> detect(const cv::Mat& bgr);

 private:
  std::vector<PersonBox> detect_hog(const cv::Mat& bgr);
  std::vector<PersonBox> suppress(std::vector<PersonBox> found) const;
  struct Net;
  std::unique_ptr<Net> net_;
  PersonDetectorOptions o_;
};

std::filesystem::path centernet_path();

}  // namespace mcpl::dnn

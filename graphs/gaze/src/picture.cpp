// The picture of one frame of the gaze pipeline (mcpl/gaze/pipeline.hpp, draw_frame).
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "mcpl/gaze/pipeline.hpp"

namespace mcpl::gaze {

cv::Mat draw_frame(const cv::Mat& image, const FrameResult& r, const std::vector<std::string>& classes) {
  cv::Mat out = image.clone();
  const cv::Scalar kept(60, 200, 60), dropped(40, 40, 230), estimate(0, 215, 255), proposal(200, 160, 90), chosen(255, 80, 255), crop(200, 200, 200);
  if (r.gaze) {
    cv::rectangle(out, cv::Rect(r.crop.x0, r.crop.y0, r.crop.x1 - r.crop.x0, r.crop.y1 - r.crop.y0), crop, 1, cv::LINE_AA);
    for (const vision::PixelBox& b : r.boxes)
      cv::rectangle(out, cv::Rect(b.x0 + r.crop.x0, b.y0 + r.crop.y0, b.x1 - b.x0, b.y1 - b.y0), proposal, 1, cv::LINE_AA);
  }
  for (const auto& [x, y] : r.dropped_points) cv::circle(out, cv::Point(cvRound(x), cvRound(y)), 4, dropped, 2, cv::LINE_AA);
  for (const auto& [x, y] : r.points) cv::circle(out, cv::Point(cvRound(x), cvRound(y)), 3, kept, cv::FILLED, cv::LINE_AA);
  if (r.gaze) {
    const cv::Point g(r.gaze->first, r.gaze->second);
    cv::drawMarker(out, g, estimate, cv::MARKER_CROSS, 22, 2, cv::LINE_AA);
  }
  char label[160];
  const bool recognised = r.cls >= 0 && r.cls < static_cast<int>(classes.size());
  if (recognised) {
    cv::rectangle(out, cv::Rect(r.box.x0, r.box.y0, r.box.x1 - r.box.x0, r.box.y1 - r.box.y0), chosen, 3, cv::LINE_AA);
    std::snprintf(label, sizeof label, "%s %.2f", classes[static_cast<std::size_t>(r.cls)].c_str(), r.probabilities[static_cast<std::size_t>(r.cls)]);
    int base = 0;
    const cv::Size ts = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.8, 2, &base);
    const cv::Point at(r.box.x0, std::max(ts.height + 4, r.box.y0 - 6));
    cv::rectangle(out, cv::Rect(at.x - 2, at.y - ts.height - 4, ts.width + 4, ts.height + base + 6), chosen, cv::FILLED);
    cv::putText(out, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  }
  // The legend, top left.
  std::snprintf(label, sizeof label, "frame %ld: %d points kept (green), %d rejected (red); estimate (yellow cross)%s", r.frame, r.points_used,
                r.points_rejected, r.gaze ? "" : ": none");
  cv::rectangle(out, cv::Rect(0, 0, out.cols, 58), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(out, label, cv::Point(10, 22), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  if (!classes.empty()) {
    const bool rejected = r.cls == static_cast<int>(classes.size());
    std::snprintf(label, sizeof label, "crop (grey), 9 proposals (blue), chosen box (magenta): %s", recognised ? classes[static_cast<std::size_t>(r.cls)].c_str()
                                                                                                    : rejected ? "rejected: no object" : "no recognition");
  } else {
    std::snprintf(label, sizeof label, "crop (grey), 9 proposals (blue); recognition off");
  }
  cv::putText(out, label, cv::Point(10, 46), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return out;
}

}  // namespace mcpl::gaze

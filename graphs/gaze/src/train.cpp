// The recognition head's training samples (mcpl/gaze/train.hpp).
#include "mcpl/gaze/train.hpp"

#include <algorithm>
#include <random>
#include <stdexcept>

#include "mcpl/gazegen/sequence.hpp"
#include "mcpl/vision/proposals.hpp"

namespace mcpl::gaze {

namespace {

// The IoU of a proposal (crop coordinates, half-open pixels) with a box in the frame's.
float iou_with(const vision::PixelBox& b, const vision::PixelBox& crop, const cv::Rect2d& object) {
  const cv::Rect2d r(b.x0 + crop.x0, b.y0 + crop.y0, b.x1 - b.x0, b.y1 - b.y0);
  const double inter = (r & object).area(), uni = r.area() + object.area() - inter;
  return uni > 0 ? static_cast<float>(inter / uni) : 0.0f;
}

// The sample of a crop around (gx, gy): the 9 proposals pooled on the backbone's map, and their
// IoUs with the object's box when the point is on an object.
dnn::TrainingSample sample_at(dnn::Backbone& net, const cv::Mat& frame, int gx, int gy, int label, const cv::Rect2d* object, int bins, int sampling) {
  const vision::PixelBox crop = vision::crop_around(gx, gy, frame.cols, frame.rows);
  vision::PixelBox boxes[vision::kProposals];
  vision::proposals_around(gx, gy, crop, boxes);
  const cv::Mat view = frame(cv::Rect(crop.x0, crop.y0, crop.x1 - crop.x0, crop.y1 - crop.y0));
  const dnn::FeatureMap map = net.forward(view);
  const int side = net.options().input_side;
  const float sx = static_cast<float>(side) / static_cast<float>(view.cols), sy = static_cast<float>(side) / static_cast<float>(view.rows);
  const float scale = static_cast<float>(map.width) / static_cast<float>(side);
  dnn::TrainingSample s;
  s.label = label;
  s.pooled.resize(vision::kProposals, static_cast<Eigen::Index>(bins) * bins * map.channels);
  for (int b = 0; b < vision::kProposals; ++b) {
    const dnn::Box box{static_cast<float>(boxes[b].x0) * sx, static_cast<float>(boxes[b].y0) * sy, static_cast<float>(boxes[b].x1) * sx,
                       static_cast<float>(boxes[b].y1) * sy};
    dnn::roi_align(map, box, bins, sampling, scale, s.pooled.row(b).data());
    if (object) s.iou.push_back(iou_with(boxes[b], crop, *object));
  }
  return s;
}

}  // namespace

std::vector<dnn::TrainingSample> collect_samples(dnn::Backbone& net, const SampleOptions& o, int bins, int sampling,
                                                 const std::function<void(int, int)>& progress) {
  if (o.sequences < 1 || o.frames < 1 || o.every < 1) throw std::invalid_argument("gaze train: sequences, frames and every must be positive");
  const int classes = static_cast<int>(gazegen::sequence_classes().size());
  std::vector<dnn::TrainingSample> out;
  for (int q = 0; q < o.sequences; ++q) {
    gazegen::SequenceOptions so;
    so.seed = o.seed + static_cast<std::uint64_t>(q);
    so.frames = o.frames;
    so.media = o.media;
    gazegen::SequenceRenderer r(so);
    std::mt19937_64 rng(so.seed * 7919 + 13);
    std::uniform_real_distribution<double> u(0, 1);
    std::normal_distribution<double> jitter(0, o.point_jitter_px);
    gazegen::GeneratedFrame f;
    while (r.next(f)) {
      if (f.index % o.every != 0) continue;
      const cv::Rect2d frame_rect(0, 0, f.image.cols, f.image.rows);
      for (const gazegen::PlacedObject& ob : f.objects) {
        // An object counts when most of it is in view.
        if ((ob.box & frame_rect).area() < 0.6 * ob.box.area()) continue;
        const double x = ob.box.x + ob.box.width * (0.25 + 0.5 * u(rng)) + jitter(rng);
        const double y = ob.box.y + ob.box.height * (0.25 + 0.5 * u(rng)) + jitter(rng);
        if (!frame_rect.contains(cv::Point2d(x, y))) continue;
        const cv::Rect2d visible = ob.box & frame_rect;
        out.push_back(sample_at(net, f.image, static_cast<int>(x), static_cast<int>(y), ob.cls, &visible, bins, sampling));
      }
      // One point on no object, when one can be found.
      for (int attempt = 0; attempt < 30; ++attempt) {
        const cv::Point2d p(u(rng) * (f.image.cols - 1), u(rng) * (f.image.rows - 1));
        bool clear = true;
        for (const gazegen::PlacedObject& ob : f.objects) {
          const double m = o.background_margin_px;
          clear = clear && !cv::Rect2d(ob.box.x - m, ob.box.y - m, ob.box.width + 2 * m, ob.box.height + 2 * m).contains(p);
        }
        if (!clear) continue;
        out.push_back(sample_at(net, f.image, static_cast<int>(p.x), static_cast<int>(p.y), classes, nullptr, bins, sampling));
        break;
      }
    }
    if (progress) progress(q + 1, o.sequences);
  }
  return out;
}

}  // namespace mcpl::gaze

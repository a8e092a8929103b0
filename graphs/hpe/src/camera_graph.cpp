// A camera node as a graph of the runtime (mcpl/hpe/camera_graph.hpp).
#include "mcpl/hpe/camera_graph.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "mcpl/hpe/keypoint_tracker.hpp"
#include "mcpl/vision/frame_reader.hpp"

namespace mcpl::hpe {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

struct FrameToken {
  long index = 0;  // in the stream: what the detector's period and the feedback count
  long frame = 0;  // the recording's frame number (from the file names, when they have them)
  double stamp = 0;
  cv::Mat image;
  cv::Mat grey;  // for the flow (only with pose_every > 1)
};

// A person the pose stage is to find: in a box, and, when the flow is to carry them, their
// skeleton of frame f - lag.
struct Subject {
  cv::Rect2f box;
  std::optional<multiview::Skeleton2d> from;
  int age = 0;  // flow steps since the network saw them
};

struct BoxedToken {
  FrameToken f;
  std::vector<Subject> people;
  cv::Mat from_grey;  // frame f - lag, when someone is to be carried
  bool detected = false;
  double ms_detect = 0;
};

struct PosedToken {
  long index = 0, frame = 0;
  double stamp = 0;
  int width = 0, height = 0;
  std::vector<multiview::Skeleton2d> people;
  std::vector<int> ages;
  int passes = 0, tracked = 0;
  bool detected = false;
  double ms_detect = 0, ms_pose = 0;
};

// What the publish stage feeds back: the people of a frame, for the frame `lag` later.
struct FollowedPerson {
  cv::Rect2f box;
  multiview::Skeleton2d skeleton;
  int age = 0;
};
struct Followed {
  long index = 0;
  std::vector<FollowedPerson> people;
  std::vector<cv::Rect2f> rejected;  // boxes whose skeletons lost the person
  bool detected = false;             // the frame's boxes were the detector's
};

double wall_seconds() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

struct Source : Process {
  Out<FrameToken> out{this, "out"};
  CameraGraphOptions o;
  std::unique_ptr<vision::FrameReader> reader;
  explicit Source(const CameraGraphOptions& opt) : o(opt), reader(std::make_unique<vision::FrameReader>(opt.images)) {}
  std::string kind() const override { return "frame_source"; }
  Task run() override {
    long f = 0;
    // A folder's file names number its frames when they all carry distinct numbers, so that
    // cameras recorded as 00_03_00004500.jpg, ... agree on frame 4500 and its stamp.
    const std::optional<std::vector<long>> numbers = o.loops == 1 ? vision::frame_numbers(reader->files()) : std::nullopt;
    for (int loop = 0; loop < o.loops; ++loop) {
      if (loop > 0) reader = std::make_unique<vision::FrameReader>(o.images);
      for (std::size_t i = 0;; ++i) {
        if (o.max_frames > 0 && f >= o.max_frames) co_return;
        FrameToken t;
        t.image = reader->next();
        if (t.image.empty()) break;
        t.index = f;
        t.frame = numbers && i < numbers->size() ? (*numbers)[i] : f;
        t.stamp = reader->live() ? wall_seconds() : o.stamp_offset + static_cast<double>(t.frame) / o.fps;
        if (o.pose_every > 1) cv::cvtColor(t.image, t.grey, cv::COLOR_BGR2GRAY);
        ++f;
        co_await out.write(std::move(t));
      }
      if (reader->live()) break;
    }
  }
};

double iou(const cv::Rect2f& a, const cv::Rect2f& b) {
  const double inter = (a & b).area(), uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0;
}

struct Boxes : Process {
  In<FrameToken> in{this, "in"};
  In<Followed> followed{this, "followed"};
  Out<BoxedToken> out{this, "out"};
  CameraGraphOptions o;
  dnn::PersonDetector detector;
  explicit Boxes(const CameraGraphOptions& opt) : o(opt), detector(dnn::centernet_path(), opt.node.detector) {}
  std::string kind() const override { return "person_boxes"; }
  Task run() override {
    std::vector<cv::Rect2f> last_detection;
    long last_detection_frame = -1;
    // The grey images of the last `lag` frames: the flow's starting frames.
    std::vector<cv::Mat> greys(static_cast<std::size_t>(o.lag));
    // The boxes of the newest detection the network found too little in (people too small or
    // cut by the frame's edge): not taken in again between detections.
    std::vector<cv::Rect2f> rejected;
    while (auto t = co_await in.read()) {
      BoxedToken b;
      std::optional<Followed> back;
      if (t->index >= o.lag) {
        back = co_await followed.read();
        if (!back || back->index != t->index - o.lag) throw std::logic_error("person_boxes: the followed people are not of frame f - lag");
      }
      if (back && back->detected) rejected = back->rejected;
      const bool due = t->index % o.detect_every == 0 || !back || back->people.empty();
      if (due) {
        const auto t0 = Clock::now();
        last_detection.clear();
        const cv::Rect2f image(0, 0, static_cast<float>(t->image.cols), static_cast<float>(t->image.rows));
        for (const dnn::PersonBox& p : detector.detect(t->image))
          if ((p.box & image).area() > 0) last_detection.push_back(p.box);
        last_detection_frame = t->index;
        for (const cv::Rect2f& d : last_detection) b.people.push_back({d, std::nullopt, 0});
        b.detected = true;
        b.ms_detect = ms_since(t0);
      } else {
        cv::Mat& from_grey = greys[static_cast<std::size_t>(back->index % o.lag)];
        for (FollowedPerson& p : back->people) {
          Subject s{p.box, std::nullopt, 0};
          if (p.age + 1 < o.pose_every && !from_grey.empty()) {
            s.from = std::move(p.skeleton);
            s.age = p.age + 1;
            b.from_grey = from_grey;
          }
          b.people.push_back(std::move(s));
        }
        // People the newest detection found after the followed skeletons' frame, and no
        // followed person covers, are taken in now rather than `lag` frames later, unless the
        // network found too little in the same box on an earlier detection's frame.
        if (last_detection_frame > back->index)
          for (const cv::Rect2f& d : last_detection) {
            bool covered = false;
            for (const FollowedPerson& f : back->people) covered = covered || iou(d, f.box) > 0.3;
            for (const cv::Rect2f& r : rejected) covered = covered || iou(d, r) > 0.3;
            if (!covered) b.people.push_back({d, std::nullopt, 0});
          }
      }
      if (o.pose_every > 1) greys[static_cast<std::size_t>(t->index % o.lag)] = t->grey;
      b.f = std::move(*t);
      co_await out.write(std::move(b));
    }
    // The last `lag` frames' followed people come back after the end; read them so that the
    // publish stage's writes find a reader.
    out.close();
    while (co_await followed.read()) {
    }
  }
};

struct Pose : Process {
  In<BoxedToken> in{this, "in"};
  Out<PosedToken> out{this, "out"};
  dnn::MoveNet net;
  float margin;
  KeypointTrackOptions flow;
  Pose(const CameraGraphOptions& o) : net(dnn::movenet_path(o.node.thunder)), margin(o.node.margin) {
    flow.min_score = o.follow_min_score;
    flow.min_joints = o.follow_min_joints;
    // The first pass sets the network up; done while the graph is built, not on frame 0.
    (void)net.forward(cv::Mat(net.input_side(), net.input_side(), CV_8UC3, cv::Scalar(0, 0, 0)));
  }
  std::string kind() const override { return "pose"; }
  Task run() override {
    while (auto b = co_await in.read()) {
      const auto t0 = Clock::now();
      PosedToken p;
      p.index = b->f.index;
      p.frame = b->f.frame;
      p.stamp = b->f.stamp;
      p.width = b->f.image.cols;
      p.height = b->f.image.rows;
      p.detected = b->detected;
      p.ms_detect = b->ms_detect;
      // The people the flow is to carry, in one flow computation; those it loses go through
      // the network with the rest.
      std::vector<multiview::Skeleton2d> from;
      for (const Subject& s : b->people)
        if (s.from) from.push_back(*s.from);
      const std::vector<std::optional<multiview::Skeleton2d>> carried =
          from.empty() ? std::vector<std::optional<multiview::Skeleton2d>>{} : track_keypoints(b->from_grey, b->f.grey, from, flow);
      std::size_t next_carried = 0;
      for (const Subject& s : b->people) {
        const std::optional<multiview::Skeleton2d>* c = s.from ? &carried[next_carried++] : nullptr;
        if (c && *c) {
          p.people.push_back(**c);
          p.ages.push_back(s.age);
          ++p.tracked;
        } else {
          p.people.push_back(pose_in_box(net, b->f.image, s.box, margin));
          p.ages.push_back(0);
          ++p.passes;
        }
      }
      p.ms_pose = ms_since(t0);
      co_await out.write(std::move(p));
    }
  }
};

struct Publish : Process {
  In<PosedToken> in{this, "in"};
  Out<Followed> followed{this, "followed"};
  CameraGraphOptions o;
  PublishFn publish;
  CameraRunStats* stats;
  Publish(const CameraGraphOptions& opt, PublishFn fn, CameraRunStats* s) : o(opt), publish(std::move(fn)), stats(s) {}
  std::string kind() const override { return "publish"; }
  Task run() override {
    while (auto p = co_await in.read()) {
      CameraFrame f;
      f.frame = p->frame;
      f.stamp = p->stamp;
      f.width = p->width;
      f.height = p->height;
      f.detected = p->detected;
      f.ms_detect = p->ms_detect;
      f.ms_pose = p->ms_pose;
      f.tracked = p->tracked;
      Followed next;
      next.index = p->index;
      next.detected = p->detected;
      // A skeleton that has lost the person (too few sure keypoints) is not published and
      // gives no box: the detector finds the person again.
      for (std::size_t i = 0; i < p->people.size(); ++i) {
        const multiview::Skeleton2d& s = p->people[i];
        const cv::Rect2f box = skeleton_box(s, o.follow_min_score, o.follow_min_joints);
        if (box.area() <= 0) {
          next.rejected.emplace_back(static_cast<float>(s.box.x()), static_cast<float>(s.box.y()), static_cast<float>(s.box.z() - s.box.x()),
                                     static_cast<float>(s.box.w() - s.box.y()));
          continue;
        }
        next.people.push_back({box, s, p->ages[i]});
        f.people.push_back(s);
      }
      ++stats->frames;
      stats->detector_frames += f.detected ? 1 : 0;
      stats->pose_passes += p->passes;
      stats->tracked += p->tracked;
      stats->people += static_cast<long>(f.people.size());
      if (publish) publish(f);
      co_await followed.write(std::move(next));
    }
  }
};

}  // namespace

cv::Rect2f skeleton_box(const multiview::Skeleton2d& s, float min_score, int min_joints) {
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  int n = 0;
  for (const multiview::Keypoint& k : s.joints)
    if (k.confidence >= min_score) {
      x0 = std::min(x0, static_cast<float>(k.pixel.x()));
      y0 = std::min(y0, static_cast<float>(k.pixel.y()));
      x1 = std::max(x1, static_cast<float>(k.pixel.x()));
      y1 = std::max(y1, static_cast<float>(k.pixel.y()));
      ++n;
    }
  if (n < min_joints || x1 <= x0 || y1 <= y0) return {};
  // The keypoints lie inside the body: the head's top and the feet are beyond them. A tenth of
  // the extent on each side gives about the detector's box.
  const float mx = 0.1f * (x1 - x0), my = 0.1f * (y1 - y0);
  return {x0 - mx, y0 - my, x1 - x0 + 2 * mx, y1 - y0 + 2 * my};
}

double keypoint_agreement(const std::vector<CameraFrame>& ref, const std::vector<CameraFrame>& run, double px, float min_score) {
  long total = 0, close = 0;
  for (std::size_t f = 0; f < ref.size() && f < run.size(); ++f)
    for (const multiview::Skeleton2d& p : ref[f].people) {
      const Eigen::Vector2d c = 0.5 * (p.box.head<2>() + p.box.tail<2>());
      const multiview::Skeleton2d* best = nullptr;
      double bd = 1e30;
      for (const multiview::Skeleton2d& q : run[f].people) {
        const double d = (0.5 * (q.box.head<2>() + q.box.tail<2>()) - c).norm();
        if (d < bd) bd = d, best = &q;
      }
      for (std::size_t j = 0; j < p.joints.size(); ++j) {
        const multiview::Keypoint& k = p.joints[j];
        if (k.confidence < min_score) continue;
        ++total;
        if (best && best->joints[j].confidence > 0 && (best->joints[j].pixel - k.pixel).norm() <= px) ++close;
      }
    }
  return total ? static_cast<double>(close) / static_cast<double>(total) : 0;
}

Graph build_camera_graph(const CameraGraphOptions& o, PublishFn publish, CameraRunStats& stats) {
  if (o.detect_every < 1) throw std::invalid_argument("hpe camera: the detector's period must be at least 1 frame");
  if (o.pose_copies < 1 || o.pose_copies > 16) throw std::invalid_argument("hpe camera: the pose stage takes 1 to 16 copies");
  if (o.lag < 1 || o.lag > 16) throw std::invalid_argument("hpe camera: the feedback's lag must be 1 to 16 frames");
  if (o.pose_every < 1 || o.pose_every > 100) throw std::invalid_argument("hpe camera: the pose network's period must be 1 to 100 steps");
  if (!(o.fps > 0)) throw std::invalid_argument("hpe camera: the frame rate must be positive");
  if (o.loops < 1) throw std::invalid_argument("hpe camera: loops must be at least 1");
  // The runtime runs the copies in parallel; OpenCV's own threads inside each pass would only
  // compete with them.
  cv::setNumThreads(1);
  GraphBuilder b("hpe_camera");
  auto& source = b.add<Source>("source", o);
  auto& boxes = b.add<Boxes>("person_boxes", o);
  auto pose = replicate<Pose>(b, "pose", static_cast<std::size_t>(o.pose_copies), o.depth, o);
  auto& sink = b.add<Publish>("publish", o, std::move(publish), &stats);
  b.connect(source.out, boxes.in, o.depth);
  b.connect(boxes.out, pose.in, o.depth);
  b.connect(pose.out, sink.in, o.depth);
  // The feedback holds the `lag` frames in flight, and the ones the end leaves behind.
  b.connect(sink.followed, boxes.followed, static_cast<std::size_t>(o.lag) + 1);
  return std::move(b).build();
}

}  // namespace mcpl::hpe

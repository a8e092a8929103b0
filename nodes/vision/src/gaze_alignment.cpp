// Gaze point alignment (mcpl/vision/gaze_alignment.hpp).
#include "mcpl/vision/gaze_alignment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/flann.hpp>
#include <opencv2/imgproc.hpp>

namespace mcpl::vision {

namespace {

cv::Mat grey_of(const cv::Mat& m) {
  if (m.empty()) throw std::invalid_argument("gaze alignment: an empty frame");
  if (m.channels() == 1) return m;
  cv::Mat g;
  cv::cvtColor(m, g, m.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return g;
}

// Matches a -> b with Lowe's ratio test: the indices of the kept pairs.
std::vector<cv::DMatch> ratio_matches(cv::DescriptorMatcher& m, const cv::Mat& a, const cv::Mat& b, double ratio) {
  std::vector<cv::DMatch> kept;
  if (a.rows < 2 || b.rows < 2) return kept;
  std::vector<std::vector<cv::DMatch>> knn;
  m.knnMatch(a, b, knn, 2);
  for (const auto& k : knn)
    if (k.size() == 2 && k[0].distance < ratio * k[1].distance) kept.push_back(k[0]);
  return kept;
}

// Why a homography cannot be trusted, or "" when it can.
std::string degenerate(const cv::Matx33d& h, double max_scale) {
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(h.val[i])) return "a homography that is not finite";
  if (std::abs(h(2, 2)) < 1e-12) return "a homography at infinity";
  const cv::Matx33d n = h * (1.0 / h(2, 2));
  const double det = n(0, 0) * n(1, 1) - n(0, 1) * n(1, 0);
  if (!(det > 0)) return "a homography that folds the image";
  const double scale = std::sqrt(det);
  if (scale > max_scale || scale < 1 / max_scale) return "a homography scaling by " + std::to_string(scale).substr(0, 5);
  if (std::abs(n(2, 0)) > 0.005 || std::abs(n(2, 1)) > 0.005) return "a homography with a strong perspective";
  return "";
}

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

struct Pairing {
  std::optional<cv::Matx33d> h;
  int matches = 0, inliers = 0;
  std::string why;
  double ms_match = 0, ms_homography = 0;
};

Pairing pair_up(cv::DescriptorMatcher& matcher, const std::vector<cv::KeyPoint>& ka, const cv::Mat& da, const std::vector<cv::KeyPoint>& kb,
                const cv::Mat& db, const AlignmentOptions& o) {
  Pairing p;
  cv::theRNG().state = 0x6d63706c;  // FLANN's and RANSAC's draws: the same pair gives the same answer
  const auto t0 = Clock::now();
  const std::vector<cv::DMatch> m = ratio_matches(matcher, da, db, o.ratio);
  p.ms_match = ms_since(t0);
  const auto t1 = Clock::now();
  struct Stamp {
    Pairing& p;
    Clock::time_point t;
    ~Stamp() { p.ms_homography = ms_since(t); }
  } stamp{p, t1};
  p.matches = static_cast<int>(m.size());
  if (p.matches < std::max(4, o.min_inliers)) {
    p.why = std::to_string(p.matches) + " matches (of " + std::to_string(ka.size()) + " and " + std::to_string(kb.size()) + " keypoints)";
    return p;
  }
  std::vector<cv::Point2f> a, b;
  for (const cv::DMatch& d : m) {
    a.push_back(ka[static_cast<std::size_t>(d.queryIdx)].pt);
    b.push_back(kb[static_cast<std::size_t>(d.trainIdx)].pt);
  }
  // RANSAC, then least squares on the inliers,
  // twice, each time taking the matches within the threshold of the refined model: the sampled
  // model is one of many near the best, the refit is the best for its inlier set.
  std::vector<unsigned char> inl;
  cv::Mat h = cv::findHomography(a, b, cv::RANSAC, o.ransac_px, inl, 2000, 0.999);
  for (int round = 0; round < 2 && !h.empty(); ++round) {
    std::vector<cv::Point2f> ia, ib;
    std::vector<cv::Point2f> moved;
    cv::perspectiveTransform(a, moved, h);
    inl.assign(a.size(), 0);
    for (std::size_t i = 0; i < a.size(); ++i)
      if (cv::norm(moved[i] - b[i]) <= o.ransac_px) {
        ia.push_back(a[i]);
        ib.push_back(b[i]);
        inl[i] = 1;
      }
    if (ia.size() < 4) break;
    const cv::Mat refit = cv::findHomography(ia, ib, 0);
    if (refit.empty()) break;
    h = refit;
  }
  p.inliers = static_cast<int>(std::count(inl.begin(), inl.end(), 1));
  if (h.empty()) {
    p.why = "no homography from " + std::to_string(p.matches) + " matches";
    return p;
  }
  if (p.inliers < o.min_inliers) {
    p.why = std::to_string(p.inliers) + " RANSAC inliers of " + std::to_string(p.matches) + " matches";
    return p;
  }
  const cv::Matx33d hm(h);
  p.why = degenerate(hm, o.max_scale);
  if (p.why.empty()) p.h = hm;
  return p;
}

}  // namespace

GazeAligner::GazeAligner(AlignmentOptions o)
    : options_(o), sift_(cv::SIFT::create()), matcher_(cv::makePtr<cv::flann::LinearIndexParams>()), radius_(std::clamp(150.0, 1.0 * o.min_radius, 1.0 * o.max_radius)) {
  if (o.window < 1) throw std::invalid_argument("gaze alignment: the window must hold at least 1 frame");
  if (o.keypoints < 4) throw std::invalid_argument("gaze alignment: at least 4 keypoints are needed for a homography");
  if (!(o.detect_scale > 0.05 && o.detect_scale <= 1))
    throw std::invalid_argument("gaze alignment: the detection scale must lie in (0.05, 1], not " + std::to_string(o.detect_scale));
}

void GazeAligner::warm_up(cv::Size size) {
  cv::Mat noise(size, CV_8U);
  cv::RNG rng(1);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(noise, noise, cv::Size(5, 5), 0);
  std::vector<cv::KeyPoint> keys;
  cv::Mat desc;
  detect(noise, cv::Point2d(size.width / 2.0, size.height / 2.0), radius_, keys, desc);
  if (desc.rows >= 2) (void)ratio_matches(matcher_, desc, desc, options_.ratio);
}

void GazeAligner::detect(const cv::Mat& grey, const cv::Point2d& centre, double radius, std::vector<cv::KeyPoint>& keys, cv::Mat& desc) {
  const int r = static_cast<int>(std::lround(radius));
  const cv::Rect all(0, 0, grey.cols, grey.rows);
  const cv::Rect roi = cv::Rect(static_cast<int>(std::lround(centre.x)) - r, static_cast<int>(std::lround(centre.y)) - r, 2 * r + 1, 2 * r + 1) & all;
  keys.clear();
  desc.release();
  if (roi.area() < 16) return;
  const double s = options_.detect_scale;
  cv::Mat patch = grey(roi);
  if (s < 1) cv::resize(grey(roi), patch, cv::Size(), s, s, cv::INTER_AREA);
  // The disc in the patch's pixels: a patch pixel i covers the frame's pixels [i / s, (i + 1) / s).
  const auto to_patch = [s](double v) { return (v + 0.5) * s - 0.5; };
  cv::Mat mask(patch.size(), CV_8U, cv::Scalar(0));
  cv::circle(mask, cv::Point(static_cast<int>(std::lround(to_patch(centre.x - roi.x))), static_cast<int>(std::lround(to_patch(centre.y - roi.y)))),
             static_cast<int>(std::lround(r * s)), cv::Scalar(255), cv::FILLED);
  sift_->detectAndCompute(patch, mask, keys, desc);
  const float inv = static_cast<float>(1 / s);
  for (cv::KeyPoint& k : keys) {
    k.pt = (k.pt + cv::Point2f(0.5f, 0.5f)) * inv - cv::Point2f(0.5f, 0.5f) + cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
    k.size *= inv;
  }
}

AlignmentStep GazeAligner::push(const cv::Mat& frame, const std::optional<cv::Point2d>& fixation) {
  const cv::Mat grey = grey_of(frame);
  if (have_prev_ && grey.size() != size_)
    throw std::invalid_argument("gaze alignment: the frame is " + std::to_string(grey.cols) + " x " + std::to_string(grey.rows) + ", the previous one " +
                                std::to_string(size_.width) + " x " + std::to_string(size_.height));
  size_ = grey.size();
  AlignmentStep s;
  s.radius = radius_;
  // The keypoints to match are taken where the previous frame's were (the same disc sees the same
  // scene); the first frame's around the fixation.
  const cv::Point2d centre = have_prev_ ? prev_centre_ : (fixation ? *fixation : cv::Point2d(grey.cols / 2.0, grey.rows / 2.0));
  std::vector<cv::KeyPoint> keys;
  cv::Mat desc;
  auto t0 = Clock::now();
  detect(grey, centre, radius_, keys, desc);
  s.ms_sift = ms_since(t0);
  s.keypoints = static_cast<int>(keys.size());
  if (!have_prev_) {
    s.why = "no previous frame";
  } else if (!held_.empty()) {
    const Pairing p = pair_up(matcher_, prev_keys_, prev_desc_, keys, desc, options_);
    s.matches = p.matches;
    s.inliers = p.inliers;
    s.ms_match = p.ms_match;
    s.ms_homography = p.ms_homography;
    if (p.h) {
      s.homography = p.h;
      t0 = Clock::now();
      std::vector<cv::Point2d> from, to;
      for (const Held& h : held_) from.push_back(h.point);
      cv::perspectiveTransform(from, to, cv::Mat(*p.h));
      for (std::size_t i = 0; i < held_.size(); ++i) held_[i].point = to[i];
      s.ms_project = ms_since(t0);
    } else {
      s.restarted = true;
      s.why = p.why;
      held_.clear();
    }
  }
  // Age the window, drop what is older than it, add the current fixation.
  for (Held& h : held_) ++h.age;
  while (!held_.empty() && held_.front().age >= options_.window) held_.pop_front();
  if (fixation) held_.push_back({*fixation, 0});
  for (const Held& h : held_) s.points.push_back(h.point);
  // The next frame's disc: around the median of the aligned points, sized for the keypoints wanted.
  if (!s.points.empty()) {
    std::vector<double> xs, ys;
    for (const cv::Point2d& q : s.points) {
      xs.push_back(q.x);
      ys.push_back(q.y);
    }
    std::nth_element(xs.begin(), xs.begin() + static_cast<long>(xs.size() / 2), xs.end());
    std::nth_element(ys.begin(), ys.begin() + static_cast<long>(ys.size() / 2), ys.end());
    centre_ = cv::Point2d(std::clamp(xs[xs.size() / 2], 0.0, grey.cols - 1.0), std::clamp(ys[ys.size() / 2], 0.0, grey.rows - 1.0));
  }
  const double want = options_.keypoints, got = std::max(1, s.keypoints);
  const double used_radius = radius_;
  radius_ = std::clamp(radius_ * std::sqrt(want / got), 1.0 * options_.min_radius, 1.0 * options_.max_radius);
  // The next frame matches against these keypoints, unless the gaze has moved away from their
  // disc (exploration, a saccade): then the disc follows it, at the cost of a second detection.
  prev_centre_ = centre;
  if (centre_ && cv::norm(*centre_ - centre) > used_radius / 2) {
    t0 = Clock::now();
    detect(grey, *centre_, radius_, keys, desc);
    s.ms_sift += ms_since(t0);
    prev_centre_ = *centre_;
  }
  prev_keys_ = std::move(keys);
  prev_desc_ = desc;
  have_prev_ = true;
  return s;
}

std::optional<cv::Matx33d> find_homography(const cv::Mat& from, const cv::Mat& to, const AlignmentOptions& o, int* inliers) {
  cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
  std::vector<cv::KeyPoint> ka, kb;
  cv::Mat da, db;
  sift->detectAndCompute(grey_of(from), cv::noArray(), ka, da);
  sift->detectAndCompute(grey_of(to), cv::noArray(), kb, db);
  cv::FlannBasedMatcher matcher;
  AlignmentOptions loose = o;
  loose.max_scale = std::max(o.max_scale, 8.0);  // real pairs may differ by more than a head's motion
  const Pairing p = pair_up(matcher, ka, da, kb, db, loose);
  if (inliers) *inliers = p.inliers;
  return p.h;
}

}  // namespace mcpl::vision

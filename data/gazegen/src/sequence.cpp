// The egocentric sequence generator (mcpl/gazegen/sequence.hpp).
#include "mcpl/gazegen/sequence.hpp"

#include <cmath>
#include <fstream>
#include <random>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace mcpl::gazegen {

namespace fs = std::filesystem;

namespace {

enum class Mask { ellipse, rect, not_white };

// Where each class's photograph is and which part of it is the object.
struct ClassSource {
  const char* name;
  const char* file;
  double x0, y0, x1, y1;  // the object's part of the photograph, relative
  Mask mask;
};
const ClassSource kClasses[] = {
    {"apple", "apple.jpg", 0.06, 0.02, 0.94, 0.98, Mask::ellipse},
    {"orange", "orange.jpg", 0.08, 0.06, 0.92, 0.94, Mask::ellipse},
    {"box", "box.png", 0.0, 0.0, 1.0, 1.0, Mask::rect},
    {"butterfly", "butterfly.jpg", 0.08, 0.12, 0.92, 0.88, Mask::ellipse},
    {"fish", "HappyFish.jpg", 0.0, 0.0, 1.0, 1.0, Mask::not_white},
    {"squirrel", "squirrel_cls.jpg", 0.25, 0.12, 0.88, 0.98, Mask::ellipse},
};
// Scenes: photographs without any of the classes in them.
const char* const kScenes[] = {"leuvenA.jpg", "building.jpg", "home.jpg", "aero1.jpg", "stuff.jpg", "graf1.png"};

cv::Mat read_media(const fs::path& dir, const std::string& file) {
  const fs::path p = dir / file;
  if (!fs::exists(p)) throw std::runtime_error(p.string() + ": no such file (the gaze sequences use Debian's opencv-doc: apt-get install opencv-doc)");
  cv::Mat m = cv::imread(p.string(), cv::IMREAD_COLOR);
  if (m.empty()) throw std::runtime_error(p.string() + ": not a readable image");
  return m;
}

struct Sprite {
  cv::Mat bgr, alpha;  // alpha: CV_32F in [0, 1]
  int cls = 0;
};

Sprite make_sprite(const fs::path& media, int cls, int long_side) {
  const ClassSource& c = kClasses[cls];
  const cv::Mat photo = read_media(media, c.file);
  const cv::Rect part(static_cast<int>(c.x0 * photo.cols), static_cast<int>(c.y0 * photo.rows), static_cast<int>((c.x1 - c.x0) * photo.cols),
                      static_cast<int>((c.y1 - c.y0) * photo.rows));
  cv::Mat obj = photo(part & cv::Rect(0, 0, photo.cols, photo.rows)).clone();
  const double k = static_cast<double>(long_side) / std::max(obj.cols, obj.rows);
  cv::resize(obj, obj, cv::Size(std::max(8, static_cast<int>(obj.cols * k)), std::max(8, static_cast<int>(obj.rows * k))), 0, 0, cv::INTER_AREA);
  cv::Mat a(obj.size(), CV_8U, cv::Scalar(0));
  if (c.mask == Mask::rect) a.setTo(255);
  if (c.mask == Mask::ellipse) cv::ellipse(a, cv::Point(a.cols / 2, a.rows / 2), cv::Size(a.cols / 2 - 1, a.rows / 2 - 1), 0, 0, 360, cv::Scalar(255), cv::FILLED);
  if (c.mask == Mask::not_white) {
    cv::Mat grey;
    cv::cvtColor(obj, grey, cv::COLOR_BGR2GRAY);
    cv::threshold(grey, a, 235, 255, cv::THRESH_BINARY_INV);
  }
  Sprite s;
  s.bgr = obj;
  cv::GaussianBlur(a, a, cv::Size(5, 5), 0);  // a soft edge, as a real object's against its background
  a.convertTo(s.alpha, CV_32F, 1.0 / 255);
  s.cls = cls;
  return s;
}

void paste(cv::Mat& world, const Sprite& s, cv::Point at) {
  for (int y = 0; y < s.bgr.rows; ++y)
    for (int x = 0; x < s.bgr.cols; ++x) {
      const int wx = at.x + x, wy = at.y + y;
      if (wx < 0 || wy < 0 || wx >= world.cols || wy >= world.rows) continue;
      const float a = s.alpha.at<float>(y, x);
      cv::Vec3b& d = world.at<cv::Vec3b>(wy, wx);
      const cv::Vec3b& o = s.bgr.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k) d[k] = cv::saturate_cast<uchar>(a * o[k] + (1 - a) * d[k]);
    }
}

cv::Point2d apply(const cv::Matx33d& h, const cv::Point2d& p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1);
  return {q[0] / q[2], q[1] / q[2]};
}

void check(const SequenceOptions& o) {
  const auto bad = [](const std::string& what) { throw std::invalid_argument("gaze sequence: " + what); };
  if (o.frames < 1) bad("--frames must be at least 1");
  if (o.width < 320 || o.height < 240) bad("the frame must be at least 320 x 240");
  if (o.fps < 1) bad("--fps must be at least 1");
  if (o.distractors < 0 || o.distractors > 8) bad("--distractors must be 0 to 8");
  if (o.exploration_frames < 0) bad("--exploration-frames cannot be negative");
  if (!(o.micro_saccade_px >= 0) || !(o.saccade_rate >= 0 && o.saccade_rate <= 1) || !(o.missing_rate >= 0 && o.missing_rate <= 1))
    bad("the noise rates must lie in [0, 1] and the jitter must not be negative");
}

}  // namespace

const std::vector<std::string>& sequence_classes() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const ClassSource& c : kClasses) v.push_back(c.name);
    return v;
  }();
  return names;
}

SequenceSummary write_sequence(const fs::path& out, const SequenceOptions& o, const std::function<void(int, int)>& progress) {
  check(o);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(0, 1);
  const int n_classes = static_cast<int>(std::size(kClasses));
  // The world: a scene photograph twice the frame's size, the objects placed around the target.
  SequenceSummary sum;
  sum.scene = kScenes[rng() % std::size(kScenes)];
  cv::Mat world;
  cv::resize(read_media(o.media, sum.scene), world, cv::Size(2 * o.width, 2 * o.height), 0, 0, cv::INTER_CUBIC);
  const cv::Point2d centre(world.cols / 2.0, world.rows / 2.0);
  std::vector<int> order(static_cast<std::size_t>(n_classes));
  for (int i = 0; i < n_classes; ++i) order[static_cast<std::size_t>(i)] = i;
  std::shuffle(order.begin(), order.end(), rng);
  const int placed = std::min(n_classes, 1 + o.distractors);
  std::vector<cv::Rect> boxes;
  std::vector<Sprite> sprites;
  for (int i = 0; i < placed; ++i) {
    Sprite s = make_sprite(o.media, order[static_cast<std::size_t>(i)], 110 + static_cast<int>(rng() % 100));
    cv::Rect r;
    for (int attempt = 0; attempt < 200; ++attempt) {
      // The target near the world's centre, the distractors around it within the camera's view.
      const double rx = i == 0 ? 40 : 0.30 * o.width, ry = i == 0 ? 30 : 0.28 * o.height;
      const int x = static_cast<int>(centre.x + (2 * u(rng) - 1) * rx) - s.bgr.cols / 2;
      const int y = static_cast<int>(centre.y + (2 * u(rng) - 1) * ry) - s.bgr.rows / 2;
      r = cv::Rect(x, y, s.bgr.cols, s.bgr.rows);
      bool overlaps = false;
      for (const cv::Rect& b : boxes) overlaps = overlaps || (r & cv::Rect(b.x - 20, b.y - 20, b.width + 40, b.height + 40)).area() > 0;
      if (!overlaps) break;
    }
    paste(world, s, r.tl());
    boxes.push_back(r);
    sprites.push_back(std::move(s));
  }
  sum.target_class = kClasses[sprites[0].cls].name;
  // The gaze target: a point of the target's central half, fixed for the sequence.
  const cv::Point2d target(boxes[0].x + boxes[0].width * (0.35 + 0.3 * u(rng)), boxes[0].y + boxes[0].height * (0.35 + 0.3 * u(rng)));
  // The head: slow pan, roll and zoom as sums of sines with random phases.
  const double ph[6] = {6.28 * u(rng), 6.28 * u(rng), 6.28 * u(rng), 6.28 * u(rng), 6.28 * u(rng), 6.28 * u(rng)};
  const auto camera = [&](int t) {
    const double s = static_cast<double>(t) / o.fps;  // seconds
    const cv::Point2d c = target + cv::Point2d(90 * std::sin(0.9 * s + ph[0]) + 25 * std::sin(3.1 * s + ph[1]), 60 * std::sin(0.7 * s + ph[2]) + 20 * std::sin(2.7 * s + ph[3]));
    const double roll = 0.035 * std::sin(0.8 * s + ph[4]), zoom = 1.0 + 0.08 * std::sin(0.5 * s + ph[5]);
    const double px = 2e-5 * std::sin(0.6 * s + ph[1]), py = 2e-5 * std::sin(0.4 * s + ph[2]);
    const cv::Matx33d to_origin(1, 0, -c.x, 0, 1, -c.y, 0, 0, 1);
    const cv::Matx33d rs(zoom * std::cos(roll), -zoom * std::sin(roll), 0, zoom * std::sin(roll), zoom * std::cos(roll), 0, 0, 0, 1);
    const cv::Matx33d persp(1, 0, 0, 0, 1, 0, px, py, 1);
    const cv::Matx33d to_frame(1, 0, o.width / 2.0, 0, 1, o.height / 2.0, 0, 0, 1);
    return cv::Matx33d(to_frame * persp * rs * to_origin);
  };

  fs::create_directories(out / "frames");
  std::ofstream gaze(out / "gaze.csv"), truth(out / "truth.csv"), classes(out / "classes.txt");
  if (!gaze || !truth || !classes) throw std::runtime_error(out.string() + ": cannot write the sequence's files");
  gaze << "frame,x,y\n";
  truth << "frame,x,y,class,x0,y0,x1,y1\n";
  for (const std::string& c : sequence_classes()) classes << c << "\n";
  nlohmann::json meta = {{"seed", o.seed}, {"frames", o.frames}, {"width", o.width}, {"height", o.height}, {"fps", o.fps}, {"scene", sum.scene},
                         {"target_class", sum.target_class}, {"classes", sequence_classes()}, {"homographies_world_to_frame", nlohmann::json::array()}};
  std::normal_distribution<double> jitter(0, o.micro_saccade_px);
  cv::Point2d explore(0, 0);
  int saccade_left = 0;
  cv::Point2d saccade_to;
  char line[160];
  for (int t = 0; t < o.frames; ++t) {
    const cv::Matx33d h = camera(t);
    cv::Mat frame;
    cv::warpPerspective(world, frame, cv::Mat(h), cv::Size(o.width, o.height), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    char name[32];
    std::snprintf(name, sizeof name, "%06d.jpg", t);
    if (!cv::imwrite((out / "frames" / name).string(), frame, {cv::IMWRITE_JPEG_QUALITY, 92}))
      throw std::runtime_error((out / "frames" / name).string() + ": cannot write the frame");
    // Truth: the target point and the target's box, in this frame.
    const cv::Point2d g = apply(h, target);
    std::vector<cv::Point2d> corners = {boxes[0].tl(), cv::Point2d(boxes[0].br().x, boxes[0].y), boxes[0].br(), cv::Point2d(boxes[0].x, boxes[0].br().y)};
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const cv::Point2d& c : corners) {
      const cv::Point2d q = apply(h, c);
      x0 = std::min(x0, q.x);
      y0 = std::min(y0, q.y);
      x1 = std::max(x1, q.x);
      y1 = std::max(y1, q.y);
    }
    std::snprintf(line, sizeof line, "%d,%.2f,%.2f,%s,%.1f,%.1f,%.1f,%.1f\n", t, g.x, g.y, sum.target_class.c_str(), x0, y0, x1, y1);
    truth << line;
    // The gaze: exploring, glancing at a distractor, or on the target; sometimes no sample.
    cv::Point2d fix;
    if (t < o.exploration_frames) {
      if (t % 3 == 0) explore = cv::Point2d(u(rng) * o.width, u(rng) * o.height);
      fix = explore + cv::Point2d(jitter(rng), jitter(rng));
      ++sum.exploration_frames;
    } else {
      if (saccade_left == 0 && sprites.size() > 1 && u(rng) < o.saccade_rate) {
        const std::size_t d = 1 + rng() % (sprites.size() - 1);
        saccade_to = cv::Point2d(boxes[d].x + boxes[d].width / 2.0, boxes[d].y + boxes[d].height / 2.0);
        saccade_left = 2 + static_cast<int>(rng() % 3);
      }
      if (saccade_left > 0) {
        fix = apply(h, saccade_to) + cv::Point2d(jitter(rng), jitter(rng));
        --saccade_left;
        ++sum.saccade_frames;
      } else {
        fix = g + cv::Point2d(jitter(rng), jitter(rng));
      }
    }
    if (u(rng) >= o.missing_rate) {
      std::snprintf(line, sizeof line, "%d,%.2f,%.2f\n", t, fix.x, fix.y);
      gaze << line;
      ++sum.with_gaze;
    }
    nlohmann::json hj = nlohmann::json::array();
    for (int i = 0; i < 9; ++i) hj.push_back(h.val[i]);
    meta["homographies_world_to_frame"].push_back(hj);
    ++sum.frames;
    if (progress) progress(t + 1, o.frames);
  }
  std::ofstream(out / "sequence.json") << meta.dump(1) << "\n";
  if (!gaze || !truth) throw std::runtime_error(out.string() + ": writing the sequence failed (disk full?)");
  return sum;
}

}  // namespace mcpl::gazegen

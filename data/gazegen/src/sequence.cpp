// The egocentric sequence generator (mcpl/gazegen/sequence.hpp).
#include "mcpl/gazegen/sequence.hpp"

#include <cmath>
#include <fstream>
#include <random>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mcpl/io/image_file.hpp"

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
  return io::read_image(p, cv::IMREAD_COLOR);
}

}  // namespace
// Named, not anonymous: a class outside this file's anonymous namespace holds one (a unity
// build puts several files in one translation unit, where that is an error).
namespace sequence_sprites {
struct Sprite {
  cv::Mat bgr, alpha;  // alpha: CV_32F in [0, 1]
  int cls = 0;
};
}  // namespace sequence_sprites
namespace {
using sequence_sprites::Sprite;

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

struct SequenceRenderer::State {
  SequenceOptions o;
  std::mt19937_64 rng;
  std::uniform_real_distribution<double> u{0, 1};
  std::normal_distribution<double> jitter;
  std::string scene, target_class;
  cv::Mat world;
  std::vector<cv::Rect> boxes;
  std::vector<Sprite> sprites;
  cv::Point2d target;
  double ph[6] = {};
  int t = 0;
  cv::Point2d explore{0, 0}, saccade_to;
  int saccade_left = 0;

  explicit State(const SequenceOptions& opts) : o(opts), rng(opts.seed), jitter(0, opts.micro_saccade_px) {
    const int n_classes = static_cast<int>(std::size(kClasses));
    // The world: a scene photograph twice the frame's size, the objects placed around the target.
    scene = kScenes[rng() % std::size(kScenes)];
    cv::resize(read_media(o.media, scene), world, cv::Size(2 * o.width, 2 * o.height), 0, 0, cv::INTER_CUBIC);
    const cv::Point2d centre(world.cols / 2.0, world.rows / 2.0);
    std::vector<int> order(static_cast<std::size_t>(n_classes));
    for (int i = 0; i < n_classes; ++i) order[static_cast<std::size_t>(i)] = i;
    std::shuffle(order.begin(), order.end(), rng);
    const int placed = std::min(n_classes, 1 + o.distractors);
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
    target_class = kClasses[sprites[0].cls].name;
    // The gaze target: a point of the target's central half, fixed for the sequence.
    target = cv::Point2d(boxes[0].x + boxes[0].width * (0.35 + 0.3 * u(rng)), boxes[0].y + boxes[0].height * (0.35 + 0.3 * u(rng)));
    // The head: slow pan, roll and zoom as sums of sines with random phases.
    for (double& p : ph) p = 6.28 * u(rng);
  }

  cv::Matx33d camera(int frame) const {
    const double s = static_cast<double>(frame) / o.fps;  // seconds
    const cv::Point2d c = target + cv::Point2d(90 * std::sin(0.9 * s + ph[0]) + 25 * std::sin(3.1 * s + ph[1]), 60 * std::sin(0.7 * s + ph[2]) + 20 * std::sin(2.7 * s + ph[3]));
    const double roll = 0.035 * std::sin(0.8 * s + ph[4]), zoom = 1.0 + 0.08 * std::sin(0.5 * s + ph[5]);
    const double px = 2e-5 * std::sin(0.6 * s + ph[1]), py = 2e-5 * std::sin(0.4 * s + ph[2]);
    const cv::Matx33d to_origin(1, 0, -c.x, 0, 1, -c.y, 0, 0, 1);
    const cv::Matx33d rs(zoom * std::cos(roll), -zoom * std::sin(roll), 0, zoom * std::sin(roll), zoom * std::cos(roll), 0, 0, 0, 1);
    const cv::Matx33d persp(1, 0, 0, 0, 1, 0, px, py, 1);
    const cv::Matx33d to_frame(1, 0, o.width / 2.0, 0, 1, o.height / 2.0, 0, 0, 1);
    return cv::Matx33d(to_frame * persp * rs * to_origin);
  }
};

SequenceRenderer::SequenceRenderer(const SequenceOptions& o) {
  check(o);
  s_ = std::make_unique<State>(o);
}
SequenceRenderer::~SequenceRenderer() = default;
const std::string& SequenceRenderer::scene() const { return s_->scene; }
const std::string& SequenceRenderer::target_class() const { return s_->target_class; }

bool SequenceRenderer::next(GeneratedFrame& f) {
  State& s = *s_;
  if (s.t >= s.o.frames) return false;
  const int t = s.t++;
  f.index = t;
  f.world_to_frame = s.camera(t);
  const cv::Matx33d& h = f.world_to_frame;
  cv::warpPerspective(s.world, f.image, cv::Mat(h), cv::Size(s.o.width, s.o.height), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  // Truth: the target point and every object's box, in this frame.
  f.target = apply(h, s.target);
  f.objects.clear();
  for (std::size_t i = 0; i < s.boxes.size(); ++i) {
    const cv::Rect& b = s.boxes[i];
    const cv::Point2d corners[4] = {b.tl(), cv::Point2d(b.br().x, b.y), b.br(), cv::Point2d(b.x, b.br().y)};
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const cv::Point2d& c : corners) {
      const cv::Point2d q = apply(h, c);
      x0 = std::min(x0, q.x);
      y0 = std::min(y0, q.y);
      x1 = std::max(x1, q.x);
      y1 = std::max(y1, q.y);
    }
    f.objects.push_back({s.sprites[i].cls, cv::Rect2d(x0, y0, x1 - x0, y1 - y0), i == 0});
  }
  // The gaze: exploring, glancing at a distractor, or on the target; sometimes no sample.
  cv::Point2d fix;
  f.exploring = f.saccade = false;
  if (t < s.o.exploration_frames) {
    if (t % 3 == 0) s.explore = cv::Point2d(s.u(s.rng) * s.o.width, s.u(s.rng) * s.o.height);
    fix = s.explore + cv::Point2d(s.jitter(s.rng), s.jitter(s.rng));
    f.exploring = true;
  } else {
    if (s.saccade_left == 0 && s.sprites.size() > 1 && s.u(s.rng) < s.o.saccade_rate) {
      const std::size_t d = 1 + s.rng() % (s.sprites.size() - 1);
      s.saccade_to = cv::Point2d(s.boxes[d].x + s.boxes[d].width / 2.0, s.boxes[d].y + s.boxes[d].height / 2.0);
      s.saccade_left = 2 + static_cast<int>(s.rng() % 3);
    }
    if (s.saccade_left > 0) {
      fix = apply(h, s.saccade_to) + cv::Point2d(s.jitter(s.rng), s.jitter(s.rng));
      --s.saccade_left;
      f.saccade = true;
    } else {
      fix = f.target + cv::Point2d(s.jitter(s.rng), s.jitter(s.rng));
    }
  }
  f.gaze.reset();
  if (s.u(s.rng) >= s.o.missing_rate) f.gaze = fix;
  return true;
}

SequenceSummary write_sequence(const fs::path& out, const SequenceOptions& o, const std::function<void(int, int)>& progress) {
  SequenceRenderer r(o);
  SequenceSummary sum;
  sum.scene = r.scene();
  sum.target_class = r.target_class();
  fs::create_directories(out / "frames");
  std::ofstream gaze(out / "gaze.csv"), truth(out / "truth.csv"), objects(out / "objects.csv"), classes(out / "classes.txt");
  if (!gaze || !truth || !objects || !classes) throw std::runtime_error(out.string() + ": cannot write the sequence's files");
  gaze << "frame,x,y\n";
  truth << "frame,x,y,class,x0,y0,x1,y1\n";
  objects << "frame,class,x0,y0,x1,y1,target\n";
  for (const std::string& c : sequence_classes()) classes << c << "\n";
  nlohmann::json meta = {{"seed", o.seed}, {"frames", o.frames}, {"width", o.width}, {"height", o.height}, {"fps", o.fps}, {"scene", sum.scene},
                         {"target_class", sum.target_class}, {"classes", sequence_classes()}, {"homographies_world_to_frame", nlohmann::json::array()}};
  char line[160];
  GeneratedFrame f;
  while (r.next(f)) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.jpg", f.index);
    if (!cv::imwrite((out / "frames" / name).string(), f.image, {cv::IMWRITE_JPEG_QUALITY, 92}))
      throw std::runtime_error((out / "frames" / name).string() + ": cannot write the frame");
    const cv::Rect2d& tb = f.objects.front().box;
    std::snprintf(line, sizeof line, "%d,%.2f,%.2f,%s,%.1f,%.1f,%.1f,%.1f\n", f.index, f.target.x, f.target.y, sum.target_class.c_str(), tb.x, tb.y, tb.x + tb.width,
                  tb.y + tb.height);
    truth << line;
    for (const PlacedObject& ob : f.objects) {
      std::snprintf(line, sizeof line, "%d,%s,%.1f,%.1f,%.1f,%.1f,%d\n", f.index, kClasses[ob.cls].name, ob.box.x, ob.box.y, ob.box.x + ob.box.width,
                    ob.box.y + ob.box.height, ob.target ? 1 : 0);
      objects << line;
    }
    sum.exploration_frames += f.exploring ? 1 : 0;
    sum.saccade_frames += f.saccade ? 1 : 0;
    if (f.gaze) {
      std::snprintf(line, sizeof line, "%d,%.2f,%.2f\n", f.index, f.gaze->x, f.gaze->y);
      gaze << line;
      ++sum.with_gaze;
    }
    nlohmann::json hj = nlohmann::json::array();
    for (int i = 0; i < 9; ++i) hj.push_back(f.world_to_frame.val[i]);
    meta["homographies_world_to_frame"].push_back(hj);
    ++sum.frames;
    if (progress) progress(f.index + 1, o.frames);
  }
  std::ofstream(out / "sequence.json") << meta.dump(1) << "\n";
  if (!gaze || !truth || !objects) throw std::runtime_error(out.string() + ": writing the sequence failed (disk full?)");
  return sum;
}

}  // namespace mcpl::gazegen

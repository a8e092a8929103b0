// mcpl hpe: the multi-camera human pose pipeline (the third seed paper; docs/hpe.md).
//   hpe geometry     the triangulation against known 3D people seen through real cameras
//   hpe triangulate  the master alone on recorded 2D detections
//   hpe detect       the camera nodes' work offline: images of each camera -> detection files
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "mcpl/commands.hpp"
#include "mcpl/hpe/camera_node.hpp"
#include "mcpl/hpe/detections.hpp"
#include "mcpl/hpe/geometry.hpp"
#include "mcpl/hpe/master.hpp"
#include "mcpl/multiview/calibration.hpp"
#include "mcpl/hpe_args.hpp"
#include "mcpl/io/image_file.hpp"
#include "mcpl/output.hpp"
#include "mcpl/vision/frame_reader.hpp"

namespace mcpl::cli {

std::vector<multiview::Camera> CalibrationArgs::read() const {
    multiview::CalibrationOptions o;
    o.type = type;
    o.mm_per_unit = mm_per_unit;
    std::vector<multiview::Camera> all = multiview::read_calibration(file, o);
    if (cameras.empty()) return all;
    std::vector<multiview::Camera> chosen;
    std::stringstream ss(cameras);
    std::string name;
    while (std::getline(ss, name, ','))
      if (!name.empty()) {
        const multiview::Camera* c = multiview::find_camera(all, name);
        if (!c) throw std::invalid_argument("--cameras: '" + name + "' is not in " + file);
        chosen.push_back(*c);
      }
    return chosen;
}

void add_calibration_args(CLI::App* a, CalibrationArgs& c, bool required) {
  a->add_option("--calibration", c.file, "Calibration JSON: CMU Panoptic ({\"cameras\": [...]}) or the seed's ({name: {intrinsic, extrinsic, distortion}})")
      ->required(required);
  a->add_option("--camera-type", c.type, "Panoptic cameras of this type only (hd, vga, kinect; '' for all)")->capture_default_str();
  a->add_option("--mm-per-unit", c.mm_per_unit, "Millimetres per unit of the file's translations (default: 10 for Panoptic, 1000 for the seed's)")
      ->check(CLI::PositiveNumber);
  a->add_option("--cameras", c.cameras, "Use these cameras only, comma separated (default: all of the type)");
}


void add_camera_node_args(CLI::App* a, hpe::CameraNodeOptions& o) {
  a->add_flag("--thunder", o.thunder, "MoveNet thunder (256 x 256) instead of lightning");
  a->add_option("--detector", o.detector.kind, "The person detector: centernet (the network), or hog (OpenCV's, needs no file)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, dnn::PersonDetectorKind>{{"centernet", dnn::PersonDetectorKind::centernet},
                                                                                          {"hog", dnn::PersonDetectorKind::hog}}));
  a->add_option("--min-score", o.detector.min_score, "The detector's least person score")->check(CLI::Range(0.0, 1.0))->capture_default_str();
}

namespace {

namespace fs = std::filesystem;

struct GeometryCli {
  CalibrationArgs calib;
  std::vector<std::string> truth;
  hpe::GeometryOptions o;
  bool outlier = false;
  std::string json;
};

int run_geometry(const GeometryCli& c) {
  const std::vector<multiview::Camera> cams = c.calib.read();
  std::vector<std::vector<hpe::TruePerson>> frames;
  for (const std::string& t : c.truth) {
    const fs::path p(t);
    std::vector<fs::path> files;
    if (fs::is_directory(p)) {
      for (const auto& e : fs::directory_iterator(p))
        if (e.path().extension() == ".json") files.push_back(e.path());
      std::sort(files.begin(), files.end());
      if (files.empty()) throw std::invalid_argument(t + ": no body3DScene .json file");
    } else {
      files.push_back(p);
    }
    for (const auto& f : files) frames.push_back(hpe::read_panoptic_bodies(f));
  }
  hpe::GeometryOptions o = c.o;
  o.synthetic.outlier_camera = c.outlier ? 0 : -1;
  const auto rows = hpe::evaluate_geometry(cams, frames, o);
  std::cout << hpe::geometry_text(rows, o);
  if (!c.json.empty()) {
    write_file(c.json, hpe::geometry_json(rows, o));
    std::cout << "wrote " << c.json << "\n";
  }
  return kOk;
}

struct TriangulateCli {
  CalibrationArgs calib;
  std::string detections, out;
  hpe::MasterOptions o;
  bool leave_one_out = false;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

int run_triangulate(const TriangulateCli& c) {
  const std::vector<multiview::Camera> cams = c.calib.read();
  const hpe::DetectionSet set = hpe::read_detections(c.detections, cams);
  hpe::Master master(cams, c.o);
  std::ostringstream lines;
  std::vector<double> loo;
  for (const auto& [frame, views] : set.frames) {
    const hpe::FrameSet f = master.step(frame, views);
    lines << hpe::frame_set_json(f, cams) << "\n";
    if (c.leave_one_out)
      for (const auto& person : f.reconstruction.people) {
        const std::vector<double> e = multiview::leave_one_out_px(cams, f.views, person, c.o.reconstruction.triangulation);
        loo.insert(loo.end(), e.begin(), e.end());
      }
  }
  write_file(c.out, lines.str());
  if (c.leave_one_out)
    std::cout << "leave-one-camera-out reprojection error over " << loo.size() << " joint views (joints seen by 3+ cameras): median " << percentile(loo, 0.5)
              << " px, 90th percentile " << percentile(loo, 0.9) << " px\n";
  const hpe::MasterStats s = master.stats();
  std::cout << "mcpl hpe triangulate: " << set.files << " detection files, " << s.frame_sets << " frame sets, " << s.people << " people triangulated; "
            << s.stale << " views stale (older than " << c.o.window_s << " s), " << s.backwards << " going back in time, " << s.unmatched
            << " skeletons no other camera agreed with, " << s.duplicates << " people dropped as another's double, " << set.keypoints_dropped << " keypoints dropped (not finite or outside the image); wrote " << c.out
            << "\n";
  return kOk;
}

struct DetectCli {
  CalibrationArgs calib;
  std::string images, out;
  hpe::CameraNodeOptions o;
  double fps = 29.97;
  bool quiet = false;
};

using vision::frame_number;

int run_detect(const DetectCli& c) {
  const std::vector<multiview::Camera> cams = c.calib.read();
  if (!fs::is_directory(c.images)) throw std::invalid_argument(c.images + ": not a folder (one subfolder of images per camera, named as in the calibration)");
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(c.images))
    if (e.is_directory()) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  if (dirs.empty()) throw std::invalid_argument(c.images + ": no camera subfolder");
  for (const auto& d : dirs)
    if (!multiview::find_camera(cams, d.filename().string()))
      throw std::invalid_argument(d.string() + ": camera '" + d.filename().string() + "' is not in " + c.calib.file);
  hpe::CameraNode node(c.o);
  fs::create_directories(c.out);
  std::size_t files = 0, people = 0;
  for (const auto& d : dirs) {
    std::vector<fs::path> images;
    for (const auto& e : fs::directory_iterator(d))
      if (e.is_regular_file()) images.push_back(e.path());
    std::sort(images.begin(), images.end());
    std::map<long, fs::path> by_frame;  // two images of one frame would write one file twice
    for (std::size_t i = 0; i < images.size(); ++i) {
      const long frame = frame_number(images[i]).value_or(static_cast<long>(i));
      const auto [it, fresh] = by_frame.emplace(frame, images[i]);
      if (!fresh) throw std::invalid_argument(images[i].string() + ": frame " + std::to_string(frame) + " again (also " + it->second.string() + ")");
    }
    for (std::size_t i = 0; i < images.size(); ++i) {
      const cv::Mat img = io::read_image(images[i], cv::IMREAD_COLOR);
      const multiview::Camera& cam = *multiview::find_camera(cams, d.filename().string());
      if (cam.width > 0 && (img.cols != cam.width || img.rows != cam.height))
        throw std::invalid_argument(images[i].string() + ": " + std::to_string(img.cols) + " x " + std::to_string(img.rows) + ", but camera " + cam.name +
                                    " is " + std::to_string(cam.width) + " x " + std::to_string(cam.height) + " in " + c.calib.file);
      hpe::Detection det;
      det.camera = d.filename().string();
      det.frame = frame_number(images[i]).value_or(static_cast<long>(i));
      det.stamp = static_cast<double>(det.frame) / c.fps;
      det.people = node.people(img);
      people += det.people.size();
      write_file((fs::path(c.out) / (det.camera + "_" + std::to_string(det.frame) + ".json")).string(), hpe::detection_json(det) + "\n");
      ++files;
      if (!c.quiet) std::cerr << "mcpl: hpe detect: " << det.camera << " frame " << det.frame << ": " << det.people.size() << " people\n";
    }
  }
  std::cout << "mcpl hpe detect: " << files << " images of " << dirs.size() << " cameras, " << people << " people; wrote " << c.out << "\n";
  return kOk;
}

}  // namespace

void add_hpe(CLI::App& app, Command& selected) {
  CLI::App* h = app.add_subcommand("hpe", "Multi-camera 3D human pose (the third seed paper): camera nodes, the master, the triangulation");
  h->require_subcommand(1);

  auto g = std::make_shared<GeometryCli>();
  CLI::App* gs = h->add_subcommand("geometry",
                                   "The triangulation against known 3D people (Panoptic body3DScene files) seen through the calibration's cameras with "
                                   "pixel noise, dropped joints and views, and an outlier camera: the seed's method as run, as meant, and ours, for 2..N cameras");
  add_calibration_args(gs, g->calib);
  gs->add_option("--truth", g->truth, "body3DScene JSON files or folders of them")->required();
  gs->add_option("--min-cameras", g->o.min_cameras, "Fewest cameras")->check(CLI::Range(2, 64))->capture_default_str();
  gs->add_option("--max-cameras", g->o.max_cameras, "Most cameras (spread evenly over the calibration's list)")->check(CLI::Range(2, 64))->capture_default_str();
  gs->add_option("--noise", g->o.synthetic.noise_px, "Pixel noise (sigma) per coordinate")->check(CLI::NonNegativeNumber)->capture_default_str();
  gs->add_option("--drop-joints", g->o.synthetic.drop_joint, "Probability that a joint is not detected in a view")->check(CLI::Range(0.0, 1.0));
  gs->add_option("--drop-views", g->o.synthetic.drop_view, "Probability that a camera misses a person")->check(CLI::Range(0.0, 1.0));
  gs->add_flag("--outlier", g->outlier, "The first camera of each subset sees every skeleton displaced (--outlier-px)");
  gs->add_option("--outlier-px", g->o.synthetic.outlier_px, "The outlier camera's displacement")->check(CLI::PositiveNumber)->capture_default_str();
  gs->add_option("--repeats", g->o.repeats, "Draws of the faults per frame")->check(CLI::Range(1, 1000))->capture_default_str();
  gs->add_option("--seed", g->o.synthetic.seed, "Seed of the draws")->capture_default_str();
  gs->add_option("--json", g->json, "Also write the table as JSON");
  gs->callback([g, &selected] { selected = [g] { return run_geometry(*g); }; });

  auto t = std::make_shared<TriangulateCli>();
  CLI::App* ts = h->add_subcommand("triangulate",
                                   "The master alone on recorded 2D detections (one JSON file per camera and frame): the synchronisation window, the "
                                   "association of people across views, the triangulation; one JSON line per frame set");
  add_calibration_args(ts, t->calib);
  ts->add_option("--detections", t->detections, "A folder of detection files {\"camera\", \"frame\", \"stamp\", \"people\"}")->required();
  ts->add_option("--out", t->out, "The JSON-lines file to write")->required();
  ts->add_option("--window", t->o.window_s, "Views older than the set's newest by more than this (seconds) are stale")->check(CLI::PositiveNumber)->capture_default_str();
  ts->add_option("--smoothing", t->o.smoothing, "Temporal smoothing of a followed person's joints, in [0, 1) (0: none)")->check(CLI::Range(0.0, 0.999));
  ts->add_option("--inlier-px", t->o.reconstruction.triangulation.inlier_px, "RANSAC: a camera agrees within this reprojection error")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  ts->add_option("--epipolar-px", t->o.reconstruction.association.epipolar_px, "Association: two skeletons agree within this epipolar distance")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  ts->add_option("--max-mm-per-px", t->o.reconstruction.triangulation.max_mm_per_px,
                 "A joint more uncertain than this (mm per pixel of noise) is missing (0: keep every joint two cameras agree on)")
      ->check(CLI::NonNegativeNumber);
  ts->add_flag("--leave-one-out", t->leave_one_out, "Also check every joint seen by 3+ cameras against each camera left out (pixels)");
  ts->callback([t, &selected] { selected = [t] { return run_triangulate(*t); }; });

  auto d = std::make_shared<DetectCli>();
  CLI::App* ds = h->add_subcommand("detect",
                                   "The camera nodes' work on recorded images: in each camera's subfolder, per image the people (CenterNet) and their "
                                   "2D skeletons (MoveNet), one detection file per camera and frame for hpe triangulate");
  add_calibration_args(ds, d->calib);
  ds->add_option("--images", d->images, "A folder with one subfolder of images per camera, named as in the calibration")->required();
  ds->add_option("--out", d->out, "The folder of detection files to write")->required();
  add_camera_node_args(ds, d->o);
  ds->add_option("--fps", d->fps, "The stamp of frame N is N / fps seconds")->check(CLI::PositiveNumber)->capture_default_str();
  ds->add_flag("--quiet", d->quiet, "No progress lines");
  ds->callback([d, &selected] { selected = [d] { return run_detect(*d); }; });

  add_hpe_nodes(h, selected);
  add_hpe_show(h, selected);
}

}  // namespace mcpl::cli

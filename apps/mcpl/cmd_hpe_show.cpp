// mcpl hpe show: the master's people (its JSON lines) reprojected into cameras' images, one
// picture per frame set, with the cameras' own detections beneath when given.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "mcpl/hpe/detections.hpp"
#include "mcpl/hpe/picture.hpp"
#include "mcpl/hpe_args.hpp"
#include "mcpl/io/image_file.hpp"
#include "mcpl/io/json_whole.hpp"
#include "mcpl/output.hpp"
#include "mcpl/vision/frame_reader.hpp"

namespace mcpl::cli {

namespace {

namespace fs = std::filesystem;

struct ShowCli {
  CalibrationArgs calib;
  std::string people, images, detections, out, show = "";
  int height = 540;
};

int run_show(ShowCli c) {
  const std::vector<multiview::Camera> all = c.calib.read();
  std::vector<std::string> names;
  {
    std::stringstream ss(c.show);
    std::string n;
    while (std::getline(ss, n, ','))
      if (!n.empty()) names.push_back(n);
  }
  // By default the first two cameras of the calibration that have a folder of images.
  if (names.empty())
    for (const multiview::Camera& cam : all)
      if (names.size() < 2 && fs::is_directory(fs::path(c.images) / cam.name)) names.push_back(cam.name);
  if (names.empty()) throw std::invalid_argument(c.images + ": no folder named after a camera of " + c.calib.file);
  std::vector<const multiview::Camera*> cams;
  // Per camera: its images by frame number.
  std::vector<std::map<long, fs::path>> frames_of;
  for (const std::string& n : names) {
    const multiview::Camera* cam = multiview::find_camera(all, n);
    if (!cam) throw std::invalid_argument("--show: camera '" + n + "' is not in " + c.calib.file);
    cams.push_back(cam);
    const fs::path dir = fs::path(c.images) / n;
    if (!fs::is_directory(dir)) throw std::invalid_argument(dir.string() + ": no such folder (--images holds one folder per camera)");
    std::map<long, fs::path> m;
    for (const auto& e : fs::directory_iterator(dir))
      if (const auto k = vision::frame_number(e.path())) m[*k] = e.path();
    frames_of.push_back(std::move(m));
  }
  hpe::DetectionSet det;
  if (!c.detections.empty()) det = hpe::read_detections(c.detections, all);
  std::ifstream in(c.people);
  if (!in) throw std::runtime_error(c.people + ": cannot be read");
  fs::create_directories(c.out);
  std::string line;
  int line_no = 0, written = 0, joints_drawn = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    long frame = -1;
    std::vector<multiview::Person3d> people;
    std::vector<int> ids;
    try {
      const nlohmann::json j = nlohmann::json::parse(line);
      const auto f = io::json_whole<long>(j.at("frame"));
      if (!f || *f < 0) throw std::runtime_error(c.people + ":" + std::to_string(line_no) + ": frame " + j.at("frame").dump() + " is not a whole number >= 0");
      frame = *f;
      for (const auto& p : j.at("people")) {
        multiview::Person3d person;
        const auto& joints = p.at("joints");
        for (std::size_t k = 0; k < joints.size() && k < static_cast<std::size_t>(multiview::kJoints); ++k)
          if (joints[k].is_array() && joints[k].size() == 3)
            person.joints[k] = Eigen::Vector3d(joints[k][0].get<double>(), joints[k][1].get<double>(), joints[k][2].get<double>());
        people.push_back(person);
        const auto id = p.contains("id") ? io::json_whole<int>(p.at("id")) : std::optional<int>(static_cast<int>(ids.size()));
        if (!id) throw std::runtime_error(c.people + ":" + std::to_string(line_no) + ": person id " + p.at("id").dump() + " is not a whole number");
        ids.push_back(*id);
      }
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(c.people + ":" + std::to_string(line_no) + ": not a frame set of the master's ({\"frame\", \"people\": [{\"joints\"}]}): " + e.what());
    }
    std::vector<hpe::PicturePanel> panels;
    for (std::size_t i = 0; i < cams.size(); ++i) {
      const auto it = frames_of[i].find(frame);
      if (it == frames_of[i].end()) continue;
      hpe::PicturePanel p;
      p.camera = cams[i];
      p.image = io::read_image(it->second, cv::IMREAD_COLOR);
      // The calibration's pixels are the image's: another size would draw everything elsewhere.
      if (cams[i]->width > 0 && (p.image.cols != cams[i]->width || p.image.rows != cams[i]->height))
        throw std::runtime_error(it->second.string() + ": " + std::to_string(p.image.cols) + " x " + std::to_string(p.image.rows) + ", but camera " +
                                 cams[i]->name + " is " + std::to_string(cams[i]->width) + " x " + std::to_string(cams[i]->height) + " in " + c.calib.file);
      if (const auto f = det.frames.find(frame); f != det.frames.end())
        for (const hpe::Detection& d : f->second)
          if (d.camera == cams[i]->name) p.detected = d.people;
      panels.push_back(std::move(p));
    }
    if (panels.empty()) {
      std::cerr << "mcpl: hpe show: frame " << frame << ": no image of the cameras shown; skipped\n";
      continue;
    }
    int drawn = 0;
    const cv::Mat pic = hpe::skeleton_picture(panels, people, ids,
                                              "frame " + std::to_string(frame) + ": " + std::to_string(people.size()) + " people triangulated, reprojected", c.height,
                                              &drawn);
    joints_drawn += drawn;
    const fs::path file = fs::path(c.out) / ("frame_" + std::to_string(frame) + ".png");
    write_image(file.string(), pic);
    ++written;
  }
  std::cout << "mcpl hpe show: " << written << " pictures in " << c.out << ", " << joints_drawn << " joints drawn inside the images\n";
  return kOk;
}

}  // namespace

void add_hpe_show(CLI::App* h, Command& selected) {
  auto c = std::make_shared<ShowCli>();
  CLI::App* s = h->add_subcommand("show", "The master's people reprojected into cameras' images: one picture per frame set");
  add_calibration_args(s, c->calib);
  s->add_option("--people", c->people, "The master's JSON lines (hpe master or hpe triangulate --out)")->required();
  s->add_option("--images", c->images, "A folder with one subfolder of images per camera, frame numbers in the file names")->required();
  s->add_option("--show", c->show, "The cameras to show, comma separated (default: the calibration's first two with a folder of images)");
  s->add_option("--detections", c->detections, "The cameras' detection files, drawn beneath");
  s->add_option("--height", c->height, "Each panel's height in pixels")->check(CLI::Range(100, 4000))->capture_default_str();
  s->add_option("--out", c->out, "The folder of pictures to write")->required();
  s->callback([c, &selected] { selected = [c] { return run_show(*c); }; });
}

}  // namespace mcpl::cli

// mcpl dataset: table-top scenes of the tools (or any URDF), in the ToolParts layout and in BOP.
// mcpl show: the ground-truth parts of a frame drawn over its image.
// mcpl model: a URDF's graph, parts and triangles.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "mcpl/commands.hpp"
#include "mcpl/runtime/interrupt.hpp"
#include "mcpl/datagen/scenes.hpp"
#include "mcpl/datagen/tools.hpp"
#include "mcpl/model/model.hpp"
#include "mcpl/scene/toolparts.hpp"
#include "mcpl/viz/overlay.hpp"

#ifndef MCPL_SOURCE_DIR
#define MCPL_SOURCE_DIR "."
#endif

namespace mcpl::cli {

namespace fs = std::filesystem;

model::LoadOptions load_options(const std::vector<std::string>& package_paths) {
  model::LoadOptions o;
  for (const auto& p : package_paths) o.packages.package_paths.push_back(p);
  return o;
}

namespace {

struct DatasetOptions {
  std::string out;
  std::vector<std::string> objects;
  std::vector<std::string> urdfs;
  std::vector<std::string> package_paths;
  std::string objects_dir = MCPL_SOURCE_DIR "/data/objects";
  int scenes = 3;
  std::uint64_t seed = 1;
};

int run_dataset(const DatasetOptions& o) {
  // The library: the six tools (targets and clutter), then any URDF given.
  std::vector<datagen::LibraryObject> lib;
  for (const auto& name : datagen::tool_names()) {
    datagen::LibraryObject obj;
    obj.name = name;
    obj.urdf = fs::absolute(fs::path(o.objects_dir) / name / (name + ".urdf"));
    if (!fs::exists(obj.urdf))
      throw std::runtime_error("no tool '" + name + "' at " + obj.urdf.string() + " (generate them with 'mcpl objects --out " + o.objects_dir +
                               "' or point --objects-dir at them)");
    obj.model = model::load_urdf(obj.urdf, load_options(o.package_paths));
    lib.push_back(std::move(obj));
  }
  std::vector<std::string> targets = o.objects;
  for (const auto& u : o.urdfs) {
    datagen::LibraryObject obj;
    obj.urdf = fs::absolute(u);
    obj.model = model::load_urdf(obj.urdf, load_options(o.package_paths));
    obj.name = obj.model.name().empty() ? obj.urdf.stem().string() : obj.model.name();
    for (const auto& other : lib)
      if (other.name == obj.name) throw std::runtime_error(u + ": an object named '" + obj.name + "' is already in the library");
    if (std::find(targets.begin(), targets.end(), obj.name) == targets.end()) targets.push_back(obj.name);  // named by --objects too: once
    lib.push_back(std::move(obj));
  }
  if (o.objects.empty() && o.urdfs.empty()) targets = datagen::tool_names();
  for (const auto& t : targets) {
    bool known = false;
    for (const auto& l : lib) known = known || l.name == t;
    if (!known) {
      std::string names;
      for (const auto& l : lib) names += (names.empty() ? "" : ", ") + l.name;
      throw std::runtime_error("unknown object '" + t + "' (known: " + names + ")");
    }
  }
  datagen::SceneGenerator gen(std::move(lib), datagen::SceneOptions{});
  datagen::DatasetSpec spec;
  spec.targets = targets;
  spec.scenes = o.scenes;
  spec.seed = o.seed;
  const fs::path out(o.out);
  datagen::write_dataset(gen, spec, out, [](int i, int n, const std::string& id) {
    std::cerr << "[" << i << "/" << n << "] " << id << "\n";
    throw_if_stopped();  // Ctrl-C: after a whole frame
  });
  std::cout << "wrote " << spec.scenes * static_cast<int>(targets.size()) << " frames to " << out.string()
            << " (ToolParts layout: images/test/, annotations/; BOP: bop/test/000000/; labels.txt names the labels)\n";
  return kOk;
}

struct ShowOptions {
  std::string scene, out;
  std::string style = "shaded";
  bool depth = false;
  std::vector<std::string> urdfs;
  std::vector<std::string> package_paths;
};

int run_show(const ShowOptions& o) {
  const scene::Frame f = scene::read_toolparts(o.scene);
  if (f.parts.empty()) throw std::runtime_error(o.scene + ": the frame has no ground-truth poses to draw");
  // The meshes: from the frame's objects (mcpl's sets) and from --urdf (any set).
  std::vector<model::ArticulatedModel> models;
  for (const auto& obj : f.objects) {
    const fs::path urdf = fs::path(obj.urdf).is_absolute() ? fs::path(obj.urdf) : f.annotation_dir / obj.urdf;
    models.push_back(model::load_urdf(urdf, load_options(o.package_paths)));
  }
  for (const auto& u : o.urdfs) models.push_back(model::load_urdf(u, load_options(o.package_paths)));
  std::vector<viz::DrawnPart> parts;
  std::size_t missing = 0;
  for (const auto& a : f.parts) {
    const model::Part* mesh = nullptr;
    for (const auto& m : models)
      if (auto i = m.find_part(a.name)) mesh = &m.parts()[*i];
    if (!mesh) {
      ++missing;
      continue;
    }
    parts.push_back({a.name, mesh->mesh.vertices, mesh->mesh.triangles, a.camera_T_part});
  }
  if (parts.empty())
    throw std::runtime_error(o.scene + ": no mesh for any annotated part; give the objects' URDFs with --urdf");
  if (missing) std::cerr << "mcpl: note: " << missing << " annotated parts have no mesh (give their URDF with --urdf)\n";
  const cv::Mat& base = (o.depth || f.rgb.empty()) ? f.depth : f.rgb;
  const auto* t = f.target();
  const std::string title = f.id + (t ? "  target: " + t->name : "");
  const cv::Mat pic = viz::draw_overlay(base, f.camera, parts, o.style == "wireframe" ? viz::OverlayStyle::wireframe : viz::OverlayStyle::shaded, title);
  write_image(o.out, pic);
  std::cout << "drew " << parts.size() << " parts of " << f.id << " to " << o.out << "\n";
  return kOk;
}

}  // namespace

void add_dataset(CLI::App& app, Command& selected) {
  auto opts = std::make_shared<DatasetOptions>();
  CLI::App* c = app.add_subcommand("dataset", "Generate table-top scenes (ToolParts layout and BOP) of the tools or of any URDF");
  c->add_option("--out", opts->out, "Output folder")->required();
  c->add_option("--objects", opts->objects, "Comma-separated targets among the tools (default: all six)")->delimiter(',');
  c->add_option("--urdf", opts->urdfs, "A URDF to use as a target too (repeatable)")->check(CLI::ExistingFile);
  c->add_option("--scenes", opts->scenes, "Frames per target")->check(CLI::PositiveNumber);
  c->add_option("--seed", opts->seed, "Random seed: the same seed gives the same files");
  c->add_option("--objects-dir", opts->objects_dir, "Where the six tools are (mcpl objects --out ...)");
  c->add_option("--package-path", opts->package_paths, "Where package:// URIs are looked up (repeatable; ROS_PACKAGE_PATH too)");
  c->callback([opts, &selected] { selected = [opts] { return run_dataset(*opts); }; });

  auto show = std::make_shared<ShowOptions>();
  CLI::App* s = app.add_subcommand("show", "Draw a frame's ground-truth parts over its image");
  s->add_option("--scene", show->scene, "A frame: any of its files, or images/SPLIT/ID")->required();
  s->add_option("--out", show->out, "The picture to write (PNG)")->required();
  s->add_option("--style", show->style, "shaded or wireframe")->check(CLI::IsMember({"shaded", "wireframe"}));
  s->add_flag("--depth", show->depth, "Draw over the depth image instead of the colour one");
  s->add_option("--urdf", show->urdfs, "URDFs of the annotated objects, for sets that do not name them (repeatable)")->check(CLI::ExistingFile);
  s->add_option("--package-path", show->package_paths, "Where package:// URIs are looked up (repeatable)");
  s->callback([show, &selected] { selected = [show] { return run_show(*show); }; });
}

}  // namespace mcpl::cli

namespace mcpl::cli {

namespace {
struct ModelOptions {
  std::string urdf;
  std::vector<std::string> package_paths;
  std::size_t budget = 0;
};
int run_model(const ModelOptions& o) {
  model::LoadOptions lo = load_options(o.package_paths);
  lo.triangle_budget = o.budget;
  const model::ArticulatedModel m = model::load_urdf(o.urdf, lo);
  std::cout << m.summary();
  for (const auto& w : m.warnings()) std::cerr << "mcpl: warning: " << w << "\n";
  return kOk;
}
}  // namespace

void add_model(CLI::App& app, Command& selected) {
  auto opts = std::make_shared<ModelOptions>();
  CLI::App* c = app.add_subcommand("model", "Load a URDF and its meshes and print its graph: parts (triangles) and joints (type, limits)");
  c->add_option("--urdf", opts->urdf, "The URDF")->required()->check(CLI::ExistingFile);
  c->add_option("--package-path", opts->package_paths, "Where package:// URIs are looked up (repeatable; ROS_PACKAGE_PATH too)");
  c->add_option("--triangle-budget", opts->budget, "Simplify every part to at most this many triangles (0: keep them all)");
  c->callback([opts, &selected] { selected = [opts] { return run_model(*opts); }; });
}

}  // namespace mcpl::cli

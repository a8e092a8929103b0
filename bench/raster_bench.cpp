// raster_bench: how fast one raster core is. For each tool, the first frame of data/scenes: every
// target part, N particles perturbed around its true pose (1 cm, 0.1 rad), each rendered into
// the window that mcpl configure would choose and compared with the observation. Prints renders
// per second and pixels (fragments) per second, per tool and over all.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstring>
#include <iomanip>
#include <iostream>

#include "mcpl/geometry/eigen.hpp"
#include "mcpl/geometry/random.hpp"
#include "mcpl/model/model.hpp"
#include "mcpl/pose/config.hpp"
#include "mcpl/raster/unary_unit.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace fs = std::filesystem;
using namespace mcpl;

int main(int argc, char** argv) {
  bool json = false;
  int particles = 256;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) json = true;
    else if (!std::strcmp(argv[i], "--particles") && i + 1 < argc) particles = std::atoi(argv[++i]);
    else {
      std::cerr << "usage: raster_bench [--json] [--particles N]\n";
      return 2;
    }
  }
  if (particles < 1) {
    std::cerr << "raster_bench: --particles must be at least 1\n";
    return 2;
  }
  const fs::path scenes = fs::path(MCPL_SOURCE_DIR) / "data/scenes";
  nlohmann::json out;
  out["benchmark"] = "mcpl raster_bench";
  out["particles_per_part"] = particles;
  out["objects"] = nlohmann::json::array();
  double all_renders = 0, all_pixels = 0, all_seconds = 0;
  for (const char* tool : {"clamp", "grey_pliers", "red_pliers", "longnose_pliers", "screwdriver", "flashlight"}) {
    const scene::Frame f = scene::read_toolparts(scenes / "images/test" / (std::string(tool) + "_0000000000"));
    const auto* target = f.target();
    const model::ArticulatedModel m = model::load_urdf(f.annotation_dir / target->urdf);
    std::vector<double> depth(static_cast<std::size_t>(f.camera.width * f.camera.height));
    std::vector<std::uint16_t> labels(depth.size());
    for (int v = 0; v < f.camera.height; ++v)
      for (int u = 0; u < f.camera.width; ++u) {
        depth[static_cast<std::size_t>(v * f.camera.width + u)] = f.depth_m(u, v);
        labels[static_cast<std::size_t>(v * f.camera.width + u)] = f.labels.at<std::uint16_t>(v, u);
      }
    const int window = pose::configure(m, f.annotation_dir / target->urdf, {}).synth.raster_memory;  // as mcpl configure chooses
    std::uint64_t renders = 0, pixels = 0, triangles = 0;
    double seconds = 0;
    Rng rng(1);
    for (const auto& part : m.parts()) {
      const scene::PartAnnotation* a = f.part(part.name);
      if (!a) continue;
      auto setup = std::make_shared<raster::UnarySetup>();
      setup->camera = {f.camera.fx, f.camera.fy, f.camera.cx, f.camera.cy};
      for (const auto& v : part.mesh.vertices) setup->vertices.push_back({v.x(), v.y(), v.z()});
      setup->triangles.assign(part.mesh.triangles.begin(), part.mesh.triangles.end());
      const Eigen::Vector3f c = part.mesh.bounds().center();  // evaluated: the box is a temporary
      setup->centre = {c.x(), c.y(), c.z()};
      setup->observation = {f.camera.width, f.camera.height, depth.data(), labels.data()};
      setup->segmentation = std::make_shared<raster::LabelIntegral>(labels.data(), f.camera.width, f.camera.height, a->label);
      setup->label = static_cast<std::uint16_t>(a->label);
      setup->window = window;
      const auto truth = geometry::dual_quat_from_isometry(a->camera_T_part);
      std::vector<raster::ParticleToken> ps;
      for (int i = 0; i < particles; ++i) ps.push_back({static_cast<std::uint32_t>(i), geometry::perturb(truth, rng, 0.01, 0.1)});
      raster::RasterMemory<double> mem(window);
      double sink = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (const auto& p : ps) {
        const auto u = raster::evaluate_unary(*setup, p, mem);
        sink += u.phi;
        pixels += u.counts.rendered;
      }
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      renders += ps.size();
      triangles += part.mesh.triangles.size();
      if (sink < 0) std::cerr << "";  // keep the work observable
    }
    out["objects"].push_back({{"name", tool}, {"window", window}, {"parts", m.parts().size()}, {"triangles", triangles},
                              {"renders", renders}, {"seconds", seconds}, {"renders_per_s", renders / seconds},
                              {"pixels_per_s", static_cast<double>(pixels) / seconds},
                              {"mean_pixels_per_render", static_cast<double>(pixels) / static_cast<double>(renders)}});
    all_renders += static_cast<double>(renders);
    all_pixels += static_cast<double>(pixels);
    all_seconds += seconds;
  }
  out["renders_per_s"] = all_renders / all_seconds;
  out["pixels_per_s"] = all_pixels / all_seconds;
  if (json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << "mcpl raster_bench: one raster core, one thread, " << particles << " particles per part\n\n"
            << std::left << std::setw(18) << "tool" << std::right << std::setw(8) << "window" << std::setw(11) << "triangles"
            << std::setw(14) << "renders/s" << std::setw(16) << "Mpixels/s" << std::setw(16) << "pixels/render\n";
  for (const auto& o : out["objects"])
    std::cout << std::left << std::setw(18) << o["name"].get<std::string>() << std::right << std::setw(8) << o["window"].get<int>()
              << std::setw(11) << o["triangles"].get<std::uint64_t>() << std::setw(14) << std::fixed << std::setprecision(0)
              << o["renders_per_s"].get<double>() << std::setw(16) << std::setprecision(2) << o["pixels_per_s"].get<double>() / 1e6
              << std::setw(15) << std::setprecision(0) << o["mean_pixels_per_render"].get<double>() << "\n";
  std::cout << "\nall: " << std::setprecision(0) << out["renders_per_s"].get<double>() << " renders/s, " << std::setprecision(2)
            << out["pixels_per_s"].get<double>() / 1e6 << " Mpixels/s\n";
  return 0;
}

// mcpl lower: a pose-estimation design as a Vitis HLS project (docs/lowering.md) and a recorded
// CPU run for its testbench, on the --scene frame or, without one, on a frame rendered of the
// design's object with mcpl dataset's generator (its camera sets the region's image size).
// --graph gaze lowers the gaze pipeline's noise reduction and proposals instead (docs/gaze.md),
// recorded on a --video / --gaze recording or, without one, on a generated sequence.
#include <cstdlib>
#include <iostream>

#include "mcpl/datagen/scenes.hpp"
#include "mcpl/gaze/lower.hpp"
#include "mcpl/gazegen/sequence.hpp"

#include "mcpl/commands.hpp"
#include "mcpl/design_args.hpp"
#include "mcpl/pose/lower.hpp"

#ifndef MCPL_SOURCE_DIR
#define MCPL_SOURCE_DIR "."
#endif

namespace mcpl::cli {

namespace {
struct LowerCli : DesignArgs {
  std::string out, numeric = "fixed", graph = "pose";
  // --graph gaze
  std::string video, gaze_file;
  gaze::PipelineOptions gaze;
  bool no_rejection = false;
  std::uint64_t sequence_seed = 1;
};

constexpr std::uint64_t kRenderedSeed = 1;

// A frame of the design's object alone (with the generator's primitive clutter), as
// `mcpl dataset --urdf U --scenes 1 --seed 1` renders it.
pose::Problem problem_on_rendered_frame(const LowerCli& c) {
  const pose::Design d = pose::read_design(c.synth, c.runtime);
  datagen::LibraryObject obj;
  obj.urdf = std::filesystem::absolute(pose::urdf_of(d, c.runtime));
  obj.model = model::load_urdf(obj.urdf, load_options(c.package_paths));
  obj.name = obj.model.name();
  const std::string target = obj.name;
  datagen::SceneGenerator gen({std::move(obj)}, datagen::SceneOptions{});
  scene::Frame f = gen.generate(target, 0, kRenderedSeed, std::filesystem::absolute(c.out).parent_path());
  f.id = target + "_rendered";
  pose::Problem p = pose::make_problem(d, std::filesystem::path(c.runtime).parent_path(), f, load_options(c.package_paths));
  p.synth_file = c.synth;
  p.runtime_file = c.runtime;
  return p;
}

RunOptions gaze_run_options(const LowerCli& c) {
  RunOptions ro;
  ro.executor = parse_executor(c.executor);
  ro.threads = c.threads;
  return ro;
}

const char* source_dir() {
  const char* env = std::getenv("MCPL_SOURCE_DIR");
  return env && *env ? env : MCPL_SOURCE_DIR;
}

int run_lower_gaze(const LowerCli& c) {
  if (!c.synth.empty() || !c.runtime.empty() || !c.scene.empty())
    throw std::invalid_argument("lower --graph gaze: --synth, --runtime and --scene are a pose design's; the gaze graph takes --video and --gaze");
  if (c.video.empty() != c.gaze_file.empty()) throw std::invalid_argument("lower --graph gaze: --video and --gaze go together (neither: a generated sequence)");
  gaze::PipelineOptions run = c.gaze;
  run.reject_outliers = !c.no_rejection;
  std::filesystem::path generated;
  if (c.video.empty()) {
    // A sequence of the generator's, beside the project, removed when the recording is made.
    gazegen::SequenceOptions so;
    so.seed = c.sequence_seed;
    so.frames = run.max_frames > 0 ? run.max_frames : 100;
    generated = std::filesystem::absolute(c.out).string() + ".sequence";
    std::filesystem::remove_all(generated);
    (void)gazegen::write_sequence(generated, so, {});
    run.video = generated / "frames";
    run.gaze = generated / "gaze.csv";
    std::cout << "no --video: a sequence of the gaze generator (seed " << so.seed << ", " << so.frames << " frames of " << so.width << " x " << so.height << ")\n";
  } else {
    run.video = c.video;
    run.gaze = c.gaze_file;
  }
  const gaze::KernelNumeric numeric = gaze::parse_kernel_numeric(c.numeric);
  gaze::LowerOptions o;
  o.out = c.out;
  o.numeric = numeric;
  o.source_dir = source_dir();
  try {
    gaze::write_project(run, o);
    std::cout << "lowered: " << c.out << " (" << c.out << "/src/region.cpp: read_points -> noise_reduction -> proposals -> write_result, run_hls.tcl, README.md)\n";
    const gaze::RecordSummary r = gaze::record_run(run, std::filesystem::path(c.out) / "tb/record.bin", numeric, gaze_run_options(c));
    std::cout << "recorded: " << r.calls << " frames of the CPU graph in " << c.numeric << (numeric == gaze::KernelNumeric::fixed ? std::string(" (") + gaze::kde_fixed_format() + ")" : "")
              << ", " << r.estimates << " with an estimate, in " << c.out << "/tb/record.bin (output hash " << std::hex << r.hash << std::dec << ")\n"
              << "simulate: scripts/csim.sh " << c.out << " [--concurrent]\n";
  } catch (...) {
    if (!generated.empty()) std::filesystem::remove_all(generated);
    throw;
  }
  if (!generated.empty()) std::filesystem::remove_all(generated);
  return kOk;
}

int run_lower(const LowerCli& c) {
  if (c.graph == "gaze") return run_lower_gaze(c);
  if (c.synth.empty() || c.runtime.empty()) throw std::invalid_argument("lower: --synth and --runtime are required (or --graph gaze)");
  const pose::Problem p = c.scene.empty() ? problem_on_rendered_frame(c) : c.problem();
  if (c.scene.empty())
    std::cout << "no --scene: a frame of '" << p.model.name() << "' rendered by the dataset generator (seed " << kRenderedSeed << ", " << p.picture_camera.width << "x"
              << p.picture_camera.height << " camera, seen at pixel step " << p.design.synth.pixel_step << ": " << p.frame.camera.width << "x"
              << p.frame.camera.height << ")\n";
  const pose::Numeric numeric = pose::parse_numeric(c.numeric);
  if (numeric == pose::Numeric::fixed) pose::check_fixed_formats(p);  // before anything is written
  pose::LowerOptions o;
  o.out = c.out;
  o.numeric = numeric;
  o.source_dir = source_dir();
  pose::write_project(p, o);
  const std::string region = (std::filesystem::path(c.out) / "src/region.cpp").string();
  std::cout << "lowered: " << c.out << " (" << region << ", run_hls.tcl, README.md)\n";
  const pose::EstimateResult r = pose::record_run(p, std::filesystem::path(c.out) / "tb/record.bin", c.threads, numeric);
  std::cout << "recorded: " << p.iterations() << " calls of the CPU run in " << c.numeric << " on '" << p.frame.id << "' in " << c.out << "/tb/record.bin (output hash "
            << std::hex << r.output_hash << std::dec << ")\n"
            << "simulate: scripts/csim.sh " << c.out << " [--concurrent]\n";
  return kOk;
}
}  // namespace

void add_lower(CLI::App& app, Command& selected) {
  auto c = std::make_shared<LowerCli>();
  CLI::App* s = app.add_subcommand("lower", "Write a Vitis HLS project of a pose-estimation design (one dataflow region per iteration, a testbench replaying a CPU run on the --scene frame, or without one on a frame rendered of the object), or with --graph gaze of the gaze pipeline's noise reduction and proposals (one region call per frame)");
  add_design_options(s, *c, /*scene_required=*/false, /*design_required=*/false);
  s->add_option("--out", c->out, "The project's folder")->required();
  s->add_option("--graph", c->graph, "What to lower: pose (a design of --synth and --runtime) or gaze (the gaze pipeline's noise reduction and proposals)")
      ->check(CLI::IsMember({"pose", "gaze"}));
  s->add_option("--video", c->video, "gaze: the recording the testbench replays (a video or a folder of images; default: a generated sequence)");
  s->add_option("--gaze", c->gaze_file, "gaze: its gaze file (CSV frame,x,y)");
  s->add_option("--frames", c->gaze.max_frames, "gaze: frames to record (0: all; a generated sequence has 100)")->check(CLI::NonNegativeNumber);
  s->add_option("--sequence-seed", c->sequence_seed, "gaze: the generated sequence's seed (without --video)");
  s->add_option("--bandwidth", c->gaze.bandwidth_px, "gaze: the KDE's bandwidth h in pixels")->check(CLI::PositiveNumber);
  s->add_option("--cluster-radius", c->gaze.cluster_radius_px, "gaze: the outlier rejection's linking radius in pixels")->check(CLI::PositiveNumber);
  s->add_flag("--no-rejection", c->no_rejection, "gaze: the KDE of every aligned point (the paper's)");
  s->add_option("--depth", c->gaze.depth, "gaze: the depth of the CPU graph's streams (the region's estimate stream is the same)")->check(CLI::Range(1, 64));
  s->add_option("--numeric", c->numeric, "The formats of the recorded CPU run the testbench checks: fixed (the design's own: synth.yaml's, or the gaze region's ap_fixed<32,13>), float or double")
      ->check(CLI::IsMember({"fixed", "float", "double"}));
  s->callback([c, &selected] { selected = [c] { return run_lower(*c); }; });
}

}  // namespace mcpl::cli

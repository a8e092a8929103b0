#include "mcpl/gaze_args.hpp"

#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "mcpl/commands.hpp"

namespace mcpl::cli {

gaze::PipelineOptions GazeInputs::options() const {
  gaze::PipelineOptions p = o;
  p.reject_outliers = !no_rejection;
  p.numeric = gaze::parse_kernel_numeric(numeric);
  if (!no_recognition) {
    p.backbone = backbone.empty() ? dnn::default_backbone() : std::filesystem::path(backbone);
    p.weights = weights.empty() ? gaze::default_weights(channels) : std::filesystem::path(weights);
    if (weights.empty() && !std::filesystem::exists(p.weights))
      throw std::runtime_error(p.weights.string() + ": no committed weights for --channels " + std::to_string(channels) +
                               " (train them: mcpl gaze train --channels " + std::to_string(channels) + " --out DIR, then --weights DIR/head-ch" +
                               std::to_string(channels) + ".bin)");
  }
  const bool given = !replicas.empty();
  std::stringstream ss(given ? replicas : default_replicas);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty() || item == "none") continue;
    // The default's recognition copies do not apply when the recognition is off.
    if (!given && no_recognition && item.rfind("noise_reduction=", 0) != 0 && item.rfind("proposals=", 0) != 0) continue;
    const auto eq = item.find('=');
    std::size_t used = 0;
    long k = 0;
    if (eq != std::string::npos) try {
        k = std::stol(item.substr(eq + 1), &used);
      } catch (const std::exception&) {
        used = 0;
      }
    if (eq == std::string::npos || used == 0 || used != item.size() - eq - 1 || k < 1)
      throw std::invalid_argument("--replicas: '" + item + "' is not stage=copies (a whole number >= 1)");
    p.replicas[item.substr(0, eq)] = static_cast<std::size_t>(k);
  }
  return p;
}

RunOptions GazeInputs::run_options() const {
  RunOptions ro;
  ro.executor = parse_executor(executor);
  ro.threads = threads;
  return ro;
}

void add_gaze_inputs(CLI::App* a, GazeInputs& in) {
  a->add_option("--video", in.o.video, "A video file, a folder of images, or a V4L2 camera (/dev/videoN)")->required();
  a->add_option("--gaze", in.o.gaze, "The gaze file: CSV with header frame,x,y")->required();
  a->add_option("--bandwidth", in.o.bandwidth_px, "The KDE's bandwidth h in pixels (the paper's 1)")->check(CLI::PositiveNumber);
  a->add_option("--cluster-radius", in.o.cluster_radius_px, "Outlier rejection: the linking radius in pixels")->check(CLI::PositiveNumber);
  a->add_flag("--no-rejection", in.no_rejection, "The paper's method: the KDE of every aligned point");
  a->add_option("--numeric", in.numeric, "The numbers of the noise reduction and the proposals: double, float or fixed (the lowered design's ap_fixed<32,13>)")
      ->check(CLI::IsMember({"double", "float", "fixed"}));
  a->add_option("--window", in.o.alignment.window, "Frames of fixations aligned into the current one (10: 400 ms at 25 fps)")->check(CLI::Range(1, 16));
  a->add_option("--detect-scale", in.o.alignment.detect_scale,
                "SIFT runs on the gaze disc resized by this (1: full resolution, as the paper; 0.5: a quarter of the work)")
      ->check(CLI::Range(0.06, 1.0));
  a->add_option("--frames", in.o.max_frames, "Stop after this many frames (0: all)")->check(CLI::NonNegativeNumber);
  a->add_option("--pace", in.o.pace_fps, "Feed the frames at this rate, as a camera would (0: as fast as they are read)")->check(CLI::NonNegativeNumber);
  a->add_option("--backbone", in.backbone, "The backbone CNN as ONNX (default: the converted MobileNetV3, scripts/models.sh)");
  a->add_option("--channels", in.channels, "The reduction layer's channels CH: picks the committed weights (data/gaze/heads/)")->check(CLI::PositiveNumber);
  a->add_option("--weights", in.weights, "The recognition head's weights (mcpl gaze train writes them); overrides --channels");
  a->add_flag("--no-recognition", in.no_recognition, "Stop after the proposals (no CNN)");
  a->add_option("--depth", in.o.depth, "The depth of the streams between stages (fewer frames in flight: less latency)")->check(CLI::Range(1, 64));
  a->add_option("--replicas", in.replicas,
                "Copies of stages, e.g. backbone=2 (mcpl gaze balance finds them); none: one of each" +
                    (in.default_replicas.empty() ? std::string() : " (default: " + in.default_replicas + ")"));
  a->add_option("--executor", in.executor, "tbb or sequential")->check(CLI::IsMember({"tbb", "sequential"}));
  a->add_option("--threads", in.threads, "Threads (0: one per core)")->check(CLI::NonNegativeNumber);
  a->add_flag("--quiet", in.quiet, "No progress lines");
}

}  // namespace mcpl::cli

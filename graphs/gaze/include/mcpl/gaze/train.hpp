#pragma once
// `mcpl gaze train`: the recognition head learnt on the sequences our generator makes. Each
// sample is what the pipeline gives the recognition on one frame: the 300 x 300 crop around a
// gaze point and its 9 proposals, pooled on the backbone's map, with the frame's label: the
// object the point lies on (a point drawn in the object's central half, then moved by the
// estimate's typical error), or the rejection class for a point on no object. Training and
// test samples come from disjoint seeds (other scenes, placements and head motions).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mcpl/dnn/backbone.hpp"
#include "mcpl/dnn/head_training.hpp"

namespace mcpl::gaze {

struct SampleOptions {
  std::uint64_t seed = 1;       // sequences seed, seed + 1, ...
  int sequences = 40;
  int frames = 60;              // per sequence
  int every = 3;                // a frame in `every`
  double point_jitter_px = 8;   // the gaze estimate's error the head must tolerate
  double background_margin_px = 40;  // a rejection sample's point is this far from every object
  std::filesystem::path media = "/usr/share/doc/opencv-doc/examples/data";
};

// The samples of the sequences, through the backbone. `progress` sees sequences done / total.
std::vector<dnn::TrainingSample> collect_samples(dnn::Backbone& backbone, const SampleOptions& o, int bins, int sampling,
                                                 const std::function<void(int, int)>& progress = {});

struct TrainReport {
  int channels = 0;
  std::vector<dnn::EpochStats> epochs;
  dnn::Evaluation train, test;
  double seconds = 0;
  std::filesystem::path weights;
};

}  // namespace mcpl::gaze

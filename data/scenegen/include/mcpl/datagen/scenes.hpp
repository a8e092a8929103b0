#pragma once
// The table-top scene generator: a target object at a random position, orientation and
// articulation lying on a table, one to three other objects as clutter (some in front of it),
// a depth camera looking down at it, the noise-free depth rendered with the full-image
// renderer, the observation made by the depth noise model, a shaded colour image and the part
// labels. Deterministic: the same seed gives the same frames, bit for bit.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "mcpl/datagen/depth_noise.hpp"
#include "mcpl/model/model.hpp"
#include "mcpl/scene/frame.hpp"

namespace mcpl::datagen {

struct SceneOptions {
  scene::Camera camera;
  DepthNoise noise;
  double camera_distance_min = 0.55, camera_distance_max = 0.85;  // metres to the target
  double elevation_min_deg = 40, elevation_max_deg = 75;          // above the table
  int clutter_min = 1, clutter_max = 3;
  double occluder_probability = 0.5;  // a clutter object is put between camera and target
  // Of the target's pixels (unoccluded by clutter and by itself) this share must be visible,
  // and of each part's this share, or the scene is drawn again. Parts can hide each other (a
  // closed pliers' lower jaw lies under the upper one), hence the lower bound per part.
  double min_visible_fraction = 0.5;
  double min_part_visible_fraction = 0.15;
};

// One object the generator may place: its model and where its URDF is.
struct LibraryObject {
  std::string name;
  std::filesystem::path urdf;
  model::ArticulatedModel model;
};

// Part labels: one per part name over the whole library, 1, 2, ... in the order parts are
// registered (the six tools first, in a fixed order), so that a label means the same part in
// every frame of a set.
class LabelTable {
 public:
  int label_of(const std::string& part);  // registers the part if new
  int find(const std::string& part) const;  // 0 if unknown
  const std::vector<std::string>& names() const noexcept { return names_; }

 private:
  std::vector<std::string> names_;
  std::map<std::string, int> index_;
};

class SceneGenerator {
 public:
  // library: every object that may appear (targets and clutter); primitives (boxes, cans) are
  // added by the generator itself as clutter.
  SceneGenerator(std::vector<LibraryObject> library, SceneOptions options);

  // Frame `index` with `target` (a library name) as the target. `annotation_dir` is where the
  // frame's poses.yaml will be written: URDF paths are recorded relative to it.
  scene::Frame generate(const std::string& target, int index, std::uint64_t seed,
                        const std::filesystem::path& annotation_dir);

  // Writes the URDFs of the primitive clutter objects into dir (referenced by the frames).
  void write_primitives(const std::filesystem::path& dir) const;
  const LabelTable& labels() const noexcept { return labels_; }
  const std::vector<LibraryObject>& library() const noexcept { return library_; }

 private:
  std::vector<LibraryObject> library_;
  std::vector<LibraryObject> primitives_;
  SceneOptions options_;
  LabelTable labels_;
};

// Renders what a frame's annotations describe: every object's parts at their recorded poses and
// the table, with the frame's camera; returns the noise-free depth in millimetres (CV_16UC1).
// The frame's URDF paths are resolved against annotation_dir.
cv::Mat render_annotations(const scene::Frame& f, const std::filesystem::path& annotation_dir);

// Writes a whole set: for each target, `scenes` frames, in the ToolParts layout under out
// (images/test/, annotations/) and in BOP under out/bop/test/000000, plus out/objects/ with the
// primitive clutter. progress(i, n) is called after each frame.
struct DatasetSpec {
  std::vector<std::string> targets;
  int scenes = 3;
  std::uint64_t seed = 1;
};
void write_dataset(SceneGenerator& gen, const DatasetSpec& spec, const std::filesystem::path& out,
                   const std::function<void(int, int, const std::string&)>& progress = {});

}  // namespace mcpl::datagen

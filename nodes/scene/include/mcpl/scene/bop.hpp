#pragma once
// BOP's layout (bop.felk.cvut.cz): ROOT/SPLIT/SCENE/{scene_camera.json, scene_gt.json, rgb/,
// depth/, mask_visib/}. Every frame written becomes one image of one BOP scene; a part's label
// is its obj_id; translations are in millimetres as BOP has them, depth_scale is 1 (mm).
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "mcpl/scene/frame.hpp"

namespace mcpl::scene {

class BopWriter {
 public:
  BopWriter(std::filesystem::path root, std::string split, int scene_id);
  ~BopWriter();
  BopWriter(const BopWriter&) = delete;
  BopWriter& operator=(const BopWriter&) = delete;
  // Writes the frame's images now and keeps its camera and ground truth for finish().
  void add(const Frame& f, int image_id);
  // Writes scene_camera.json and scene_gt.json (also done by the destructor if forgotten).
  void finish();
  const std::filesystem::path& scene_dir() const noexcept { return dir_; }

 private:
  std::filesystem::path dir_;
  std::unique_ptr<nlohmann::json> camera_, gt_;
  bool finished_ = false;
};

// Reads image `image_id` of the BOP scene folder `scene_dir` (depth, rgb if present, ground
// truth poses with obj_id as label and name "obj_<id>"; labels from mask_visib).
Frame read_bop(const std::filesystem::path& scene_dir, int image_id);

}  // namespace mcpl::scene

// The scene generator: frames that can be rendered again from their annotations, the same bytes
// for the same seed, the target visible, and the committed default set consistent.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "mcpl/datagen/scenes.hpp"
#include "mcpl/datagen/tools.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace mcpl::datagen {
namespace {

namespace fs = std::filesystem;

std::vector<LibraryObject> library() {
  std::vector<LibraryObject> lib;
  for (const auto& name : tool_names()) {
    LibraryObject o;
    o.name = name;
    o.urdf = fs::path(MCPL_SOURCE_DIR) / "data/objects" / name / (name + ".urdf");
    o.model = model::load_urdf(o.urdf);
    lib.push_back(std::move(o));
  }
  return lib;
}

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mcpl_scenes_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

// Pixels where two depth images differ by more than 1 mm.
int differing(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  return cv::countNonZero(d > 1);
}

TEST(SceneGenerator, EveryToolGivesAFrameThatRendersAgainFromItsAnnotations) {
  SceneGenerator gen(library(), SceneOptions{});
  const fs::path out = fresh("render");
  DatasetSpec spec;
  spec.targets = tool_names();
  spec.scenes = 1;
  spec.seed = 11;
  write_dataset(gen, spec, out);
  const auto frames = scene::list_toolparts(out);
  ASSERT_EQ(frames.size(), tool_names().size());
  for (const auto& path : frames) {
    SCOPED_TRACE(path.string());
    const scene::Frame f = scene::read_toolparts(path);
    ASSERT_NE(f.target(), nullptr);
    ASSERT_FALSE(f.depth_gt.empty());
    // Re-rendered from the poses and URDFs the annotations name: the same depth.
    const cv::Mat again = render_annotations(f, f.annotation_dir);
    EXPECT_EQ(differing(again, f.depth_gt), 0);
    // Every part of the target is annotated and seen.
    const auto m = model::load_urdf(f.annotation_dir / f.target()->urdf);
    for (const auto& part : m.parts()) {
      const auto* a = f.part(part.name);
      ASSERT_NE(a, nullptr) << part.name;
      EXPECT_GT(cv::countNonZero(f.labels == a->label), 20) << part.name;
    }
    // The observation is the ground truth with noise: close where both have a reading.
    cv::Mat both = (f.depth > 0) & (f.depth_gt > 0);
    const double valid = cv::countNonZero(both), surface = cv::countNonZero(f.depth_gt > 0);
    EXPECT_GT(valid / surface, 0.8);
    cv::Mat diff;
    cv::absdiff(f.depth, f.depth_gt, diff);
    cv::Mat big = (diff > 20) & both;
    EXPECT_LT(cv::countNonZero(big) / valid, 0.02);  // flying pixels are few
    EXPECT_GT(cv::countNonZero((f.depth == 0) & (f.depth_gt > 0)), 0);  // some readings missing
  }
  EXPECT_TRUE(fs::exists(out / "bop/test/000000/scene_gt.json"));
  EXPECT_TRUE(fs::exists(out / "labels.txt"));
  fs::remove_all(out);
}

std::map<std::string, std::string> files_of(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::string bytes(static_cast<std::size_t>(e.file_size()), '\0');
    std::ifstream(e.path(), std::ios::binary).read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    files[fs::relative(e.path(), root).string()] = bytes;
  }
  return files;
}

TEST(SceneGenerator, TheSameSeedGivesTheSameBytesAndAnotherSeedOthers) {
  const auto lib = library();
  DatasetSpec spec;
  spec.targets = {"red_pliers", "flashlight"};
  spec.scenes = 2;
  spec.seed = 7;
  const fs::path a = fresh("a"), b = fresh("b"), c = fresh("c");
  {
    SceneGenerator gen(lib, SceneOptions{});
    write_dataset(gen, spec, a);
  }
  {
    SceneGenerator gen(lib, SceneOptions{});
    write_dataset(gen, spec, b);
  }
  spec.seed = 8;
  {
    SceneGenerator gen(lib, SceneOptions{});
    write_dataset(gen, spec, c);
  }
  const auto fa = files_of(a), fb = files_of(b), fc = files_of(c);
  EXPECT_GT(fa.size(), 10u);
  EXPECT_EQ(fa, fb);
  EXPECT_NE(fa.at("images/test/red_pliers_0000000000_depth.png"), fc.at("images/test/red_pliers_0000000000_depth.png"));
  for (const auto& d : {a, b, c}) fs::remove_all(d);
}

TEST(SceneGenerator, AnUnknownTargetIsNamedWithTheKnownOnes) {
  SceneGenerator gen(library(), SceneOptions{});
  try {
    gen.generate("hammer", 0, 1, fresh("x") / "annotations");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown object 'hammer'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("clamp"), std::string::npos);
  }
}

// The committed default set (data/scenes/): every frame renders again to its ground truth.
TEST(CommittedScenes, EveryFrameRendersAgainToItsGroundTruth) {
  const fs::path root = fs::path(MCPL_SOURCE_DIR) / "data/scenes";
  const auto frames = scene::list_toolparts(root);
  ASSERT_GE(frames.size(), 12u);
  std::map<std::string, int> per_target;
  for (const auto& path : frames) {
    SCOPED_TRACE(path.string());
    const scene::Frame f = scene::read_toolparts(path);
    ASSERT_NE(f.target(), nullptr);
    ++per_target[f.target()->name];
    EXPECT_EQ(differing(render_annotations(f, f.annotation_dir), f.depth_gt), 0);
  }
  for (const auto& name : tool_names()) EXPECT_GE(per_target[name], 2) << name;
}

}  // namespace
}  // namespace mcpl::datagen

// The scene generator: frames that can be rendered again from their annotations, the same bytes
// for the same seed, the target visible, and the committed default set consistent.
#include <gtest/gtest.h>

#include <cctype>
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

// An object of any size: a 1.1 m arm (URDF of boxes) is seen from as far as it needs to fit the
// view, every vertex of it inside the image; one too large for the depth images' range is refused
// with a message that says why.
const char* const kArm = R"(<robot name="arm">
  <link name="arm_base"><visual><geometry><box size="0.35 0.35 0.2"/></geometry></visual></link>
  <link name="arm_upper"><visual><origin xyz="0 0 0.25"/><geometry><box size="0.14 0.14 0.5"/></geometry></visual></link>
  <link name="arm_fore"><visual><origin xyz="0 0 0.2"/><geometry><box size="0.1 0.1 0.4"/></geometry></visual></link>
  <joint name="shoulder" type="revolute"><parent link="arm_base"/><child link="arm_upper"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="0.3" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="arm_upper"/><child link="arm_fore"/><origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="0.3" effort="1" velocity="1"/></joint>
</robot>
)";

LibraryObject arm(const fs::path& dir, const std::string& name, double scale) {
  fs::create_directories(dir);
  std::string text = kArm;
  if (scale != 1.0) {  // every length times scale
    std::string out;
    for (std::size_t i = 0; i < text.size();) {
      if ((std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.') && i > 0 && (text[i - 1] == '"' || text[i - 1] == ' ')) {
        std::size_t j = i;
        while (j < text.size() && (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '.')) ++j;
        out += std::to_string(std::stod(text.substr(i, j - i)) * scale);
        i = j;
      } else {
        out += text[i++];
      }
    }
    text = out;
  }
  LibraryObject o;
  o.name = name;
  o.urdf = dir / (name + ".urdf");
  std::ofstream(o.urdf) << text;
  o.model = model::load_urdf(o.urdf);
  return o;
}

TEST(SceneGenerator, ALargeObjectIsSeenFromAsFarAsItNeedsToFitTheView) {
  const fs::path out = fresh("large");
  std::vector<LibraryObject> lib = library();
  lib.push_back(arm(out / "objects", "arm", 1.0));
  SceneGenerator gen(lib, SceneOptions{});
  DatasetSpec spec;
  spec.targets = {"arm"};
  spec.scenes = 4;
  spec.seed = 5;
  write_dataset(gen, spec, out / "set");
  const auto frames = scene::list_toolparts(out / "set");
  ASSERT_EQ(frames.size(), 4u);
  for (const auto& path : frames) {
    SCOPED_TRACE(path.string());
    const scene::Frame f = scene::read_toolparts(path);
    ASSERT_NE(f.target(), nullptr);
    EXPECT_EQ(f.target()->name, "arm");
    const auto m = model::load_urdf(f.annotation_dir / f.target()->urdf);
    for (const auto& part : m.parts()) {
      const auto* a = f.part(part.name);
      ASSERT_NE(a, nullptr) << part.name;
      for (const auto& v : part.mesh.vertices) {
        const Eigen::Vector3d c = a->camera_T_part * v.cast<double>();
        ASSERT_GT(c.z(), 0.5) << part.name;  // in front, and farther than a hand tool's 0.55 m at most
        const double u = f.camera.fx * c.x() / c.z() + f.camera.cx, w = f.camera.fy * c.y() / c.z() + f.camera.cy;
        EXPECT_TRUE(u >= 0 && u < f.camera.width && w >= 0 && w < f.camera.height) << part.name << " projects to (" << u << ", " << w << ")";
      }
      EXPECT_GT(cv::countNonZero(f.labels == a->label), 20) << part.name;
    }
  }
  // Two hundred times as large: it would have to be seen from farther than depth images reach.
  std::vector<LibraryObject> huge = library();
  huge.push_back(arm(out / "objects", "tower", 200.0));
  SceneGenerator big(huge, SceneOptions{});
  try {
    (void)big.generate("tower", 0, 1, out / "tower");
    ADD_FAILURE() << "a 220 m object accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'tower' is too large"), std::string::npos) << e.what();
  }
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

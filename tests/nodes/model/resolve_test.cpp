// Mesh file names as URDF authors write them: relative, file://, package:// through an explicit
// package path or ROS_PACKAGE_PATH.
#include <cstdlib>
#include <optional>

#include "test_util.hpp"

namespace mcpl::model::test {
namespace {

// Sets ROS_PACKAGE_PATH for one test and restores it after.
class RosPackagePath {
 public:
  explicit RosPackagePath(const std::optional<std::string>& value) {
    if (const char* old = std::getenv("ROS_PACKAGE_PATH")) old_ = old;
    if (value)
      ::setenv("ROS_PACKAGE_PATH", value->c_str(), 1);
    else
      ::unsetenv("ROS_PACKAGE_PATH");
  }
  ~RosPackagePath() {
    if (old_)
      ::setenv("ROS_PACKAGE_PATH", old_->c_str(), 1);
    else
      ::unsetenv("ROS_PACKAGE_PATH");
  }
  RosPackagePath(const RosPackagePath&) = delete;
  RosPackagePath& operator=(const RosPackagePath&) = delete;

 private:
  std::optional<std::string> old_;
};

std::string one_mesh(const std::string& filename) { return robot(mesh_link("part", filename)); }

LoadOptions only_paths(std::vector<fs::path> paths) {
  LoadOptions o;
  o.packages.package_paths = std::move(paths);
  o.packages.use_ros_package_path = false;
  o.packages.use_ament_prefix_path = false;
  return o;
}

TEST(Resolve, RelativeToTheUrdfFileNotTheWorkingDirectory) {
  ScratchDir dir;
  write_binary_stl(dir / "robot/meshes/cube.stl", unit_cube());
  write_file(dir / "robot/urdf/r.urdf", one_mesh("../meshes/cube.stl"));
  const auto m = load_urdf(dir / "robot/urdf/r.urdf");
  EXPECT_EQ(m.parts()[0].triangle_count(), 12u);
  EXPECT_EQ(fs::path(m.parts()[0].sources[0]), dir / "robot/meshes/cube.stl");
}

TEST(Resolve, AbsolutePathAndFileUriWithPercentEscapes) {
  ScratchDir dir;
  write_ascii_stl(dir / "with space/tet.stl", tetrahedron());
  const std::string abs = (dir / "with space/tet.stl").string();
  EXPECT_EQ(parse(one_mesh(abs)).parts()[0].triangle_count(), 4u);
  std::string escaped = abs;
  escaped.replace(escaped.find(' '), 1, "%20");
  const auto m = parse(one_mesh("file://" + escaped));
  EXPECT_EQ(m.parts()[0].triangle_count(), 4u);
  EXPECT_EQ(fs::path(m.parts()[0].sources[0]), fs::path(abs));
}

TEST(Resolve, FileUriWithoutAbsolutePathIsRelativeToTheUrdf) {
  ScratchDir dir;
  write_obj_cube(dir / "meshes/cube.obj");
  write_file(dir / "r.urdf", one_mesh("file://meshes/cube.obj"));
  EXPECT_EQ(load_urdf(dir / "r.urdf").parts()[0].triangle_count(), 12u);
}

TEST(Resolve, PackageAsADirectoryOfAPackagePath) {
  ScratchDir dir;
  write_binary_stl(dir / "pkgs/my_tools/meshes/cube.stl", unit_cube());
  const auto m = parse(one_mesh("package://my_tools/meshes/cube.stl"), only_paths({dir / "pkgs"}));
  EXPECT_EQ(m.parts()[0].triangle_count(), 12u);
  EXPECT_EQ(fs::path(m.parts()[0].sources[0]), dir / "pkgs/my_tools/meshes/cube.stl");
}

TEST(Resolve, PackageFoundByItsPackageXmlBelowARoot) {
  ScratchDir dir;
  // The directory is not named after the package: package.xml says the name.
  write_file(dir / "ws/src/tools_repo/package.xml",
             "<?xml version=\"1.0\"?>\n<package format=\"3\">\n  <name> bar_clamp </name>\n"
             "  <version>1.0.0</version>\n</package>\n");
  write_ply_pyramid(dir / "ws/src/tools_repo/meshes/jaw.ply");
  const auto m = parse(one_mesh("package://bar_clamp/meshes/jaw.ply"), only_paths({dir / "ws"}));
  EXPECT_EQ(m.parts()[0].triangle_count(), 6u);
  const auto found = find_package("bar_clamp", {{dir / "ws", "test"}});
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(*found, dir / "ws/src/tools_repo");
}

TEST(Resolve, PackagePathItselfMayBeThePackage) {
  ScratchDir dir;
  write_ascii_stl(dir / "clamp/meshes/bar.stl", tetrahedron());
  EXPECT_EQ(parse(one_mesh("package://clamp/meshes/bar.stl"), only_paths({dir / "clamp"})).parts()[0].triangle_count(),
            4u);
}

TEST(Resolve, RosPackagePathIsColonSeparatedAndSearchedInOrder) {
  ScratchDir dir;
  write_ascii_stl(dir / "first/tools/meshes/m.stl", tetrahedron());  // 4 triangles
  write_binary_stl(dir / "second/tools/meshes/m.stl", unit_cube());  // 12 triangles
  write_binary_stl(dir / "second/other/meshes/o.stl", unit_cube());
  const RosPackagePath env((dir / "nonexistent").string() + "::" + (dir / "first").string() + ":" +
                           (dir / "second").string());
  EXPECT_EQ(parse(one_mesh("package://tools/meshes/m.stl")).parts()[0].triangle_count(), 4u);
  EXPECT_EQ(parse(one_mesh("package://other/meshes/o.stl")).parts()[0].triangle_count(), 12u);
  // An explicit package path (--package-path) comes before ROS_PACKAGE_PATH.
  LoadOptions o;
  o.packages.package_paths = {dir / "second"};
  EXPECT_EQ(parse(one_mesh("package://tools/meshes/m.stl"), o).parts()[0].triangle_count(), 12u);
  const auto roots = package_search_roots(o.packages);
  ASSERT_EQ(roots.size(), 4u);
  EXPECT_EQ(roots[0].origin, "package path");
  EXPECT_EQ(roots[1].origin, "ROS_PACKAGE_PATH");
  EXPECT_EQ(roots[2].path, dir / "first");
}

TEST(Resolve, UnresolvedPackageListsWhereItLooked) {
  ScratchDir dir;
  fs::create_directories(dir / "pkgs");
  const RosPackagePath env((dir / "ros").string());
  LoadOptions o;
  o.packages.package_paths = {dir / "pkgs"};
  try {
    (void)parse_urdf(one_mesh("package://ghost/meshes/x.stl"), dir / "ghost.urdf", o);
    FAIL() << "no error";
  } catch (const ModelError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("ghost.urdf"), std::string::npos) << w;
    EXPECT_NE(w.find("link 'part'"), std::string::npos) << w;
    EXPECT_NE(w.find("package 'ghost' not found"), std::string::npos) << w;
    EXPECT_NE(w.find((dir / "pkgs").string() + " (package path)"), std::string::npos) << w;
    EXPECT_NE(w.find((dir / "ros").string() + " (ROS_PACKAGE_PATH, not a directory)"), std::string::npos) << w;
  }
}

TEST(Resolve, PackageWithoutAnySearchPathSaysSo) {
  const RosPackagePath env(std::nullopt);
  LoadOptions o;
  o.packages.use_ament_prefix_path = false;
  try {
    (void)parse(one_mesh("package://ghost/x.stl"), o);
    FAIL() << "no error";
  } catch (const ModelError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("no package search path"), std::string::npos) << w;
    EXPECT_NE(w.find("link 'part'"), std::string::npos) << w;
  }
}

TEST(Resolve, UriForms) {
  const PackageSearch none{{}, false};
  EXPECT_EQ(resolve_uri("a/b.stl", "/base", none), fs::path("/base/a/b.stl"));
  EXPECT_EQ(resolve_uri("/abs/b.stl", "/base", none), fs::path("/abs/b.stl"));
  EXPECT_EQ(resolve_uri("file:///abs/b%2Bc.stl", "/base", none), fs::path("/abs/b+c.stl"));
  EXPECT_EQ(resolve_uri("file://localhost/abs/b.stl", "/base", none), fs::path("/abs/b.stl"));
  EXPECT_THROW((void)resolve_uri("http://example.com/b.stl", "/base", none), ModelError);
  EXPECT_THROW((void)resolve_uri("package:///b.stl", "/base", none), ModelError);
  EXPECT_THROW((void)resolve_uri("package://pkg", "/base", none), ModelError);
  EXPECT_THROW((void)resolve_uri("", "/base", none), ModelError);
}

TEST(Resolve, TheCommittedTestPackageLoadsThroughPackageUris) {
  // tests/nodes/model/data/mcpl_test_gripper: a ROS-style package whose URDF names its meshes
  // (ASCII STL, OBJ, PLY, DAE) as package://mcpl_test_gripper/meshes/...
  const fs::path data = MCPL_MODEL_TEST_DATA;
  const auto m = load_urdf(data / "mcpl_test_gripper/urdf/gripper.urdf", only_paths({data}));
  ASSERT_EQ(m.parts().size(), 4u);
  EXPECT_EQ(m.parts()[0].name, "palm");
  EXPECT_EQ(m.part("palm").triangle_count(), 12u);         // palm.stl: an ASCII STL cube
  EXPECT_EQ(m.part("left_finger").triangle_count(), 12u);  // finger.obj: a cube of quads
  EXPECT_EQ(m.part("right_finger").triangle_count(), 12u);
  EXPECT_EQ(m.part("sensor").triangle_count(), 8u);  // sensor.ply (a square pyramid, 6) + lens.dae (2)
  EXPECT_EQ(m.part("sensor").sources.size(), 2u);
  ASSERT_EQ(m.edges().size(), 3u);
  EXPECT_EQ(m.edge("left_slide").type, JointType::prismatic);
  EXPECT_TRUE(m.edge("right_slide").mimic.has_value());
  EXPECT_EQ(m.edge("sensor_mount").type, JointType::fixed);
  // The fingers' scale (0.01 0.02 0.05) and the visual origin (-0.005 -0.01 0) centre them.
  const auto b = m.part("left_finger").mesh.bounds();
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3f(-0.005f, -0.01f, 0.0f), 1e-5f)) << b.min().transpose();
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3f(0.005f, 0.01f, 0.05f), 1e-5f)) << b.max().transpose();
  ASSERT_TRUE(m.part("palm").rgba.has_value());
  EXPECT_TRUE(m.part("palm").rgba->isApprox(Eigen::Vector4d(0.2, 0.2, 0.2, 1.0)));
  // Both fingers open by 0.02 (right mimics left).
  const auto p = m.forward_kinematics({{"left_slide", 0.02}});
  EXPECT_NEAR(p[m.find_part("left_finger").value()].translation().y(), 0.03 + 0.02, 1e-12);
  EXPECT_NEAR(p[m.find_part("right_finger").value()].translation().y(), -0.03 - 0.02, 1e-12);
}

TEST(Resolve, UrdfInsideItsOwnPackageNeedsNoSearchPath) {
  const fs::path data = MCPL_MODEL_TEST_DATA;
  const fs::path urdf = data / "mcpl_test_gripper/urdf/gripper.urdf";
  const auto m = load_urdf(urdf, only_paths({}));  // found above the URDF, by its package.xml
  EXPECT_EQ(m.parts().size(), 4u);
  EXPECT_EQ(fs::path(m.part("palm").sources[0]), data / "mcpl_test_gripper/meshes/palm.stl");
  LoadOptions none = only_paths({});
  none.packages.search_urdf_ancestors = false;
  EXPECT_THROW((void)load_urdf(urdf, none), ModelError);
}

TEST(Resolve, AmentPrefixPathShare) {
  ScratchDir dir;
  write_obj_cube(dir / "install/share/arm_description/meshes/link.obj");
  const char* old = std::getenv("AMENT_PREFIX_PATH");
  const std::optional<std::string> saved = old ? std::optional<std::string>(old) : std::nullopt;
  ::setenv("AMENT_PREFIX_PATH", (dir / "install").c_str(), 1);
  LoadOptions o;
  o.packages.use_ros_package_path = false;
  const auto m = parse(one_mesh("package://arm_description/meshes/link.obj"), o);
  if (saved)
    ::setenv("AMENT_PREFIX_PATH", saved->c_str(), 1);
  else
    ::unsetenv("AMENT_PREFIX_PATH");
  EXPECT_EQ(m.parts()[0].triangle_count(), 12u);
}

TEST(Resolve, TheCommittedDaeLoads) {
  const fs::path data = MCPL_MODEL_TEST_DATA;
  const Mesh m = load_mesh(data / "mcpl_test_gripper/meshes/lens.dae");
  EXPECT_EQ(m.triangle_count(), 2u);
  EXPECT_TRUE(has_vertex(m, {0.11f, 0.02f, 0.03f}));
}

}  // namespace
}  // namespace mcpl::model::test

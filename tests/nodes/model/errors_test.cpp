// Bad input: each is a ModelError whose message names the file and the element at fault.
#include <functional>

#include "test_util.hpp"

namespace mcpl::model::test {
namespace {

// The message of the ModelError f throws ("" and a test failure if it throws none).
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ModelError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a ModelError: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no error";
  return {};
}

::testing::AssertionResult mentions(const std::string& message, const std::vector<std::string>& fragments) {
  for (const auto& f : fragments)
    if (message.find(f) == std::string::npos)
      return ::testing::AssertionFailure() << "'" << f << "' is not in: " << message;
  return ::testing::AssertionSuccess();
}

// Writes the URDF into a scratch directory and loads it from there.
struct UrdfFile {
  ScratchDir dir;
  fs::path path;
  explicit UrdfFile(const std::string& xml, const std::string& name = "bad.urdf") : path(dir / name) {
    write_file(path, xml);
  }
  std::string error(const LoadOptions& o = {}) const {
    return error_of([&] { (void)load_urdf(path, o); });
  }
};

const std::string kLimit = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";

TEST(Errors, MissingUrdfFile) {
  EXPECT_TRUE(mentions(error_of([] { (void)load_urdf("/nonexistent/dir/robot.urdf"); }),
                       {"/nonexistent/dir/robot.urdf", "URDF file not found"}));
}

TEST(Errors, MalformedXmlNamesTheLineAndTheElementNearIt) {
  const UrdfFile f("<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\">\n</robot>\n");
  EXPECT_TRUE(mentions(f.error(), {"bad.urdf:5:", "near link 'b'", "malformed XML"}));
}

TEST(Errors, EmptyFileAndNonUrdfXml) {
  EXPECT_TRUE(mentions(UrdfFile("").error(), {"bad.urdf", "malformed XML"}));
  EXPECT_TRUE(mentions(UrdfFile("<sdf version=\"1.6\"><model name=\"m\"/></sdf>\n").error(),
                       {"bad.urdf", "<sdf>", "not a URDF"}));
}

TEST(Errors, UrdfdomsReasonIsGivenWithTheJoint) {
  // A revolute joint without <limit>: urdfdom refuses it.
  const UrdfFile no_limit(robot(box_link("a") + box_link("b") + joint("hinge", "revolute", "a", "b")));
  EXPECT_TRUE(mentions(no_limit.error(), {"bad.urdf", "joint 'hinge'", "rejected by urdfdom", "does not specify limits"}));
  // A joint naming a link that does not exist.
  const UrdfFile dangling(robot(box_link("a") + joint("j", "fixed", "a", "ghost")));
  EXPECT_TRUE(mentions(dangling.error(), {"bad.urdf", "joint 'j'", "ghost"}));
  // Two root links.
  const UrdfFile two_roots(robot(box_link("a") + box_link("b")));
  EXPECT_TRUE(mentions(two_roots.error(), {"bad.urdf", "robot 'test_robot'", "Two root links"}));
}

TEST(Errors, VisualUrdfdomDropsIsAnErrorNotASilentlyMissingPart) {
  // urdfdom logs "could not parse visual element" and returns a model without that visual;
  // the object would silently lose its part (or, here, have none).
  const UrdfFile f(robot("  <link name=\"jaw\"><visual><origin xyz=\"1 2\"/><geometry><box size=\"1 1 1\"/>"
                         "</geometry></visual></link>\n"));
  EXPECT_TRUE(mentions(f.error(), {"bad.urdf", "link 'jaw'", "rejected by urdfdom", "2 elements but 3 expected"}));
}

TEST(Errors, InvertedLimits) {
  const UrdfFile f(robot(box_link("bar") + box_link("jaw") +
                         joint("slide", "prismatic", "bar", "jaw",
                               "<limit lower=\"0.2\" upper=\"0.06\" effort=\"1\" velocity=\"1\"/>")));
  EXPECT_TRUE(mentions(f.error(), {"bad.urdf:", "joint 'slide'", "inverted limits: lower 0.2 > upper 0.06"}));
}

TEST(Errors, MissingMesh) {
  const UrdfFile f(robot(mesh_link("jaw", "meshes/jaw.stl")));
  EXPECT_TRUE(mentions(f.error(), {"bad.urdf", "link 'jaw'", "meshes/jaw.stl", "mesh file not found"}));
}

TEST(Errors, TruncatedBinaryStl) {
  UrdfFile f(robot(mesh_link("jaw", "jaw.stl")));
  auto tris = unit_cube();
  tris.resize(5);
  write_binary_stl(f.dir / "jaw.stl", tris, /*declared*/ 12);
  EXPECT_TRUE(mentions(f.error(), {"bad.urdf", "link 'jaw'", "jaw.stl", "cannot read the mesh"}));
}

TEST(Errors, GarbageBytesInEveryFormat) {
  for (const std::string ext : {"stl", "ply", "dae", "obj"}) {
    UrdfFile f(robot(mesh_link("jaw", "jaw." + ext)));
    std::string junk;
    for (int i = 0; i < 300; ++i) junk.push_back(static_cast<char>((i * 7919 + 13) % 251 + 1));
    write_file(f.dir / ("jaw." + ext), junk);
    EXPECT_TRUE(mentions(f.error(), {"bad.urdf", "link 'jaw'", "jaw." + ext})) << ext;
  }
}

TEST(Errors, MeshWithoutTriangles) {
  UrdfFile f(robot(mesh_link("wire", "wire.obj")));
  write_file(f.dir / "wire.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n");
  EXPECT_TRUE(mentions(f.error(), {"bad.urdf", "link 'wire'", "wire.obj"}));
}

TEST(Errors, UnknownMeshFormat) {
  UrdfFile f(robot(mesh_link("jaw", "jaw.xyz")));
  write_file(f.dir / "jaw.xyz", "not a mesh\n");
  EXPECT_TRUE(mentions(f.error(), {"bad.urdf", "link 'jaw'", "jaw.xyz", "cannot read the mesh"}));
}

TEST(Errors, EmptyMeshFile) {
  UrdfFile f(robot(mesh_link("jaw", "jaw.stl")));
  write_file(f.dir / "jaw.stl", "");
  EXPECT_TRUE(mentions(f.error(), {"bad.urdf", "link 'jaw'", "jaw.stl", "empty"}));
}

TEST(Errors, UnresolvablePackage) {
  LoadOptions o;
  o.packages.package_paths = {"/nonexistent/pkgs"};
  o.packages.use_ros_package_path = false;
  o.packages.use_ament_prefix_path = false;
  const UrdfFile f(robot(mesh_link("jaw", "package://tools/meshes/jaw.stl")));
  EXPECT_TRUE(mentions(f.error(o), {"bad.urdf", "link 'jaw'", "package 'tools' not found", "/nonexistent/pkgs"}));
}

TEST(Errors, UnsupportedUriScheme) {
  const UrdfFile f(robot(mesh_link("jaw", "http://example.com/jaw.stl")));
  EXPECT_TRUE(mentions(f.error(), {"bad.urdf", "link 'jaw'", "unsupported URI scheme 'http://'"}));
}

TEST(Errors, NoMeshAtAll) {
  const UrdfFile f(robot(bare_link("a") + bare_link("b") + joint("j", "fixed", "a", "b"), "empty_bot"));
  EXPECT_TRUE(mentions(f.error(), {"bad.urdf", "robot 'empty_bot'", "no link has a visual"}));
}

TEST(Errors, ZeroMeshScale) {
  const UrdfFile f(robot("  <link name=\"flat\"><visual><geometry><mesh filename=\"x.stl\" scale=\"1 0 1\"/>"
                         "</geometry></visual></link>\n"));
  EXPECT_TRUE(mentions(f.error(), {"bad.urdf", "link 'flat'", "zero component"}));
}

TEST(Errors, ZeroAxis) {
  const UrdfFile f(robot(box_link("a") + box_link("b") +
                         joint("j", "revolute", "a", "b", "<axis xyz=\"0 0 0\"/>" + kLimit)));
  EXPECT_TRUE(mentions(f.error(), {"bad.urdf", "joint 'j'", "zero vector"}));
}

TEST(Errors, TwoMovableJointsInOneChain) {
  const UrdfFile f(robot(box_link("a") + bare_link("m") + box_link("b") + joint("j1", "revolute", "a", "m", kLimit) +
                         joint("j2", "prismatic", "m", "b", kLimit)));
  EXPECT_TRUE(mentions(f.error(), {"bad.urdf", "joint chain a -> j1 -> m -> j2 -> b", "2 movable joints",
                                   "joint 'j1' (revolute)", "joint 'j2' (prismatic)"}));
}

TEST(Errors, FloatingJointBetweenParts) {
  const UrdfFile f(robot(box_link("a") + box_link("b") + joint("loose", "floating", "a", "b")));
  EXPECT_TRUE(mentions(f.error(), {"bad.urdf", "joint 'loose'", "floating is not supported"}));
}

TEST(Errors, PartsInSeparateTrees) {
  const UrdfFile f(robot(bare_link("world") + box_link("left") + box_link("right") +
                         joint("wl", "fixed", "world", "left") + joint("wr", "fixed", "world", "right")));
  EXPECT_TRUE(mentions(f.error(), {"bad.urdf", "robot 'test_robot'", "2 separate trees", "'left', 'right'", "'world'"}));
}

TEST(Errors, NonPositiveBox) {
  const UrdfFile f(robot(box_link("crate", "1 -1 1")));
  EXPECT_TRUE(mentions(f.error(), {"bad.urdf", "link 'crate'", "box size must be positive"}));
}

struct NonFinite {
  std::string label;
  std::string xml;
  std::vector<std::string> fragments;
};

// gtest names the case by its label (instead of dumping the struct's bytes).
void PrintTo(const NonFinite& n, std::ostream* os) { *os << n.label; }

class ErrorsNonFinite : public ::testing::TestWithParam<NonFinite> {};

TEST_P(ErrorsNonFinite, IsRejectedNamingTheElementAndTheAttribute) {
  const UrdfFile f(GetParam().xml);
  auto fragments = GetParam().fragments;
  fragments.push_back("bad.urdf:");
  EXPECT_TRUE(mentions(f.error(), fragments));
}

const std::string kTwoBoxes = box_link("a") + box_link("b");

INSTANTIATE_TEST_SUITE_P(
    EveryNumber, ErrorsNonFinite,
    ::testing::Values(
        NonFinite{"JointOrigin",
                  robot(kTwoBoxes + joint("j", "fixed", "a", "b", "<origin xyz=\"0 nan 0\"/>")),
                  {"joint 'j'", "origin xyz=\"0 nan 0\"", "'nan' is not a finite number"}},
        NonFinite{"JointRpy",
                  robot(kTwoBoxes + joint("j", "fixed", "a", "b", "<origin rpy=\"inf 0 0\"/>")),
                  {"joint 'j'", "origin rpy", "'inf' is not a finite number"}},
        NonFinite{"Axis",
                  robot(kTwoBoxes + joint("j", "revolute", "a", "b", "<axis xyz=\"0 0 -inf\"/>" + kLimit)),
                  {"joint 'j'", "axis xyz", "'-inf'"}},
        NonFinite{"Limit",
                  robot(kTwoBoxes + joint("j", "revolute", "a", "b",
                                          "<limit lower=\"0\" upper=\"1e999\" effort=\"1\" velocity=\"1\"/>")),
                  {"joint 'j'", "limit upper=\"1e999\"", "out of the range"}},
        NonFinite{"MeshScale",
                  robot("  <link name=\"m\"><visual><geometry><mesh filename=\"x.stl\" scale=\"1 NaN 1\"/>"
                        "</geometry></visual></link>\n"),
                  {"link 'm'", "visual/geometry/mesh scale", "'NaN'"}},
        NonFinite{"VisualOrigin",
                  robot("  <link name=\"v\"><visual><origin xyz=\"0 0 0\" rpy=\"0 nan 0\"/><geometry>"
                        "<box size=\"1 1 1\"/></geometry></visual></link>\n"),
                  {"link 'v'", "visual/origin rpy"}},
        NonFinite{"Cylinder",
                  robot("  <link name=\"c\"><visual><geometry><cylinder radius=\"inf\" length=\"1\"/>"
                        "</geometry></visual></link>\n"),
                  {"link 'c'", "visual/geometry/cylinder radius"}},
        NonFinite{"NotANumber",
                  robot(kTwoBoxes + joint("j", "fixed", "a", "b", "<origin xyz=\"0 zero 0\"/>")),
                  {"joint 'j'", "'zero' is not a number"}},
        NonFinite{"MaterialColour",
                  robot("  <material name=\"glow\"><color rgba=\"1 1 nan 1\"/></material>\n" + box_link("a")),
                  {"material 'glow'", "color rgba"}}),
    [](const ::testing::TestParamInfo<NonFinite>& p) { return p.param.label; });

}  // namespace
}  // namespace mcpl::model::test

// The six generated tools: their URDFs (read back with urdfdom), their meshes (read back with the
// test's own STL reader), their kinematics at the joint limits, the determinism of the generator,
// and the committed data/objects/ against a fresh generation.
#include <gtest/gtest.h>
#include <unistd.h>
#include <urdf_parser/urdf_parser.h>

#include <filesystem>
#include <functional>
#include <numbers>
#include <set>

#include "mcpl/datagen/tools.hpp"
#include "mesh_check.hpp"

namespace {
namespace fs = std::filesystem;
using namespace mcpl::datagen;
using mcpl::test::StlMesh;

const fs::path kCommitted = fs::path(MCPL_SOURCE_DIR) / "data" / "objects";

// A fresh folder per test case (ctest runs the cases as parallel processes).
fs::path scratch(const std::string& what) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path p = fs::temp_directory_path() / ("mcpl_tools_" + std::string(info->name()) + "_" + what + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

// The tools generated once per test process into a folder, as the CLI does, for the read-back
// tests; removed when the process's tests end.
const fs::path kGenerated = fs::temp_directory_path() / ("mcpl_tools_generated_" + std::to_string(::getpid()));
const fs::path& generated() {
  static const bool once = [] {
    fs::remove_all(kGenerated);
    write_objects(make_tools({}), kGenerated);
    return true;
  }();
  (void)once;
  return kGenerated;
}
struct RemoveGenerated : ::testing::Environment {
  void TearDown() override { fs::remove_all(kGenerated); }
};
[[maybe_unused]] const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new RemoveGenerated);

struct ExpectedJoint {
  std::string name;
  int type;  // urdf::Joint::FIXED, REVOLUTE, PRISMATIC
  std::string parent, child;
  double lower, upper;
};
struct ExpectedPart {
  std::string name;
  Eigen::Vector3d size;  // bounding box in the part frame (m), within 1.5 mm
};
struct ExpectedTool {
  std::string name;
  std::vector<ExpectedPart> parts;
  std::vector<ExpectedJoint> joints;
  Eigen::Vector3d size_closed;  // the assembled tool at its lower limits (m), within 2 mm
};

std::vector<ExpectedTool> expected() {
  using urdf::Joint;
  const auto pliers = [](const std::string& n, Eigen::Vector3d pinch, Eigen::Vector3d handle, double open, Eigen::Vector3d size) {
    return ExpectedTool{n,
                        {{n + "_pinch_left", pinch}, {n + "_handle_left", handle}, {n + "_pinch_right", pinch}, {n + "_handle_right", handle}},
                        {{n + "_handle_left_fixed", Joint::FIXED, n + "_pinch_left", n + "_handle_left", 0, 0},
                         {n + "_pivot", Joint::REVOLUTE, n + "_pinch_left", n + "_pinch_right", 0, open},
                         {n + "_handle_right_fixed", Joint::FIXED, n + "_pinch_right", n + "_handle_right", 0, 0}},
                        size};
  };
  return {
      {"clamp",
       {{"clamp_bar", {0.300, 0.019, 0.0065}},
        {"clamp_top_clamp", {0.036, 0.112, 0.032}},
        {"clamp_bottom_clamp", {0.026, 0.112, 0.032}},
        {"clamp_handle", {0.060, 0.149, 0.034}}},
       {{"clamp_top_clamp_fixed", Joint::FIXED, "clamp_bar", "clamp_top_clamp", 0, 0},
        {"clamp_slide", Joint::PRISMATIC, "clamp_bar", "clamp_bottom_clamp", 0.06, 0.20},
        {"clamp_handle_fixed", Joint::FIXED, "clamp_bottom_clamp", "clamp_handle", 0, 0}},
       {0.308, 0.149, 0.034}},
      pliers("grey_pliers", {0.0515, 0.023, 0.0109}, {0.1335, 0.0285, 0.0138}, 0.5, {0.168, 0.059, 0.0138}),
      pliers("red_pliers", {0.0555, 0.027, 0.0129}, {0.1564, 0.0325, 0.0148}, 0.5, {0.192, 0.0676, 0.0148}),
      pliers("longnose_pliers", {0.0815, 0.019, 0.0100}, {0.1296, 0.0272, 0.0126}, 0.45, {0.197, 0.0563, 0.0126}),
      {"screwdriver",
       {{"screwdriver_handle", {0.100, 0.0277, 0.029}}, {"screwdriver_tip", {0.115, 0.0069, 0.006}}},
       {{"screwdriver_tip_fixed", Joint::FIXED, "screwdriver_handle", "screwdriver_tip", 0, 0}},
       {0.200, 0.0277, 0.029}},
      {"flashlight",
       {{"flashlight_base", {0.137, 0.026, 0.026}}, {"flashlight_light", {0.054, 0.040, 0.040}}},
       {{"flashlight_light_fixed", Joint::FIXED, "flashlight_base", "flashlight_light", 0, 0}},
       {0.187, 0.040, 0.040}},
  };
}

void PrintTo(const ExpectedTool& e, std::ostream* os) { *os << e.name; }

StlMesh load_stl(const fs::path& p) {
  std::string err;
  auto m = mcpl::test::parse_binary_stl(mcpl::test::read_all(p.string()), err);
  EXPECT_TRUE(m) << p << ": " << err;
  return m ? *m : StlMesh{};
}

// Forward kinematics from what urdfdom read, written apart from the generator's.
Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}
std::map<std::string, Eigen::Isometry3d> urdf_poses(const urdf::ModelInterface& model, const std::map<std::string, double>& q) {
  std::map<std::string, Eigen::Isometry3d> poses;
  std::function<void(const urdf::Link&, const Eigen::Isometry3d&)> walk = [&](const urdf::Link& l, const Eigen::Isometry3d& T) {
    poses[l.name] = T;
    for (const auto& j : l.child_joints) {
      Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
      const double v = q.count(j->name) ? q.at(j->name) : 0.0;
      const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
      if (j->type == urdf::Joint::REVOLUTE) motion.linear() = Eigen::AngleAxisd(v, axis).toRotationMatrix();
      if (j->type == urdf::Joint::PRISMATIC) motion.translation() = axis * v;
      walk(*model.getLink(j->child_link_name), T * to_eigen(j->parent_to_joint_origin_transform) * motion);
    }
  };
  walk(*model.getRoot(), Eigen::Isometry3d::Identity());
  return poses;
}

struct Loaded {
  urdf::ModelInterfaceSharedPtr model;
  std::map<std::string, StlMesh> meshes;  // by link name
};
Loaded load_tool(const std::string& name) {
  Loaded l;
  const fs::path urdf = generated() / name / (name + ".urdf");
  l.model = urdf::parseURDFFile(urdf.string());
  EXPECT_TRUE(l.model) << urdf;
  if (!l.model) return l;
  std::vector<urdf::LinkSharedPtr> links;
  l.model->getLinks(links);
  for (const auto& link : links) {
    const auto* mesh = link->visual ? dynamic_cast<const urdf::Mesh*>(link->visual->geometry.get()) : nullptr;
    EXPECT_TRUE(mesh) << link->name << " has no visual mesh";
    if (mesh) l.meshes[link->name] = load_stl(urdf.parent_path() / mesh->filename);
  }
  return l;
}

std::vector<Eigen::Vector3d> placed(const StlMesh& m, const Eigen::Isometry3d& T) {
  std::vector<Eigen::Vector3d> v;
  for (const auto& p : m.vertices) v.push_back(T * p);
  return v;
}

// Vertices of `a` pushed 0.3 mm into `a` that lie inside `b` (both placed in the root frame).
int interpenetrating(const StlMesh& a, const Eigen::Isometry3d& Ta, const StlMesh& b, const Eigen::Isometry3d& Tb) {
  const auto normals = mcpl::test::vertex_normals(a);
  const Eigen::Isometry3d a_in_b = Tb.inverse() * Ta;
  const Eigen::AlignedBox3d bb = mcpl::test::bounds(b);
  int inside = 0;
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    const Eigen::Vector3d p = a_in_b * (a.vertices[i] - 0.0003 * normals[i]);
    if (bb.contains(p) && mcpl::test::winding(b, p) > 0) ++inside;
  }
  return inside;
}

class EachTool : public ::testing::TestWithParam<ExpectedTool> {};

TEST_P(EachTool, UrdfParsesWithTheExpectedLinksAndJoints) {
  const ExpectedTool& e = GetParam();
  const Loaded l = load_tool(e.name);
  ASSERT_TRUE(l.model);
  EXPECT_EQ(l.model->getName(), e.name);
  std::vector<urdf::LinkSharedPtr> links;
  l.model->getLinks(links);
  std::set<std::string> names;
  for (const auto& link : links) names.insert(link->name);
  std::set<std::string> want;
  for (const auto& p : e.parts) want.insert(p.name);
  EXPECT_EQ(names, want);
  EXPECT_EQ(l.model->getRoot()->name, e.parts.front().name);
  EXPECT_EQ(l.model->joints_.size(), e.joints.size());
  for (const auto& ej : e.joints) {
    const auto j = l.model->getJoint(ej.name);
    ASSERT_TRUE(j) << ej.name;
    EXPECT_EQ(j->type, ej.type) << ej.name;
    EXPECT_EQ(j->parent_link_name, ej.parent) << ej.name;
    EXPECT_EQ(j->child_link_name, ej.child) << ej.name;
    if (ej.type != urdf::Joint::FIXED) {
      ASSERT_TRUE(j->limits) << ej.name;
      EXPECT_DOUBLE_EQ(j->limits->lower, ej.lower) << ej.name;
      EXPECT_DOUBLE_EQ(j->limits->upper, ej.upper) << ej.name;
      EXPECT_GT(j->limits->effort, 0);
      EXPECT_GT(j->limits->velocity, 0);
    }
  }
  for (const auto& link : links) {
    ASSERT_TRUE(link->visual && link->visual->material) << link->name;
    const auto& c = link->visual->material->color;
    EXPECT_EQ(c.a, 1.0f) << link->name;
    EXPECT_TRUE(c.r >= 0 && c.r <= 1 && c.g >= 0 && c.g <= 1 && c.b >= 0 && c.b <= 1) << link->name;
    ASSERT_TRUE(link->inertial) << link->name;
    EXPECT_GT(link->inertial->mass, 0.001) << link->name;
    EXPECT_LT(link->inertial->mass, 1.0) << link->name;
    Eigen::Matrix3d I;
    const auto& in = *link->inertial;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues().minCoeff(), 0) << link->name;
  }
}

TEST_P(EachTool, EveryMeshIsAClosedOutwardBinaryStlOfTheExpectedSize) {
  const ExpectedTool& e = GetParam();
  const Loaded l = load_tool(e.name);
  ASSERT_EQ(l.meshes.size(), e.parts.size());
  for (const auto& p : e.parts) {
    SCOPED_TRACE(p.name);
    const StlMesh& m = l.meshes.at(p.name);
    const auto t = mcpl::test::check_topology(m);
    EXPECT_TRUE(t.closed) << t.first_problem;
    EXPECT_TRUE(t.oriented) << t.first_problem;
    EXPECT_EQ(t.degenerate, 0);
    EXPECT_EQ(t.bad_normals, 0);
    EXPECT_GT(t.volume, 0);
    EXPECT_GE(m.triangles.size(), 200u);
    EXPECT_LE(m.triangles.size(), 5000u);
    const Eigen::Vector3d size = mcpl::test::bounds(m).sizes();
    EXPECT_LT((size - p.size).cwiseAbs().maxCoeff(), 0.0015) << size.transpose() << " vs " << p.size.transpose();
  }
}

TEST_P(EachTool, AssembledSizeMatchesTheRealTool) {
  const ExpectedTool& e = GetParam();
  const Loaded l = load_tool(e.name);
  ASSERT_TRUE(l.model);
  std::map<std::string, double> q;
  for (const auto& j : e.joints) q[j.name] = j.lower;
  Eigen::AlignedBox3d box;
  for (const auto& [link, T] : urdf_poses(*l.model, q))
    for (const auto& v : placed(l.meshes.at(link), T)) box.extend(v);
  EXPECT_LT((box.sizes() - e.size_closed).cwiseAbs().maxCoeff(), 0.002) << box.sizes().transpose();
}

TEST_P(EachTool, GeneratorKinematicsAgreeWithTheUrdf) {
  const ExpectedTool& e = GetParam();
  const Tool tool = make_tool(e.name);
  const Loaded l = load_tool(e.name);
  ASSERT_TRUE(l.model);
  for (double f : {0.0, 0.37, 1.0}) {
    std::map<std::string, double> q;
    for (const auto& j : e.joints) q[j.name] = j.lower + f * (j.upper - j.lower);
    const auto ours = part_poses(tool, q);
    const auto theirs = urdf_poses(*l.model, q);
    for (const auto& [name, T] : theirs) EXPECT_LT((ours.at(name).matrix() - T.matrix()).norm(), 1e-6) << name;
  }
}

TEST_P(EachTool, PartsNotRigidlyJoinedNeverInterpenetrateOverTheRange) {
  const ExpectedTool& e = GetParam();
  const Loaded l = load_tool(e.name);
  ASSERT_TRUE(l.model);
  // Pairs that may overlap: parts joined by a fixed joint (one body) and, in the clamp, the bar,
  // which runs through the sliding jaw and the handle.
  std::set<std::pair<std::string, std::string>> allowed;
  for (const auto& j : e.joints)
    if (j.type == urdf::Joint::FIXED) allowed.insert({j.parent, j.child});
  const auto may_overlap = [&](const std::string& a, const std::string& b) {
    return allowed.count({a, b}) || allowed.count({b, a}) || a == "clamp_bar" || b == "clamp_bar";
  };
  int pairs = 0;
  for (double f : {0.0, 0.5, 1.0}) {
    std::map<std::string, double> q;
    for (const auto& j : e.joints) q[j.name] = j.lower + f * (j.upper - j.lower);
    const auto poses = urdf_poses(*l.model, q);
    for (const auto& a : e.parts)
      for (const auto& b : e.parts) {
        if (a.name >= b.name || may_overlap(a.name, b.name)) continue;
        ++pairs;
        EXPECT_EQ(interpenetrating(l.meshes.at(a.name), poses.at(a.name), l.meshes.at(b.name), poses.at(b.name)), 0)
            << a.name << " enters " << b.name << " at " << f << " of the range";
        EXPECT_EQ(interpenetrating(l.meshes.at(b.name), poses.at(b.name), l.meshes.at(a.name), poses.at(a.name)), 0)
            << b.name << " enters " << a.name << " at " << f << " of the range";
      }
  }
  if (e.name.find("pliers") != std::string::npos) {
    EXPECT_EQ(pairs, 3 * 4);  // the two halves, part by part
  } else if (e.name == "clamp") {
    EXPECT_EQ(pairs, 3 * 2);  // the fixed jaw against the sliding jaw and the handle
  }
}

INSTANTIATE_TEST_SUITE_P(Tools, EachTool, ::testing::ValuesIn(expected()),
                         [](const ::testing::TestParamInfo<ExpectedTool>& p) { return p.param.name; });

TEST(Tools, TheSixAreListedInTheOrderOfThePaper) {
  EXPECT_EQ(tool_names(), (std::vector<std::string>{"clamp", "grey_pliers", "red_pliers", "longnose_pliers", "screwdriver", "flashlight"}));
}

TEST(Tools, PartClassIsTheNameWithoutTheSide) {
  EXPECT_EQ(part_class("grey_pliers_handle_left"), "grey_pliers_handle");
  EXPECT_EQ(part_class("red_pliers_pinch_right"), "red_pliers_pinch");
  EXPECT_EQ(part_class("clamp_top_clamp"), "clamp_top_clamp");
  // Every generated part's class is one of the ToolParts classes.
  const std::set<std::string> toolparts{"clamp_bar", "clamp_top_clamp", "clamp_bottom_clamp", "clamp_handle",
                                        "flashlight_base", "flashlight_light", "grey_pliers_handle", "grey_pliers_pinch",
                                        "red_pliers_handle", "red_pliers_pinch", "longnose_pliers_handle",
                                        "longnose_pliers_pinch", "screwdriver_handle", "screwdriver_tip"};
  std::set<std::string> seen;
  for (const auto& t : make_tools({}))
    for (const auto& p : t.parts) {
      EXPECT_TRUE(toolparts.count(part_class(p.name))) << p.name;
      seen.insert(part_class(p.name));
    }
  EXPECT_EQ(seen, toolparts);
}

TEST(Tools, UnknownNameIsRejectedWithTheKnownOnes) {
  try {
    make_tools({"clamp", "bogus"});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "unknown tool 'bogus'; the known tools are: clamp, grey_pliers, red_pliers, longnose_pliers, screwdriver, flashlight");
  }
  EXPECT_THROW(make_tool(""), std::invalid_argument);
  EXPECT_EQ(make_tools({"flashlight", "clamp", "flashlight"}).size(), 2u);  // duplicates once, in order
  EXPECT_EQ(make_tools({"flashlight", "clamp"}).front().name, "flashlight");
}

TEST(Tools, KinematicsRejectUnknownJointsAndValuesOutsideTheLimits) {
  const Tool clamp = make_tool("clamp");
  EXPECT_THROW(part_poses(clamp, {{"clamp_slide", 0.3}}), std::invalid_argument);
  EXPECT_THROW(part_poses(clamp, {{"nope", 0.1}}), std::invalid_argument);
  EXPECT_NO_THROW(part_poses(clamp, {{"clamp_slide", 0.2}}));
}

TEST(Clamp, SlidingJointValueIsTheDistanceBetweenThePadFaces) {
  const Loaded l = load_tool("clamp");
  ASSERT_TRUE(l.model);
  for (double q : {0.06, 0.1234, 0.20}) {
    const auto poses = urdf_poses(*l.model, {{"clamp_slide", q}});
    double top_face = 1e9, bottom_face = -1e9;
    for (const auto& v : placed(l.meshes.at("clamp_top_clamp"), poses.at("clamp_top_clamp")))
      if (v.y() < -0.04) top_face = std::min(top_face, v.x());
    for (const auto& v : placed(l.meshes.at("clamp_bottom_clamp"), poses.at("clamp_bottom_clamp")))
      if (v.y() < -0.04) bottom_face = std::max(bottom_face, v.x());
    EXPECT_NEAR(top_face - bottom_face, q, 1e-6);
    // The sliding jaw and its handle stay on the bar: the handle's housing ends before the bar does.
    double bar_end = 1e9, housing_back = 1e9;
    for (const auto& v : placed(l.meshes.at("clamp_bar"), poses.at("clamp_bar"))) bar_end = std::min(bar_end, v.x());
    for (const auto& v : placed(l.meshes.at("clamp_handle"), poses.at("clamp_handle")))
      if (std::abs(v.y()) < 0.0095) housing_back = std::min(housing_back, v.x());
    EXPECT_GT(housing_back, bar_end + 0.002) << "at q = " << q;
  }
}

TEST(Pliers, JawsMeetWhenClosedAndOpenAtTheUpperLimit) {
  for (const std::string n : {"grey_pliers", "red_pliers", "longnose_pliers"}) {
    SCOPED_TRACE(n);
    const Loaded l = load_tool(n);
    ASSERT_TRUE(l.model);
    const auto pivot = l.model->getJoint(n + "_pivot");
    ASSERT_TRUE(pivot);
    const auto jaws = [&](double q) {  // the jaw points of each pinch beyond the boss, in the root frame
      const auto poses = urdf_poses(*l.model, {{n + "_pivot", q}});
      std::pair<std::vector<Eigen::Vector3d>, std::vector<Eigen::Vector3d>> out;
      for (const auto& v : placed(l.meshes.at(n + "_pinch_left"), poses.at(n + "_pinch_left")))
        if (v.x() > 0.02) out.first.push_back(v);
      for (const auto& v : placed(l.meshes.at(n + "_pinch_right"), poses.at(n + "_pinch_right")))
        if (v.x() > 0.02 * std::cos(q)) out.second.push_back(v);
      return out;
    };
    const auto closed = jaws(0);
    double left_max = -1, right_min = 1;
    for (const auto& v : closed.first) left_max = std::max(left_max, v.y());
    for (const auto& v : closed.second) right_min = std::min(right_min, v.y());
    EXPECT_NEAR(left_max, 0, 1e-6);   // the gripping faces lie on y = 0 ...
    EXPECT_NEAR(right_min, 0, 1e-6);  // ... from both sides: closed, touching
    const auto open = jaws(pivot->limits->upper);
    Eigen::Vector3d tip_l = open.first.front(), tip_r = open.second.front();
    for (const auto& v : open.first)
      if (v.x() > tip_l.x()) tip_l = v;
    for (const auto& v : open.second)
      if (v.norm() > tip_r.norm()) tip_r = v;
    EXPECT_GT((tip_l - tip_r).norm(), 0.015);  // a realistic opening at the tips
  }
}

TEST(Pliers, TheTwoHalvesAreTheSameShape) {
  for (const std::string n : {"grey_pliers", "red_pliers", "longnose_pliers"}) {
    const auto files = tool_files(make_tool(n));
    for (const std::string part : {"pinch", "handle"}) {
      std::string l = files.at(n + "/meshes/" + n + "_" + part + "_left.stl"), r = files.at(n + "/meshes/" + n + "_" + part + "_right.stl");
      EXPECT_EQ(l.substr(80), r.substr(80)) << n << " " << part;  // all but the header (it names the part)
    }
  }
}

// The bytes of every file below `root`, by path relative to it.
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> files;
  if (!fs::exists(root)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    if (entry.is_regular_file()) files[fs::relative(entry.path(), root).generic_string()] = mcpl::test::read_all(entry.path().string());
  return files;
}

TEST(Generator, SameRunSameBytes) {
  const auto a = scratch("a"), b = scratch("b");
  write_objects(make_tools({}), a);
  write_objects(make_tools({}), b);
  const auto ta = tree(a), tb = tree(b);
  EXPECT_EQ(ta.size(), 6u + 20u + 1u);  // six URDFs, twenty meshes, the README
  EXPECT_TRUE(ta == tb);
  for (const auto& t : make_tools({}))
    for (const auto& [rel, bytes] : tool_files(t)) EXPECT_EQ(ta.at(rel), bytes) << rel;
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Generator, CommittedDataIsAFreshGeneration) {
  const auto fresh = tree(generated()), committed = tree(kCommitted);
  ASSERT_FALSE(committed.empty()) << kCommitted << " is missing: run 'mcpl objects --out data/objects'";
  for (const auto& [rel, bytes] : fresh) {
    const auto it = committed.find(rel);
    if (it == committed.end()) {
      ADD_FAILURE() << rel << " is generated but not committed in " << kCommitted;
      continue;
    }
    EXPECT_TRUE(it->second == bytes) << kCommitted / rel << " differs from a fresh generation: regenerate data/objects";
  }
  for (const auto& [rel, bytes] : committed)
    EXPECT_TRUE(fresh.count(rel)) << kCommitted / rel << " is committed but no longer generated";
}

TEST(Generator, ReadmeListsEveryPartWithItsTriangles) {
  const auto tools = make_tools({});
  const std::string readme = objects_readme(tools);
  for (const auto& t : tools) {
    EXPECT_NE(readme.find("## " + t.name + "\n"), std::string::npos) << t.name;
    for (const auto& p : t.parts)
      EXPECT_NE(readme.find("| " + p.name + " | " + part_class(p.name) + " | " + p.material), std::string::npos) << p.name;
    for (const auto& j : t.joints) EXPECT_NE(readme.find("| " + j.name + " | " + std::string(to_string(j.type))), std::string::npos);
  }
  EXPECT_NE(readme.find("| clamp_slide | prismatic | clamp_bar -> clamp_bottom_clamp"), std::string::npos);
  EXPECT_NE(readme.find("[0.06, 0.2] m"), std::string::npos);
}

TEST(Generator, WriteToAnUnwritablePlaceNamesThePath) {
  try {
    write_tool(make_tool("screwdriver"), "/proc/mcpl_nope");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/mcpl_nope/screwdriver/"), std::string::npos) << e.what();
  }
}

}  // namespace

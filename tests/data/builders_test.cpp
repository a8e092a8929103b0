// The mesh builders and the two writers of data/tools: closed, outward meshes of the right volume;
// exact, deterministic STL and URDF bytes.
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <numbers>

#include "mcpl/datagen/mesh.hpp"
#include "mcpl/datagen/stl.hpp"
#include "mcpl/datagen/urdf.hpp"
#include "mesh_check.hpp"

namespace {
using namespace mcpl::datagen;
constexpr double kPi = std::numbers::pi;

mcpl::test::StlMesh round_trip(const Mesh& m) {
  std::string err;
  auto parsed = mcpl::test::parse_binary_stl(stl_bytes(m, "test"), err);
  EXPECT_TRUE(parsed) << err;
  return parsed ? *parsed : mcpl::test::StlMesh{};
}

void expect_closed_outward(const Mesh& m) {
  const auto t = mcpl::test::check_topology(round_trip(m));
  EXPECT_TRUE(t.closed) << t.first_problem;
  EXPECT_TRUE(t.oriented) << t.first_problem;
  EXPECT_EQ(t.degenerate, 0);
  EXPECT_EQ(t.bad_normals, 0);
  EXPECT_GT(t.volume, 0);
}

// The checks the tool tests rely on do catch what they are meant to catch.
TEST(MeshChecks, DetectOpenFlippedAndInsideOutMeshes) {
  const Mesh good = revolve({{0, 0}, {0.01, 0}, {0.01, 0.02}, {0, 0.02}}, 16);
  Mesh open = good;
  open.triangles.pop_back();
  auto t = mcpl::test::check_topology(round_trip(open));
  EXPECT_FALSE(t.closed);
  Mesh flipped = good;
  std::swap(flipped.triangles[3][1], flipped.triangles[3][2]);
  t = mcpl::test::check_topology(round_trip(flipped));
  EXPECT_TRUE(t.closed);
  EXPECT_FALSE(t.oriented);
  Mesh inside_out = good;
  for (auto& tr : inside_out.triangles) std::swap(tr[1], tr[2]);
  t = mcpl::test::check_topology(round_trip(inside_out));
  EXPECT_TRUE(t.closed && t.oriented);
  EXPECT_LT(t.volume, 0);
  Mesh two = good;
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() = Vec3(0.005, 0, 0);
  Mesh moved = good;
  two.append(moved.transform(shift));
  const auto parsed = round_trip(two);
  EXPECT_EQ(mcpl::test::check_topology(parsed).shells, 2);
  EXPECT_EQ(mcpl::test::winding(parsed, Vec3(0.002, 0, 0.01)), 2);   // inside both (overlapping) shells
  EXPECT_EQ(mcpl::test::winding(parsed, Vec3(-0.008, 0, 0.01)), 1);  // inside the first only
  EXPECT_EQ(mcpl::test::winding(parsed, Vec3(0.02, 0, 0.01)), 0);
  std::string err;
  EXPECT_FALSE(mcpl::test::parse_binary_stl(stl_bytes(good, "x").substr(0, 200), err));
  EXPECT_NE(err.find("does not match"), std::string::npos);
}

TEST(MeshBuilders, RevolvedCylinderIsClosedOutwardWithItsVolume) {
  const Mesh m = revolve({{0, 0}, {0.01, 0}, {0.01, 0.05}, {0, 0.05}}, 256);
  expect_closed_outward(m);
  EXPECT_NEAR(m.signed_volume(), kPi * 0.01 * 0.01 * 0.05, 1e-3 * kPi * 0.01 * 0.01 * 0.05);
  EXPECT_EQ(m.triangles.size(), 4u * 256u);
}

TEST(MeshBuilders, RevolvedProfileWithFlatEndsAndARecess) {
  // Flat start, a lens-like recess and a pole at the end: still closed and outward.
  const Mesh m = revolve({{0.02, 0}, {0.02, 0.03}, {0.017, 0.03}, {0.017, 0.027}, {0.01, 0.027}, {0, 0.0272}}, 48,
                         [](std::size_t, double th) { return 1 - 0.05 * std::cos(8 * th); });
  expect_closed_outward(m);
}

TEST(MeshBuilders, RevolveRejectsAFlatEndReachedAgainstTheAxis) {
  EXPECT_THROW(revolve({{0.02, 0.03}, {0.02, 0}, {0, 0}}, 16), std::invalid_argument);
  EXPECT_THROW(revolve({{0, 0}, {0, 1}}, 16), std::invalid_argument);
}

TEST(MeshBuilders, SweepOfABoxLikeSectionHasTheBoxVolume) {
  SweepSpec s;
  s.path = [](double t) { return Vec3(0.1 * t, 0, 0); };
  s.shape = [](double) { return SlabShape{0, 0, 0.01, 0.005}; };
  s.s_values = uniform(5);
  s.n = 64;
  s.p = 40;  // nearly a rectangle
  const Mesh m = sweep(s);
  expect_closed_outward(m);
  EXPECT_NEAR(m.signed_volume(), 0.1 * 0.02 * 0.01, 0.02 * 0.1 * 0.02 * 0.01);
  const auto b = m.bounds();
  EXPECT_NEAR(b.sizes().x(), 0.1, 1e-12);
  EXPECT_NEAR(b.sizes().y(), 0.02, 1e-9);
  EXPECT_NEAR(b.sizes().z(), 0.01, 1e-9);
}

TEST(MeshBuilders, CurvedSweepWithRoundedEndsStaysClosedAndKeepsItsLength) {
  SweepSpec s;
  s.path = [](double t) { return Vec3(-0.1 * t, 0.02 * std::pow(std::sin(kPi * t), 2), 0); };  // straight at both ends
  s.shape = [](double t) { return SlabShape{0, 0.001 * t, 0.008 + 0.002 * t, 0.006}; };
  s.s_values = uniform(30);
  s.p = 2.5;
  s.p_neg_u = 6;
  s.round_start = 0.003;
  s.round_end = 0.004;
  const Mesh m = sweep(s);
  expect_closed_outward(m);
  EXPECT_NEAR(m.bounds().sizes().x(), 0.1, 1e-3);
}

TEST(MeshBuilders, TubeRejectsRingsOfDifferentSizes) {
  EXPECT_THROW(tube({Ring(4, Vec3::Zero()), Ring(5, Vec3::Zero())}), std::invalid_argument);
  EXPECT_THROW(tube({Ring(4, Vec3::Zero())}), std::invalid_argument);
}

TEST(MeshBuilders, ReflectionIsRejectedAndRotationKeepsTheVolume) {
  Mesh m = revolve({{0, 0}, {0.01, 0}, {0.01, 0.02}, {0, 0.02}}, 32);
  const double v = m.signed_volume();
  Eigen::Isometry3d mirror = Eigen::Isometry3d::Identity();
  mirror.linear()(0, 0) = -1;
  EXPECT_THROW(m.transform(mirror), std::invalid_argument);
  Eigen::Isometry3d r = Eigen::Isometry3d::Identity();
  r.linear() = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  r.translation() = Vec3(0.1, -0.2, 0.3);
  m.transform(r);
  EXPECT_NEAR(m.signed_volume(), v, 1e-12);
  expect_closed_outward(m);
}

TEST(MeshBuilders, MassPropertiesOfABoxMatchTheFormulas) {
  // An exact box: a 4-point square section swept straight (two rings).
  const double a = 0.03, b = 0.02, c = 0.01;  // half-widths x, y, z
  std::vector<Ring> rings;
  for (double x : {-a, a}) rings.push_back({Vec3(x, -b, -c), Vec3(x, b, -c), Vec3(x, b, c), Vec3(x, -b, c)});
  Mesh m = tube(rings);
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() = Vec3(0.5, 0.25, -0.125);
  m.transform(shift);
  const double rho = 1000;
  const MassProperties mp = mass_properties(m, rho);
  const double mass = rho * 8 * a * b * c;
  EXPECT_NEAR(mp.volume, 8 * a * b * c, 1e-15);
  EXPECT_NEAR(mp.mass, mass, 1e-12);
  EXPECT_NEAR((mp.centre - Vec3(0.5, 0.25, -0.125)).norm(), 0, 1e-12);
  EXPECT_NEAR(mp.inertia(0, 0), mass / 3 * (b * b + c * c), 1e-12);
  EXPECT_NEAR(mp.inertia(1, 1), mass / 3 * (a * a + c * c), 1e-12);
  EXPECT_NEAR(mp.inertia(2, 2), mass / 3 * (a * a + b * b), 1e-12);
  EXPECT_NEAR(mp.inertia(0, 1), 0, 1e-14);
}

TEST(MeshBuilders, PolarSectionsSampleTheHexagonCorners) {
  EXPECT_NEAR(polygon_radius(0, 6, 0.003), 0.003 / std::cos(kPi / 6), 1e-15);
  EXPECT_NEAR(polygon_radius(kPi / 6, 6, 0.003), 0.003, 1e-15);
  EXPECT_NEAR(superellipse_radius(0, 0.004, 0.001, 8), 0.004, 1e-15);
  EXPECT_NEAR(superellipse_radius(kPi / 2, 0.004, 0.001, 8), 0.001, 1e-15);
  const Section s = superellipse(8, 2, 1, 2);
  EXPECT_NEAR(s[0].x(), 2, 1e-15);
  EXPECT_NEAR(s[2].y(), 1, 1e-15);
}

TEST(StlWriter, LayoutIsHeaderCountAndFiftyBytesPerTriangle) {
  const Mesh m = revolve({{0, 0}, {0.01, 0}, {0.01, 0.02}, {0, 0.02}}, 12);
  const std::string bytes = stl_bytes(m, "mcpl test header");
  ASSERT_EQ(bytes.size(), 84 + 50 * m.triangles.size());
  EXPECT_EQ(bytes.substr(0, 16), "mcpl test header");
  EXPECT_EQ(bytes.substr(16, 64), std::string(64, '\0'));
  const auto count = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[80])) |
                     static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[81])) << 8;
  EXPECT_EQ(count, m.triangles.size());
  EXPECT_EQ(bytes[82], 0);
  EXPECT_EQ(bytes[83], 0);
}

TEST(StlWriter, WritesLittleEndianFloatsOfTheVertices) {
  std::vector<Ring> rings;
  for (double x : {0.0, 1.0}) rings.push_back({Vec3(x, 0, 0), Vec3(x, 1, 0), Vec3(x, 1, 1), Vec3(x, 0, 1)});
  const Mesh m = tube(rings);
  const std::string bytes = stl_bytes(m, "x");
  // First triangle: rings[0][0], rings[0][1], rings[1][1]; its normal is -z: (0,1,0)-(0,0,0) x (1,1,0)-(0,0,0).
  const auto f = [&](std::size_t at) {
    std::uint32_t u = 0;
    for (int i = 3; i >= 0; --i) u = (u << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
    float v;
    std::memcpy(&v, &u, 4);
    return v;
  };
  EXPECT_EQ(f(84 + 8), -1.0f);            // normal z
  EXPECT_EQ(f(84 + 12 + 12 + 4), 1.0f);   // second vertex y
  EXPECT_EQ(f(84 + 12 + 24), 1.0f);       // third vertex x
  EXPECT_EQ(static_cast<unsigned char>(bytes[84 + 12 + 24 + 3]), 0x3Fu);  // 1.0f = 0x3F800000, top byte last
}

TEST(StlWriter, SameMeshSameBytesAndBadInputIsRejected) {
  const Mesh m = revolve({{0, 0}, {0.01, 0}, {0.01, 0.02}, {0, 0.02}}, 40);
  EXPECT_EQ(stl_bytes(m, "h"), stl_bytes(m, "h"));
  EXPECT_THROW(stl_bytes(m, "solid name"), std::invalid_argument);
  Mesh degenerate;
  degenerate.vertices = {Vec3::Zero(), Vec3::UnitX(), Vec3(2, 0, 0)};
  degenerate.triangles = {{0, 1, 2}};
  EXPECT_THROW(stl_bytes(degenerate, "h"), std::invalid_argument);
  Mesh nan = degenerate;
  nan.vertices[2] = Vec3(0, std::nan(""), 0);
  EXPECT_THROW(stl_bytes(nan, "h"), std::invalid_argument);
}

TEST(UrdfWriter, NumbersAreWrittenExactlyAndShortly) {
  EXPECT_EQ(format_fixed(0.122, 6), "0.122");
  EXPECT_EQ(format_fixed(-0.0000001, 6), "0");
  EXPECT_EQ(format_fixed(3.0, 6), "3");
  EXPECT_EQ(format_fixed(kPi, 9), "3.141592654");
  EXPECT_EQ(format_general(2.5e-5), "2.5e-05");
  EXPECT_EQ(format_general(0.12345678), "0.1234568");
  EXPECT_THROW(format_fixed(std::nan(""), 3), std::invalid_argument);
}

UrdfRobot two_links() {
  UrdfRobot r;
  r.name = "thing";
  r.comment = "a test";
  r.links = {{"a", "meshes/a.stl", "steel", {0.5, 0.5, 0.5, 1}, UrdfInertial{Vec3(0.01, 0, 0), 0.2, Eigen::Matrix3d::Identity() * 1e-5}, true, "root"},
             {"b", "meshes/b.stl", "red", {1, 0, 0, 1}, std::nullopt, false, ""}};
  UrdfJoint j;
  j.name = "a_to_b";
  j.type = "revolute";
  j.parent = "a";
  j.child = "b";
  j.origin.xyz = Vec3(0.1, 0, 0);
  j.origin.rpy = Vec3(kPi, 0, 0);
  j.axis = Vec3(0, 0, -2);
  j.lower = 0;
  j.upper = 0.5;
  j.effort = 10;
  j.velocity = 2;
  r.joints = {j};
  return r;
}

TEST(UrdfWriter, OutputParsesWithUrdfdomWithEveryValue) {
  const std::string xml = urdf_xml(two_links());
  EXPECT_EQ(xml, urdf_xml(two_links()));
  const auto model = urdf::parseURDF(xml);
  ASSERT_TRUE(model) << xml;
  EXPECT_EQ(model->getName(), "thing");
  EXPECT_EQ(model->getRoot()->name, "a");
  const auto a = model->getLink("a");
  ASSERT_TRUE(a && a->visual && a->inertial);
  EXPECT_NEAR(a->inertial->mass, 0.2, 1e-12);
  EXPECT_NEAR(a->inertial->ixx, 1e-5, 1e-12);
  const auto* mesh = dynamic_cast<const urdf::Mesh*>(a->visual->geometry.get());
  ASSERT_TRUE(mesh);
  EXPECT_EQ(mesh->filename, "meshes/a.stl");
  ASSERT_TRUE(a->visual->material);
  EXPECT_EQ(a->visual->material->name, "steel");
  EXPECT_FLOAT_EQ(a->visual->material->color.r, 0.5f);
  EXPECT_TRUE(a->collision);
  const auto b = model->getLink("b");
  ASSERT_TRUE(b);
  EXPECT_FALSE(b->collision);
  const auto j = model->getJoint("a_to_b");
  ASSERT_TRUE(j && j->limits);
  EXPECT_EQ(j->type, urdf::Joint::REVOLUTE);
  EXPECT_DOUBLE_EQ(j->limits->upper, 0.5);
  EXPECT_DOUBLE_EQ(j->axis.z, -1);  // normalised
  double roll, pitch, yaw;
  j->parent_to_joint_origin_transform.rotation.getRPY(roll, pitch, yaw);
  EXPECT_NEAR(std::abs(roll), kPi, 1e-9);
}

TEST(UrdfWriter, RejectsWhatWouldMakeABadFile) {
  auto r = two_links();
  r.joints[0].lower = 1;
  EXPECT_THROW(urdf_xml(r), std::invalid_argument);  // inverted limits
  r = two_links();
  r.joints[0].child = "c";
  EXPECT_THROW(urdf_xml(r), std::invalid_argument);  // unknown link
  r = two_links();
  r.links[1].name = "b\"><evil";
  EXPECT_THROW(urdf_xml(r), std::invalid_argument);
  r = two_links();
  r.comment = "made with --out";
  EXPECT_THROW(urdf_xml(r), std::invalid_argument);
  r = two_links();
  r.joints[0].type = "ball";
  EXPECT_THROW(urdf_xml(r), std::invalid_argument);
  r = two_links();
  r.links.push_back(r.links[0]);
  EXPECT_THROW(urdf_xml(r), std::invalid_argument);  // a link twice
}

}  // namespace

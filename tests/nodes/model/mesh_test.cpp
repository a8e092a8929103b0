// Meshes: every format with its triangle count, the URDF's scale and origin applied, the
// primitives, simplification to a budget.
#include <map>
#include <numbers>

#include "test_util.hpp"

namespace mcpl::model::test {
namespace {

// Every edge of a closed, consistently oriented mesh is used once in each direction.
bool closed_and_oriented(const Mesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)]}];
  for (const auto& [edge, count] : directed)
    if (count != 1 || directed.count({edge.second, edge.first}) == 0) return false;
  return !m.triangles.empty();
}

TEST(Mesh, BinaryStlIsReadAndWelded) {
  ScratchDir dir;
  write_binary_stl(dir / "cube.stl", unit_cube());
  const Mesh m = load_mesh(dir / "cube.stl");
  EXPECT_EQ(m.triangle_count(), 12u);
  EXPECT_EQ(m.vertex_count(), 8u);
  EXPECT_TRUE(closed_and_oriented(m));
  EXPECT_NEAR(m.signed_volume(), 1.0, 1e-6);
  EXPECT_TRUE(has_vertex(m, {1, 1, 1}));
}

TEST(Mesh, BinaryStlWhoseHeaderStartsWithSolid) {
  // Some CAD exporters begin the binary header with "solid", the ASCII keyword.
  ScratchDir dir;
  write_binary_stl(dir / "cad.stl", unit_cube(), -1, "solid part exported by a CAD tool");
  EXPECT_EQ(load_mesh(dir / "cad.stl").triangle_count(), 12u);
}

TEST(Mesh, AsciiStl) {
  ScratchDir dir;
  write_ascii_stl(dir / "tet.stl", tetrahedron());
  const Mesh m = load_mesh(dir / "tet.stl");
  EXPECT_EQ(m.triangle_count(), 4u);
  EXPECT_EQ(m.vertex_count(), 4u);
  EXPECT_NEAR(m.signed_volume(), 1.0 / 6.0, 1e-6);
}

TEST(Mesh, ObjQuadsAreTriangulated) {
  ScratchDir dir;
  write_obj_cube(dir / "cube.obj");
  const Mesh m = load_mesh(dir / "cube.obj");
  EXPECT_EQ(m.triangle_count(), 12u);
  EXPECT_EQ(m.vertex_count(), 8u);
  EXPECT_TRUE(closed_and_oriented(m));
  EXPECT_NEAR(m.signed_volume(), 1.0, 1e-6);
}

TEST(Mesh, AsciiAndBinaryPly) {
  ScratchDir dir;
  write_ply_pyramid(dir / "pyr.ply");
  write_binary_ply_pyramid(dir / "pyr_bin.ply");
  for (const char* f : {"pyr.ply", "pyr_bin.ply"}) {
    const Mesh m = load_mesh(dir / f);
    EXPECT_EQ(m.triangle_count(), 6u) << f;
    EXPECT_EQ(m.vertex_count(), 5u) << f;
    EXPECT_TRUE(has_vertex(m, {0.5f, 0.5f, 1.f})) << f;
    EXPECT_NEAR(m.signed_volume(), 1.0 / 3.0, 1e-6) << f;  // base 1, height 1
  }
}

TEST(Mesh, DaeUnitAndNodeTransformAppliedUpAxisNot) {
  ScratchDir dir;
  write_dae(dir / "tri.dae");
  const Mesh m = load_mesh(dir / "tri.dae");
  EXPECT_EQ(m.triangle_count(), 2u);
  // (1,2,3) cm, node +10 cm in x -> (0.11, 0.02, 0.03) m; (1,2,6) -> (0.11, 0.02, 0.06), not
  // rotated to y-up (which would give (0.11, 0.06, -0.02)).
  EXPECT_TRUE(has_vertex(m, {0.11f, 0.02f, 0.03f}));
  EXPECT_TRUE(has_vertex(m, {0.11f, 0.02f, 0.06f}));
  EXPECT_TRUE(has_vertex(m, {0.14f, 0.02f, 0.03f}));
  EXPECT_FALSE(has_vertex(m, {0.11f, 0.06f, -0.02f}));
}

TEST(Mesh, ScaleAndOriginOfLoadMesh) {
  ScratchDir dir;
  write_binary_stl(dir / "cube.stl", unit_cube());
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  origin.translate(Eigen::Vector3d(1, 0, 0));
  const Mesh m = load_mesh(dir / "cube.stl", Eigen::Vector3d(2, 3, 4), origin);
  EXPECT_TRUE(has_vertex(m, {3, 3, 4}));  // (1,1,1) * (2,3,4) + (1,0,0)
  EXPECT_NEAR(m.signed_volume(), 24.0, 1e-4);
}

TEST(Mesh, MirroringScaleKeepsTrianglesOutward) {
  ScratchDir dir;
  write_binary_stl(dir / "cube.stl", unit_cube());
  const Mesh m = load_mesh(dir / "cube.stl", Eigen::Vector3d(-1, 1, 1));
  EXPECT_TRUE(has_vertex(m, {-1, 1, 1}));
  EXPECT_NEAR(m.signed_volume(), 1.0, 1e-6);
  EXPECT_TRUE(closed_and_oriented(m));
}

TEST(Mesh, UrdfScaleAndVisualOriginPutVerticesInThePartFrame) {
  // Cube [0,1]^3, scale (2,3,4), visual origin (1,2,3) rpy (0,0,90deg):
  // (1,1,1) -> (2,3,4) -> Rz(90) -> (-3,2,4) -> + (1,2,3) = (-2,4,7).
  ScratchDir dir;
  write_binary_stl(dir / "meshes/cube.stl", unit_cube());
  write_file(dir / "r.urdf",
             robot("  <link name=\"block\"><visual><origin xyz=\"1 2 3\" rpy=\"0 0 1.5707963267948966\"/>"
                   "<geometry><mesh filename=\"meshes/cube.stl\" scale=\"2 3 4\"/></geometry></visual></link>\n"));
  const auto model = load_urdf(dir / "r.urdf");
  const Part& p = model.part("block");
  EXPECT_EQ(p.triangle_count(), 12u);
  EXPECT_EQ(p.source_triangles, 12u);
  EXPECT_TRUE(has_vertex(p.mesh, {-2, 4, 7}));
  const auto b = p.mesh.bounds();
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3f(-2, 2, 3), 1e-5f)) << b.min().transpose();
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3f(1, 4, 7), 1e-5f)) << b.max().transpose();
  ASSERT_EQ(p.sources.size(), 1u);
  EXPECT_EQ(fs::path(p.sources[0]), (dir / "meshes/cube.stl").lexically_normal());
}

TEST(Mesh, EveryFormatThroughAUrdfReportsTrianglesPerPart) {
  ScratchDir dir;
  write_binary_stl(dir / "m/bin.stl", unit_cube());
  write_ascii_stl(dir / "m/ascii.stl", tetrahedron());
  write_obj_cube(dir / "m/cube.obj");
  write_ply_pyramid(dir / "m/pyr.ply");
  write_dae(dir / "m/tri.dae");
  write_file(dir / "all.urdf",
             robot(mesh_link("bin", "m/bin.stl") + mesh_link("ascii", "m/ascii.stl") + mesh_link("obj", "m/cube.obj") +
                   mesh_link("ply", "m/pyr.ply") + mesh_link("dae", "m/tri.dae") +
                   joint("j1", "fixed", "bin", "ascii") + joint("j2", "fixed", "bin", "obj") +
                   joint("j3", "fixed", "bin", "ply") + joint("j4", "fixed", "bin", "dae")));
  const auto m = load_urdf(dir / "all.urdf");
  EXPECT_EQ(m.part("bin").triangle_count(), 12u);
  EXPECT_EQ(m.part("ascii").triangle_count(), 4u);
  EXPECT_EQ(m.part("obj").triangle_count(), 12u);
  EXPECT_EQ(m.part("ply").triangle_count(), 6u);
  EXPECT_EQ(m.part("dae").triangle_count(), 2u);
  EXPECT_EQ(m.triangle_count(), 36u);
}

TEST(Mesh, SeveralVisualsOfOneLinkAreOnePart) {
  const auto m = parse(robot(
      "  <link name=\"t\">"
      "<visual><geometry><box size=\"1 1 1\"/></geometry></visual>"
      "<visual><origin xyz=\"0 0 2\"/><geometry><sphere radius=\"0.5\"/></geometry></visual></link>\n"));
  ASSERT_EQ(m.parts().size(), 1u);
  const Part& p = m.parts()[0];
  EXPECT_EQ(p.sources, (std::vector<std::string>{"box", "sphere"}));
  EXPECT_EQ(p.triangle_count(), 12u + 2u * 32u * 15u);
  EXPECT_NEAR(p.mesh.bounds().max().z(), 2.5f, 1e-6f);
}

TEST(Mesh, PrimitivesAreClosedWithTheDocumentedCounts) {
  const Mesh box = make_box({0.1, 0.2, 0.3});
  EXPECT_EQ(box.triangle_count(), 12u);
  EXPECT_NEAR(box.signed_volume(), 0.006, 1e-9);
  EXPECT_TRUE(closed_and_oriented(box));
  const Mesh cyl = make_cylinder(0.5, 2.0, 16);
  EXPECT_EQ(cyl.triangle_count(), 64u);
  EXPECT_TRUE(closed_and_oriented(cyl));
  EXPECT_GT(cyl.signed_volume(), 0.0);
  EXPECT_NEAR(cyl.bounds().max().z(), 1.0f, 1e-6f);
  EXPECT_NEAR(cyl.bounds().min().z(), -1.0f, 1e-6f);
  const Mesh sph = make_sphere(1.0, 32);
  EXPECT_EQ(sph.triangle_count(), 2u * 32u * 15u);
  EXPECT_TRUE(closed_and_oriented(sph));
  EXPECT_NEAR(sph.signed_volume(), 4.0 / 3.0 * std::numbers::pi, 0.03 * 4.0 / 3.0 * std::numbers::pi);
}

TEST(Mesh, CylinderVisualFollowsItsOrigin) {
  // URDF cylinders lie along z; rotated by 90 degrees about y they lie along x.
  const auto m = parse(robot("  <link name=\"rod\"><visual><origin rpy=\"0 1.5707963267948966 0\"/>"
                             "<geometry><cylinder radius=\"0.01\" length=\"0.4\"/></geometry></visual></link>\n"));
  const auto b = m.parts()[0].mesh.bounds();
  EXPECT_NEAR(b.max().x(), 0.2f, 1e-6f);
  EXPECT_NEAR(b.max().z(), 0.01f, 1e-6f);
}

TEST(Mesh, SimplificationReachesTheBudgetAndStaysClosed) {
  Mesh m = make_sphere(0.05, 64);  // 2*64*31 = 3968 triangles
  ASSERT_EQ(m.triangle_count(), 3968u);
  const double volume = m.signed_volume();
  const SimplifyResult r = simplify(m, 500);
  EXPECT_EQ(r.before, 3968u);
  EXPECT_EQ(r.after, m.triangle_count());
  EXPECT_LE(r.after, 500u);
  EXPECT_GE(r.after, 400u);
  EXPECT_FALSE(r.sloppy);
  EXPECT_TRUE(closed_and_oriented(m));
  EXPECT_NEAR(m.signed_volume(), volume, 0.05 * volume);
  for (const auto& t : m.triangles)
    for (const auto i : t) ASSERT_LT(i, m.vertex_count());
}

TEST(Mesh, SimplificationWithinTheBudgetChangesNothing) {
  Mesh m = make_box({1, 1, 1});
  const SimplifyResult r = simplify(m, 100);
  EXPECT_EQ(r.after, 12u);
  EXPECT_EQ(m.triangle_count(), 12u);
  EXPECT_EQ(simplify(m, 0).after, 12u);
}

TEST(Mesh, SloppyFallbackReachesBudgetsTheErrorLimitStops) {
  // With a tight error limit the topology-keeping simplifier stops far above the budget; the
  // sloppy fallback (clustering, error not limited) gets below it.
  SimplifyOptions o;
  o.max_error = 1e-4f;
  Mesh strict = make_sphere(0.05, 64);
  const SimplifyResult r1 = simplify(strict, 100, o);
  EXPECT_GT(r1.after, 1000u);
  EXPECT_LT(r1.after, 3968u);
  EXPECT_FALSE(r1.sloppy);
  EXPECT_TRUE(closed_and_oriented(strict));
  o.sloppy_fallback = true;
  Mesh sloppy = make_sphere(0.05, 64);
  const SimplifyResult r2 = simplify(sloppy, 100, o);
  EXPECT_TRUE(r2.sloppy);
  EXPECT_LE(r2.after, 100u);
  EXPECT_GT(r2.after, 0u);
  EXPECT_EQ(sloppy.triangle_count(), r2.after);
}

TEST(Mesh, SimplificationStoppedAboveTheBudgetIsAWarning) {
  LoadOptions o;
  o.triangle_budget = 100;
  o.simplify.max_error = 1e-4f;
  o.primitive_segments = 64;
  const auto m = parse(robot("  <link name=\"ball\"><visual><geometry><sphere radius=\"0.1\"/></geometry></visual></link>\n"), o);
  EXPECT_GT(m.part("ball").triangle_count(), 100u);
  ASSERT_EQ(m.warnings().size(), 1u);
  EXPECT_NE(m.warnings()[0].find("part 'ball': simplification stopped at"), std::string::npos) << m.warnings()[0];
}

TEST(Mesh, UrdfTriangleBudgetSimplifiesEveryPartAndKeepsTheSourceCount) {
  LoadOptions o;
  o.triangle_budget = 300;
  o.primitive_segments = 48;  // sphere: 2*48*23 = 2208 triangles
  const auto m = parse(robot("  <link name=\"ball\"><visual><geometry><sphere radius=\"0.1\"/></geometry></visual></link>\n" +
                             box_link("small") + joint("j", "fixed", "ball", "small")),
                       o);
  EXPECT_EQ(m.part("ball").source_triangles, 2208u);
  EXPECT_LE(m.part("ball").triangle_count(), 300u);
  EXPECT_GE(m.part("ball").triangle_count(), 200u);
  EXPECT_EQ(m.part("small").triangle_count(), 12u);  // already within the budget
  EXPECT_TRUE(m.warnings().empty());
}

// A sphere of 5 cm radius: the polygon's sagitta is r (1 - cos(pi / n)), so at a tolerance of
// 1 mm about 14 segments are enough where 64 were given; at a tenth of that it keeps far more.
// Every vertex left stays on the sphere, the mesh stays closed, and 0 changes nothing.
TEST(Mesh, SimplificationToAToleranceKeepsTheSurfaceWithinItAndTheMeshClosed) {
  Mesh fine = make_sphere(0.05, 64);
  const std::size_t before = fine.triangle_count();
  Mesh coarse = fine, finer = fine, same = fine;
  const SimplifyResult r = simplify_to_tolerance(coarse, 0.001);
  const SimplifyResult r2 = simplify_to_tolerance(finer, 0.0001);
  EXPECT_EQ(r.before, before);
  EXPECT_LT(r.after, before / 4);
  EXPECT_GT(r2.after, 2 * r.after);
  EXPECT_LT(r2.after, before);
  EXPECT_EQ(coarse.triangle_count(), r.after);
  EXPECT_TRUE(closed_and_oriented(coarse));
  EXPECT_TRUE(closed_and_oriented(finer));
  for (const auto& v : coarse.vertices) EXPECT_NEAR(v.norm(), 0.05, 1e-6);  // collapses keep vertices of the original
  // The volume lost is about what a shell of the tolerance's thickness holds, not more.
  const double full = 4.0 / 3.0 * 3.14159265358979 * 0.05 * 0.05 * 0.05;
  EXPECT_GT(coarse.signed_volume(), full - 4 * 3.14159265358979 * 0.05 * 0.05 * 0.001);
  EXPECT_EQ(simplify_to_tolerance(same, 0).after, before);
  EXPECT_EQ(same.triangle_count(), before);
}

TEST(Mesh, UrdfMeshToleranceSimplifiesEveryPartBeforeTheBudget) {
  LoadOptions o;
  o.mesh_tolerance = 0.001;
  o.primitive_segments = 64;
  const auto m = parse(robot("  <link name=\"ball\"><visual><geometry><sphere radius=\"0.05\"/></geometry></visual></link>\n"), o);
  EXPECT_EQ(m.part("ball").source_triangles, 2u * 64u * 31u);
  EXPECT_LT(m.part("ball").triangle_count(), m.part("ball").source_triangles / 4);
  o.triangle_budget = 50;
  const auto capped = parse(robot("  <link name=\"ball\"><visual><geometry><sphere radius=\"0.05\"/></geometry></visual></link>\n"), o);
  EXPECT_LE(capped.part("ball").triangle_count(), 50u);
}

}  // namespace
}  // namespace mcpl::model::test

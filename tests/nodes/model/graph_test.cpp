// A URDF becomes the object's Markov random field: parts for links with visuals, edges for the
// joint chains between them.
#include <numbers>

#include "test_util.hpp"

namespace mcpl::model::test {
namespace {

const std::string kLimits = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";

TEST(Graph, SingleLinkIsOnePartAndNoEdge) {
  const auto m = parse(robot(box_link("only")));
  ASSERT_EQ(m.parts().size(), 1u);
  EXPECT_EQ(m.edges().size(), 0u);
  EXPECT_EQ(m.parts()[0].name, "only");
  EXPECT_FALSE(m.parts()[0].parent_edge.has_value());
  EXPECT_EQ(m.name(), "test_robot");
  EXPECT_EQ(m.source(), fs::path("inline_test.urdf"));
}

TEST(Graph, ChainThroughAMeshlessLinkIsOneEdge) {
  // a -(fixed f)-> m (no visual) -(revolute r)-> b: one edge a-b named after the movable joint.
  const auto m = parse(robot(box_link("a") + bare_link("m") + box_link("b") +
                             joint("f", "fixed", "a", "m", "<origin xyz=\"0 0 0.5\"/>") +
                             joint("r", "revolute", "m", "b", kLimits)));
  ASSERT_EQ(m.parts().size(), 2u);
  ASSERT_EQ(m.edges().size(), 1u);
  const Edge& e = m.edges()[0];
  EXPECT_EQ(e.name, "r");
  EXPECT_EQ(e.type, JointType::revolute);
  EXPECT_EQ(m.parts()[e.parent].name, "a");
  EXPECT_EQ(m.parts()[e.child].name, "b");
  EXPECT_EQ(e.chain, (std::vector<std::string>{"a", "f", "m", "r", "b"}));
  EXPECT_EQ(e.chain_text(), "a -> f -> m -> r -> b");
  EXPECT_TRUE(e.origin.translation().isApprox(Eigen::Vector3d(0, 0, 0.5)));
  EXPECT_FALSE(m.find_part("m").has_value());
}

TEST(Graph, BranchingTreeInDepthFirstDocumentOrder) {
  // base has three children; the first one has a child of its own. The joints are named so that
  // their alphabetical order (urdfdom's) differs from the document order (ours).
  const auto m = parse(robot(box_link("base") + box_link("a") + box_link("a1") + box_link("b") + box_link("c") +
                             joint("zz_to_a", "revolute", "base", "a", kLimits) +
                             joint("yy_to_b", "prismatic", "base", "b", kLimits) +
                             joint("xx_to_c", "continuous", "base", "c") +
                             joint("aa_to_a1", "fixed", "a", "a1")));
  ASSERT_EQ(m.parts().size(), 5u);
  ASSERT_EQ(m.edges().size(), 4u);
  std::vector<std::string> names;
  for (const auto& p : m.parts()) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"base", "a", "a1", "b", "c"}));
  for (std::size_t i = 0; i < m.edges().size(); ++i) {
    EXPECT_EQ(m.edges()[i].child, i + 1) << i;
    EXPECT_LT(m.edges()[i].parent, m.edges()[i].child) << i;
    EXPECT_EQ(m.parts()[i + 1].parent_edge, std::optional<std::size_t>(i));
  }
  EXPECT_EQ(m.edge("zz_to_a").type, JointType::revolute);
  EXPECT_EQ(m.edge("aa_to_a1").type, JointType::fixed);
  EXPECT_EQ(m.edge("yy_to_b").type, JointType::prismatic);
  EXPECT_EQ(m.edge("xx_to_c").type, JointType::continuous);
  EXPECT_EQ(m.parts()[m.edge("aa_to_a1").parent].name, "a");
  EXPECT_EQ(m.neighbours(0), (std::vector<std::size_t>{1, 3, 4}));
  EXPECT_EQ(m.neighbours(1), (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(m.neighbours(2), (std::vector<std::size_t>{1}));
}

TEST(Graph, FixedJointIsAnEdgeWithNoMotion) {
  const auto m = parse(robot(box_link("a") + box_link("b") +
                             joint("weld", "fixed", "a", "b", "<origin xyz=\"1 2 3\"/>")));
  ASSERT_EQ(m.edges().size(), 1u);
  const Edge& e = m.edges()[0];
  EXPECT_EQ(e.type, JointType::fixed);
  EXPECT_FALSE(e.movable());
  EXPECT_EQ(e.lower, 0.0);
  EXPECT_EQ(e.upper, 0.0);
  EXPECT_TRUE(e.axis.isZero());
  EXPECT_TRUE(e.relative_pose(0.7).isApprox(e.origin));
  EXPECT_TRUE(m.default_configuration().empty());
}

TEST(Graph, ContinuousJointHasTheFullTurnAsItsRange) {
  const auto m = parse(robot(box_link("hub") + box_link("wheel") +
                             joint("spin", "continuous", "hub", "wheel", "<axis xyz=\"0 1 0\"/>")));
  const Edge& e = m.edge("spin");
  EXPECT_EQ(e.type, JointType::continuous);
  EXPECT_FALSE(e.bounded());
  EXPECT_DOUBLE_EQ(e.lower, -std::numbers::pi);
  EXPECT_DOUBLE_EQ(e.upper, std::numbers::pi);
  EXPECT_TRUE(e.axis.isApprox(Eigen::Vector3d::UnitY()));
}

TEST(Graph, JointWithoutAxisUsesTheUrdfDefaultXAndAxesAreNormalised) {
  const auto m = parse(robot(box_link("a") + box_link("b") + box_link("c") +
                             joint("no_axis", "revolute", "a", "b", kLimits) +
                             joint("long_axis", "prismatic", "a", "c", "<axis xyz=\"0 0 2\"/>" + kLimits)));
  EXPECT_TRUE(m.edge("no_axis").axis.isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(m.edge("long_axis").axis.isApprox(Eigen::Vector3d::UnitZ()));
}

TEST(Graph, MeshlessRootLinkGivesTheRootToItsNearestPartAndIsIgnored) {
  // world (no visual) -floating-> base -revolute-> arm: the object frame is base's.
  const auto m = parse(robot(bare_link("world") + box_link("base") + box_link("arm") +
                             joint("float", "floating", "world", "base", "<origin xyz=\"5 5 5\"/>") +
                             joint("hinge", "revolute", "base", "arm", kLimits)));
  ASSERT_EQ(m.parts().size(), 2u);
  EXPECT_EQ(m.parts()[m.root()].name, "base");
  ASSERT_EQ(m.edges().size(), 1u);
  EXPECT_EQ(m.edges()[0].name, "hinge");
  ASSERT_EQ(m.warnings().size(), 1u);
  EXPECT_NE(m.warnings()[0].find("'float'"), std::string::npos) << m.warnings()[0];
  const auto poses = m.forward_kinematics();
  EXPECT_TRUE(poses[0].isApprox(Eigen::Isometry3d::Identity()));
}

TEST(Graph, MeshlessLeavesAreNotParts) {
  const auto m = parse(robot(box_link("a") + bare_link("camera_frame") + box_link("b") +
                             joint("cam", "fixed", "a", "camera_frame") + joint("j", "fixed", "a", "b")));
  EXPECT_EQ(m.parts().size(), 2u);
  EXPECT_EQ(m.edges().size(), 1u);
  EXPECT_FALSE(m.find_edge("cam").has_value());
}

TEST(Graph, ChainOfFixedJointsIsNamedAfterTheJointAboveTheChild) {
  const auto m = parse(robot(box_link("a") + bare_link("m") + box_link("b") + joint("first", "fixed", "a", "m") +
                             joint("second", "fixed", "m", "b")));
  ASSERT_EQ(m.edges().size(), 1u);
  EXPECT_EQ(m.edges()[0].name, "second");
}

TEST(Graph, MeshlessLinkWithTwoPartsBelowGivesTwoEdges) {
  // p -> m (no visual) -> {x, y}: both chains start at p.
  const auto m = parse(robot(box_link("p") + bare_link("m") + box_link("x") + box_link("y") +
                             joint("pm", "fixed", "p", "m") + joint("mx", "revolute", "m", "x", kLimits) +
                             joint("my", "revolute", "m", "y", kLimits)));
  ASSERT_EQ(m.edges().size(), 2u);
  EXPECT_EQ(m.edges()[0].parent, 0u);
  EXPECT_EQ(m.edges()[1].parent, 0u);
  EXPECT_EQ(m.edges()[0].name, "mx");
  EXPECT_EQ(m.edges()[1].name, "my");
}

TEST(Graph, LoadMeshesFalseGivesTheGraphWithoutReadingFiles) {
  LoadOptions o;
  o.load_meshes = false;
  const auto m = parse(robot(mesh_link("a", "does/not/exist.stl") + mesh_link("b", "package://nowhere/b.stl") +
                             joint("j", "fixed", "a", "b")),
                       o);
  ASSERT_EQ(m.parts().size(), 2u);
  EXPECT_TRUE(m.parts()[0].mesh.empty());
  EXPECT_EQ(m.parts()[0].sources, (std::vector<std::string>{"does/not/exist.stl"}));
}

TEST(Graph, MaterialColourFromTheVisualOrAGlobalMaterial) {
  const auto m = parse(robot(
      "  <material name=\"steel\"><color rgba=\"0.5 0.5 0.6 1\"/></material>\n"
      "  <link name=\"a\"><visual><geometry><box size=\"1 1 1\"/></geometry>"
      "<material name=\"red\"><color rgba=\"1 0 0 0.5\"/></material></visual></link>\n"
      "  <link name=\"b\"><visual><geometry><box size=\"1 1 1\"/></geometry><material name=\"steel\"/></visual></link>\n" +
      box_link("c") + joint("ab", "fixed", "a", "b") + joint("ac", "fixed", "a", "c")));
  ASSERT_TRUE(m.part("a").rgba.has_value());
  EXPECT_TRUE(m.part("a").rgba->isApprox(Eigen::Vector4d(1, 0, 0, 0.5)));
  ASSERT_TRUE(m.part("b").rgba.has_value());
  EXPECT_TRUE(m.part("b").rgba->isApprox(Eigen::Vector4d(0.5, 0.5, 0.6, 1)));
  EXPECT_FALSE(m.part("c").rgba.has_value());
}

TEST(Graph, SummaryNamesPartsAndEdges) {
  const auto m = parse(robot(box_link("a") + box_link("b") + joint("j", "revolute", "a", "b", kLimits)));
  const std::string s = m.summary();
  EXPECT_NE(s.find("2 parts, 1 edges, 24 triangles"), std::string::npos) << s;
  EXPECT_NE(s.find("edge 0 'j' revolute: 'a' -> 'b', limits [-1, 1]"), std::string::npos) << s;
}

TEST(Graph, ModelErrorIsARuntimeErrorThatKeepsItsParts) {
  static_assert(std::is_base_of_v<std::runtime_error, ModelError>);
  const ModelError e("x.urdf", "joint 'j'", "is bad", 7);
  EXPECT_STREQ(e.what(), "x.urdf:7: joint 'j': is bad");
  EXPECT_EQ(e.file(), "x.urdf");
  EXPECT_EQ(e.element(), "joint 'j'");
  EXPECT_EQ(e.reason(), "is bad");
  EXPECT_EQ(e.line(), 7);
}

}  // namespace
}  // namespace mcpl::model::test

// The six committed tools through the model loader: the Markov random field each becomes, its
// meshes, and forward kinematics at the joint limits.
#include <gtest/gtest.h>

#include <cmath>

#include "mcpl/datagen/tools.hpp"
#include "mcpl/model/model.hpp"

namespace mcpl {
namespace {

model::ArticulatedModel load(const std::string& tool) {
  return model::load_urdf(std::string(MCPL_SOURCE_DIR) + "/data/objects/" + tool + "/" + tool + ".urdf");
}

TEST(ToolModels, EachToolLoadsIntoTheExpectedGraph) {
  struct Expect {
    const char* name;
    std::size_t parts, edges, movable;
  };
  for (const Expect e : {Expect{"clamp", 4, 3, 1}, Expect{"grey_pliers", 4, 3, 1}, Expect{"red_pliers", 4, 3, 1},
                         Expect{"longnose_pliers", 4, 3, 1}, Expect{"screwdriver", 2, 1, 0}, Expect{"flashlight", 2, 1, 0}}) {
    SCOPED_TRACE(e.name);
    const auto m = load(e.name);
    EXPECT_EQ(m.parts().size(), e.parts);
    EXPECT_EQ(m.edges().size(), e.edges);
    std::size_t movable = 0;
    for (const auto& edge : m.edges()) movable += edge.movable();
    EXPECT_EQ(movable, e.movable);
    // A chain: every part has at most two neighbours, and the four-part tools have parts whose
    // messages need a neighbour's neighbour (two parts with two neighbours).
    std::size_t inner = 0;
    for (std::size_t i = 0; i < m.parts().size(); ++i) {
      EXPECT_LE(m.neighbours(i).size(), 2u);
      inner += m.neighbours(i).size() == 2;
    }
    if (e.parts == 4) {
      EXPECT_EQ(inner, 2u);
    }
  }
}

TEST(ToolModels, MeshesLoadWithTheGeneratorsTriangleCounts) {
  for (const auto& name : datagen::tool_names()) {
    SCOPED_TRACE(name);
    const auto tool = datagen::make_tool(name);
    const auto m = load(name);
    for (const auto& p : tool.parts) {
      ASSERT_TRUE(m.find_part(p.name)) << p.name;
      EXPECT_EQ(m.part(p.name).triangle_count(), p.mesh.triangles.size()) << p.name;
      EXPECT_GT(m.part(p.name).mesh.signed_volume(), 0.0) << p.name;
    }
  }
}

TEST(ToolModels, TheClampsJawOpeningIsItsJointValue) {
  const auto m = load("clamp");
  const auto& slide = m.edge("clamp_slide");
  EXPECT_EQ(slide.type, model::JointType::prismatic);
  EXPECT_DOUBLE_EQ(slide.lower, 0.06);
  EXPECT_DOUBLE_EQ(slide.upper, 0.20);
  for (double q : {slide.lower, slide.upper}) {
    const auto poses = m.forward_kinematics({{"clamp_slide", q}});
    const auto top = poses[*m.find_part("clamp_top_clamp")].translation();
    const auto bottom = poses[*m.find_part("clamp_bottom_clamp")].translation();
    // The pad faces are the two jaws' frame origins, on the bar's axis.
    EXPECT_NEAR((top - bottom).norm(), q, 1e-9) << "at q = " << q;
  }
  EXPECT_THROW(m.forward_kinematics({{"clamp_slide", 0.25}}), model::ModelError);
}

TEST(ToolModels, ThePliersOpenByTheirJointAngle) {
  for (const char* name : {"grey_pliers", "red_pliers", "longnose_pliers"}) {
    SCOPED_TRACE(name);
    const auto m = load(name);
    const std::string pivot = std::string(name) + "_pivot";
    const auto& e = m.edge(pivot);
    ASSERT_EQ(e.type, model::JointType::revolute);
    const auto left = *m.find_part(std::string(name) + "_pinch_left");
    const auto right = *m.find_part(std::string(name) + "_pinch_right");
    const auto closed = m.forward_kinematics({{pivot, e.lower}});
    const auto open = m.forward_kinematics({{pivot, e.upper}});
    // The right jaw's frame turns by (upper - lower) about the pivot axis relative to the left.
    const Eigen::Isometry3d rel_closed = closed[left].inverse() * closed[right];
    const Eigen::Isometry3d rel_open = open[left].inverse() * open[right];
    const Eigen::AngleAxisd turn((rel_closed.inverse() * rel_open).linear());
    EXPECT_NEAR(turn.angle(), e.upper - e.lower, 1e-9);
    // About the pivot: the frames' origins (on the pivot) do not move.
    EXPECT_NEAR((rel_open.translation() - rel_closed.translation()).norm(), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace mcpl

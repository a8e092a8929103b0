// Panoptic's body files read as COCO-17 people in millimetres, malformed ones refused naming the
// file; the metrics on hand-made cases; the geometry experiment on a rig of our own: ours within
// a few millimetres at a pixel of noise, the seed's method as it ran far off.
#include <gtest/gtest.h>

#include <sstream>

#include "mcpl/hpe/geometry.hpp"
#include "mcpl/hpe/truth.hpp"
#include "rig.hpp"
#include "temp_file.hpp"

namespace mcpl::hpe {
namespace {

// A body3DScene file of one body: joint i of coco19 at (i, 2 i, 3 i) cm, the left ankle (coco19
// index 8) not reconstructed.
std::string body_file() {
  std::ostringstream os;
  os << R"({"version": 0.7, "univTime": 1.0, "bodies": [{"id": 4, "joints19": [)";
  for (int i = 0; i < 19; ++i) os << (i ? ", " : "") << i << ", " << 2 * i << ", " << 3 * i << ", " << (i == 8 ? -1 : 0.5);
  os << "]}]}";
  return os.str();
}

TEST(HpeTruth, PanopticBodiesAreCoco17InMillimetres) {
  const test::TempFile f(body_file());
  const std::vector<TruePerson> people = read_panoptic_bodies(f.path);
  ASSERT_EQ(people.size(), 1u);
  EXPECT_EQ(people[0].id, 4);
  // COCO-17 joint 0 (nose) is coco19 joint 1; joint 5 (left shoulder) is coco19 joint 3.
  ASSERT_TRUE(people[0].joints[0].has_value());
  EXPECT_DOUBLE_EQ(people[0].joints[0]->y(), 20.0);
  EXPECT_DOUBLE_EQ(people[0].joints[5]->z(), 90.0);
  EXPECT_FALSE(people[0].joints[15].has_value());  // left ankle = coco19 8, not reconstructed
  for (const std::string& bad : {std::string("{\"bodies\": [{\"id\": 0, \"joints19\": [1, 2]}]}"), std::string("{\"x\": 1}"), std::string("{")}) {
    const test::TempFile b(bad);
    try {
      (void)read_panoptic_bodies(b.path);
      ADD_FAILURE() << bad;
    } catch (const TruthError& e) {
      EXPECT_NE(std::string(e.what()).find(b.path.string()), std::string::npos) << e.what();
    }
  }
}

TEST(HpeTruth, TheMetricsOnHandMadeCases) {
  TruePerson t;
  for (int k = 0; k < multiview::kJoints; ++k) t.joints[static_cast<std::size_t>(k)] = Eigen::Vector3d(100.0 * k, 0, 1000);
  multiview::Person3d e;
  for (int k = 0; k < multiview::kJoints; ++k) e.joints[static_cast<std::size_t>(k)] = *t.joints[static_cast<std::size_t>(k)] + Eigen::Vector3d(0, 0, k < 8 ? 10 : 200);
  e.joints[16].reset();  // one joint missing: a miss for PCK, not in MPJPE
  const Scores s = score({t}, {e});
  EXPECT_EQ(s.people_matched, 1);
  EXPECT_EQ(s.joints_true, 17);
  EXPECT_EQ(s.joints_found, 16);
  EXPECT_NEAR(s.mpjpe_mm, (8 * 10.0 + 8 * 200.0) / 16, 1e-9);
  EXPECT_NEAR(s.pck_250, 16.0 / 17, 1e-12);
  EXPECT_NEAR(s.pck_150, 8.0 / 17, 1e-12);
  EXPECT_DOUBLE_EQ(s.worst_mm, 200);
  // Nobody found: nothing matched, PCK 0.
  const Scores none = score({t}, {});
  EXPECT_EQ(none.people_matched, 0);
  EXPECT_EQ(none.pck_250, 0);
}

TEST(HpeGeometry, OursIsWithinMillimetresWhereTheSeedsCodeIsNot) {
  const std::vector<multiview::Camera> cams = multiview::test::ring(6);
  std::vector<TruePerson> frame;
  const double where[3][3] = {{-500, 200, 0.3}, {400, -300, 2.0}, {100, 600, -1.2}};
  for (int p = 0; p < 3; ++p) {
    TruePerson t;
    t.id = p;
    const auto j = multiview::test::person_at(where[p][0], where[p][1], where[p][2]);
    for (int k = 0; k < multiview::kJoints; ++k) t.joints[static_cast<std::size_t>(k)] = j[static_cast<std::size_t>(k)];
    frame.push_back(t);
  }
  GeometryOptions o;
  o.min_cameras = o.max_cameras = 5;
  o.repeats = 3;
  const std::vector<GeometryRow> rows = evaluate_geometry(cams, {frame}, o);
  ASSERT_EQ(rows.size(), 4u);
  const GeometryRow& ours = rows.back();
  EXPECT_EQ(ours.method, "ours");
  EXPECT_EQ(ours.scores.people_matched, 9);
  EXPECT_LT(ours.scores.mpjpe_mm, 3.0);
  EXPECT_DOUBLE_EQ(ours.scores.pck_150, 1.0);
  EXPECT_GT(rows[0].scores.mpjpe_mm + (9 - rows[0].scores.people_matched) * 1000.0, 10 * ours.scores.mpjpe_mm);  // the seed as it ran
  // An outlier camera: ours keeps every joint within 20 mm.
  o.synthetic.outlier_camera = 0;
  const GeometryRow outlier = evaluate_geometry(cams, {frame}, o).back();
  EXPECT_LT(outlier.scores.worst_3_mm, 20.0);
  EXPECT_THROW((void)evaluate_geometry(cams, {frame}, [] {
                 GeometryOptions bad;
                 bad.max_cameras = 9;
                 return bad;
               }()),
               std::invalid_argument);
}

}  // namespace
}  // namespace mcpl::hpe

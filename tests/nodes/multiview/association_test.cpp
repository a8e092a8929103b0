// The association of people across views: three people seen by five cameras in shuffled order
// (some cameras missing some people) come out as three groups of the right skeletons, and each
// triangulates to its own person.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "mcpl/multiview/reconstruction.hpp"
#include "rig.hpp"

namespace mcpl::multiview {
namespace {

TEST(MultiviewAssociation, PeopleInShuffledViewsAreGroupedAndTriangulated) {
  const std::vector<Camera> cams = test::ring(5);
  const std::vector<std::array<Eigen::Vector3d, kJoints>> people = {test::person_at(-500, 200, 0.3), test::person_at(400, -300, 2.0), test::person_at(100, 600, -1.2)};
  std::mt19937_64 rng(11);
  std::vector<CameraView> views;
  std::vector<std::vector<int>> who;  // per view, the true person of each skeleton
  for (std::size_t c = 0; c < cams.size(); ++c) {
    CameraView v;
    v.camera = static_cast<int>(c);
    std::vector<int> order = {0, 1, 2};
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<int> ids;
    for (int p : order) {
      if (c == 1 && p == 2) continue;  // camera 1 misses the third person
      v.people.push_back(test::seen(cams[c], people[static_cast<std::size_t>(p)]));
      ids.push_back(p);
    }
    views.push_back(v);
    who.push_back(ids);
  }
  const Association a = associate(cams, views);
  ASSERT_EQ(a.groups.size(), 3u);
  EXPECT_EQ(a.unmatched, 0);
  for (const auto& g : a.groups) {
    const int first = who[static_cast<std::size_t>(g[0].first)][static_cast<std::size_t>(g[0].second)];
    for (const auto& [v, p] : g) EXPECT_EQ(who[static_cast<std::size_t>(v)][static_cast<std::size_t>(p)], first);
    EXPECT_EQ(g.size(), first == 2 ? 4u : 5u);
  }
  const Reconstruction r = reconstruct(cams, views);
  ASSERT_EQ(r.people.size(), 3u);
  for (const Person3d& p : r.people) {
    // Each estimate is one of the people, joint for joint.
    double best = 1e18;
    for (const auto& t : people) {
      double worst = 0;
      for (int k = 0; k < kJoints; ++k) worst = std::max(worst, (*p.joints[static_cast<std::size_t>(k)] - t[static_cast<std::size_t>(k)]).norm());
      best = std::min(best, worst);
    }
    EXPECT_LT(best, 1e-3);
  }
  // The seed's first-skeleton rule mixes people in these views.
  const Reconstruction seed = reconstruct(cams, views, seed_as_meant());
  EXPECT_LE(seed.people.size(), 1u);
}

TEST(MultiviewAssociation, TheEpipolarDistanceIsZeroForThePersonAndLargeForAnother) {
  const std::vector<Camera> cams = test::ring(4);
  const auto a = test::person_at(0, 0, 0), b = test::person_at(600, 300, 1);
  EXPECT_LT(epipolar_distance(cams[0], test::seen(cams[0], a), cams[1], test::seen(cams[1], a)), 1e-6);
  EXPECT_GT(epipolar_distance(cams[0], test::seen(cams[0], a), cams[1], test::seen(cams[1], b)), 30.0);
  Skeleton2d faint = test::seen(cams[1], a, 0.1);
  EXPECT_LT(epipolar_distance(cams[0], test::seen(cams[0], a), cams[1], faint), 0);  // nothing to compare
}

}  // namespace
}  // namespace mcpl::multiview

namespace mcpl::multiview {
namespace {

Person3d column(double x, int joints, std::size_t views) {
  Person3d p;
  for (int j = 0; j < joints; ++j) p.joints[static_cast<std::size_t>(j)] = Eigen::Vector3d(x + 5 * j % 3, 100, 90 + 97 * j);
  p.views.assign(views, {0, 0});
  return p;
}

// A person split in two by the association (four views in one group, two in another, their
// joints in one place) is one person: the group with fewer views goes; two people 400 mm apart
// both stay, and so does a pair that shares fewer than 3 joints.
TEST(MultiviewReconstruction, APersonSplitInTwoIsKeptOnce) {
  Reconstruction r;
  r.people = {column(0, 17, 4), column(400, 17, 4), column(30, 6, 2)};
  r.confidence.resize(3);
  drop_duplicate_people(r, 150);
  ASSERT_EQ(r.people.size(), 2u);
  EXPECT_EQ(r.duplicates, 1);
  EXPECT_EQ(r.people[0].views.size(), 4u);
  EXPECT_NEAR((*r.people[1].joints[0]).x(), 400, 1e-9);
  Reconstruction two;
  two.people = {column(0, 17, 4), column(10, 2, 2)};
  two.confidence.resize(2);
  drop_duplicate_people(two, 150);
  EXPECT_EQ(two.people.size(), 2u);
}

}  // namespace
}  // namespace mcpl::multiview

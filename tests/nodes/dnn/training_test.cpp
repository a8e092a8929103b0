// The head's training: the hand-written gradient against finite differences, and learning a
// task whose answer is known.
#include <gtest/gtest.h>

#include <random>

#include "mcpl/dnn/head_training.hpp"

namespace mcpl::dnn {
namespace {

std::vector<TrainingSample> random_samples(int n, int boxes, int channels, int classes, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0, 1);
  std::vector<TrainingSample> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    out[static_cast<std::size_t>(i)].pooled.resize(boxes, 9 * channels);
    for (Eigen::Index k = 0; k < out[static_cast<std::size_t>(i)].pooled.size(); ++k) out[static_cast<std::size_t>(i)].pooled.data()[k] = g(rng);
    out[static_cast<std::size_t>(i)].label = i % (classes + 1);
  }
  return out;
}

// Both losses: the frame's alone, and with the box term on samples that know their boxes.
class HeadGradient : public ::testing::TestWithParam<float> {};

TEST_P(HeadGradient, MatchesFiniteDifferences) {
  const float box_weight = GetParam();
  auto samples = random_samples(5, 4, 6, 2, 1);
  if (box_weight > 0)
    for (TrainingSample& s : samples)
      if (s.label < 2) s.iou = {0.1f, 0.7f, 0.3f, 0.2f};
  HeadWeights w = HeadWeights::random(6, 5, 7, 3, {"a", "b"}, 2);
  w.fc2_w *= 10.0f;  // logits of a useful size
  HeadWeights g;
  (void)loss_and_gradient(w, samples, box_weight, &g);
  // Central differences in double would be ideal; in float a step of 1e-2 keeps the rounding
  // well under the tolerance on these sizes.
  const auto check = [&](Eigen::Ref<RowMatrix> p, const RowMatrix& gp, const char* what) {
    for (Eigen::Index i = 0; i < p.size(); i += 7) {
      const float keep = p.data()[i], h = 1e-2f;
      p.data()[i] = keep + h;
      const double up = loss_and_gradient(w, samples, box_weight, nullptr);
      p.data()[i] = keep - h;
      const double down = loss_and_gradient(w, samples, box_weight, nullptr);
      p.data()[i] = keep;
      EXPECT_NEAR(gp.data()[i], (up - down) / (2 * h), 2e-3 + 2e-2 * std::abs(gp.data()[i])) << what << " " << i;
    }
  };
  check(w.reduce_w, g.reduce_w, "reduction");
  check(w.fc1_w, g.fc1_w, "hidden");
  check(w.fc2_w, g.fc2_w, "classifier");
  for (Eigen::Index i = 0; i < w.reduce_b.size(); ++i) {
    const float keep = w.reduce_b[i], h = 1e-2f;
    w.reduce_b[i] = keep + h;
    const double up = loss_and_gradient(w, samples, box_weight, nullptr);
    w.reduce_b[i] = keep - h;
    const double down = loss_and_gradient(w, samples, box_weight, nullptr);
    w.reduce_b[i] = keep;
    EXPECT_NEAR(g.reduce_b[i], (up - down) / (2 * h), 2e-3 + 2e-2 * std::abs(g.reduce_b[i])) << "reduction bias " << i;
  }
  if (box_weight > 0) {  // the box term counts: the same weights have a larger loss with it
    HeadWeights unused;
    EXPECT_GT(loss_and_gradient(w, samples, box_weight, &unused), loss_and_gradient(w, samples, 0.0f, &unused) + 1e-3);
  }
}

INSTANTIATE_TEST_SUITE_P(HeadTraining, HeadGradient, ::testing::Values(0.0f, 1.5f));

// The two known-answer tasks' samples: 9 boxes of 3 x 3 bins of 8 channels of noise, a label of
// 3 classes or the rejection class; `mark` lights the object's evidence into it.
constexpr int kTaskChannels = 8, kTaskClasses = 3, kTaskBoxes = 9;

template <class Mark>
std::vector<TrainingSample> task(int n, unsigned seed, Mark mark) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0, 0.3f);
  std::vector<TrainingSample> out;
  for (int i = 0; i < n; ++i) {
    TrainingSample s;
    s.pooled.resize(kTaskBoxes, 9 * kTaskChannels);
    for (Eigen::Index k = 0; k < s.pooled.size(); ++k) s.pooled.data()[k] = noise(rng);
    s.label = static_cast<int>(rng() % (kTaskClasses + 1));
    if (s.label < kTaskClasses) mark(s, rng);
    out.push_back(std::move(s));
  }
  return out;
}

// A task with a known answer: the object is in one box of nine (which one varies), its class
// the channel that lights up there; a rejection sample lights nothing. MIL must find the box.
std::vector<TrainingSample> box_task(int n, unsigned seed) {
  const int channels = kTaskChannels, boxes = kTaskBoxes;
  return task(n, seed, [&](TrainingSample& s, std::mt19937& rng) {
    const auto b = static_cast<Eigen::Index>(rng() % boxes);
    for (int bin = 0; bin < 9; ++bin) s.pooled(b, bin * channels + s.label) += 2.0f;
  });
}

TEST(HeadTraining, LearnsWhichBoxHoldsTheObject) {
  const auto train = box_task(600, 1), test = box_task(300, 2);
  TrainOptions o;
  o.channels = 8;
  o.hidden = 16;
  o.epochs = 25;
  std::vector<EpochStats> seen;
  const HeadWeights w = train_head(train, 8, {"a", "b", "c"}, o, [&](const EpochStats& e) { seen.push_back(e); });
  ASSERT_EQ(seen.size(), 25u);
  EXPECT_LT(seen.back().loss, seen.front().loss);
  const Evaluation e = evaluate_head(w, test);
  EXPECT_GT(e.accuracy, 0.95) << "loss " << e.loss;
  EXPECT_EQ(e.per_class.size(), 4u);
}

// The box term's task: the class shows in three boxes, most strongly in one that is not the
// object's (a small box inside it, say), while the best-fitting box carries a mark of its own
// (channel 7, the same for every class). The frame's label alone picks the strongest box; with
// the box term the head learns to score the marked box highest.
std::vector<TrainingSample> fit_task(int n, unsigned seed) {
  const int channels = kTaskChannels, boxes = kTaskBoxes;
  return task(n, seed, [&](TrainingSample& s, std::mt19937& rng) {
    const auto fit = static_cast<Eigen::Index>(rng() % boxes);
    const auto strong = (fit + 1 + static_cast<Eigen::Index>(rng() % (boxes - 1))) % boxes;
    const auto other = (fit + 1 + static_cast<Eigen::Index>(rng() % (boxes - 1))) % boxes;
    s.iou.assign(boxes, 0.2f);
    s.iou[static_cast<std::size_t>(fit)] = 0.9f;
    for (int bin = 0; bin < 9; ++bin) {
      s.pooled(fit, bin * channels + s.label) += 1.5f;
      s.pooled(other, bin * channels + s.label) += 1.5f;
      s.pooled(strong, bin * channels + s.label) += 3.0f;
      s.pooled(fit, bin * channels + 7) += 2.0f;
    }
  });
}

TEST(HeadTraining, TheBoxTermMakesTheBestScoredBoxTheBestFitting) {
  const auto train = fit_task(600, 3), test = fit_task(300, 4);
  TrainOptions o;
  o.channels = 8;
  o.hidden = 16;
  o.epochs = 25;
  o.box_weight = 0;
  const Evaluation frame_only = evaluate_head(train_head(train, 8, {"a", "b", "c"}, o), test);
  o.box_weight = 1;
  const Evaluation with_boxes = evaluate_head(train_head(train, 8, {"a", "b", "c"}, o), test);
  EXPECT_NEAR(with_boxes.best_box_iou, 0.9, 1e-6);
  EXPECT_GT(frame_only.accuracy, 0.95);
  EXPECT_GT(with_boxes.accuracy, 0.95);
  EXPECT_LT(frame_only.box_iou, 0.5) << "the frame's label alone should not find the fitting box";
  EXPECT_GT(with_boxes.box_iou, 0.85);
}

TEST(HeadTraining, BadSamplesAreRefused) {
  auto s = random_samples(3, 9, 6, 2, 1);
  s[1].label = 7;
  EXPECT_THROW((void)train_head(s, 6, {"a", "b"}, TrainOptions{}), std::invalid_argument);
  EXPECT_THROW((void)train_head({}, 6, {"a", "b"}, TrainOptions{}), std::invalid_argument);
  s[1].label = 0;
  s[1].iou = {0.5f, 0.5f};  // two IoUs for nine boxes
  EXPECT_THROW((void)train_head(s, 6, {"a", "b"}, TrainOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace mcpl::dnn

// Training the recognition head (mcpl/dnn/head_training.hpp).
#include "mcpl/dnn/head_training.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace mcpl::dnn {

namespace {

// Adam's state for one parameter array.
struct Adam {
  Eigen::ArrayXf m, v;
  void step(float* p, const float* g, Eigen::Index n, double lr, double decay, int t, bool decayed) {
    if (m.size() != n) {
      m = Eigen::ArrayXf::Zero(n);
      v = Eigen::ArrayXf::Zero(n);
    }
    const float b1 = 0.9f, b2 = 0.999f;
    const float c1 = 1.0f - std::pow(b1, static_cast<float>(t)), c2 = 1.0f - std::pow(b2, static_cast<float>(t));
    for (Eigen::Index i = 0; i < n; ++i) {
      const float gi = g[i] + (decayed ? static_cast<float>(decay) * p[i] : 0.0f);
      m[i] = b1 * m[i] + (1 - b1) * gi;
      v[i] = b2 * v[i] + (1 - b2) * gi * gi;
      p[i] -= static_cast<float>(lr) * (m[i] / c1) / (std::sqrt(v[i] / c2) + 1e-8f);
    }
  }
};

struct Forward {
  RowMatrix x, reduced, a1, h, y;
};

// The forward pass of a batch: samples' pooled maps stacked, as roi_heads_pooled does for one.
void forward(const HeadWeights& w, const std::vector<const TrainingSample*>& batch, Forward& f) {
  const Eigen::Index boxes = batch.front()->pooled.rows();
  const int bins2 = w.bins * w.bins;
  const Eigen::Index rows = static_cast<Eigen::Index>(batch.size()) * boxes * bins2;
  f.x.resize(rows, w.in_channels);
  for (std::size_t n = 0; n < batch.size(); ++n)
    f.x.middleRows(static_cast<Eigen::Index>(n) * boxes * bins2, boxes * bins2) =
        Eigen::Map<const RowMatrix>(batch[n]->pooled.data(), boxes * bins2, w.in_channels);
  f.reduced.noalias() = f.x * w.reduce_w.transpose();
  f.reduced.rowwise() += w.reduce_b.transpose();
  const Eigen::Map<const RowMatrix> flat(f.reduced.data(), static_cast<Eigen::Index>(batch.size()) * boxes, static_cast<Eigen::Index>(bins2) * w.channels);
  f.a1.noalias() = flat * w.fc1_w.transpose();
  f.a1.rowwise() += w.fc1_b.transpose();
  f.h = f.a1.cwiseMax(0.0f);
  f.y.noalias() = f.h * w.fc2_w.transpose();
  f.y.rowwise() += w.fc2_b.transpose();
}

// Per sample: the MIL softmax's probabilities and, into dy, the loss's gradient on y(b, c). With
// the sample's IoUs and box_weight > 0, the box term: - log softmax_b(gamma y(b, label)) at the
// proposal that overlaps the object most.
double mil_loss(const RowMatrix& y, Eigen::Index first, Eigen::Index boxes, const TrainingSample& s, float gamma, float box_weight, RowMatrix* dy,
                double scale, int* predicted) {
  const int label = s.label;
  const Eigen::Index classes = y.cols();
  Eigen::VectorXd frame(classes);
  Eigen::MatrixXd attn(boxes, classes);  // d frame_c / d y(b, c): the softmax over boxes of gamma y
  for (Eigen::Index c = 0; c < classes; ++c) {
    const float m = y.block(first, c, boxes, 1).maxCoeff();
    double sum = 0;
    for (Eigen::Index b = 0; b < boxes; ++b) {
      const double e = std::exp(static_cast<double>(gamma) * (y(first + b, c) - m));
      attn(b, c) = e;
      sum += e;
    }
    attn.col(c) /= sum;
    frame[c] = m + std::log(sum) / gamma;
  }
  const double top = frame.maxCoeff();
  Eigen::VectorXd p = (frame.array() - top).exp();
  p /= p.sum();
  Eigen::Index arg = 0;
  p.maxCoeff(&arg);
  *predicted = static_cast<int>(arg);
  double loss = -std::log(std::max(p[label], 1e-12));
  const bool boxed = box_weight > 0 && label < classes - 1 && static_cast<Eigen::Index>(s.iou.size()) == boxes;
  Eigen::Index best = 0;
  if (boxed) {
    for (Eigen::Index b = 1; b < boxes; ++b)
      if (s.iou[static_cast<std::size_t>(b)] > s.iou[static_cast<std::size_t>(best)]) best = b;
    loss -= box_weight * std::log(std::max(attn(best, label), 1e-12));
  }
  if (dy) {
    for (Eigen::Index c = 0; c < classes; ++c) {
      const double g = (p[c] - (c == label ? 1.0 : 0.0)) * scale;
      for (Eigen::Index b = 0; b < boxes; ++b) (*dy)(first + b, c) = static_cast<float>(attn(b, c) * g);
    }
    if (boxed)  // d(-log attn(best)) / d y(b, label) = gamma (attn(b) - [b = best])
      for (Eigen::Index b = 0; b < boxes; ++b)
        (*dy)(first + b, label) += static_cast<float>(box_weight * gamma * (attn(b, label) - (b == best ? 1.0 : 0.0)) * scale);
  }
  return loss;
}

// The gradient of the batch's loss (dy: on the scores) on every weight, into g.
void backward(const HeadWeights& w, const Forward& f, const RowMatrix& dy, Eigen::Index rows, HeadWeights& g) {
  const int bins2 = w.bins * w.bins;
  g.fc2_w.noalias() = dy.transpose() * f.h;
  g.fc2_b = dy.colwise().sum().transpose();
  RowMatrix da1 = dy * w.fc2_w;
  da1 = (f.a1.array() > 0.0f).select(da1, 0.0f);
  const Eigen::Map<const RowMatrix> flat(f.reduced.data(), rows, static_cast<Eigen::Index>(bins2) * w.channels);
  g.fc1_w.noalias() = da1.transpose() * flat;
  g.fc1_b = da1.colwise().sum().transpose();
  RowMatrix dflat = da1 * w.fc1_w;
  const Eigen::Map<const RowMatrix> dred(dflat.data(), rows * bins2, w.channels);
  g.reduce_w.noalias() = dred.transpose() * f.x;
  g.reduce_b = dred.colwise().sum().transpose();
}

void check_samples(const std::vector<TrainingSample>& samples, int in_channels, int outputs, int bins) {
  if (samples.empty()) throw std::invalid_argument("training: no samples");
  const Eigen::Index boxes = samples.front().pooled.rows();
  for (const TrainingSample& s : samples) {
    if (s.pooled.rows() != boxes || s.pooled.cols() != static_cast<Eigen::Index>(bins) * bins * in_channels)
      throw std::invalid_argument("training: the samples' pooled features differ in size");
    if (s.label < 0 || s.label >= outputs) throw std::invalid_argument("training: a label outside the classes");
    if (!s.iou.empty() && static_cast<Eigen::Index>(s.iou.size()) != boxes) throw std::invalid_argument("training: a sample's IoUs are not one per box");
  }
}

}  // namespace

HeadWeights train_head(const std::vector<TrainingSample>& samples, int in_channels, const std::vector<std::string>& classes, const TrainOptions& o,
                       const std::function<void(const EpochStats&)>& on_epoch) {
  if (o.channels < 1 || o.hidden < 1 || o.epochs < 1 || o.batch < 1) throw std::invalid_argument("training: channels, hidden, epochs and batch must be positive");
  if (o.bins < 1 || o.sampling < 1 || !(o.gamma > 0)) throw std::invalid_argument("training: bins, sampling and gamma must be positive");
  if (!(o.box_weight >= 0)) throw std::invalid_argument("training: the box term's weight must be >= 0");
  HeadWeights w = HeadWeights::random(in_channels, o.channels, o.hidden, o.bins, classes, static_cast<unsigned>(o.seed));
  w.sampling = o.sampling;
  w.gamma = o.gamma;
  check_samples(samples, in_channels, w.outputs(), w.bins);
  const Eigen::Index boxes = samples.front().pooled.rows();
  std::vector<std::size_t> order(samples.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(o.seed);
  Adam a_rw, a_rb, a_1w, a_1b, a_2w, a_2b;
  int step = 0;
  Forward f;
  HeadWeights grad;
  for (int epoch = 1; epoch <= o.epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    double loss = 0;
    std::vector<int> right(static_cast<std::size_t>(w.outputs()), 0), seen(static_cast<std::size_t>(w.outputs()), 0);
    for (std::size_t start = 0; start < order.size(); start += static_cast<std::size_t>(o.batch)) {
      std::vector<const TrainingSample*> batch;
      for (std::size_t i = start; i < std::min(order.size(), start + static_cast<std::size_t>(o.batch)); ++i) batch.push_back(&samples[order[i]]);
      forward(w, batch, f);
      const auto n = static_cast<Eigen::Index>(batch.size());
      RowMatrix dy(n * boxes, w.outputs());
      for (Eigen::Index s = 0; s < n; ++s) {
        int predicted = 0;
        const TrainingSample& sample = *batch[static_cast<std::size_t>(s)];
        const int label = sample.label;
        loss += mil_loss(f.y, s * boxes, boxes, sample, w.gamma, o.box_weight, &dy, 1.0 / static_cast<double>(n), &predicted);
        ++seen[static_cast<std::size_t>(label)];
        right[static_cast<std::size_t>(label)] += predicted == label ? 1 : 0;
      }
      HeadWeights& g = grad;
      backward(w, f, dy, n * boxes, g);
      ++step;
      a_rw.step(w.reduce_w.data(), g.reduce_w.data(), w.reduce_w.size(), o.learning_rate, o.weight_decay, step, true);
      a_rb.step(w.reduce_b.data(), g.reduce_b.data(), w.reduce_b.size(), o.learning_rate, 0, step, false);
      a_1w.step(w.fc1_w.data(), g.fc1_w.data(), w.fc1_w.size(), o.learning_rate, o.weight_decay, step, true);
      a_1b.step(w.fc1_b.data(), g.fc1_b.data(), w.fc1_b.size(), o.learning_rate, 0, step, false);
      a_2w.step(w.fc2_w.data(), g.fc2_w.data(), w.fc2_w.size(), o.learning_rate, o.weight_decay, step, true);
      a_2b.step(w.fc2_b.data(), g.fc2_b.data(), w.fc2_b.size(), o.learning_rate, 0, step, false);
    }
    EpochStats st;
    st.epoch = epoch;
    st.loss = loss / static_cast<double>(samples.size());
    double acc = 0;
    int present = 0;
    for (std::size_t c = 0; c < seen.size(); ++c)
      if (seen[c] > 0) {
        acc += static_cast<double>(right[c]) / seen[c];
        ++present;
      }
    st.accuracy = present ? acc / present : 0;
    if (on_epoch) on_epoch(st);
  }
  return w;
}

double loss_and_gradient(const HeadWeights& w, const std::vector<TrainingSample>& samples, float box_weight, HeadWeights* gradient) {
  check_samples(samples, w.in_channels, w.outputs(), w.bins);
  std::vector<const TrainingSample*> batch;
  for (const TrainingSample& s : samples) batch.push_back(&s);
  Forward f;
  forward(w, batch, f);
  const Eigen::Index boxes = samples.front().pooled.rows();
  const auto n = static_cast<Eigen::Index>(batch.size());
  RowMatrix dy(n * boxes, w.outputs());
  double loss = 0;
  for (Eigen::Index s = 0; s < n; ++s) {
    int predicted = 0;
    loss += mil_loss(f.y, s * boxes, boxes, *batch[static_cast<std::size_t>(s)], w.gamma, box_weight, &dy, 1.0 / static_cast<double>(n), &predicted);
  }
  if (gradient) backward(w, f, dy, n * boxes, *gradient);
  return loss / static_cast<double>(n);
}

Evaluation evaluate_head(const HeadWeights& w, const std::vector<TrainingSample>& samples) {
  check_samples(samples, w.in_channels, w.outputs(), w.bins);
  Evaluation e;
  std::vector<int> right(static_cast<std::size_t>(w.outputs()), 0), seen(static_cast<std::size_t>(w.outputs()), 0);
  int total_right = 0, boxed = 0;
  for (const TrainingSample& s : samples) {
    const RowMatrix y = roi_heads_pooled(w, s.pooled);
    int predicted = 0;
    e.loss += mil_loss(y, 0, y.rows(), s, w.gamma, 0.0f, nullptr, 1.0, &predicted);  // the frame's loss, comparable across box weights
    if (s.label < w.rejection() && static_cast<Eigen::Index>(s.iou.size()) == y.rows()) {
      Eigen::Index chosen = 0;
      y.col(s.label).maxCoeff(&chosen);
      e.box_iou += s.iou[static_cast<std::size_t>(chosen)];
      e.best_box_iou += *std::max_element(s.iou.begin(), s.iou.end());
      ++boxed;
    }
    ++seen[static_cast<std::size_t>(s.label)];
    right[static_cast<std::size_t>(s.label)] += predicted == s.label ? 1 : 0;
    total_right += predicted == s.label ? 1 : 0;
  }
  e.loss /= static_cast<double>(samples.size());
  if (boxed > 0) {
    e.box_iou /= boxed;
    e.best_box_iou /= boxed;
  }
  e.sample_accuracy = static_cast<double>(total_right) / static_cast<double>(samples.size());
  std::vector<double> present;
  e.per_class.assign(seen.size(), 0.0);
  for (std::size_t c = 0; c < seen.size(); ++c)
    if (seen[c] > 0) {
      e.per_class[c] = static_cast<double>(right[c]) / seen[c];
      present.push_back(e.per_class[c]);
    }
  if (!present.empty()) {
    e.accuracy = std::accumulate(present.begin(), present.end(), 0.0) / static_cast<double>(present.size());
    double v = 0;
    for (double a : present) v += (a - e.accuracy) * (a - e.accuracy);
    e.accuracy_std = std::sqrt(v / static_cast<double>(present.size()));
  }
  return e;
}

}  // namespace mcpl::dnn

// The reduction layer, the ROI heads and the MIL aggregation (mcpl/dnn/recognition_head.hpp).
#include "mcpl/dnn/recognition_head.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "mcpl/io/json_whole.hpp"

namespace mcpl::dnn {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMagic = "mcpl-recognition-head 1";

template <class M>
void write_floats(std::ofstream& f, const M& m) {
  // Row-major matrices and vectors are contiguous in the order the file keeps.
  f.write(reinterpret_cast<const char*>(m.data()), static_cast<std::streamsize>(m.size() * sizeof(float)));
}

template <class M>
void read_floats(std::ifstream& f, M& m, const fs::path& file, const char* what) {
  f.read(reinterpret_cast<char*>(m.data()), static_cast<std::streamsize>(m.size() * sizeof(float)));
  if (f.gcount() != static_cast<std::streamsize>(m.size() * sizeof(float)))
    throw HeadFileError(file.string() + ": ends inside " + what + " (truncated file?)");
  for (Eigen::Index i = 0; i < m.size(); ++i)
    if (!std::isfinite(m.data()[i])) throw HeadFileError(file.string() + ": " + what + " holds a value that is not finite");
}

}  // namespace

HeadWeights HeadWeights::random(int in_channels, int channels, int hidden, int bins, std::vector<std::string> classes, unsigned seed) {
  HeadWeights w;
  w.bins = bins;
  w.in_channels = in_channels;
  w.channels = channels;
  w.hidden = hidden;
  w.classes = std::move(classes);
  std::mt19937 rng(seed);
  const auto fill = [&rng](RowMatrix& m, int rows, int cols) {
    std::normal_distribution<float> n(0.0f, std::sqrt(2.0f / static_cast<float>(cols)));
    m.resize(rows, cols);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = n(rng);
  };
  fill(w.reduce_w, channels, in_channels);
  w.reduce_b = Eigen::VectorXf::Zero(channels);
  fill(w.fc1_w, hidden, w.bins * w.bins * channels);
  w.fc1_b = Eigen::VectorXf::Zero(hidden);
  fill(w.fc2_w, w.outputs(), hidden);
  w.fc2_w *= 0.1f;  // small logits at first: every class starts near equally likely
  w.fc2_b = Eigen::VectorXf::Zero(w.outputs());
  return w;
}

void save_head(const fs::path& file, const HeadWeights& w) {
  const fs::path tmp = file.string() + ".part";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw HeadFileError(file.string() + ": cannot be written");
    nlohmann::json h = {{"in_channels", w.in_channels}, {"channels", w.channels}, {"bins", w.bins}, {"sampling", w.sampling},
                        {"hidden", w.hidden}, {"gamma", w.gamma}, {"classes", w.classes}, {"backbone", w.backbone},
                        {"input_side", w.input_side}, {"input_scale", w.input_scale},
                        {"input_mean", {w.input_mean[0], w.input_mean[1], w.input_mean[2]}}, {"trained", w.trained}};
    f << kMagic << "\n" << h.dump() << "\n";
    write_floats(f, w.reduce_w);
    write_floats(f, w.reduce_b);
    write_floats(f, w.fc1_w);
    write_floats(f, w.fc1_b);
    write_floats(f, w.fc2_w);
    write_floats(f, w.fc2_b);
    if (!f) throw HeadFileError(file.string() + ": writing failed (disk full?)");
  }
  fs::rename(tmp, file);
}

HeadWeights load_head(const fs::path& file) {
  std::ifstream f(file, std::ios::binary);
  if (!f) throw HeadFileError(file.string() + ": no such recognition weights file");
  std::string magic, header;
  std::getline(f, magic);
  if (magic != kMagic) throw HeadFileError(file.string() + ": not a recognition weights file (its first line is not \"" + kMagic + "\")");
  std::getline(f, header);
  HeadWeights w;
  try {
    const nlohmann::json h = nlohmann::json::parse(header);
    const auto whole = [&](const char* key, std::optional<int> fallback = std::nullopt) {
      if (fallback && !h.contains(key)) return *fallback;
      const auto v = io::json_whole<int>(h.at(key));
      if (!v) throw HeadFileError(file.string() + ": its header's " + key + " is " + h.at(key).dump() + ", not a whole number");
      return *v;
    };
    w.in_channels = whole("in_channels");
    w.channels = whole("channels");
    w.bins = whole("bins");
    w.sampling = whole("sampling");
    w.hidden = whole("hidden");
    w.gamma = h.at("gamma").get<float>();
    w.classes = h.at("classes").get<std::vector<std::string>>();
    w.backbone = h.value("backbone", "");
    w.input_side = whole("input_side", 224);
    // The first files were trained before the scale was recorded, on inputs in [0, 1].
    w.input_scale = h.value("input_scale", 1.0 / 255);
    const std::vector<double> mean = h.value("input_mean", std::vector<double>{0, 0, 0});
    if (mean.size() != 3) throw HeadFileError(file.string() + ": its header's input_mean must hold 3 values (R, G, B)");
    for (int k = 0; k < 3; ++k) w.input_mean[k] = mean[static_cast<std::size_t>(k)];
    w.trained = h.value("trained", "");
  } catch (const nlohmann::json::exception& e) {
    throw HeadFileError(file.string() + ": its header is not valid: " + e.what());
  }
  const auto in = [](int v, int lo, int hi) { return v >= lo && v <= hi; };
  if (!in(w.in_channels, 1, 8192) || !in(w.channels, 1, 8192) || !in(w.bins, 1, 16) || !in(w.sampling, 1, 8) || !in(w.hidden, 1, 8192) ||
      w.classes.empty() || w.classes.size() > 1000 || !(w.gamma > 0) || !in(w.input_side, 32, 2048) ||
      !(w.input_scale > 0) || !std::isfinite(w.input_scale) || !std::isfinite(w.input_mean[0] + w.input_mean[1] + w.input_mean[2]))
    throw HeadFileError(file.string() + ": its header gives sizes out of range");
  // The arrays' size from the header, checked against the file before anything is allocated (a
  // corrupt header within the ranges above could otherwise ask for 64 GB).
  {
    using U = std::uint64_t;
    const U c = static_cast<U>(w.channels), h = static_cast<U>(w.hidden), o = static_cast<U>(w.outputs()), b = static_cast<U>(w.bins);
    const U floats = c * static_cast<U>(w.in_channels) + c + h * b * b * c + h + o * h + o;
    // A header that ends the file (no newline after it) leaves the stream at its end, where
    // tellg() says -1: no bytes of weights (fuzzing found that this skipped the check).
    U rest = 0;
    if (!f.eof()) {
      std::error_code ec;
      const std::streamoff at = f.tellg();
      const U size = std::filesystem::file_size(file, ec);
      if (ec || at < 0 || static_cast<U>(at) > size) throw HeadFileError(file.string() + ": cannot be read to its end");
      rest = size - static_cast<U>(at);
    }
    if (rest != floats * sizeof(float))
      throw HeadFileError(file.string() + ": holds " + std::to_string(rest) + " bytes of weights, but its header's sizes need " +
                          std::to_string(floats * sizeof(float)) + " (truncated, or not the header's file)");
  }
  w.reduce_w.resize(w.channels, w.in_channels);
  w.reduce_b.resize(w.channels);
  w.fc1_w.resize(w.hidden, w.bins * w.bins * w.channels);
  w.fc1_b.resize(w.hidden);
  w.fc2_w.resize(w.outputs(), w.hidden);
  w.fc2_b.resize(w.outputs());
  read_floats(f, w.reduce_w, file, "the reduction layer");
  read_floats(f, w.reduce_b, file, "the reduction layer's bias");
  read_floats(f, w.fc1_w, file, "the hidden layer");
  read_floats(f, w.fc1_b, file, "the hidden layer's bias");
  read_floats(f, w.fc2_w, file, "the classifier");
  read_floats(f, w.fc2_b, file, "the classifier's bias");
  if (f.peek() != std::char_traits<char>::eof()) throw HeadFileError(file.string() + ": has bytes after the last array (not the sizes its header gives)");
  return w;
}

void roi_align(const FeatureMap& map, const Box& box, int bins, int sampling, float scale, float* out) {
  const int c = map.channels;
  std::fill(out, out + static_cast<std::size_t>(bins) * bins * c, 0.0f);
  const float x0 = box.x0 * scale - 0.5f, y0 = box.y0 * scale - 0.5f;
  const float bw = std::max((box.x1 - box.x0) * scale, 1e-3f) / static_cast<float>(bins);
  const float bh = std::max((box.y1 - box.y0) * scale, 1e-3f) / static_cast<float>(bins);
  const float share = 1.0f / static_cast<float>(sampling * sampling);
  for (int i = 0; i < bins; ++i)
    for (int j = 0; j < bins; ++j) {
      float* dst = out + static_cast<std::size_t>(i * bins + j) * c;
      for (int sy = 0; sy < sampling; ++sy)
        for (int sx = 0; sx < sampling; ++sx) {
          float y = y0 + (static_cast<float>(i) + (static_cast<float>(sy) + 0.5f) / static_cast<float>(sampling)) * bh;
          float x = x0 + (static_cast<float>(j) + (static_cast<float>(sx) + 0.5f) / static_cast<float>(sampling)) * bw;
          if (y < -1.0f || y > static_cast<float>(map.height) || x < -1.0f || x > static_cast<float>(map.width)) continue;  // outside: zero
          y = std::max(y, 0.0f);
          x = std::max(x, 0.0f);
          int yl = static_cast<int>(y), xl = static_cast<int>(x), yh, xh;
          if (yl >= map.height - 1) {
            yl = yh = map.height - 1;
            y = static_cast<float>(yl);
          } else {
            yh = yl + 1;
          }
          if (xl >= map.width - 1) {
            xl = xh = map.width - 1;
            x = static_cast<float>(xl);
          } else {
            xh = xl + 1;
          }
          const float ly = y - static_cast<float>(yl), lx = x - static_cast<float>(xl);
          const float w00 = (1 - ly) * (1 - lx) * share, w01 = (1 - ly) * lx * share, w10 = ly * (1 - lx) * share, w11 = ly * lx * share;
          const float *p00 = map.at(yl, xl), *p01 = map.at(yl, xh), *p10 = map.at(yh, xl), *p11 = map.at(yh, xh);
          for (int k = 0; k < c; ++k) dst[k] += w00 * p00[k] + w01 * p01[k] + w10 * p10[k] + w11 * p11[k];
        }
    }
}

FeatureMap reduce(const HeadWeights& w, const FeatureMap& backbone) {
  if (backbone.channels != w.in_channels)
    throw std::invalid_argument("recognition: the backbone gives " + std::to_string(backbone.channels) + " channels, the weights expect " +
                                std::to_string(w.in_channels) + " (train them on this backbone: mcpl gaze train --backbone FILE)");
  FeatureMap r;
  r.height = backbone.height;
  r.width = backbone.width;
  r.channels = w.channels;
  r.data.resize(static_cast<std::size_t>(r.height) * r.width * r.channels);
  const Eigen::Index cells = static_cast<Eigen::Index>(r.height) * r.width;
  const Eigen::Map<const RowMatrix> in(backbone.data.data(), cells, backbone.channels);
  Eigen::Map<RowMatrix> outm(r.data.data(), cells, r.channels);
  outm.noalias() = in * w.reduce_w.transpose();
  outm.rowwise() += w.reduce_b.transpose();
  return r;
}

namespace {

RowMatrix classify(const HeadWeights& w, const RowMatrix& flat) {
  RowMatrix h = flat * w.fc1_w.transpose();
  h.rowwise() += w.fc1_b.transpose();
  h = h.cwiseMax(0.0f);
  RowMatrix y = h * w.fc2_w.transpose();
  y.rowwise() += w.fc2_b.transpose();
  return y;
}

}  // namespace

RowMatrix roi_heads(const HeadWeights& w, const FeatureMap& reduced, const std::vector<Box>& boxes) {
  const int per = w.bins * w.bins * w.channels;
  RowMatrix flat(static_cast<Eigen::Index>(boxes.size()), per);
  const float scale = static_cast<float>(reduced.width) / static_cast<float>(w.input_side);
  for (std::size_t b = 0; b < boxes.size(); ++b) roi_align(reduced, boxes[b], w.bins, w.sampling, scale, flat.row(static_cast<Eigen::Index>(b)).data());
  return classify(w, flat);
}

RowMatrix roi_heads_pooled(const HeadWeights& w, const RowMatrix& pooled) {
  const int bins2 = w.bins * w.bins;
  const Eigen::Index boxes = pooled.rows();
  // Each box's P P x C block through the reduction: rows (box, bin), then one row per box again.
  const Eigen::Map<const RowMatrix> cells(pooled.data(), boxes * bins2, w.in_channels);
  RowMatrix reduced = cells * w.reduce_w.transpose();
  reduced.rowwise() += w.reduce_b.transpose();
  const Eigen::Map<const RowMatrix> flat(reduced.data(), boxes, static_cast<Eigen::Index>(bins2) * w.channels);
  return classify(w, RowMatrix(flat));
}

Recognition mil(const RowMatrix& y, float gamma) {
  Recognition r;
  const Eigen::Index classes = y.cols();
  r.frame_scores.assign(static_cast<std::size_t>(classes), 0.0f);
  for (Eigen::Index c = 0; c < classes; ++c) {
    // Eq. 3, with the maximum taken out so that exp never overflows.
    const float m = y.col(c).maxCoeff();
    double s = 0;
    for (Eigen::Index b = 0; b < y.rows(); ++b) s += std::exp(static_cast<double>(gamma) * (y(b, c) - m));
    r.frame_scores[static_cast<std::size_t>(c)] = m + static_cast<float>(std::log(s) / gamma);
  }
  const float top = *std::max_element(r.frame_scores.begin(), r.frame_scores.end());
  double z = 0;
  r.probabilities.resize(r.frame_scores.size());
  for (std::size_t c = 0; c < r.frame_scores.size(); ++c) z += std::exp(static_cast<double>(r.frame_scores[c] - top));
  for (std::size_t c = 0; c < r.frame_scores.size(); ++c)
    r.probabilities[c] = static_cast<float>(std::exp(static_cast<double>(r.frame_scores[c] - top)) / z);
  r.cls = static_cast<int>(std::max_element(r.probabilities.begin(), r.probabilities.end()) - r.probabilities.begin());
  Eigen::Index best = 0;
  y.col(r.cls).maxCoeff(&best);
  r.box = static_cast<int>(best);
  return r;
}

}  // namespace mcpl::dnn

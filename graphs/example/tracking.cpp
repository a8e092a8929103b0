#include "example/tracking.hpp"

#include <bit>
#include <cmath>
#include <stdexcept>

namespace mcpl::example {

namespace {

constexpr double kTwoPi = 6.283185307179586;

struct Observation {
  int frame = 0;
  double zx = 0, zy = 0;
};
struct Particle {
  int frame = 0;
  double x = 0, y = 0;
  double zx = 0, zy = 0;  // the frame's measurement travels with the particle
};
struct Weighted {
  int frame = 0;
  double x = 0, y = 0, w = 0;
};
struct ParticleSet {
  std::vector<double> x, y;
};
struct Estimate {
  int frame = 0;
  double x = 0, y = 0;
};

void truth(int frame, double& x, double& y) {
  const double a = kTwoPi * frame / 80.0;
  x = std::cos(a);
  y = 0.6 * std::sin(a);
}

// Measures the true position with Gaussian noise, one frame at a time.
struct Observe : Process {
  Out<Observation> out{this, "out"};
  TrackingConfig cfg;
  explicit Observe(const TrackingConfig& c) : cfg(c) {}
  std::string kind() const override { return "observe"; }
  Task run() override {
    for (int f = 0; f < cfg.frames; ++f) {
      double x, y;
      truth(f, x, y);
      co_await out.write(Observation{f, x + rng().normal(0, cfg.measurement_sigma), y + rng().normal(0, cfg.measurement_sigma)});
    }
  }
};

// Draws the frame's particles from the previous (resampled) set with motion noise.
struct Predict : Process {
  In<Observation> obs{this, "obs"};
  In<ParticleSet> prior{this, "prior"};
  Out<Particle> out{this, "out"};
  TrackingConfig cfg;
  explicit Predict(const TrackingConfig& c) : cfg(c) {}
  std::string kind() const override { return "predict"; }
  Task run() override {
    ParticleSet set;
    for (int i = 0; i < cfg.particles; ++i) {
      set.x.push_back(rng().uniform(-1.5, 1.5));
      set.y.push_back(rng().uniform(-1.0, 1.0));
    }
    while (auto z = co_await obs.read()) {
      for (int i = 0; i < cfg.particles; ++i) {
        const auto k = static_cast<std::size_t>(i);
        co_await out.write(Particle{z->frame, set.x[k] + rng().normal(0, cfg.motion_sigma), set.y[k] + rng().normal(0, cfg.motion_sigma),
                                    z->zx, z->zy});
      }
      auto next = co_await prior.read();  // the resampled set of this frame: the feedback loop
      if (!next) break;
      set = std::move(*next);
    }
  }
};

// The likelihood of one particle: replicable (no state, per-token randomness only).
struct Likelihood : Process {
  In<Particle> in{this, "in"};
  Out<Weighted> out{this, "out"};
  TrackingConfig cfg;
  explicit Likelihood(const TrackingConfig& c) : cfg(c) {}
  std::string kind() const override { return "likelihood"; }
  Task run() override {
    const double inv = 1.0 / (2 * cfg.measurement_sigma * cfg.measurement_sigma);
    while (auto p = co_await in.read()) {
      // Synthetic "rendering": integrates the Gaussian over a small jittered footprint, as a
      // raster core integrates a rendered patch; the amount of work is the knob.
      Rng r = rng_at(in.index());
      double w = 0;
      for (int k = 0; k < cfg.likelihood_work; ++k) {
        const double dx = p->x - p->zx + 1e-3 * (r.uniform() - 0.5);
        const double dy = p->y - p->zy + 1e-3 * (r.uniform() - 0.5);
        w += std::exp(-(dx * dx + dy * dy) * inv);
      }
      co_await out.write(Weighted{p->frame, p->x, p->y, w / cfg.likelihood_work + 1e-300});
    }
  }
};

// Gathers a frame's weighted particles, estimates, and resamples (systematic resampling).
struct Resample : Process {
  In<Weighted> in{this, "in"};
  Out<ParticleSet> posterior{this, "posterior"};
  Out<Estimate> estimate{this, "estimate"};
  TrackingConfig cfg;
  explicit Resample(const TrackingConfig& c) : cfg(c) {}
  std::string kind() const override { return "resample"; }
  Task run() override {
    const auto m = static_cast<std::size_t>(cfg.particles);
    std::vector<double> x(m), y(m), cdf(m);
    for (;;) {
      double total = 0, ex = 0, ey = 0;
      int frame = -1;
      for (std::size_t i = 0; i < m; ++i) {
        auto w = co_await in.read();
        if (!w) co_return;
        if (frame >= 0 && w->frame != frame) throw std::logic_error("resample: particles of two frames interleaved");
        frame = w->frame;
        x[i] = w->x;
        y[i] = w->y;
        total += w->w;
        cdf[i] = total;
        ex += w->w * w->x;
        ey += w->w * w->y;
      }
      co_await estimate.write(Estimate{frame, ex / total, ey / total});
      ParticleSet next;
      next.x.reserve(m);
      next.y.reserve(m);
      const double step = total / static_cast<double>(m);
      double u = rng().uniform() * step;
      std::size_t j = 0;
      for (std::size_t i = 0; i < m; ++i, u += step) {
        while (j + 1 < m && cdf[j] < u) ++j;
        next.x.push_back(x[j]);
        next.y.push_back(y[j]);
      }
      co_await posterior.write(std::move(next));
    }
  }
};

struct Report : Process {
  In<Estimate> in{this, "in"};
  TrackingResult* out;
  explicit Report(TrackingResult* r) : out(r) {}
  std::string kind() const override { return "report"; }
  Task run() override {
    double se = 0;
    std::uint64_t h = 0;
    while (auto e = co_await in.read()) {
      double tx, ty;
      truth(e->frame, tx, ty);
      out->estimate_x.push_back(e->x);
      out->estimate_y.push_back(e->y);
      out->truth_x.push_back(tx);
      out->truth_y.push_back(ty);
      se += (e->x - tx) * (e->x - tx) + (e->y - ty) * (e->y - ty);
      h = mix_keys(mix_keys(h, std::bit_cast<std::uint64_t>(e->x)), std::bit_cast<std::uint64_t>(e->y));
    }
    out->rmse = out->estimate_x.empty() ? 0.0 : std::sqrt(se / static_cast<double>(out->estimate_x.size()));
    out->output_hash = h;
  }
};

}  // namespace

Graph build_tracking_graph(const TrackingConfig& cfg, TrackingResult& out) {
  if (cfg.frames < 1 || cfg.particles < 1 || cfg.replicas < 1 || cfg.likelihood_work < 1 || cfg.depth < 1)
    throw std::invalid_argument("tracking example: frames, particles, replicas, work and depth must all be at least 1");
  GraphBuilder b("tracking");
  auto& observe = b.add<Observe>("observe", cfg);
  auto& predict = b.add<Predict>("predict", cfg);
  auto likelihood = replicate<Likelihood>(b, "likelihood", static_cast<std::size_t>(cfg.replicas), cfg.depth, cfg);
  auto& resample = b.add<Resample>("resample", cfg);
  auto& report = b.add<Report>("report", &out);
  b.connect(observe.out, predict.obs, 2);
  b.connect(predict.out, likelihood.in, cfg.depth);
  b.connect(likelihood.out, resample.in, cfg.depth);
  b.connect(resample.posterior, predict.prior, 1);
  b.connect(resample.estimate, report.in, 2);
  return std::move(b).build();
}

}  // namespace mcpl::example

// `mcpl run --record`: what every call of the lowered region reads and writes, from a CPU run.
// The file is a sequence of named entries (format below), each the bytes of plain data in the
// region's own token and configuration types at number_t = double; the lowered project's
// testbench (tb/record.h) reads them back. The run is the formats' loop (in double the fused
// loop, whose bits are the graph's: the Estimator tests check output_hash of both).
//
// Format: hw::RecordWriter (hw/lower/include/mcpl/hw/project.hpp).
#include <fstream>

#include <nlohmann/json.hpp>

#include "mcpl/io/atomic_file.hpp"
#include "mcpl/geometry/eigen.hpp"
#include "mcpl/hw/project.hpp"
#include "mcpl/pose/lower.hpp"
#include "mcpl/pose/numeric.hpp"
#include "mcpl/pose/region_types.hpp"

namespace mcpl::pose {

namespace {

namespace hr = hls_region;
using D = UniformNumbers<double>;

using hw::RecordWriter;

std::vector<hr::MessageSlot<D>> slots(const Message& m) {
  std::vector<hr::MessageSlot<D>> out(m.particles.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {m.particles[i], m.weights[i], m.belief_unary[i]};
  return out;
}

}  // namespace

EstimateResult record_run(const Problem& p, const std::filesystem::path& file, int threads, Numeric numeric) {
  if (!file.parent_path().empty()) std::filesystem::create_directories(file.parent_path());
  const std::filesystem::path partial = file.string() + ".partial";
  RecordWriter w(partial);
  w.put("seed", static_cast<std::uint64_t>(p.seed()));
  w.put("calls", static_cast<std::int32_t>(p.iterations()));
  w.put("particles", static_cast<std::int32_t>(p.particles()));
  w.put("depth", p.depth_m);
  w.put("labels", p.labels);
  for (std::size_t n = 0; n < p.nodes.size(); ++n) {
    const Node& node = p.nodes[n];
    const std::string N = "n" + std::to_string(n);
    w.put(N + ".vertices", node.unary->vertices);
    w.put(N + ".triangles", node.unary->triangles);
    w.put(N + ".mask", node.mask);
    w.put(N + ".segmentation", node.unary->segmentation->table());
    w.put(N + ".unary", unary_config(*node.unary));
    w.put(N + ".proposal", proposal_config(node));
  }
  for (std::size_t e = 0; e < p.streams.size(); ++e) {
    w.put("s" + std::to_string(e) + ".pairwise", pairwise_config(p, e));
  }
  const IterationTap tap = [&](const IterationRecord& r) {
    const std::string C = "call" + std::to_string(r.iteration) + ".";
    for (std::size_t e = 0; e < p.streams.size(); ++e) {
      const std::string S = C + "s" + std::to_string(e);
      w.put(S + ".sampler", belief_sample_config(p, e, r.iteration));
      w.put(S + ".message_in", slots(r.messages_in[e]));
      w.put(S + ".message_out", slots(r.messages_out[e]));
    }
    for (std::size_t n = 0; n < p.nodes.size(); ++n) {
      const std::string N = C + "n" + std::to_string(n);
      w.put(N + ".belief_in", r.belief_in[n]);
      w.put(N + ".belief_out", r.belief_out[n]);
      w.put(N + ".estimate_in", hr::Estimate<D>{r.estimates_in[n]});
      w.put(N + ".estimate_out", hr::Estimate<D>{r.estimates_out[n]});
    }
  };
  EstimateResult result = estimate_numeric(p, numeric, threads, {}, tap);
  w.close();
  nlohmann::json manifest = {{"schema", "mcpl.record/1"},
                             {"object", p.model.name()},
                             {"algorithm", to_string(p.design.synth.algorithm)},
                             {"frame", p.frame.id},
                             {"numeric", to_string(numeric)},
                             {"seed", p.seed()},
                             {"calls", p.iterations()},
                             {"particles", p.particles()},
                             {"output_hash", result.output_hash},
                             {"entries", w.entries()}};
  io::write_file(file.string() + ".json", manifest.dump(1) + "\n");
  std::filesystem::rename(partial, file);
  return result;
}

}  // namespace mcpl::pose

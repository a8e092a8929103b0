// mcpl graph: a pose-estimation design's graph as data (--json) and as a picture (--dot, --svg),
// built and not run.
#include <iostream>

#include "mcpl/commands.hpp"
#include "mcpl/design_args.hpp"
#include "mcpl/output.hpp"
#include "mcpl/pose/estimator.hpp"
#include "mcpl/runtime/describe.hpp"

namespace mcpl::cli {

namespace {
struct GraphCli : DesignArgs {
  bool json = false, full = false;
  std::string dot, svg;
};

int run_graph(const GraphCli& c) {
  const pose::Problem p = c.problem();
  pose::EstimateResult unused;
  const pose::Progress none;
  const Graph g = pose::build_graph(p, unused, none);
  const Profile structure = structure_of(g);
  std::string dot_path = c.dot;
  if (dot_path.empty() && !c.svg.empty()) dot_path = c.svg + ".dot";
  if (!dot_path.empty()) write_file(dot_path, structure.to_dot(c.full));
  if (!c.svg.empty() && render_svg(dot_path, c.svg) && !c.quiet) std::cerr << "mcpl: graph picture written to " << c.svg << "\n";
  if (c.json) {
    std::cout << describe_json(g);
    return kOk;
  }
  std::cout << g.name() << ": " << g.processes().size() << " processes, " << g.channels().size() << " channels, " << g.groups().size()
            << " replicated stages\n";
  for (const ProcessGroup& grp : g.groups()) std::cout << "  " << grp.name << " x " << grp.replicas.size() << "\n";
  return kOk;
}
}  // namespace

void add_graph(CLI::App& app, Command& selected) {
  auto c = std::make_shared<GraphCli>();
  CLI::App* s = app.add_subcommand("graph", "Describe a pose-estimation design's graph without running it: processes, channels (type, depth), replicated stages");
  add_design_options(s, *c);
  s->add_flag("--json", c->json, "Print the graph as JSON (mcpl.graph/1)");
  s->add_option("--dot", c->dot, "Write the graph as Graphviz");
  s->add_option("--svg", c->svg, "Render the graph to SVG (needs Graphviz)");
  s->add_flag("--full", c->full, "Every process and channel (default: a box per message stream, a node per replicated stage)");
  s->callback([c, &selected] { selected = [c] { return run_graph(*c); }; });
}

}  // namespace mcpl::cli

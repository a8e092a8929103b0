// mcpl objects: generates the six tools (URDF + binary STL per part) into a folder.
#include <filesystem>
#include <iostream>

#include "mcpl/commands.hpp"
#include "mcpl/datagen/tools.hpp"

namespace mcpl::cli {

namespace {
struct ObjectsOptions {
  std::string out;
  std::vector<std::string> objects;
};

int run_objects(const ObjectsOptions& o) {
  // Every name is checked (and an unknown one rejected with the list of known tools) before
  // anything is built or written.
  const std::vector<datagen::Tool> tools = datagen::make_tools(o.objects);
  const std::filesystem::path out(o.out);
  const auto written = datagen::write_objects(tools, out);
  for (const auto& t : tools)
    std::cout << datagen::tool_summary(t) << "  -> " << (out / t.name / (t.name + ".urdf")).string() << " and "
              << t.parts.size() << " meshes in " << (out / t.name / "meshes").string() << "\n";
  std::cout << "wrote " << written.size() << " files for " << tools.size() << (tools.size() == 1 ? " tool" : " tools")
            << ", listed in " << (out / "README.md").string() << "\n";
  return kOk;
}
}  // namespace

void add_objects(CLI::App& app, Command& selected) {
  auto opts = std::make_shared<ObjectsOptions>();
  std::string known;
  for (const auto& n : datagen::tool_names()) known += (known.empty() ? "" : ", ") + n;
  CLI::App* c = app.add_subcommand("objects", "Generate the six articulated tools (URDF + binary STL meshes) into a folder");
  c->add_option("--out", opts->out, "Output folder: writes <tool>/<tool>.urdf, <tool>/meshes/<part>.stl and README.md")->required();
  c->add_option("--objects", opts->objects, "Comma-separated tools to generate (default: all): " + known)->delimiter(',');
  c->callback([opts, &selected] { selected = [opts] { return run_objects(*opts); }; });
}

}  // namespace mcpl::cli

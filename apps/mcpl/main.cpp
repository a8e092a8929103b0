// mcpl: the command-line front end of the Monte-Carlo Perception Library.
#include <CLI/CLI.hpp>

#include <iostream>

#include "mcpl/commands.hpp"
#include "mcpl/runtime.hpp"

int main(int argc, char** argv) {
  CLI::App app{"mcpl: Monte-Carlo Perception Library, a Kahn-process-network dataflow runtime for robot perception\n"
               "that runs on oneTBB, profiles every channel, and mirrors the FPGA's streams."};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print help for every subcommand");
  mcpl::cli::Command selected;

  app.add_subcommand("version", "Print the version")->callback([&] {
    selected = [] {
      std::cout << "mcpl " << MCPL_VERSION << "\n";
      return mcpl::cli::kOk;
    };
  });
  mcpl::cli::add_example(app, selected);
  mcpl::cli::add_objects(app, selected);
  mcpl::cli::add_model(app, selected);
  mcpl::cli::add_dataset(app, selected);
  mcpl::cli::add_configure(app, selected);
  mcpl::cli::add_run(app, selected);
  mcpl::cli::add_eval(app, selected);
  mcpl::cli::add_profile(app, selected);
  mcpl::cli::add_fifo_size(app, selected);
  mcpl::cli::add_balance(app, selected);
  mcpl::cli::add_graph(app, selected);
  mcpl::cli::add_lower(app, selected);
  mcpl::cli::add_dse(app, selected);
  mcpl::cli::add_gaze(app, selected);
  mcpl::cli::add_hpe(app, selected);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "mcpl: error: " << e.what() << "\n(run 'mcpl --help' for the commands and their options)\n";
    return mcpl::cli::kUsage;
  }
  try {
    return selected ? selected() : mcpl::cli::kOk;
  } catch (const mcpl::DeadlockError& e) {
    std::cerr << "mcpl: error: " << e.what() << "\n";
    return mcpl::cli::kDeadlock;
  } catch (const std::exception& e) {
    std::cerr << "mcpl: error: " << e.what() << "\n";
    return mcpl::cli::kError;
  }
}

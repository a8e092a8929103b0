// mcpl: the command-line front end of the Monte-Carlo Perception Library.
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstring>
#include <iostream>

#include <unistd.h>

#include "mcpl/commands.hpp"
#include "mcpl/runtime.hpp"

namespace {

// Ctrl-C (SIGINT): the first asks the command to stop at its next step (a graph at its next
// channel operation, a loop between frames or iterations), unwinding cleanly, keeping the files it
// finished, and exiting with 130; a second one kills at once, as SIGINT does by default.
extern "C" void on_interrupt(int) {
  if (mcpl::stop_requested()) {
    std::signal(SIGINT, SIG_DFL);
    std::raise(SIGINT);
    return;
  }
  mcpl::request_stop();
  const char msg[] = "\nmcpl: interrupted; stopping at the next step (Ctrl-C again to kill)\n";
  [[maybe_unused]] const auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);  // async-signal-safe
}

// Not when SIGINT was ignored when we started (a background job of a shell without job control,
// nohup): that caller asked for the terminal's Ctrl-C not to reach us.
void install_interrupt_handler() {
  struct sigaction old;
  if (sigaction(SIGINT, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) return;
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
}

}  // namespace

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
  install_interrupt_handler();
  try {
    return selected ? selected() : mcpl::cli::kOk;
  } catch (const mcpl::Interrupted&) {
    std::cerr << "mcpl: stopped by Ctrl-C; the files it finished are complete, none is left half-written\n";
    return mcpl::cli::kInterrupted;
  } catch (const mcpl::DeadlockError& e) {
    std::cerr << "mcpl: error: " << e.what() << "\n";
    return mcpl::cli::kDeadlock;
  } catch (const std::exception& e) {
    std::cerr << "mcpl: error: " << e.what() << "\n";
    return mcpl::cli::kError;
  }
}

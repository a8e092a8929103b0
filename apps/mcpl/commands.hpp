#pragma once
// Each subcommand registers its options on the CLI11 app and returns the function that runs it.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

#include "mcpl/model/model.hpp"

namespace mcpl::cli {

using Command = std::function<int()>;

void add_example(CLI::App& app, Command& selected);
void add_objects(CLI::App& app, Command& selected);
void add_dataset(CLI::App& app, Command& selected);  // dataset and show
void add_model(CLI::App& app, Command& selected);
void add_configure(CLI::App& app, Command& selected);
void add_run(CLI::App& app, Command& selected);
void add_eval(CLI::App& app, Command& selected);
void add_profile(CLI::App& app, Command& selected);
void add_fifo_size(CLI::App& app, Command& selected);
void add_balance(CLI::App& app, Command& selected);
void add_graph(CLI::App& app, Command& selected);
void add_lower(CLI::App& app, Command& selected);
void add_dse(CLI::App& app, Command& selected);
void add_gaze(CLI::App& app, Command& selected);  // gaze sequence, train, run, eval, profile, balance
void add_gaze_tuning(CLI::App* gaze, Command& selected);  // gaze profile, balance
void add_gaze_partition(CLI::App* gaze, Command& selected);  // gaze partition
void add_hpe(CLI::App& app, Command& selected);  // hpe geometry, triangulate

// LoadOptions from --package-path values.
model::LoadOptions load_options(const std::vector<std::string>& package_paths);

// Exit codes shared by every subcommand.
inline constexpr int kOk = 0;
inline constexpr int kError = 1;     // bad input, failed run
inline constexpr int kUsage = 2;     // command line not understood
inline constexpr int kDeadlock = 3;  // the graph deadlocked
inline constexpr int kInterrupted = 130;  // stopped by Ctrl-C (128 + SIGINT, as a shell reports it)

}  // namespace mcpl::cli

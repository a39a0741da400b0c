#pragma once
// `whitted sweep SCENE`: run time against error over a grid of quality knobs.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace whitted {

struct SweepArgs {
  std::string scene;
  std::string reference;       ///< linear EXR of the same size; empty: rendered here
  std::string save_reference;  ///< write the rendered reference here
  std::vector<std::string> knobs;
  std::string grid = "axes";  ///< axes | product
  std::string csv, plot;
  std::string metric = "flip";
  double target_error = -1.0;
  int repeats = 3;
  int threads = 0;
  int width = 0, height = 0;
  bool quiet = false;
  std::string command_line;
};

CLI::App* add_sweep_command(CLI::App& app, SweepArgs& args);

/// Exit 0; with --target-error, 1 when no frontier setting reaches it.
int run_sweep(const SweepArgs& args);

}  // namespace whitted

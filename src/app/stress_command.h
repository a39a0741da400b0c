#pragma once
// `whitted stress`: the numerical stress suite of NUMERICS.md, N1 to N18.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace whitted {

struct StressArgs {
  std::vector<std::string> tests;  ///< empty: all
  std::string size = "quick";
  std::string json;
  std::string images;
};

CLI::App* add_stress_command(CLI::App& app, StressArgs& args);

/// Exit 0 when every robust-path row passes, 1 otherwise.
int run_stress(const StressArgs& args);

}  // namespace whitted

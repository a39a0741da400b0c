#pragma once
// `whitted diff A B`: idiff's comparison, flags and exit codes (0 pass,
// 1 warning, 2 failure, 3 size mismatch, 4 file error), plus relMSE and FLIP,
// a difference image and a FLIP heatmap.

#include "image/compare.h"

#include <CLI/CLI.hpp>

#include <string>

namespace whitted {

struct DiffArgs {
  std::string a, b;
  DiffThresholds thresholds;
  std::string diff_out;  ///< -o: the difference image
  bool diff_only_on_fail = false;
  bool absolute = false;
  float scale = 1.f;
  std::string heatmap;  ///< FLIP error heatmap (PNG)
  std::string json;
  bool quiet = false;
};

CLI::App* add_diff_command(CLI::App& app, DiffArgs& args);
int run_diff(const DiffArgs& args);

}  // namespace whitted

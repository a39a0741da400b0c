#pragma once
// `whitted regress DIR`: render every scene of a suite, compare it with its
// reference image and render statistics, print gtest-style lines and write a
// self-contained HTML report (docs/regression.md).

#include <CLI/CLI.hpp>

#include <string>

namespace whitted {

struct RegressArgs {
  std::string dir;
  bool update = false;     ///< rewrite the references of the selected scenes
  std::string report;      ///< HTML report (default: OUTPUT_DIR/report.html)
  std::string filter;      ///< glob over scene names; a leading '-' excludes
  int jobs = 1;            ///< renders run at once (each a separate process)
  std::string output_dir;  ///< new renders, previews, diffs (default: regress-out)
  std::string renderer;    ///< the whitted binary to render with (default: this one)
  double timeout_s = 0.0;  ///< per render; 0: none
};

CLI::App* add_regress_command(CLI::App& app, RegressArgs& args);

/// 0 when every selected scene passed (or was updated), 1 otherwise.
int run_regress(const RegressArgs& args);

}  // namespace whitted

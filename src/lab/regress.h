#pragma once
// Image regression suites. A suite is a folder: scene files, each with an
// optional sidecar NAME.regress.json (render options, thresholds, a scene
// elsewhere, exact variants), an optional suite.json of defaults, and the
// references in refs/NAME.exr (half float) with refs/NAME.stats.json.

#include "image/compare.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace whitted {

struct RegressCase {
  std::string name;                      ///< the scene file's stem
  std::string scene;                     ///< path of the scene to render
  std::string sidecar;                   ///< its NAME.regress.json, if any
  std::vector<std::string> render_args;  ///< extra `whitted render` options
  DiffThresholds thresholds;
  /// Renders that must give exactly the same pixels as the main one (other
  /// thread counts, other structures): extra options replacing the main ones.
  std::vector<std::vector<std::string>> exact_variants;
  std::vector<std::string> exact_labels;  ///< each variant's own options, for messages
};

/// Every case of the suite in `dir`, sorted by name; throws InputError naming
/// the file and JSON pointer of anything malformed.
std::vector<RegressCase> load_suite(const std::string& dir);

/// fnmatch-style glob over names; patterns separated by ',' and a leading '-'
/// excluding (Blender's BLENDER_TEST_FILTER convention). Empty selects all.
bool filter_selects(const std::string& filter, const std::string& name);

enum class RegressStatus { kPassed, kFailed, kCrash, kNoOutput, kNoReference, kUpdated };
const char* status_word(RegressStatus s);

struct RegressResult {
  RegressCase test;
  RegressStatus status = RegressStatus::kPassed;
  std::string detail;            ///< the one-line reason
  std::vector<std::string> why;  ///< what changed besides pixels (ray counts, ...)
  DiffReport diff;               ///< when both images exist
  double seconds = 0.0;
  std::string log;                   ///< the render's stderr, for CRASH / NO OUTPUT
  std::string new_image, ref_image;  ///< EXR paths
  std::string new_png, ref_png, diff_png, heatmap_png;  ///< previews for the report
  std::string render_command, diff_command, update_command;
};

/// Differences between the reference's render statistics and the new ones,
/// as readable lines ("shadow rays 5625 -> 5000 (-11.1%)"); empty when equal.
std::vector<std::string> explain_stats(const nlohmann::json& reference, const nlohmann::json& now);

/// Values rounded to half float, as the references store them.
std::vector<float> round_to_half(const std::vector<float>& values);

}  // namespace whitted

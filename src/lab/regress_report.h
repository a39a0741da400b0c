#pragma once
// The self-contained HTML report of `whitted regress`: one row per scene
// (New | Reference | Diff x16 | FLIP heatmap, metrics, why, commands), failures
// first, images embedded so the file can be mailed or archived alone.

#include "lab/regress.h"

#include <string>
#include <vector>

namespace whitted {

/// The report as HTML. Images are embedded as data: URIs; hovering the new
/// image shows the reference. On load, a script records how many images the
/// browser decoded in <body data-images-loaded="N/M"> (the browser test reads it).
std::string regress_report_html(const std::string& suite,
                                const std::vector<RegressResult>& results);

/// Orders results as the report and summary show them: failures first.
void sort_failures_first(std::vector<RegressResult>& results);

}  // namespace whitted

#pragma once
// A log-log scatter plot of run time against error with the Pareto frontier
// drawn and labelled, rendered with OpenImageIO's drawing and text functions
// (text needs a TrueType font: DejaVu Sans, Debian's fonts-dejavu-core).

#include <string>
#include <vector>

namespace whitted {

struct PlotPoint {
  double x = 0, y = 0;  ///< both > 0 (log axes); others are left out
  std::string label;    ///< drawn beside frontier points
  bool frontier = false;
  bool excluded = false;  ///< drawn as a cross: not allowed on the frontier
};

struct PlotText {
  std::string title, x_label, y_label;
};

/// Writes a PNG; returns false (and writes the plot without text) when no font
/// was found. Throws OutputError when the file cannot be written.
bool write_pareto_plot(const std::string& path, const std::vector<PlotPoint>& points,
                       const PlotText& text);

}  // namespace whitted

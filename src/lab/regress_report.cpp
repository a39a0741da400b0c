#include "lab/regress_report.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace whitted {

namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t v = static_cast<uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<uint8_t>(bytes[i + 2]);
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

/// The PNG at `path` as a data: URI, or empty when there is none.
std::string data_uri(const std::string& path) {
  if (path.empty()) return "";
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return "data:image/png;base64," + base64(bytes.str());
}

int rank(RegressStatus s) {
  switch (s) {
    case RegressStatus::kCrash:
      return 0;
    case RegressStatus::kNoOutput:
      return 1;
    case RegressStatus::kNoReference:
      return 2;
    case RegressStatus::kFailed:
      return 3;
    case RegressStatus::kUpdated:
      return 4;
    case RegressStatus::kPassed:
      return 5;
  }
  return 6;
}

std::string g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string image_cell(const std::string& uri, const std::string& alt, const std::string& hover) {
  if (uri.empty()) return "<td class=\"none\">&mdash;</td>";
  std::string s = "<td><img src=\"" + uri + "\" alt=\"" + escape(alt) + "\"";
  if (!hover.empty())
    s += " data-new=\"" + uri + "\" data-ref=\"" + hover +
         "\" onmouseover=\"this.src=this.dataset.ref\" onmouseout=\"this.src=this.dataset.new\"" +
         " title=\"hover: reference\"";
  return s + "></td>";
}

}  // namespace

void sort_failures_first(std::vector<RegressResult>& results) {
  std::stable_sort(results.begin(), results.end(),
                   [](const RegressResult& a, const RegressResult& b) {
                     if (rank(a.status) != rank(b.status)) return rank(a.status) < rank(b.status);
                     return a.test.name < b.test.name;
                   });
}

std::string regress_report_html(const std::string& suite,
                                const std::vector<RegressResult>& results) {
  size_t failed = 0;
  for (const RegressResult& r : results)
    failed += r.status != RegressStatus::kPassed && r.status != RegressStatus::kUpdated;
  std::string h;
  h += "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<title>whitted regress: " + escape(suite) + "</title>\n";
  h += R"(<style>
body { font-family: sans-serif; margin: 1.5em; color: #222; }
table { border-collapse: collapse; }
th, td { border: 1px solid #ccc; padding: 4px 6px; vertical-align: top; text-align: left; }
tr.failed { background: #f8d7da; }
tr.passed { background: #e9f7ef; }
tr.updated { background: #fff3cd; }
td.status { font-weight: bold; white-space: nowrap; }
img { width: 240px; image-rendering: pixelated; display: block; }
td.metrics { min-width: 28em; max-width: 40em; }
code { font-size: 85%; white-space: pre-wrap; word-break: break-all; }
ul { margin: 0; padding-left: 1.2em; }
</style>
</head>
)";
  h += "<body>\n<h1>whitted regress: " + escape(suite) + "</h1>\n";
  h += "<p id=\"summary\">" + std::to_string(results.size()) + " scenes, " +
       std::to_string(failed) + " failed, " + std::to_string(results.size() - failed) +
       " passed or updated. <span id=\"load-status\"></span></p>\n";
  h += "<table id=\"results\">\n<thead><tr><th>Scene</th><th>Status</th><th>New (hover: "
       "reference)</th><th>Reference</th><th>Diff &times;16</th><th>FLIP</th><th>Metrics and "
       "reasons</th></tr></thead>\n<tbody>\n";
  for (const RegressResult& r : results) {
    const bool ok = r.status == RegressStatus::kPassed;
    const std::string cls = ok                                    ? "passed"
                            : r.status == RegressStatus::kUpdated ? "updated"
                                                                  : "failed";
    const std::string ref_uri = data_uri(r.ref_png);
    h += "<tr class=\"" + cls + "\" id=\"case-" + escape(r.test.name) + "\" data-status=\"" +
         status_word(r.status) + "\">";
    h += "<td>" + escape(r.test.name) + "</td>";
    h += "<td class=\"status\">" + std::string(status_word(r.status)) + "</td>";
    h += image_cell(data_uri(r.new_png), r.test.name + ": new", ref_uri);
    h += image_cell(ref_uri, r.test.name + ": reference", "");
    h += image_cell(data_uri(r.diff_png), r.test.name + ": difference x16", "");
    h += image_cell(data_uri(r.heatmap_png), r.test.name + ": FLIP", "");
    h += "<td class=\"metrics\"><ul>";
    if (!r.detail.empty()) h += "<li>" + escape(r.detail) + "</li>";
    const DiffReport& d = r.diff;
    if (d.pixels > 0) {
      h += "<li>max error " + g(d.max_error) + " @ (" + std::to_string(d.max_x) + ", " +
           std::to_string(d.max_y) + "), mean " + g(d.mean_error) + ", RMS " + g(d.rms_error) +
           ", PSNR " + g(d.psnr) + " dB</li>";
      h += "<li>" + std::to_string(d.nfail) + " pixels (" +
           g(100.0 * double(d.nfail) / double(d.pixels)) + "%) over " + g(r.test.thresholds.fail) +
           ", relMSE " + g(d.rel_mse) + ", FLIP mean " + g(d.flip.mean) + "</li>";
    }
    for (const std::string& w : r.why) h += "<li>" + escape(w) + "</li>";
    h += "<li>render: <code>" + escape(r.render_command) + "</code></li>";
    if (!r.diff_command.empty())
      h += "<li>compare: <code>" + escape(r.diff_command) + "</code></li>";
    h += "<li>update: <code>" + escape(r.update_command) + "</code></li>";
    if (!r.log.empty()) h += "<li>log: <code>" + escape(r.log) + "</code></li>";
    h += "</ul></td></tr>\n";
  }
  h += "</tbody>\n</table>\n";
  h += R"(<script>
window.addEventListener('load', function () {
  var images = Array.prototype.slice.call(document.images);
  var loaded = images.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length;
  document.body.setAttribute('data-images-loaded', loaded + '/' + images.length);
  document.getElementById('load-status').textContent = loaded + ' of ' + images.length + ' images loaded.';
});
</script>
</body>
</html>
)";
  return h;
}

}  // namespace whitted

#include "stress/stress.h"

#include <algorithm>
#include <cstdio>

namespace whitted {

void StressContext::report(const std::string& test, const std::string& variant,
                           const std::string& structure, const std::string& metric, double measured,
                           double threshold, bool required, std::string detail) {
  add({test, variant, structure, metric, measured, threshold, required, std::move(detail)});
}

namespace {

std::string number(double v) {
  char buf[32];
  if (v == static_cast<double>(static_cast<long long>(v)) && std::abs(v) < 1e15)
    std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(v));
  else
    std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

std::string format_stress_table(std::span<const StressRow> rows) {
  size_t wv = 7, ws = 9, wm = 6;
  for (const StressRow& r : rows) {
    wv = std::max(wv, r.variant.size());
    ws = std::max(ws, r.structure.size());
    wm = std::max(wm, r.metric.size());
  }
  std::string out;
  char line[1024];
  std::snprintf(line, sizeof line, "%-4s  %-*s  %-*s  %-*s  %12s  %10s  %-6s  %s\n", "test",
                int(wv), "variant", int(ws), "structure", int(wm), "metric", "measured",
                "threshold", "result", "detail");
  out += line;
  for (const StressRow& r : rows) {
    const char* verdict = r.pass() ? "PASS" : (r.required ? "FAIL" : "fail*");
    std::snprintf(line, sizeof line, "%-4s  %-*s  %-*s  %-*s  %12s  %10s  %-6s  %s\n",
                  r.test.c_str(), int(wv), r.variant.c_str(), int(ws), r.structure.c_str(), int(wm),
                  r.metric.c_str(), number(r.measured).c_str(), number(r.threshold).c_str(),
                  verdict, r.detail.c_str());
    out += line;
  }
  return out;
}

}  // namespace whitted

#include "accel/accel_options.h"

#include <charconv>
#include <cmath>

namespace whitted {

void AccelOptions::set(const std::string& entry) {
  const size_t dot = entry.find('.'), eq = entry.find('=');
  if (dot == std::string::npos || eq == std::string::npos || dot == 0 || eq < dot + 2 ||
      eq + 1 >= entry.size())
    throw InputError("--accel-opt " + entry + ": expected NAME.KEY=VALUE, e.g. bvh.bins=32");
  values_[entry.substr(0, eq)] = entry.substr(eq + 1);
}

const std::string* AccelOptions::find(const std::string& accel, const std::string& key) const {
  auto it = values_.find(accel + "." + key);
  if (it == values_.end()) return nullptr;
  read_.insert(it->first);
  return &it->second;
}

int AccelOptions::get_int(const std::string& accel, const std::string& key, int fallback, int lo,
                          int hi) const {
  const std::string* v = find(accel, key);
  if (!v) return fallback;
  int out = 0;
  auto [ptr, ec] = std::from_chars(v->data(), v->data() + v->size(), out);
  if (ec != std::errc() || ptr != v->data() + v->size() || out < lo || out > hi)
    throw InputError("--accel-opt " + accel + "." + key + "=" + *v + ": expected an integer in [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return out;
}

double AccelOptions::get_double(const std::string& accel, const std::string& key, double fallback,
                                double lo, double hi) const {
  const std::string* v = find(accel, key);
  if (!v) return fallback;
  char* end = nullptr;
  double out = std::strtod(v->c_str(), &end);
  if (end != v->c_str() + v->size() || !std::isfinite(out) || out < lo || out > hi)
    throw InputError("--accel-opt " + accel + "." + key + "=" + *v + ": expected a number in [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return out;
}

std::string AccelOptions::get_choice(const std::string& accel, const std::string& key,
                                     const std::string& fallback,
                                     std::initializer_list<const char*> choices) const {
  const std::string* v = find(accel, key);
  if (!v) return fallback;
  std::string list;
  for (const char* c : choices) {
    if (*v == c) return *v;
    list += (list.empty() ? "" : ", ") + std::string(c);
  }
  throw InputError("--accel-opt " + accel + "." + key + "=" + *v + ": expected one of " + list);
}

bool AccelOptions::get_bool(const std::string& accel, const std::string& key, bool fallback) const {
  return get_choice(accel, key, fallback ? "true" : "false", {"true", "false"}) == "true";
}

void AccelOptions::reject_unread(const std::string& accel) const {
  const std::string prefix = accel + ".";
  for (const auto& [k, v] : values_)
    if (k.compare(0, prefix.size(), prefix) == 0 && !read_.count(k))
      throw InputError("--accel-opt " + k + "=" + v + ": '" + accel + "' has no option '" +
                       k.substr(prefix.size()) + "'");
}

void AccelOptions::reject_other_structures(const std::string& used) const {
  for (const auto& [k, v] : values_) {
    const std::string structure = k.substr(0, k.find('.'));
    if (structure != used)
      throw InputError("--accel-opt " + k + "=" + v + ": the render uses " + used + ", not " +
                       structure + " (add --accel " + structure + ")");
  }
}

void AccelOptions::reject_unknown_structures(const std::set<std::string>& known) const {
  for (const auto& [k, v] : values_)
    if (!known.count(k.substr(0, k.find('.'))))
      throw InputError("--accel-opt " + k + "=" + v + ": unknown structure '" +
                       k.substr(0, k.find('.')) + "'");
}

}  // namespace whitted

#include "lab/regress.h"

#include "core/error.h"

#include <Imath/half.h>
#include <fnmatch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace whitted {

namespace fs = std::filesystem;

namespace {

const std::set<std::string> kSceneExtensions = {".json", ".gltf", ".glb", ".nff", ".obj", ".ply"};

// `whitted render` options a suite may set, with whether they take a value.
const std::vector<std::pair<std::string, bool>> kRenderOptions = {
    {"width", true},     {"height", true},           {"spp", true},
    {"max-depth", true}, {"min-contribution", true}, {"accel", true},
    {"accel-opt", true}, {"camera", true},           {"seed", true},
    {"threads", true},   {"spd-sampling", false}};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  try {
    nlohmann::json j = nlohmann::json::parse(text.str());
    if (!j.is_object()) throw InputError(path + ": expected a JSON object at the top level");
    return j;
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path + ": invalid JSON: " + e.what());
  }
}

const std::set<std::string> kTopKeys = {"scene", "render", "thresholds", "exact"};

void check_keys(const nlohmann::json& j, const std::string& path, bool allow_scene) {
  for (const auto& [key, value] : j.items()) {
    if (!kTopKeys.count(key) || (key == "scene" && !allow_scene))
      throw InputError(path + ": /" + key + ": unknown key (expected " +
                       (allow_scene ? "scene, " : "") + "render, thresholds or exact)");
  }
}

/// Render options as command-line arguments, checked against kRenderOptions.
std::vector<std::string> render_args(const nlohmann::json& options, const std::string& path,
                                     const std::string& pointer) {
  if (!options.is_object()) throw InputError(path + ": " + pointer + ": expected an object");
  std::vector<std::string> args;
  for (const auto& [raw_key, value] : options.items()) {
    std::string key = raw_key;
    std::replace(key.begin(), key.end(), '_', '-');
    const auto it = std::find_if(kRenderOptions.begin(), kRenderOptions.end(),
                                 [&](const auto& o) { return o.first == key; });
    const std::string where = path + ": " + pointer + "/" + raw_key;
    if (it == kRenderOptions.end()) {
      std::string names;
      for (const auto& o : kRenderOptions) names += (names.empty() ? "" : ", ") + o.first;
      throw InputError(where + ": unknown render option (expected one of " + names + ")");
    }
    if (!it->second) {
      if (!value.is_boolean()) throw InputError(where + ": expected true or false");
      if (value.get<bool>()) args.push_back("--" + key);
      continue;
    }
    auto scalar = [&](const nlohmann::json& v) {
      if (v.is_string()) return v.get<std::string>();
      if (v.is_number_integer()) return std::to_string(v.get<int64_t>());
      if (v.is_number()) {
        std::ostringstream s;
        s << v.get<double>();
        return s.str();
      }
      throw InputError(where + ": expected a number or a string");
    };
    if (value.is_array()) {
      for (const nlohmann::json& v : value) args.insert(args.end(), {"--" + key, scalar(v)});
    } else {
      args.insert(args.end(), {"--" + key, scalar(value)});
    }
  }
  return args;
}

void read_thresholds(const nlohmann::json& t, const std::string& path, DiffThresholds& out) {
  if (!t.is_object()) throw InputError(path + ": /thresholds: expected an object");
  for (const auto& [key, value] : t.items()) {
    const std::string where = path + ": /thresholds/" + key;
    if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0)
      throw InputError(where + ": expected a non-negative number");
    const double v = value.get<double>();
    if (key == "fail")
      out.fail = v;
    else if (key == "failrelative")
      out.fail_relative = v;
    else if (key == "failpercent")
      out.fail_percent = v;
    else if (key == "hardfail")
      out.hard_fail = v;
    else if (key == "allowfailures")
      out.allow_failures = static_cast<uint64_t>(v);
    else if (key == "warn")
      out.warn = v;
    else if (key == "warnrelative")
      out.warn_relative = v;
    else if (key == "warnpercent")
      out.warn_percent = v;
    else if (key == "hardwarn")
      out.hard_warn = v;
    else
      throw InputError(where +
                       ": unknown threshold (expected fail, failrelative, failpercent, hardfail, "
                       "allowfailures, warn, warnrelative, warnpercent or hardwarn)");
  }
}

}  // namespace

std::vector<RegressCase> load_suite(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir + ": not a folder");
  nlohmann::json defaults = nlohmann::json::object();
  const std::string suite_file = (fs::path(dir) / "suite.json").string();
  if (fs::exists(suite_file)) {
    defaults = read_json(suite_file);
    check_keys(defaults, suite_file, false);
  }
  // Cases: scene files, and sidecars naming a scene elsewhere. Scene files that
  // share a name without a sidecar (x.json and x.nff) are each a case, named
  // with their extension, so none is silently left out.
  std::set<std::string> sidecars;
  std::map<std::string, std::vector<std::string>> scene_files;  // stem -> extensions
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string file = e.path().filename().string();
    if (file == "suite.json") continue;
    if (ends_with(file, ".regress.json")) {
      sidecars.insert(file.substr(0, file.size() - std::string(".regress.json").size()));
    } else if (kSceneExtensions.count(e.path().extension().string())) {
      scene_files[e.path().stem().string()].push_back(e.path().extension().string());
    }
  }
  std::vector<std::pair<std::string, std::string>> named;  // case name, scene file or ""
  for (const std::string& name : sidecars) named.emplace_back(name, "");
  for (auto& [stem, exts] : scene_files) {
    if (sidecars.count(stem)) continue;
    std::sort(exts.begin(), exts.end());
    for (const std::string& ext : exts)
      named.emplace_back(exts.size() == 1 ? stem : stem + ext,
                         (fs::path(dir) / (stem + ext)).string());
  }
  std::sort(named.begin(), named.end());
  std::vector<RegressCase> cases;
  for (const auto& [name, scene_file] : named) {
    RegressCase c;
    c.name = name;
    nlohmann::json side = nlohmann::json::object();
    const fs::path sidecar = fs::path(dir) / (name + ".regress.json");
    if (scene_file.empty() && fs::exists(sidecar)) {
      c.sidecar = sidecar.string();
      side = read_json(c.sidecar);
      check_keys(side, c.sidecar, true);
    }
    const std::string where = c.sidecar.empty() ? suite_file : c.sidecar;
    if (!scene_file.empty()) {
      c.scene = scene_file;
    } else if (side.contains("scene")) {
      if (!side["scene"].is_string()) throw InputError(c.sidecar + ": /scene: expected a path");
      c.scene = (fs::path(dir) / side["scene"].get<std::string>()).lexically_normal().string();
    } else {
      for (const std::string& ext : kSceneExtensions) {
        const fs::path p = fs::path(dir) / (name + ext);
        if (fs::exists(p)) c.scene = p.string();
      }
      if (c.scene.empty())
        throw InputError(c.sidecar + ": /scene: missing (no scene file " + name + ".*)");
    }
    nlohmann::json render = defaults.value("render", nlohmann::json::object());
    if (side.contains("render")) {
      if (!side["render"].is_object()) throw InputError(where + ": /render: expected an object");
      render.update(side["render"]);
    }
    c.render_args = render_args(render, where, "/render");
    if (defaults.contains("thresholds"))
      read_thresholds(defaults["thresholds"], suite_file, c.thresholds);
    if (side.contains("thresholds")) read_thresholds(side["thresholds"], c.sidecar, c.thresholds);
    const nlohmann::json exact = side.contains("exact")       ? side["exact"]
                                 : defaults.contains("exact") ? defaults["exact"]
                                                              : nlohmann::json::array();
    if (!exact.is_array()) throw InputError(where + ": /exact: expected an array of objects");
    for (size_t i = 0; i < exact.size(); ++i) {
      nlohmann::json v = render;
      if (!exact[i].is_object())
        throw InputError(where + ": /exact/" + std::to_string(i) + ": expected an object");
      v.update(exact[i]);
      c.exact_variants.push_back(render_args(v, where, "/exact/" + std::to_string(i)));
      std::string label;
      for (const std::string& a : render_args(exact[i], where, "/exact/" + std::to_string(i)))
        label += (label.empty() ? "" : " ") + a;
      c.exact_labels.push_back(label);
    }
    cases.push_back(std::move(c));
  }
  return cases;
}

bool filter_selects(const std::string& filter, const std::string& name) {
  if (filter.empty()) return true;
  bool any_positive = false, selected = false;
  std::stringstream list(filter);
  std::string pattern;
  while (std::getline(list, pattern, ',')) {
    if (pattern.empty()) continue;
    if (pattern[0] == '-') {
      if (fnmatch(pattern.c_str() + 1, name.c_str(), 0) == 0) return false;
    } else {
      any_positive = true;
      selected = selected || fnmatch(pattern.c_str(), name.c_str(), 0) == 0;
    }
  }
  return any_positive ? selected : true;
}

const char* status_word(RegressStatus s) {
  switch (s) {
    case RegressStatus::kPassed:
      return "PASSED";
    case RegressStatus::kFailed:
      return "FAILED";
    case RegressStatus::kCrash:
      return "CRASH";
    case RegressStatus::kNoOutput:
      return "NO OUTPUT";
    case RegressStatus::kNoReference:
      return "NO REFERENCE";
    case RegressStatus::kUpdated:
      return "UPDATED";
  }
  return "?";
}

std::vector<std::string> explain_stats(const nlohmann::json& ref, const nlohmann::json& now) {
  std::vector<std::string> lines;
  auto compare_group = [&](const char* group, const char* noun) {
    const nlohmann::json a = ref.value(group, nlohmann::json::object());
    const nlohmann::json b = now.value(group, nlohmann::json::object());
    std::set<std::string> kinds;
    for (const auto& [k, v] : a.items()) kinds.insert(k);
    for (const auto& [k, v] : b.items()) kinds.insert(k);
    for (const std::string& k : kinds) {
      if (k == "total") continue;
      const int64_t x = a.contains(k) && a[k].is_number() ? a[k].get<int64_t>() : 0;
      const int64_t y = b.contains(k) && b[k].is_number() ? b[k].get<int64_t>() : 0;
      if (x == y) continue;
      char buf[160];
      if (x > 0)
        std::snprintf(buf, sizeof buf, "%s %s %lld -> %lld (%+.1f%%)", k.c_str(), noun,
                      static_cast<long long>(x), static_cast<long long>(y),
                      100.0 * double(y - x) / double(x));
      else
        std::snprintf(buf, sizeof buf, "%s %s %lld -> %lld", k.c_str(), noun,
                      static_cast<long long>(x), static_cast<long long>(y));
      lines.emplace_back(buf);
    }
  };
  compare_group("rays", "rays");
  compare_group("hits", "hits");
  if (ref.contains("deepest_depth") && now.contains("deepest_depth") &&
      ref["deepest_depth"] != now["deepest_depth"])
    lines.push_back("deepest ray depth reached " + ref["deepest_depth"].dump() + " -> " +
                    now["deepest_depth"].dump());
  for (const char* key : {"max_depth", "spp", "lights"}) {
    if (ref.contains(key) && now.contains(key) && ref[key] != now[key])
      lines.push_back(std::string(key) + " " + ref[key].dump() + " -> " + now[key].dump());
  }
  if (ref.contains("image") && now.contains("image") && ref["image"] != now["image"])
    lines.push_back("image size " + ref["image"].dump() + " -> " + now["image"].dump());
  return lines;
}

std::vector<float> round_to_half(const std::vector<float>& values) {
  std::vector<float> out(values.size());
  for (size_t i = 0; i < values.size(); ++i) out[i] = static_cast<float>(Imath::half(values[i]));
  return out;
}

}  // namespace whitted

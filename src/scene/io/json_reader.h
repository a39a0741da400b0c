#pragma once
// Strict typed access to a JSON document: every error names the file and the
// JSON pointer of the offending value (DESIGN.md 4.1), e.g.
//   scene.json: /objects/3/radius: expected a positive number, got -2

#include "core/error.h"
#include "core/math.h"

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>
#include <string_view>

namespace whitted {

using Json = nlohmann::json;

class JsonReader {
 public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  /// Parses text, reporting syntax errors as file:line:column.
  Json parse(const std::string& text) const;

  [[noreturn]] void fail(const std::string& ptr, const std::string& what) const;

  static std::string child(const std::string& ptr, std::string_view key);
  static std::string child(const std::string& ptr, size_t index) {
    return ptr + "/" + std::to_string(index);
  }

  /// Requires an object whose keys are all in `allowed`.
  void expect_object(const Json& j, const std::string& ptr,
                     std::initializer_list<std::string_view> allowed) const;
  void expect_array(const Json& j, const std::string& ptr) const;

  double number(const Json& j, const std::string& ptr) const;
  double positive(const Json& j, const std::string& ptr) const;
  double non_negative(const Json& j, const std::string& ptr) const;
  int64_t integer(const Json& j, const std::string& ptr, int64_t lo, int64_t hi) const;
  bool boolean(const Json& j, const std::string& ptr) const;
  std::string string(const Json& j, const std::string& ptr) const;
  DVec3 vec3(const Json& j, const std::string& ptr) const;
  /// A non-negative RGB triple.
  float colour_component(const Json& j, const std::string& ptr) const;
  Color color(const Json& j, const std::string& ptr) const;
  /// A non-negative number (grey) or RGB triple.
  Color color_or_number(const Json& j, const std::string& ptr) const;

  /// The member `key` of object j, or nullptr.
  static const Json* find(const Json& j, std::string_view key) {
    auto it = j.find(key);
    return it == j.end() ? nullptr : &*it;
  }

 private:
  std::string file_;
};

}  // namespace whitted

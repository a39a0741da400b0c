#pragma once
// `--accel-opt name.key=value` settings for the structures' Config structs.
// Each structure reads its own keys; a key nobody reads is an error, so a typo
// never passes silently.

#include "core/error.h"

#include <map>
#include <set>
#include <string>

namespace whitted {

class AccelOptions {
 public:
  /// Parses "name.key=value". Throws InputError on a malformed entry.
  void set(const std::string& entry);
  void set(const std::string& accel, const std::string& key, const std::string& value) {
    values_[accel + "." + key] = value;
  }

  int get_int(const std::string& accel, const std::string& key, int fallback, int lo, int hi) const;
  double get_double(const std::string& accel, const std::string& key, double fallback, double lo,
                    double hi) const;
  std::string get_choice(const std::string& accel, const std::string& key,
                         const std::string& fallback,
                         std::initializer_list<const char*> choices) const;
  bool get_bool(const std::string& accel, const std::string& key, bool fallback) const;

  /// Throws InputError naming any option addressed to `accel` that no getter read.
  /// Every setting as "name.key=value", sorted, comma-separated.
  std::string describe() const {
    std::string out;
    for (const auto& [k, v] : values_) out += (out.empty() ? "" : ",") + k + "=" + v;
    return out;
  }

  void reject_unread(const std::string& accel) const;
  /// Throws InputError naming any option addressed to a structure not in `known`.
  void reject_unknown_structures(const std::set<std::string>& known) const;
  /// For a command that builds one structure: an option naming another would
  /// silently do nothing, so it is an InputError naming both.
  void reject_other_structures(const std::string& used) const;

 private:
  const std::string* find(const std::string& accel, const std::string& key) const;
  std::map<std::string, std::string> values_;
  mutable std::set<std::string> read_;
};

}  // namespace whitted

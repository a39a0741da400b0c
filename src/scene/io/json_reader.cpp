#include "scene/io/json_reader.h"

#include <cmath>
#include <sstream>
#include <unordered_set>
#include <vector>

namespace whitted {

namespace {

std::string describe(const Json& j) {
  std::string s = j.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

const char* type_name(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::object:
      return "an object";
    case Json::value_t::array:
      return "an array";
    case Json::value_t::string:
      return "a string";
    case Json::value_t::boolean:
      return "a boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float:
      return "a number";
    default:
      return "an unknown value";
  }
}

}  // namespace

namespace {

std::string line_column(const std::string& text, size_t byte) {
  size_t line = 1, col = 1;
  for (size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return std::to_string(line) + ":" + std::to_string(col);
}

}  // namespace

/// The JSON pointer of the value being parsed, kept from the parser's events,
/// so that a duplicate key (which nlohmann::json resolves silently to the last
/// value: a second "objects": [] would drop the scene) is an error at its place.
class DuplicateKeyCheck {
 public:
  struct Duplicate {
    std::string pointer, key;
  };
  bool operator()(int, Json::parse_event_t event, Json& parsed) {
    using E = Json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start:
        frames_.push_back({event == E::array_start, 0, {}, {}});
        break;
      case E::object_end:
      case E::array_end:
        if (!frames_.empty()) frames_.pop_back();
        element_done();
        break;
      case E::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second) throw Duplicate{pointer(), f.key};
        break;
      }
      case E::value:
        element_done();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool array;
    size_t index;
    std::unordered_set<std::string> keys;
    std::string key;
  };
  void element_done() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  std::string pointer() const {
    std::string out;
    for (const Frame& f : frames_) {
      out += '/';
      if (f.array) {
        out += std::to_string(f.index);
        continue;
      }
      for (char c : f.key) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
    }
    return out;
  }
  std::vector<Frame> frames_;
};

Json JsonReader::parse(const std::string& text) const {
  try {
    return Json::parse(text, DuplicateKeyCheck());
  } catch (const DuplicateKeyCheck::Duplicate& d) {
    fail(d.pointer, "duplicate key '" + d.key +
                        "' (a key may appear once in an object; JSON parsers disagree on "
                        "which value wins)");
  } catch (const Json::parse_error& e) {
    std::string msg = e.what();
    if (auto p = msg.find(": syntax error"); p != std::string::npos)
      msg = msg.substr(p + 2);
    else if (auto q = msg.find("] "); q != std::string::npos)
      msg = msg.substr(q + 2);
    throw InputError(file_ + ":" + line_column(text, e.byte > 0 ? e.byte - 1 : 0) +
                     ": invalid JSON: " + msg);
  } catch (const Json::exception& e) {
    // Numbers beyond double range ("1e999") are reported without a position;
    // find the quoted token to give one.
    std::string msg = e.what();
    if (auto q = msg.find("] "); q != std::string::npos) msg = msg.substr(q + 2);
    std::string where;
    if (auto a = msg.find('\''), b = msg.rfind('\''); a != std::string::npos && b > a)
      if (auto at = text.find(msg.substr(a + 1, b - a - 1)); at != std::string::npos)
        where = ":" + line_column(text, at);
    throw InputError(file_ + where + ": invalid JSON: " + msg + " (expected a finite number)");
  }
}

void JsonReader::fail(const std::string& ptr, const std::string& what) const {
  throw InputError(file_ + ": " + (ptr.empty() ? std::string("/") : ptr) + ": " + what);
}

std::string JsonReader::child(const std::string& ptr, std::string_view key) {
  std::string out = ptr + "/";
  for (char c : key) {  // RFC 6901 escaping
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

void JsonReader::expect_object(const Json& j, const std::string& ptr,
                               std::initializer_list<std::string_view> allowed) const {
  if (!j.is_object()) fail(ptr, std::string("expected an object, got ") + type_name(j));
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (std::string_view a : allowed) ok = ok || a == it.key();
    if (!ok) {
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(child(ptr, it.key()), "unknown key '" + it.key() + "' (expected one of: " + list + ")");
    }
  }
}

void JsonReader::expect_array(const Json& j, const std::string& ptr) const {
  if (!j.is_array()) fail(ptr, std::string("expected an array, got ") + type_name(j));
}

double JsonReader::number(const Json& j, const std::string& ptr) const {
  if (!j.is_number()) fail(ptr, std::string("expected a number, got ") + type_name(j));
  double v = j.get<double>();
  if (!std::isfinite(v)) fail(ptr, "expected a finite number, got " + describe(j));
  return v;
}

double JsonReader::positive(const Json& j, const std::string& ptr) const {
  double v = number(j, ptr);
  if (!(v > 0)) fail(ptr, "expected a positive number, got " + describe(j));
  return v;
}

double JsonReader::non_negative(const Json& j, const std::string& ptr) const {
  double v = number(j, ptr);
  if (!(v >= 0)) fail(ptr, "expected a non-negative number, got " + describe(j));
  return v;
}

int64_t JsonReader::integer(const Json& j, const std::string& ptr, int64_t lo, int64_t hi) const {
  if (!j.is_number_integer())
    fail(ptr,
         std::string("expected an integer, got ") + (j.is_number() ? describe(j) : type_name(j)));
  if (j.is_number_unsigned() && j.get<uint64_t>() > static_cast<uint64_t>(INT64_MAX))
    fail(ptr, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "], got " + describe(j));
  int64_t v = j.get<int64_t>();
  if (v < lo || v > hi)
    fail(ptr, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "], got " + describe(j));
  return v;
}

bool JsonReader::boolean(const Json& j, const std::string& ptr) const {
  if (!j.is_boolean()) fail(ptr, std::string("expected true or false, got ") + type_name(j));
  return j.get<bool>();
}

std::string JsonReader::string(const Json& j, const std::string& ptr) const {
  if (!j.is_string()) fail(ptr, std::string("expected a string, got ") + type_name(j));
  return j.get<std::string>();
}

DVec3 JsonReader::vec3(const Json& j, const std::string& ptr) const {
  if (!j.is_array() || j.size() != 3)
    fail(ptr, "expected an array of 3 numbers, got " + describe(j));
  return {number(j[0], child(ptr, 0)), number(j[1], child(ptr, 1)), number(j[2], child(ptr, 2))};
}

/// Colours are stored as float: a component beyond the float range would
/// become infinity and every pixel it touches NaN.
float JsonReader::colour_component(const Json& j, const std::string& ptr) const {
  const double v = non_negative(j, ptr);
  if (v > 3.4028234663852886e38)
    fail(ptr, "expected a colour component a float can hold (at most 3.4e38), got " + describe(j));
  return static_cast<float>(v);
}

Color JsonReader::color(const Json& j, const std::string& ptr) const {
  if (!j.is_array() || j.size() != 3)
    fail(ptr, "expected an RGB array of 3 numbers, got " + describe(j));
  return Color(colour_component(j[0], child(ptr, 0)), colour_component(j[1], child(ptr, 1)),
               colour_component(j[2], child(ptr, 2)));
}

Color JsonReader::color_or_number(const Json& j, const std::string& ptr) const {
  if (j.is_number()) return Color(colour_component(j, ptr));
  return color(j, ptr);
}

}  // namespace whitted

#pragma once
// Helpers shared by the tests: temporary folders, scene files written from
// strings, and in-process runs of the `whitted` command.

#include "scene/scene.h"

#include <filesystem>
#include <string>
#include <vector>

namespace whitted::test {

/// A fresh folder under the system temp dir, removed on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::filesystem::path path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Writes `text` to `name` in this folder and returns its path.
  std::string write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path path_;
};

struct AppRun {
  int exit_code;
  std::string err;  ///< what the command printed on stderr
};

/// Runs `whitted ARGS...` in-process, capturing stderr.
AppRun run_whitted(const std::vector<std::string>& args);

/// Loads a scene from JSON text (written to a temporary file).
Scene load_scene_text(const std::string& json);

std::string source_path(const std::string& relative);

/// Standard base64 (RFC 4648), for glTF data URIs built in tests.
std::string base64(const std::string& bytes);

}  // namespace whitted::test

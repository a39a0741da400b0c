#include "core/atomic_file.h"

#include "core/error.h"

#include <unistd.h>

namespace whitted {

namespace fs = std::filesystem;

fs::path temporary_sibling(const fs::path& target) {
  std::string name(".");
  name += target.filename().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  name += target.extension().string();
  return target.parent_path() / name;
}

void commit_temporary(const fs::path& tmp, const fs::path& target) {
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    discard_temporary(tmp);
    throw OutputError(target.string() +
                      ": cannot move the finished file into place: " + ec.message());
  }
}

void discard_temporary(const fs::path& tmp) noexcept {
  std::error_code ec;
  fs::remove(tmp, ec);
}

}  // namespace whitted

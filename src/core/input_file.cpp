#include "core/input_file.h"

#include "core/error.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace whitted {

std::string file_kind(unsigned mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

namespace {

std::string what_it_is(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory, not a file";
  const std::string kind = file_kind(mode);
  return kind == "not a regular file" ? kind : "not a regular file (" + kind + ")";
}

std::string size_text(uint64_t bytes) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buf;
}

void check_name(const std::string& path) {
  if (path.find('\0') != std::string::npos)
    throw InputError(path.substr(0, path.find('\0')) +
                     ": the file name contains a NUL byte (\\u0000)");
  if (path.empty()) throw InputError("an empty file name");
}

void check_stat(const std::string& path, const struct stat& st, uint64_t max_bytes) {
  if (!S_ISREG(st.st_mode)) throw InputError(path + ": " + what_it_is(st.st_mode));
  const auto size = static_cast<uint64_t>(st.st_size);
  if (size > max_bytes)
    throw InputError(path + ": " + size_text(size) + ", larger than the limit file-mb=" +
                     std::to_string(max_bytes >> 20) + file_limit_hint());
}

}  // namespace

std::string file_limit_hint() {
  return " (raise it with --limit file-mb=N)";
}

uint64_t check_input_file(const std::string& path, uint64_t max_bytes) {
  check_name(path);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError(path + ": " + (errno == ENOENT ? "no such file" : std::strerror(errno)));
  check_stat(path, st, max_bytes);
  return static_cast<uint64_t>(st.st_size);
}

std::string read_input_file(const std::string& path, uint64_t max_bytes) {
  // stat first: opening a device can itself do something (a tape rewinds, a
  // watchdog arms); then fstat the descriptor, against a swap in between.
  check_input_file(path, max_bytes);
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0) check_stat(path, st, max_bytes);
    throw InputError(path + ": " + (err == ENOENT ? "no such file" : "cannot open file: ") +
                     (err == ENOENT ? "" : std::strerror(err)));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    throw InputError(path + ": cannot open file");
  }
  try {
    check_stat(path, st, max_bytes);
  } catch (...) {
    ::close(fd);
    throw;
  }
  std::string data;
  data.resize(static_cast<size_t>(st.st_size));
  size_t got = 0;
  while (got < data.size()) {
    const ssize_t n = ::read(fd, data.data() + got, data.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += static_cast<size_t>(n);
  }
  ::close(fd);
  if (got != data.size()) throw InputError(path + ": read error (the file changed while read)");
  return data;
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {
  }, sb{};
  if (a.find('\0') != std::string::npos || b.find('\0') != std::string::npos) return false;
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace whitted

#include "core/output_file.h"

#include "core/error.h"
#include "core/input_file.h"
#include "core/temporary_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace whitted {

namespace fs = std::filesystem;

namespace {

/// write(2) until every byte is out; false with errno set on failure.
bool write_all(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) {
      errno = EIO;
      return false;
    }
    bytes.remove_prefix(static_cast<size_t>(n));
  }
  return true;
}

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw OutputError(path + ": " + what + ": " + std::strerror(err));
}

void write_in_place(const OutputTarget& t, const std::string& shown, std::string_view bytes) {
  // Our own standard streams are written through their descriptors: reopening
  // /proc/self/fd/1 would start a redirected log at offset 0.
  const int own =
      t.path == "/dev/stdout" || t.path == "/proc/self/fd/1" || t.path == "/dev/fd/1"   ? 1
      : t.path == "/dev/stderr" || t.path == "/proc/self/fd/2" || t.path == "/dev/fd/2" ? 2
                                                                                        : -1;
  if (own >= 0) {
    std::fflush(nullptr);
    if (!write_all(own, bytes)) fail(shown, "cannot write", errno);
    return;
  }
  const int fd = ::open(t.path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) fail(shown, "cannot open for writing", errno);
  if (!write_all(fd, bytes)) {
    const int err = errno;
    ::close(fd);
    fail(shown, "cannot write", err);
  }
  if (::close(fd) != 0) fail(shown, "cannot write", errno);
}

void write_replacing(const OutputTarget& t, const std::string& shown, std::string_view bytes) {
  remove_stale_temporaries(t.path);
  const std::string tmp = temporary_sibling(t.path, static_cast<long>(::getpid()));
  // A temp file of ours from an earlier failed attempt in this process is ours to replace.
  ::unlink(tmp.c_str());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(shown, "cannot create a temporary file beside it", errno);
  const int slot = register_temporary(tmp.c_str());
  auto abandon = [&](const char* what, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    release_temporary(slot);
    fail(shown, what, err);
  };
  // A full disk shows as ENOSPC from write(2), or (delayed allocation) from fsync.
  if (!write_all(fd, bytes)) abandon("cannot write", errno);
  if (::fsync(fd) != 0 && errno != EINVAL) abandon("cannot write", errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    release_temporary(slot);
    fail(shown, "cannot write", err);
  }
  if (::rename(tmp.c_str(), t.path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    release_temporary(slot);
    fail(shown, "cannot move the finished file into place", err);
  }
  release_temporary(slot);
}

}  // namespace

OutputTarget resolve_output(const std::string& path) {
  if (path.find('\0') != std::string::npos) throw OutputError("output path contains a NUL byte");
  if (path.empty()) throw OutputError("empty output path");
  struct stat followed {};
  if (::stat(path.c_str(), &followed) == 0) {
    if (S_ISDIR(followed.st_mode)) throw OutputError(path + ": is a directory, not a file");
    if (S_ISBLK(followed.st_mode))
      throw OutputError(path + ": a block device; outputs are never written to one");
    // A device, FIFO or socket (/dev/stdout when stdout is a pipe: the link
    // names "pipe:[N]", not a path) is written in place, through the name given.
    if (!S_ISREG(followed.st_mode)) return {path, true, true};
    // /dev/stdout, /dev/fd/N, /proc/self/fd/N naming a regular file (`>> log`):
    // the open descriptor's file, written in place, so its offset and the file
    // itself stay the caller's.
    if (path.rfind("/dev/std", 0) == 0 || path.rfind("/dev/fd/", 0) == 0 ||
        path.rfind("/proc/", 0) == 0)
      return {path, true, true};
    std::error_code ec;
    const fs::path real = fs::canonical(path, ec);
    if (!ec) return {real.string(), false, true};
  }
  fs::path p(path);
  for (int hops = 0;; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) {
      if (errno == ENOENT) return {p.string(), false, false};
      throw OutputError(path + ": cannot inspect: " + std::strerror(errno));
    }
    if (S_ISLNK(st.st_mode)) {
      if (hops >= 40) throw OutputError(path + ": too many levels of symbolic links");
      std::error_code ec;
      const fs::path next = fs::read_symlink(p, ec);
      if (ec) throw OutputError(path + ": cannot read the symbolic link: " + ec.message());
      p = next.is_absolute() ? next : p.parent_path() / next;
      continue;
    }
    if (S_ISDIR(st.st_mode)) throw OutputError(path + ": is a directory, not a file");
    return {p.string(), !S_ISREG(st.st_mode), true};
  }
}

void check_image_output(const std::string& path, const std::string& option) {
  try {
    const OutputTarget t = resolve_output(path);
    if (t.special) {
      struct stat st {};
      ::stat(t.path.c_str(), &st);
      throw InputError(option + " " + path + ": not a regular file (" + file_kind(st.st_mode) +
                       "); images are written only to regular files or new paths");
    }
  } catch (const OutputError& e) {
    throw InputError(option + " " + e.what());
  }
}

void write_output_file(const std::string& path, std::string_view bytes, bool allow_special) {
  const OutputTarget t = resolve_output(path);
  if (t.special) {
    if (!allow_special) {
      struct stat st {};
      ::stat(t.path.c_str(), &st);
      throw OutputError(path + ": not a regular file (" + file_kind(st.st_mode) +
                        "); images are written only to regular files or new paths");
    }
    write_in_place(t, path, bytes);
    return;
  }
  write_replacing(t, path, bytes);
}

std::string temporary_sibling(const std::string& target, long pid) {
  const fs::path p(target);
  std::string name(".");
  name += p.filename().string();
  name += ".tmp";
  name += std::to_string(pid);
  name += p.extension().string();
  return (p.parent_path() / name).string();
}

int remove_stale_temporaries(const std::string& target) noexcept {
  int removed = 0;
  try {
    const fs::path p(target);
    std::string prefix(1, '.');
    prefix.append(p.filename().string()).append(".tmp");
    const std::string suffix = p.extension().string();
    const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (name.size() <= prefix.size() + suffix.size() || name.compare(0, prefix.size(), prefix))
        continue;
      if (name.compare(name.size() - suffix.size(), suffix.size(), suffix)) continue;
      const std::string digits =
          name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
      if (digits.empty() || digits.size() > 9 ||
          digits.find_first_not_of("0123456789") != std::string::npos)
        continue;
      const long pid = std::stol(digits);
      if (pid <= 0 || pid == static_cast<long>(::getpid())) continue;
      if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // still running
      if (it->is_regular_file(ec) && ::unlink(it->path().c_str()) == 0) ++removed;
    }
  } catch (...) {
  }
  return removed;
}

}  // namespace whitted

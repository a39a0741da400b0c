#pragma once
// Reading a user's file without trusting it: only a regular file is read (a
// FIFO or device could block or never end, a directory is not a file), a path
// with a NUL byte is refused (the OS would open the part before it while the
// extension check saw the part after), and a file larger than the limit is an
// error before any byte is read.

#include <cstdint>
#include <string>

namespace whitted {

/// No size limit (for files the program itself wrote).
inline constexpr uint64_t kAnySize = UINT64_MAX;

/// The limit's message tail: "; raise it with --limit file-mb=N".
std::string file_limit_hint();

/// Throws InputError naming `path` unless it is a regular file (symlinks
/// followed) of at most `max_bytes`; returns its size.
uint64_t check_input_file(const std::string& path, uint64_t max_bytes = kAnySize);

/// The whole file, checked as above. The file is opened non-blocking and
/// checked with fstat, so a FIFO swapped in after the check still cannot block.
std::string read_input_file(const std::string& path, uint64_t max_bytes = kAnySize);

/// "a FIFO", "a character device", ... for a stat mode that is not a regular file.
std::string file_kind(unsigned mode);

/// Same file (device and inode) as an existing `other`.
bool same_file(const std::string& a, const std::string& b);

}  // namespace whitted

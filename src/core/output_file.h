#pragma once
// Writing an output so that it is never half-written and never replaces what it
// should not. A regular file (or a new path) is written to a temporary sibling,
// every byte and the close checked, and renamed over the target only then; a
// symlink is followed and its target replaced (the link stays a link); a device
// or FIFO (`--stats /dev/stdout`) is written in place, because renaming over it
// would turn it into a regular file. Temporary files are registered with the
// signal handler (core/temporary_files.h), so an interrupted write leaves none.

#include <string>
#include <string_view>

namespace whitted {

/// Where an output path leads once symlinks are followed.
struct OutputTarget {
  std::string path;      ///< the file that will be replaced or written
  bool special = false;  ///< a device, FIFO or socket: written in place
  bool exists = false;   ///< the (resolved) file exists now
};

/// Follows symlinks (a dangling one leads to the path it names); throws
/// OutputError for a directory, a symlink loop or a NUL byte in the path.
OutputTarget resolve_output(const std::string& path);

/// Throws InputError (before anything is rendered) unless an image could be
/// written at `path`: images go only to regular files or new paths.
/// `option` names the command-line option ("-o").
void check_image_output(const std::string& path, const std::string& option);

/// Writes `bytes` to `path` as described above; throws OutputError naming the
/// path and the reason (ENOSPC, EFBIG, ...) and leaves any old file as it was.
/// `allow_special`: whether a device or FIFO may be written in place.
void write_output_file(const std::string& path, std::string_view bytes, bool allow_special);

/// ".NAME.tmpPID.EXT" beside `target` (exposed for tests).
std::string temporary_sibling(const std::string& target, long pid);

/// Removes temporary siblings of `target` left by processes that no longer run
/// (a `kill -9` mid-write); returns how many. Never throws.
int remove_stale_temporaries(const std::string& target) noexcept;

}  // namespace whitted

#pragma once
// What every scene fuzz target does with its bytes: write them where a user's
// file would be, load them as one, and render a few pixels of whatever loaded.
// Any input must end as a Scene or an InputError; anything else (a crash, a
// sanitizer report, an uncaught exception, a hang) is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

namespace whitted::fuzz {

/// A folder of this process's own for scratch files (removed at exit).
const std::string& scratch_dir();

/// Writes `size` bytes to scratch_dir()/name and returns the path.
std::string write_scratch(const std::string& name, const uint8_t* data, size_t size);

/// Loads `path` as a scene, and if it loads, renders it at 6 x 4 pixels, one
/// sample, depth at most 4, one thread. Returns 0 (libFuzzer's "keep going").
int load_and_render(const std::string& path);

}  // namespace whitted::fuzz

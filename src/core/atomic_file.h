#pragma once
// Writing a file so that readers never see a partial one: write a temporary
// file in the same folder (same filesystem, so the rename is atomic), then
// rename it over the target.

#include <filesystem>

namespace whitted {

/// ".NAME.tmpPID.EXT" beside `target` (keeping the extension for format lookup).
std::filesystem::path temporary_sibling(const std::filesystem::path& target);

/// Renames `tmp` over `target`; on failure removes `tmp` and throws OutputError.
void commit_temporary(const std::filesystem::path& tmp, const std::filesystem::path& target);

/// Removes `tmp` if it exists (after a failed write); never throws.
void discard_temporary(const std::filesystem::path& tmp) noexcept;

}  // namespace whitted

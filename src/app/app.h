#pragma once
// The `whitted` command: subcommands and the mapping of failures to exit codes
// (DESIGN.md 3: 0 ok, 2 bad input of any kind, 1 internal failure or unwritable output).

namespace whitted {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;

/// Runs the command line; never throws.
int run_app(int argc, const char* const* argv);

/// "whitted 0.1.0 (abc1234)".
const char* version_string();

}  // namespace whitted

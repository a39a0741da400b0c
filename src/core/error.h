#pragma once
// Errors at the edges (loading, command line) carry where the problem is;
// main maps InputError to exit code 2 and everything else to 1.

#include <stdexcept>
#include <string>
#include <vector>

namespace whitted {

/// Bad user input: a file, option or value that is not what was expected.
/// what() reads "file:line: message" or "file: /json/pointer: message".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An output that cannot be written (exit code 1, not 2).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Warnings about a scene, collected while loading and printed once.
struct Warnings {
  std::vector<std::string> messages;
  void add(std::string m) { messages.push_back(std::move(m)); }
};

}  // namespace whitted

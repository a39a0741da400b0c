#pragma once
// SIGINT and SIGTERM as a request to stop, not an abrupt end: while an
// InterruptGuard lives, the first such signal sets a flag the renderer polls
// (RenderOptions::stop) and restores the default action, so a second one ends
// the process at once.

#include <atomic>

namespace whitted {

class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  /// Set once a signal arrived.
  const std::atomic<bool>& requested() const;
  /// The signal that arrived (SIGINT or SIGTERM), or 0.
  int signal() const;
  /// The conventional exit status for it, 128 + signal (130 for SIGINT, 143 for SIGTERM).
  int exit_code() const { return 128 + signal(); }
};

}  // namespace whitted

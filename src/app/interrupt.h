#pragma once
// SIGINT and SIGTERM end a run promptly at every stage. While an
// InterruptGuard lives (run_app holds one for every command), a signal removes
// the temporary files being written (core/temporary_files.h), stops the child
// process groups registered here (regress's renders), says so on stderr and
// exits 128 + signal. Inside a CooperativeInterrupts scope (the tile loop) the
// first signal is instead a request the renderer polls, so finished tiles can
// be kept (--partial); a second one ends the process as above.

#include <sys/types.h>
#include <atomic>

namespace whitted {

class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};

class CooperativeInterrupts {
 public:
  /// Clears the request; signals still end the process until begin().
  CooperativeInterrupts();
  /// Leaves cooperative mode: a signal from now on ends the process at once.
  ~CooperativeInterrupts();
  /// From now on the first signal is a request (the tile loop polls it).
  void begin();
  CooperativeInterrupts(const CooperativeInterrupts&) = delete;
  CooperativeInterrupts& operator=(const CooperativeInterrupts&) = delete;

  /// Set once a signal arrived (in this scope).
  const std::atomic<bool>& requested() const;
  /// The signal that arrived (SIGINT or SIGTERM), or 0; still valid after the
  /// scope ended, so read it after leaving cooperative mode.
  static int last_signal();
  int signal() const { return last_signal(); }
  /// The conventional exit status for it, 128 + signal (130 for SIGINT, 143 for SIGTERM).
  int exit_code() const { return 128 + signal(); }
};

/// A child's process group to stop (SIGKILL) if this process is interrupted;
/// returns a slot for release_child_group, -1 when all are taken.
int register_child_group(pid_t group) noexcept;
void release_child_group(int slot) noexcept;

}  // namespace whitted

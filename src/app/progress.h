#pragma once
// A progress bar on stderr, drawn only when stderr is a terminal (pbrt's
// ProgressReporter in spirit), refreshed at most ten times a second.

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace whitted {

class ProgressBar {
 public:
  ProgressBar(std::string title, bool enabled);
  /// Thread-safe; cheap when not redrawing (a try-lock, never a wait).
  void update(int done, int total);
  void finish();

 private:
  std::string title_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex mutex_;
};

}  // namespace whitted

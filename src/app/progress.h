#pragma once
// Progress on stderr: a bar drawn only when stderr is a terminal (pbrt's
// ProgressReporter in spirit), refreshed at most ten times a second; or, for
// scripts and tests that watch a render, lines "rendering: 12/300" for the
// first step and each further percent.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace whitted {

class ProgressBar {
 public:
  enum class Style : uint8_t { kNone, kBar, kLines };
  ProgressBar(std::string title, Style style);
  ProgressBar(std::string title, bool enabled)
      : ProgressBar(std::move(title), enabled ? Style::kBar : Style::kNone) {}
  /// Thread-safe; cheap when not redrawing (a try-lock, never a wait).
  void update(int done, int total);
  void finish();

 private:
  std::string title_;
  Style style_;
  int last_percent_ = -1;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex mutex_;
};

}  // namespace whitted

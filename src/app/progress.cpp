#include "app/progress.h"

#include <unistd.h>
#include <algorithm>
#include <cstdio>

namespace whitted {

ProgressBar::ProgressBar(std::string title, Style style)
    : title_(std::move(title)),
      style_(style == Style::kBar && !::isatty(STDERR_FILENO) ? Style::kNone : style),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void ProgressBar::update(int done, int total) {
  if (style_ == Style::kNone) return;
  if (style_ == Style::kLines) {
    std::lock_guard lock(mutex_);
    const int percent = total > 0 ? static_cast<int>(int64_t{done} * 100 / total) : 100;
    if (percent <= last_percent_ && done != 1) return;
    last_percent_ = std::max(percent, last_percent_);
    std::fprintf(stderr, "%s: %d/%d\n", title_.c_str(), done, total);
    std::fflush(stderr);
    return;
  }
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  auto now = std::chrono::steady_clock::now();
  if (done < total && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  constexpr int kWidth = 40;
  int filled = total > 0 ? done * kWidth / total : kWidth;
  double elapsed = std::chrono::duration<double>(now - start_).count();
  double remaining = done > 0 ? elapsed * (total - done) / done : 0.0;
  std::string bar(static_cast<size_t>(filled), '+');
  bar.resize(kWidth, ' ');
  std::fprintf(stderr, "\r%s: [%s] %3d%% (%.1fs|%.1fs)", title_.c_str(), bar.c_str(),
               total > 0 ? done * 100 / total : 100, elapsed, remaining);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (style_ != Style::kBar || !drawn_) return;
  std::fprintf(stderr, "\r%*s\r", 80, "");
  std::fflush(stderr);
}

}  // namespace whitted

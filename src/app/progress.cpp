#include "app/progress.h"

#include <unistd.h>
#include <cstdio>

namespace whitted {

ProgressBar::ProgressBar(std::string title, bool enabled)
    : title_(std::move(title)),
      enabled_(enabled && ::isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void ProgressBar::update(int done, int total) {
  if (!enabled_) return;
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
  if (!enabled_ || !drawn_) return;
  std::fprintf(stderr, "\r%*s\r", 80, "");
  std::fflush(stderr);
}

}  // namespace whitted

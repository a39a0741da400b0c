#include "app/interrupt.h"

#include "core/temporary_files.h"

#include <unistd.h>

#include <csignal>

namespace whitted {

namespace {

// Lock-free atomics are what a signal handler may touch (C++20 [support.signal]).
std::atomic<bool> g_cooperative{false};
std::atomic<bool> g_requested{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

constexpr int kChildSlots = 256;
std::atomic<pid_t> g_children[kChildSlots];
static_assert(std::atomic<pid_t>::is_always_lock_free);

struct sigaction g_previous_int, g_previous_term;
std::atomic<int> g_guards{0};

/// Only async-signal-safe calls: unlink, kill, write, _exit.
[[noreturn]] void end_now(int sig) {
  unlink_registered_temporaries();
  for (std::atomic<pid_t>& c : g_children) {
    const pid_t g = c.load();
    if (g > 0) ::kill(-g, SIGKILL);
  }
  char msg[] = "whitted: interrupted (signal NN); nothing more written\n";
  constexpr size_t at = sizeof("whitted: interrupted (signal ") - 1;
  msg[at] = static_cast<char>('0' + (sig / 10) % 10);
  msg[at + 1] = static_cast<char>('0' + sig % 10);
  const ssize_t ignored = ::write(2, msg, sizeof msg - 1);
  (void)ignored;
  ::_exit(128 + sig);
}

extern "C" void on_interrupt(int sig) {
  if (g_cooperative.load() && !g_requested.load()) {
    g_signal.store(sig, std::memory_order_relaxed);
    g_requested.store(true, std::memory_order_relaxed);
    return;
  }
  end_now(sig);
}

}  // namespace

InterruptGuard::InterruptGuard() {
  if (g_guards.fetch_add(1) != 0) return;  // nested (a test calling run_app): one handler
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &g_previous_int);
  sigaction(SIGTERM, &sa, &g_previous_term);
  // A file-size limit (ulimit -f) then fails write(2) with EFBIG, reported as
  // an output error, instead of killing the process mid-write.
  std::signal(SIGXFSZ, SIG_IGN);
  // A FIFO whose reader went away: write(2) fails with EPIPE, reported as an
  // output error naming the file, instead of a silent death by SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
}

InterruptGuard::~InterruptGuard() {
  if (g_guards.fetch_sub(1) != 1) return;
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
}

CooperativeInterrupts::CooperativeInterrupts() {
  g_requested.store(false);
  g_signal.store(0);
}

void CooperativeInterrupts::begin() {
  g_cooperative.store(true);
}

CooperativeInterrupts::~CooperativeInterrupts() {
  g_cooperative.store(false);
}

const std::atomic<bool>& CooperativeInterrupts::requested() const {
  return g_requested;
}

int CooperativeInterrupts::last_signal() {
  return g_signal.load();
}

int register_child_group(pid_t group) noexcept {
  for (int i = 0; i < kChildSlots; ++i) {
    pid_t expected = 0;
    if (g_children[i].compare_exchange_strong(expected, group)) return i;
  }
  return -1;
}

void release_child_group(int slot) noexcept {
  if (slot >= 0 && slot < kChildSlots) g_children[slot].store(0);
}

}  // namespace whitted

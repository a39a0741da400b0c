// Interrupted renders, with real processes and real signals: SIGINT/SIGTERM
// stop cleanly (exit 128 + signal, nothing written over the output, or with
// --partial the finished tiles in out.partial.exr), kill -9 leaves an existing
// output as it was, and --resume finishes to the bytes of a render never
// interrupted. The signal is sent once the render reports its first finished
// tile (--progress lines), so it always lands mid-render, without sleeps.

#include "image/image_io.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <fstream>

namespace whitted {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::string s(static_cast<size_t>(fs::file_size(p)), '\0');
  in.read(s.data(), static_cast<std::streamsize>(s.size()));
  return s;
}

struct Finished {
  int status = -1;     ///< exit code, or -1
  int signal = 0;      ///< the signal that ended it, or 0
  std::string stderr;  ///< everything it printed there
};

/// True once a progress line "rendering: K/N" with K >= fraction x N is in `err`.
bool progressed(const std::string& err, double fraction) {
  for (size_t at = err.find("rendering: "); at != std::string::npos;
       at = err.find("rendering: ", at + 1)) {
    long done = 0, total = 0;
    if (std::sscanf(err.c_str() + at, "rendering: %ld/%ld", &done, &total) == 2 &&
        done >= fraction * total)
      return true;
  }
  return false;
}

/// Runs `whitted ARGS` in `dir`; with `sig`, sends it once stderr shows progress
/// past `fraction` (default: the first progress line, "rendering: 1/N").
Finished run_process(const fs::path& dir, const std::vector<std::string>& args, int sig = 0,
                     double fraction = 0.0) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], STDERR_FILENO);
    close(fds[0]);
    close(fds[1]);
    if (chdir(dir.c_str()) != 0) _exit(127);
    std::vector<char*> argv{const_cast<char*>(WHITTED_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(WHITTED_BINARY, argv.data());
    _exit(127);
  }
  close(fds[1]);
  Finished f;
  bool sent = sig == 0;
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) {
    f.stderr.append(buf, static_cast<size_t>(n));
    if (!sent && progressed(f.stderr, fraction)) {
      kill(pid, sig);
      sent = true;
    }
  }
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status)) f.status = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) f.signal = WTERMSIG(status);
  return f;
}

std::vector<std::string> render_args(const std::vector<std::string>& extra) {
  // 256 tiles of 16 x 16 (at 4 samples, or adaptive): long enough that a signal
  // sent after the first tile always finds most of the render still to do.
  std::vector<std::string> a{"render",     test::source_path("scenes/showcase.json"),
                             "-o",         "out.png",
                             "--width",    "256",
                             "--height",   "256",
                             "--progress", "lines"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

/// Every file in `dir`, by name.
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(Interrupt, SigintWritesNothingAndKeepsTheExistingOutput) {
  test::TempDir dir;
  dir.write("out.png", "an image the user already had");
  Finished f = run_process(dir.path(), render_args({"--spp", "4"}), SIGINT);
  EXPECT_EQ(f.status, 130) << f.stderr;
  EXPECT_NE(f.stderr.find("interrupted (signal 2)"), std::string::npos) << f.stderr;
  EXPECT_EQ(slurp(dir.path() / "out.png"), "an image the user already had");
  EXPECT_EQ(listing(dir.path()), std::vector<std::string>{"out.png"});  // no temporary left
}

TEST(Interrupt, KillNineLeavesTheExistingOutputIntact) {
  test::TempDir dir;
  dir.write("out.png", "an image the user already had");
  Finished f = run_process(dir.path(), render_args({"--spp", "4", "--partial"}), SIGKILL);
  EXPECT_EQ(f.signal, SIGKILL);
  EXPECT_EQ(slurp(dir.path() / "out.png"), "an image the user already had");
  EXPECT_EQ(listing(dir.path()), std::vector<std::string>{"out.png"});
}

TEST(Interrupt, KillNineAtTheEndLeavesTheOldOutputOrTheNewNeverAPartOfOne) {
  // Killed once the last tile is reported: while the image is encoded, written
  // to its temporary file or renamed. Whichever moment it lands on, OUT is the
  // old bytes or a whole new image (a temporary file may stay behind: kill -9
  // cannot be cleaned up after).
  test::TempDir dir;
  dir.write("out.png", "an image the user already had");
  Finished f = run_process(dir.path(), render_args({"--spp", "4"}), SIGKILL, 1.0);
  const std::string now = slurp(dir.path() / "out.png");
  if (now != "an image the user already had") {
    const ImageData img = read_image((dir.path() / "out.png").string());
    EXPECT_EQ(img.width, 256);
    EXPECT_EQ(img.height, 256);
  }
  for (const std::string& name : listing(dir.path()))
    EXPECT_TRUE(name == "out.png" || name.find(".tmp") != std::string::npos) << name;
}

class Resume : public testing::TestWithParam<std::vector<std::string>> {};

TEST_P(Resume, SigtermKeepsFinishedTilesAndResumeGivesTheSameBytes) {
  // Adaptive sampling traces all pixel corners first (h + 1 of its 2h + 1
  // progress steps) and keeps nothing when stopped then; signal in the pixel rows.
  const bool adaptive = GetParam()[0] == "--aa";
  test::TempDir whole, parts;
  Finished ref = run_process(whole.path(), render_args(GetParam()));
  ASSERT_EQ(ref.status, 0) << ref.stderr;

  Finished stopped = run_process(parts.path(), render_args([&] {
                                   auto a = GetParam();
                                   a.push_back("--partial");
                                   return a;
                                 }()),
                                 SIGTERM, adaptive ? 0.6 : 0.0);
  ASSERT_EQ(stopped.status, 143) << stopped.stderr;
  EXPECT_FALSE(fs::exists(parts.path() / "out.png"));
  const PartialImage partial = read_partial_image((parts.path() / "out.partial.exr").string());
  const size_t finished =
      static_cast<size_t>(std::count(partial.done.begin(), partial.done.end(), uint8_t{1}));
  EXPECT_GT(finished, 0u);
  EXPECT_LT(finished, partial.done.size());

  auto resume_args = GetParam();
  resume_args.push_back("--resume");
  Finished resumed = run_process(parts.path(), render_args(resume_args));
  ASSERT_EQ(resumed.status, 0) << resumed.stderr;
  EXPECT_EQ(slurp(parts.path() / "out.png"), slurp(whole.path() / "out.png"));
  EXPECT_FALSE(fs::exists(parts.path() / "out.partial.exr"));
}

INSTANTIATE_TEST_SUITE_P(Samplers, Resume,
                         testing::Values(std::vector<std::string>{"--spp", "4"},
                                         std::vector<std::string>{"--aa", "adaptive"}),
                         [](const auto& p) {
                           return p.param[0] == "--spp" ? "uniform" : "adaptive";
                         });

TEST(Interrupt, ResumeRefusesThePartialImageOfOtherOptions) {
  test::TempDir dir;
  Finished stopped = run_process(dir.path(), render_args({"--spp", "4", "--partial"}), SIGINT);
  ASSERT_EQ(stopped.status, 130) << stopped.stderr;
  Finished other = run_process(dir.path(), render_args({"--spp", "4", "--resume", "--seed", "5"}));
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.stderr.find("out.partial.exr: is the partial image of a different scene"),
            std::string::npos)
      << other.stderr;
  EXPECT_FALSE(fs::exists(dir.path() / "out.png"));
  EXPECT_TRUE(fs::exists(dir.path() / "out.partial.exr"));  // still there to resume properly
}

TEST(Interrupt, ResumeWithoutAPartialImageIsBadInput) {
  test::TempDir dir;
  Finished f = run_process(dir.path(), render_args({"--resume"}));
  EXPECT_EQ(f.status, 2);
  EXPECT_NE(f.stderr.find("no partial image 'out.partial.exr'"), std::string::npos) << f.stderr;
}

}  // namespace
}  // namespace whitted
